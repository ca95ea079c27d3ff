"""`cyborg ros2 up|node|clock|list|echo`: the system on ROS 2 (see docs/ros2.md).

- `ros2 up`: every module as its own ROS 2 node, one process each (`--compose`: the
  nodes in one process or in named groups; `cyborg up --ros2`, the same command:
  `cyborg.cli.up_command`), started from this venv with the ROS 2
  env's interpreter (`cyborg ros2 setup` makes it); it reports when every action
  server is reachable (the `ros2 ready` probe, `cyborg.middleware.ros2.ready`).
- `ros2 node MODULE[,MODULE...]`: one module of the catalog (or NODE=TARGET) as a ROS
  2 node; several: one process with a node each.
- `ros2 ready`: wait until every state's action server is reachable (what `up` runs
  to say when it is ready).
- `ros2 clock`: the simulated `/clock` that `up --sim-time` runs.
- `ros2 list`: nodes, topics, services and actions with their types (there is
  no ros2cli on PyPI).
- `ros2 echo TOPIC`: print the messages on a topic.

Commands that must be a ROS 2 node themselves (node, clock, list, echo) re-run
themselves with the ROS 2 env's interpreter when this one has no rclpy.
`register_into(sub)` adds them to the `ros2` group of `cyborg.cli.ros2_commands`.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

from cyborg.cli.launch_options import (
    add_module_argument,
    add_node_options,
    map_and_fragment_args,
    run_up,
)
from cyborg.cli.middleware_options import add_domain_option, check_domain_id
from cyborg.cli.up_command import add_base_option, add_sim_time_option, add_up_command_options
from cyborg.errors import CyborgError


def register_into(sub: Any) -> None:
    up = sub.add_parser(
        "up",
        help="start every module as its own ROS 2 node (or composed; = cyborg up --ros2); "
        "Ctrl-C stops all",
    )
    add_domain_option(up)
    add_up_command_options(up, "ros2")

    node = sub.add_parser("node", help="run one module of the catalog as a ROS 2 node")
    add_module_argument(node, groups=True)
    add_domain_option(node)
    add_sim_time_option(node)
    add_node_options(node)
    add_base_option(node)
    node.set_defaults(func=_node)

    ready = sub.add_parser(
        "ready", help="wait until every action server of the behaviour's states is reachable"
    )
    add_domain_option(ready)
    ready.add_argument(
        "--nodes", metavar="A,B", help="only the states these nodes serve (default: the catalog's)"
    )
    ready.add_argument("--since", type=float, help=argparse.SUPPRESS)  # `up`'s start
    ready.add_argument(
        "--timeout", type=float, default=120.0, help="give up after S seconds (default 120)"
    )
    add_node_options(ready)
    ready.set_defaults(func=_ready)

    clock = sub.add_parser("clock", help="publish a simulated /clock")
    clock.add_argument("--speed", type=float, default=1.0, help="0: held until set_speed")
    clock.add_argument("--start", type=float, help="start, seconds since the epoch (default now)")
    clock.add_argument("--ready-file", type=Path, help=argparse.SUPPRESS)
    clock.set_defaults(func=_clock)

    listing = sub.add_parser("list", help="nodes, topics, services and actions with types")
    add_domain_option(listing)
    listing.add_argument(
        "--wait", type=float, default=2.0, help="seconds of discovery before listing (default 2)"
    )
    listing.set_defaults(func=_list)

    echo = sub.add_parser("echo", help="print the messages published on a topic")
    echo.add_argument("topic")
    add_domain_option(echo)
    echo.add_argument("--count", type=int, default=0, help="stop after N messages (0: never)")
    echo.add_argument(
        "--timeout", type=float, default=0.0, help="give up after S seconds (0: never)"
    )
    echo.set_defaults(func=_echo)


def in_ros2_env() -> None:
    """Re-run this command with the ROS 2 env's interpreter unless rclpy is here."""
    from cyborg.middleware.ros2.env.sourced import needs_reexec, sourced
    from cyborg.middleware.ros2.system import rclpy_here, ros2_python

    if rclpy_here():
        install = sourced()
        if install is None or not needs_reexec(install):
            return
        # a sourced ROS 2: start again with cyborg's interface overlay on the path
        from cyborg.middleware.ros2 import env as ros2env

        sys.stdout.flush()
        sys.stderr.flush()
        argv = [sys.executable, "-m", "cyborg.cli.main", *sys.argv[1:]]
        os.execve(sys.executable, argv, ros2env.process_env())
    python = ros2_python()
    if python == sys.executable or not Path(python).is_file():
        raise CyborgError("ROS 2 (rclpy) is not installed: run `cyborg ros2 setup` first")
    from cyborg.middleware.ros2 import env as ros2env

    sys.stdout.flush()
    sys.stderr.flush()
    os.execve(python, [python, "-m", "cyborg.cli.main", *sys.argv[1:]], ros2env.process_env())


def _apply_domain(args: argparse.Namespace) -> None:
    if getattr(args, "domain_id", None) is not None:
        check_domain_id(args.domain_id)
        os.environ["ROS_DOMAIN_ID"] = str(args.domain_id)


def _node_args(args: argparse.Namespace) -> list[str]:
    out = ["--seed", str(args.seed)]
    if args.behaviour:
        out += ["--behaviour", str(Path(args.behaviour).resolve())]
    base = getattr(args, "base", "rosarnl")  # commands without --base drive the simulated one
    if base != "rosarnl":
        out += ["--base", base]
    return out + map_and_fragment_args(args)


def up_modules(base: str, modules: str | None) -> str | None:
    """`--modules` for `up --base`: with Nav2 the simulated base is left out (Nav2 is the
    base); naming it anyway is an error, as two bases would answer the robot."""
    if base == "rosarnl":
        return modules
    if modules is None:
        from cyborg.launch.embedded import ordered_modules

        return ",".join(s.name for s in ordered_modules() if s.name != "base")
    if "base" in [m.strip() for m in modules.split(",")]:
        raise CyborgError(f"--base {base}: leave the simulated base (module base) out")
    return modules


def up_ros2(args: argparse.Namespace) -> int:
    """`cyborg up --ros2`: every module its own ROS 2 node, in a process each or composed."""
    from cyborg.middleware.ros2.system import Ros2Middleware

    _apply_domain(args)
    args.modules = up_modules(args.base, args.modules)
    return run_up(args, lambda: Ros2Middleware(args.domain_id), _node_args)


def _node(args: argparse.Namespace) -> int:
    from cyborg.launch.module_runner import make_config, module_spec, run_module

    names = [n.strip() for n in args.module.split(",") if n.strip()]
    for name in names:
        module_spec(name)  # an unknown module is a one-line error before any re-run
    _apply_domain(args)
    in_ros2_env()
    from cyborg.middleware.ros2.system import process_opener

    config = make_config(args.behaviour, args.map, args.seed, args.add)
    config.options.setdefault("navigation", {})["base"] = args.base
    opener = process_opener(True if args.sim_time else None)
    if len(names) == 1:
        return run_module(names[0], config, opener)
    from cyborg.launch.composition import run_group

    return run_group(names, config, opener)


def _ready(args: argparse.Namespace) -> int:
    from cyborg.launch.catalog import MODULES
    from cyborg.launch.module_runner import make_config

    since = time.monotonic() if args.since is None else args.since
    _apply_domain(args)
    in_ros2_env()
    from cyborg.middleware.ros2.ready import wait_ready

    config = make_config(args.behaviour, args.map, args.seed, args.add)
    nodes = args.nodes.split(",") if args.nodes else [s.node_name for s in MODULES.values()]
    return wait_ready(config, nodes, since, args.timeout)


def _clock(args: argparse.Namespace) -> int:
    if not args.speed >= 0:
        raise CyborgError(f"--speed must not be negative, got {args.speed}")
    in_ros2_env()
    from cyborg.middleware.ros2.system import run_clock

    run_clock(time.time() if args.start is None else args.start, args.speed, ready=args.ready_file)
    return 0


def _graph_node(name: str) -> Any:
    import rclpy

    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    return rclpy.create_node(name, start_parameter_services=False)


def _list(args: argparse.Namespace) -> int:
    _apply_domain(args)
    in_ros2_env()
    import rclpy
    from rclpy.action import get_action_names_and_types

    node = _graph_node("cyborg_list")
    try:
        time.sleep(max(0.0, args.wait))  # discovery
        ours = node.get_fully_qualified_name()
        nodes = sorted(
            f"{ns.rstrip('/')}/{name}" for name, ns in node.get_node_names_and_namespaces()
        )
        print("nodes:")
        for name in nodes:
            if name != ours:
                print(f"  {name}")
        actions = get_action_names_and_types(node)
        hidden = tuple(f"{name}/_action/" for name, _ in actions)
        print("topics:")
        for topic, types in sorted(node.get_topic_names_and_types()):
            if not topic.startswith(hidden) and topic not in ("/rosout", "/parameter_events"):
                print(f"  {topic} [{', '.join(types)}]")
        print("services:")
        for service, types in sorted(node.get_service_names_and_types()):
            if not service.startswith(hidden) and not _parameter_service(service):
                print(f"  {service} [{', '.join(types)}]")
        print("actions:")
        for action, types in sorted(actions):
            print(f"  {action} [{', '.join(types)}]")
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def _parameter_service(name: str) -> bool:
    return name.rsplit("/", 1)[-1] in {
        "describe_parameters", "get_parameter_types", "get_parameters", "list_parameters",
        "set_parameters", "set_parameters_atomically", "get_type_description",
    }  # fmt: skip


def _message_class(type_name: str) -> Any:
    import importlib

    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def _echo(args: argparse.Namespace) -> int:
    _apply_domain(args)
    in_ros2_env()
    import threading

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    topic = args.topic if args.topic.startswith("/") else "/" + args.topic
    node = _graph_node("cyborg_echo")
    deadline = time.monotonic() + args.timeout if args.timeout > 0 else None
    try:
        # the topic's type and durability from its publishers: a subscriber alone (the
        # dashboard's, started first) names the type too, but then a latched topic was
        # read as volatile and its last value, and anything sent before the match, lost
        publishers: list[Any] = []
        while not publishers:
            publishers = node.get_publishers_info_by_topic(topic)
            if not publishers:
                if deadline is not None and time.monotonic() > deadline:
                    raise CyborgError(f"no publisher on {topic} within {args.timeout:g} s")
                time.sleep(0.1)
        types = [publishers[0].topic_type]
        cls = _message_class(types[0])
        latched = any(
            info.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for info in publishers
        )
        qos = QoSProfile(
            depth=100,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
        )
        done = threading.Event()
        seen = 0

        def on_message(msg: Any) -> None:
            nonlocal seen
            if done.is_set():
                return
            print(_format(msg), flush=True)
            print("---", flush=True)
            seen += 1
            if args.count and seen >= args.count:
                done.set()

        node.create_subscription(cls, topic, on_message, qos)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        print(f"# {topic} [{types[0]}]", file=sys.stderr, flush=True)
        try:
            while not done.wait(0.1):
                if deadline is not None and time.monotonic() > deadline:
                    break
        finally:
            executor.shutdown(timeout_sec=1.0)
            spinner.join(timeout=2.0)  # a thread still in rclpy at exit aborts the process
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def _format(msg: Any) -> str:
    try:
        from rosidl_runtime_py import message_to_yaml

        return str(message_to_yaml(msg)).rstrip()
    except ImportError:
        return _plain(msg, "")


def _plain(msg: Any, indent: str) -> str:
    fields = getattr(msg, "get_fields_and_field_types", None)
    if fields is None:
        return f"{indent}{msg!r}"
    lines = []
    for name in fields():
        value = getattr(msg, name)
        if hasattr(value, "get_fields_and_field_types"):
            lines.append(f"{indent}{name}:")
            lines.append(_plain(value, indent + "  "))
        else:
            shown = list(value) if hasattr(value, "tolist") or isinstance(value, list) else value
            lines.append(f"{indent}{name}: {shown!r}")
    return "\n".join(lines)
