initial: idle
include:
  - fragments/no_such_file.yaml
states:
  idle:
    transitions: {}
