states:
  idle:
    transitions: {}
