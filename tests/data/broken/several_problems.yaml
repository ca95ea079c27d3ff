# several problems at once: all of them are reported
initial: idle
states:
  idle:
    action: cyborg_idle/idle
    transitions: {music_play: musik, aborted: idle}
  music:
    action: cyborg_music/music
    transitons: {succeeded: idle}
  joke:
    action: cyborg_joke/joke
    transitions: {succeeded: idle}
    limits: {max_duration: -5}
