# a group lists a state no file defines
initial: idle
groups:
  free: [idle, musik]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {music_play: music, aborted: idle}
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
