"""The user's side of the two-machines test, a ROS 2 node on host A (`remote_checks.py`).

Beside the controller and idle on host A, and on host B the speaker gatekeeper, the plain
rclpy greeter and `other_talker` (a node that never holds the speaker): greet, see the
remote greeter entered and its speech let through, then preempt it with the valid event
`greeter_stop`. Prints one "KEY value" line per observation and exits 0.
"""

from __future__ import annotations

from tests.greeter_walk import enter_greeter, leave_greeter, say


def main() -> None:
    from cyborg import names
    from cyborg.middleware.ros2.node import Ros2Process
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String
    from cyborg.names import SPEAK

    process = Ros2Process("cyborg_user")
    node = process.node
    states: list[SystemState] = []
    spoken: list[tuple[str, str]] = []
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: states.append(m))
    speak = node.subscribe(SPEAK, String, lambda m, i: spoken.append((m.data, i.sender)))
    text = node.publisher(names.TEXT_FROM_SPEECH, String)
    event = node.publisher(names.REGISTER_EVENT, String)
    node_names = lambda: {n for n, _ in node.rcl.get_node_names_and_namespaces()}  # noqa: E731
    wanted = {"cyborg_greeter", "cyborg_controller", "cyborg_idle", "cyborg_gatekeeper_speaker",
              "other_talker"}  # fmt: skip
    if not process.run_until(lambda: wanted <= node_names(), 120, poll=0.05):
        raise SystemExit(f"missing nodes: {wanted - node_names()}")
    process.run_until(lambda: speak._sub.get_publisher_count() > 0, 30, poll=0.05)  # type: ignore[attr-defined]
    process.run_for(2.0)  # other_talker talks, twice a second, while nobody holds the speaker
    say("BEFORE", sorted({data for data, _ in spoken}))
    enter_greeter(process, states, text)
    greeting = "Hello, nice to meet you."
    process.run_until(lambda: any(d == greeting for d, _ in spoken), 20, poll=0.05)
    say("SPOKEN", next(((d, s) for d, s in spoken if d == greeting), "nothing"))
    leave_greeter(process, states, event)
    process.run_for(2.0)
    say("ALL", sorted({data for data, _ in spoken}))
    process.shutdown()


if __name__ == "__main__":
    main()
