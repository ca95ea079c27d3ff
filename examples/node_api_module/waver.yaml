# The waver's state and how it plugs in: read with `--add waver.yaml` (or
# `include:` it from your own behaviour file). No other file is edited.
version: 1

extend:
  idle:
    transitions: {waver_wave: waving}
  conversation:
    transitions: {waver_wave: waving}

states:
  waving:
    description: Waves and says hello, then goes back to the conversation.
    action: cyborg_waver/wave
    resources: {speaker: cyborg_waver}
    limits: {max_duration: 30}
    transitions: {succeeded: conversation, aborted: idle}
