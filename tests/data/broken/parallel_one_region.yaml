initial: idle
states:
  idle:
    transitions: {go: both}
  both:
    parallel: true
    transitions: {done: idle}
    states:
      only_region: {}
