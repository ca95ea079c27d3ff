initial: idle
states:
  idle:
    action: cyborg_idle/idle
     transitions: {aborted: idle}
