initial: idle
states:
  idle: cyborg_idle/idle
