"""The cyborg system on ROS 2, every module its own node: what `cyborg ros2 up` starts.

    ros2 launch cyborg_controller cyborg.launch.py [sim_time:=true] [speed:=10]
        [behaviour:=/path/file.yaml] [map:=/path/map.yaml] [seed:=0] [base:=nav2]

Each module runs as `cyborg ros2 node MODULE ...` (cyborg on PATH, set up with
`cyborg ros2 setup` or the robot's own ROS 2), in the order `cyborg ros2 up` starts them:
the outputs first, the controller last. `base:=nav2` leaves the simulated base out and
points the navigation module at Nav2 (`/navigate_to_pose`, `/map`, `/amcl_pose`), as
`cyborg ros2 up --base nav2` does. Leave a module out by deleting it from MODULES; a
robot module of your own is one more ExecuteProcess (or launch_ros Node) in the list.
"""

from launch import LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction

MODULES = (
    "emotion",
    "text_to_speech",
    "gatekeeper_speaker",
    "base",
    "navigation",
    "idle",
    "music",
    "conversation",
    "joke",
    "weather",
    "selfie",
    "simon_says",
    "follower",
    "motivator",
    "controller",
)
"""The catalog's default modules in `cyborg ros2 up`'s start order (a test checks it)."""

ARGUMENTS = {
    "sim_time": ("false", "follow the simulated /clock, which this launch then starts"),
    "speed": ("1.0", "simulated seconds per second (sim_time only)"),
    "behaviour": ("", "behaviour file (empty: the built-in default)"),
    "map": ("", "map of the simulated base: ARNL .map or map_server .yaml"),
    "seed": ("0", "seed of the nodes' random generators"),
    "base": ("rosarnl", "rosarnl (the simulated base) or nav2 (a running Nav2)"),
}
"""Launch arguments: the options of `cyborg ros2 up` with the same names (a test checks it)."""


def _processes(context: LaunchContext) -> list[ExecuteProcess]:
    """The clock (simulated time only) and one `cyborg ros2 node` per module."""
    value = context.launch_configurations
    sim_time = value["sim_time"].lower() in ("true", "1", "yes")
    node_args = ["--seed", value["seed"]]
    for option in ("behaviour", "map"):
        if value[option]:
            node_args += [f"--{option}", value[option]]
    if value["base"] != "rosarnl":
        node_args += ["--base", value["base"]]
    if sim_time:
        node_args.append("--sim-time")
    out: list[ExecuteProcess] = []
    if sim_time:
        out.append(
            ExecuteProcess(
                cmd=["cyborg", "ros2", "clock", "--speed", value["speed"]],
                name="cyborg_clock",
                output="screen",
            )
        )
    for module in MODULES:
        if module == "base" and value["base"] == "nav2":
            continue  # Nav2 is the base
        out.append(
            ExecuteProcess(
                cmd=["cyborg", "ros2", "node", module, *node_args],
                name=f"cyborg_{module}",
                output="screen",
            )
        )
    return out


def generate_launch_description() -> LaunchDescription:
    """The launch arguments, then the processes they choose."""
    return LaunchDescription(
        [
            *(
                DeclareLaunchArgument(name, default_value=default, description=text)
                for name, (default, text) in ARGUMENTS.items()
            ),
            OpaqueFunction(function=_processes),
        ]
    )
