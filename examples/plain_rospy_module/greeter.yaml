# The greeter's state and how it plugs in: give this fragment to the controller
# with `--add greeter.yaml` (or include it from your root behaviour file). Its
# `extend:` adds the transition into the greeter to idle, so no other file is
# edited.
version: 1

extend:
  idle:
    transitions: {greeter_greet: greeter}

states:
  greeter:
    description: Greets whoever said hello (a plain rospy module).
    action: cyborg_greeter/greet
    resources: {speaker: cyborg_greeter}
    limits: {max_duration: 30}
    transitions: {succeeded: idle, aborted: idle}
