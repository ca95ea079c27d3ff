states:
  both:
    parallel: true
    description: music and dancing at once
    transitions: {aborted: idle, stop: idle}
    states:
      music:
        action: cyborg_music/music
        resources: {speaker: cyborg_music}
        transitions: {succeeded: idle}
      dancing:
        initial: dance_slow
        states:
          dance_slow:
            action: cyborg_dance/slow
            resources: {base: cyborg_dance}
            transitions: {faster: dance_fast}
          dance_fast:
            action: cyborg_dance/fast
            resources: {base: cyborg_dance}
            transitions: {slower: dance_slow}
