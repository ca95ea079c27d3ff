initial: idle
states:
  idle:
    transitions: {music_play: music}
  music:
    transitions: {succeeded: idle}
  selfie:
    transitions: {succeeded: idle}
