initial: idle
defaults:
  server_timeout: five
states:
  idle:
    transitions: {}
