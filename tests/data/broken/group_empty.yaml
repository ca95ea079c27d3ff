# a group without states
initial: idle
groups:
  free: []
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
