initial: idle
include: [fragments/has_idle.yaml]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
