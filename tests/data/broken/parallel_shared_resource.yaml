initial: idle
states:
  idle:
    transitions: {music_play: both}
  both:
    parallel: true
    transitions: {succeeded: idle}
    states:
      music:
        resources: {speaker: cyborg_music}
      dance:
        resources: {base: cyborg_dance, speaker: cyborg_dance}
