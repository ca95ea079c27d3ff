# The greeter's entry for the behaviour file: include this fragment from your
# root behaviour file and give a state a transition into it, e.g. under idle:
#
#   include: [navigation.yaml, /path/to/examples/plain_rospy_module/greeter.yaml]
#   states:
#     idle:
#       transitions:
#         greeter_greet: greeter
#         ...
states:
  greeter:
    description: Greets whoever said hello (a plain rospy module).
    action: cyborg_greeter/greet
    resources: {speaker: cyborg_greeter}
    limits: {max_duration: 30}
    transitions: {succeeded: idle, aborted: idle}
