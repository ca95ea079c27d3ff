initial: idle
include: [fragments/with_initial.yaml]
states:
  idle:
    transitions: {music_play: music}
