initial: idle
states:
  idle:
    action: cyborg idle/idle
    transitions: {aborted: idle}
