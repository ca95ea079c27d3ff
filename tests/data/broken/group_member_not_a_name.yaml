# a group's member must be a state name
initial: idle
groups:
  free: [idle, 3]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
