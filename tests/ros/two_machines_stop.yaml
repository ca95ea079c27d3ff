# The two-machines test's addition to the plain rospy greeter's fragment: a valid event
# that preempts the greeter (given after examples/plain_rospy_module/greeter.yaml).
version: 1

extend:
  greeter:
    transitions: {greeter_stop: idle}
