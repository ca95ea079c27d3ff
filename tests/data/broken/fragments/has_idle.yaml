# a fragment that defines 'idle' again
states:
  idle:
    transitions: {music_play: idle}
