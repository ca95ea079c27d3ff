# idle already says where music_play goes; the fragment says otherwise
initial: idle
include: [fragments/extends_music_play.yaml]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {music_play: idle, aborted: idle}
