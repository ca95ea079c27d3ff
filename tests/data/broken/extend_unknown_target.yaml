# the added transition's target is misspelled: reported at the fragment's line
initial: idle
include: [fragments/extends_to_musci.yaml]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
