include:
  - ../include_cycle.yaml
states:
  music:
    transitions: {succeeded: idle}
