# a fragment extends a state nobody defines
initial: idle
include: [fragments/extends_idel.yaml]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
