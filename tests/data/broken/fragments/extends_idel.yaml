# plugs music in, but misspells the state it extends
extend:
  idel:
    transitions: {music_play: music}
states:
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
