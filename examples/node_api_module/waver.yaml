# The waver's state and how it plugs in: read with `--add waver.yaml` (or
# `include:` it from your own behaviour file). No other file is edited. Its
# `extend:` names the default behaviour's group `free_to_talk` (idle, music,
# conversation, wandering): the robot waves from wherever it is free to talk.
version: 1

extend:
  free_to_talk:
    transitions: {waver_wave: waving}

x-always: &always {stop: conversation}   # as in the default behaviour: valid everywhere

states:
  waving:
    description: Waves and says hello, then goes back to the conversation.
    action: cyborg_waver/wave
    resources: {speaker: cyborg_waver}
    limits: {max_duration: 30}
    transitions: {<<: *always, succeeded: conversation, aborted: idle}
