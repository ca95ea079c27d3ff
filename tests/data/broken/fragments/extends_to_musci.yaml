# the target of the added transition is a typo
extend:
  idle:
    transitions:
      music_play: musci
states:
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
