# extends a state of the same file
initial: idle
extend:
  idle:
    transitions: {music_play: music}
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
