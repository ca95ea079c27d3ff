# a typo in the group's name
extend:
  fre_to_talk:
    transitions: {wave: waving}
states:
  waving:
    action: cyborg_waver/wave
    transitions: {succeeded: idle, aborted: idle}
