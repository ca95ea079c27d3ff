"""The two-machines test on ROS 1, as ROS nodes: `remote_checks.py user|talker`.

- `user` (host A): beside the controller and idle, and on host B the speaker gatekeeper,
  the plain rospy greeter and `other_talker`: greet, see the remote greeter entered and its
  speech let through, then preempt it with the valid event `greeter_stop`. One
  "KEY value" line per observation; exits 0.
- `talker` (host B): node `other_talker`, which never holds the speaker, says "from other"
  on the gatekeeper's input twice a second.
"""

from __future__ import annotations

import sys

from tests.greeter_walk import enter_greeter, leave_greeter, say


def user() -> None:
    import rosgraph

    from cyborg import names
    from cyborg.middleware.ros1.node import RosProcess
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String
    from cyborg.names import SPEAK

    process = RosProcess("cyborg_user", sim_time=False)
    node = process.node
    master = rosgraph.Master("/cyborg_user")
    states: list[SystemState] = []
    spoken: list[str] = []
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: states.append(m))
    node.subscribe(SPEAK, String, lambda m, i: spoken.append(m.data))
    text = node.publisher(names.TEXT_FROM_SPEECH, String)
    event = node.publisher(names.REGISTER_EVENT, String)

    def nodes() -> set[str]:
        publishers = master.getSystemState()[0]
        return {n for _, names in publishers for n in names}

    wanted = {"/cyborg_greeter", "/cyborg_controller", "/cyborg_idle",
              "/cyborg_gatekeeper_speaker", "/other_talker"}  # fmt: skip
    if not process.run_until(lambda: wanted <= nodes(), 120, poll=0.2):
        raise SystemExit(f"missing nodes: {wanted - nodes()}")
    process.run_until(lambda: any(s.to_system_state == "idle" for s in states), 30, poll=0.05)
    process.run_for(2.0)  # other_talker talks, twice a second, while nobody holds the speaker
    say("BEFORE", sorted(set(spoken)))
    enter_greeter(process, states, text)
    greeting = "Hello, nice to meet you."
    process.run_until(lambda: greeting in spoken, 20, poll=0.05)
    say("SPOKEN", greeting in spoken)
    leave_greeter(process, states, event)
    process.run_for(2.0)
    say("ALL", sorted(set(spoken)))
    process.shutdown()


def talker() -> None:
    from cyborg.middleware.ros1.node import RosProcess
    from cyborg.msgs.std_msgs import String
    from cyborg.names import TEXT_TO_SPEECH

    process = RosProcess("other_talker", sim_time=False)
    pub = process.node.publisher(TEXT_TO_SPEECH, String)
    process.node.every(0.5, lambda: pub.publish(String("from other")))
    process.run_forever()


if __name__ == "__main__":
    {"user": user, "talker": talker}[sys.argv[1]]()
