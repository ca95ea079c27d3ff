# a typo in the target of a group's transition
extend:
  free:
    transitions: {wave: wavng}
states:
  waving:
    action: cyborg_waver/wave
    transitions: {succeeded: idle, aborted: idle}
