initial: idle
states:
  idle:
    transitions: {music_play: music}
  music:
    transitions: {succeeded: idle, stop: music_done}
  music_done:
    description: waits forever
