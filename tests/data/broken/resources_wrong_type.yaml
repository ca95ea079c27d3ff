initial: idle
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
    resources:
      speaker: {node: cyborg_idle}
