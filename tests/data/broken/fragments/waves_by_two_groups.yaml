# wave leads to waving from free, to resting from quiet: idle is in both
extend:
  free:
    transitions: {wave: waving}
  quiet:
    transitions: {wave: resting}
states:
  waving:
    action: cyborg_waver/wave
    transitions: {succeeded: idle, aborted: idle}
  resting:
    action: cyborg_waver/rest
    transitions: {succeeded: idle, aborted: idle}
