# a group with the name of a state: `extend: {idle: ...}` could mean either
initial: idle
groups:
  idle: [idle, music]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {music_play: music, aborted: idle}
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
