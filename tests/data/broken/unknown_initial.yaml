initial: idel
states:
  idle:
    transitions: {}
