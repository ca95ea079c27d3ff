initial: idle
states:
  idle:
    transitions: {music_play: Music}
  Music:
    transitions: {succeeded: idle}
