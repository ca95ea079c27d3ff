# two groups hold idle; the fragment gives each the event wave, to different states
initial: idle
include: [fragments/waves_by_two_groups.yaml]
groups:
  free: [idle, music]
  quiet: [idle]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {music_play: music, aborted: idle}
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
