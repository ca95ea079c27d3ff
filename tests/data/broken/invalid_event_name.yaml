initial: idle
states:
  idle:
    transitions: {music-play: music}
  music:
    transitions: {succeeded: idle}
