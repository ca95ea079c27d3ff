initial: idle
states:
  idle:
    transitions:
      on: idle
