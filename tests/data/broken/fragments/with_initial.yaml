initial: music
states:
  music:
    transitions: {succeeded: idle}
