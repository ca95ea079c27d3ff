initial: idle
states:
  idle:
    transitions:
      - aborted: idle
