# The greeter's state and how it plugs in: give this fragment to the controller with
# `--add greeter.yaml`. Its `extend:` names the default behaviour's group
# `free_to_talk` (idle, music, conversation, wandering), so a greeting reaches the
# greeter from wherever the robot is free to talk, and no other file is edited.
# Extending `idle` alone would do nothing in the running system: "good morning"
# starts a conversation there first, and the motivator keeps the robot busy.
# `greeter_stop` is a valid event that leaves the state early (the controller then
# cancels the greeter's goal).
version: 1

extend:
  free_to_talk:
    transitions: {greeter_greet: greeter}

x-always: &always {stop: conversation}   # as in the default behaviour: valid everywhere

states:
  greeter:
    description: Greets whoever said hello (a plain rclpy module), then talks on.
    action: cyborg_greeter/greet
    resources: {speaker: cyborg_greeter}
    limits: {max_duration: 60}
    # whoever greeted is still there: the conversation goes on
    transitions: {<<: *always, succeeded: conversation, aborted: idle, greeter_stop: idle}
