initial: idle
states:
  idle:
    action: cyborg_idle/idle
    transitons: {aborted: idle}
