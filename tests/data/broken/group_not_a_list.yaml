# a group must be a list of states
initial: idle
groups:
  free: idle
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
