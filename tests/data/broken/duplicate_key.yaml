initial: idle
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle, music_play: music}
  music:
    transitions: {succeeded: idle}
  music:
    transitions: {aborted: idle}
