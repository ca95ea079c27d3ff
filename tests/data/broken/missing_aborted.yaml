initial: idle
states:
  idle:
    transitions: {music_play: music}
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle}
