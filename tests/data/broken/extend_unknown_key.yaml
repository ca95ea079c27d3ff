# the extension's keys are checked like a state's
initial: idle
include: [fragments/extends_with_typo.yaml]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
