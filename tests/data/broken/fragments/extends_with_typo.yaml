# 'transitons' is not a key of an extension
extend:
  idle:
    transitons: {music_play: music}
states:
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
