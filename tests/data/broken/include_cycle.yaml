initial: idle
include: [fragments/cycle_b.yaml]
states:
  idle:
    transitions: {music_play: music}
