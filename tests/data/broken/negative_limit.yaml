initial: idle
states:
  idle:
    action: cyborg_idle/idle
    transitions: {aborted: idle}
    limits: {preempt_timeout: -1}
