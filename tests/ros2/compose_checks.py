"""Checks of a composed system run as a ROS 2 node (`compose_checks.py CHECK`), beside
`cyborg ros2 up`. Each prints what it saw for the test to judge and exits 0.

- `graph`: the whole graph as one JSON line: per node its publishers, subscriptions,
  services, clients (names and types), the QoS of each of its topic endpoints, and the
  names and types of its parameters. The test compares it between the two forms.
- `imports A,B,...`: what `cyborg ros2 node A,B,...` imports: the command line, then the
  modules started as nodes of one process (as `run_group` does); one JSON line.
- `crash PID`: with the music module in its own process beside the rest, play music, kill
  that process (SIGKILL) while it plays, and say how the rest of the robot reacts.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from typing import Any

from tests.greeter_walk import say

IGNORED_TOPICS = ("/rosout", "/parameter_events")


def _qos(info: Any) -> list[str]:
    profile = info.qos_profile
    return [profile.reliability.name, profile.durability.name, profile.history.name,
            str(profile.depth if profile.history.name == "KEEP_LAST" else "")]  # fmt: skip


def _parameters(node: Any, name: str) -> list[str]:
    """'name:type' of every parameter of node `name`, from its parameter services."""
    from rcl_interfaces.srv import DescribeParameters, ListParameters

    listing = node.create_client(ListParameters, f"{name}/list_parameters")
    describe = node.create_client(DescribeParameters, f"{name}/describe_parameters")
    import rclpy

    if not listing.wait_for_service(timeout_sec=10) or not describe.wait_for_service(10):
        return ["<no parameter services>"]
    future = listing.call_async(ListParameters.Request())
    rclpy.spin_until_future_complete(node, future, timeout_sec=10)
    names = sorted(future.result().result.names)
    future = describe.call_async(DescribeParameters.Request(names=names))
    rclpy.spin_until_future_complete(node, future, timeout_sec=10)
    return [f"{d.name}:{d.type}" for d in future.result().descriptors]


def graph(nodes: str, settle: str = "3") -> None:
    """Once every node of `nodes` (comma-separated) is in the graph and `settle` seconds
    have passed, the graph as one JSON line."""
    import rclpy

    rclpy.init()
    node = rclpy.create_node("cyborg_graph_check", start_parameter_services=False)
    wanted = set(nodes.split(","))
    deadline = time.monotonic() + 60
    while not wanted <= {n for n, _ in node.get_node_names_and_namespaces()}:
        if time.monotonic() > deadline:
            raise SystemExit("nodes missing")
        time.sleep(0.1)
    time.sleep(float(settle))
    seen: dict[str, Any] = {}
    for name in sorted(wanted):
        full = f"/{name}"
        topics = {}
        for kind, by_node, info_of in (
            ("pub", node.get_publisher_names_and_types_by_node, node.get_publishers_info_by_topic),
            ("sub", node.get_subscriber_names_and_types_by_node,
             node.get_subscriptions_info_by_topic),
        ):  # fmt: skip
            for topic, types in by_node(name, "/"):
                if topic in IGNORED_TOPICS:
                    continue
                qos = sorted(_qos(i) for i in info_of(topic) if f"/{i.node_name}".endswith(full))
                topics[f"{kind} {topic}"] = [sorted(types), qos]
        services = node.get_service_names_and_types_by_node(name, "/")
        clients = node.get_client_names_and_types_by_node(name, "/")
        seen[full] = {
            "topics": topics,
            "services": sorted(f"{s} {sorted(t)}" for s, t in services),
            "clients": sorted(f"{s} {sorted(t)}" for s, t in clients),
            "parameters": _parameters(node, full),
        }
    print(json.dumps(seen, sort_keys=True), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


def crash(music_pid: str) -> None:
    """Play music, SIGKILL the music module's process while it plays, then ask for music
    again; say what the controller reports each time and that idle still runs."""
    from cyborg import names
    from cyborg.middleware.ros2.node import Ros2Process
    from cyborg.msgs.cyborg_controller import SystemState, Transition
    from cyborg.msgs.std_msgs import String

    process = Ros2Process("cyborg_crash_check")
    node = process.node
    states: list[str] = []
    transitions: list[Transition] = []
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: states.append(m.to_system_state))
    node.subscribe(names.TRANSITION, Transition, lambda m, i: transitions.append(m))
    event = node.publisher(names.REGISTER_EVENT, String)

    def current() -> str:
        return states[-1] if states else ""

    def ask_music(timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            event.publish(String("music_play"))
            if process.run_until(lambda: current() == "music", 1.0, poll=0.02):
                return True
        return False

    if not process.run_until(lambda: current() == "idle", 60, poll=0.05):
        raise SystemExit(f"never idle: {states}")
    say("MUSIC_BEFORE", ask_music(30))
    process.run_for(1.0)  # it plays
    before = len(transitions)
    os.kill(int(music_pid), signal.SIGKILL)
    left = process.run_until(lambda: current() != "music", 30, poll=0.05)
    out = [t for t in transitions[before:] if "music" in t.from_states]
    say("LEFT_MUSIC", left and current())
    say("LEFT_BY", out[0].event if out else None)
    say("LEFT_REASON", out[0].note if out else None)
    process.run_for(2.0)
    before = len(transitions)
    entered = ask_music(10)  # the controller still takes events: it tries the music again
    process.run_until(lambda: current() != "music", 15, poll=0.05)
    again = [t for t in transitions[before:] if "music" in t.from_states]
    say("MUSIC_AGAIN_ENTERED", entered)
    say("MUSIC_AGAIN_LEFT_BY", again[0].event if again else None)
    say("MUSIC_AGAIN_REASON", again[0].note if again else None)
    say("STATE_AFTER", current())
    process.shutdown()


HEAVY = ("scipy", "skimage", "matplotlib", "starlette", "uvicorn", "textual")
"""What a process should import only when one of its modules uses it (numpy is rclpy's)."""


def imports(modules: str) -> None:
    from cyborg.cli.main import build_parser, command_word

    argv = ["ros2", "node", modules]
    build_parser(command_word(argv)).parse_args(argv)
    from cyborg.launch.module_runner import make_config, module_spec  # what `ros2 node` runs
    from cyborg.middleware.ros2.system import process_opener

    names = modules.split(",")
    config = make_config(None, None, 0)
    process = process_opener()(module_spec(names[0]).node_name, 0)
    kept = []
    for index, name in enumerate(names):
        spec = module_spec(name)
        node = process.node if index == 0 else process.add_node(spec.node_name, 0)
        kept.append(spec.start_on(node, config))
    process.run_for(2.0)
    print(json.dumps({"heavy": sorted(m for m in HEAVY if m in sys.modules)}), flush=True)
    process.shutdown()


if __name__ == "__main__":
    {"graph": graph, "crash": crash, "imports": imports}[sys.argv[1]](*sys.argv[2:])
