version: 2
initial: idle
states:
  idle: {}
