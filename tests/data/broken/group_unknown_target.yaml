# the fragment's group transition leads to a state no file defines
initial: idle
include: [fragments/waves_to_wavng.yaml]
groups:
  free: [idle, music]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {music_play: music, aborted: idle}
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
