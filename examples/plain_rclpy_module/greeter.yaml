# The greeter's state and how it plugs in: give this fragment to the controller with
# `--add greeter.yaml`. `extend:` adds the transition into the greeter to idle, so no other
# file is edited. `greeter_stop` is a valid event that leaves the state early (the
# controller then cancels the greeter's goal).
version: 1

extend:
  idle:
    transitions: {greeter_greet: greeter}

states:
  greeter:
    description: Greets whoever said hello (a plain rclpy module).
    action: cyborg_greeter/greet
    resources: {speaker: cyborg_greeter}
    limits: {max_duration: 60}
    transitions: {succeeded: idle, aborted: idle, greeter_stop: idle}
