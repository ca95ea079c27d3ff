# adds a transition on an event idle already has
extend:
  idle:
    transitions:
      music_play: music
states:
  music:
    action: cyborg_music/music
    transitions: {succeeded: idle, aborted: idle}
