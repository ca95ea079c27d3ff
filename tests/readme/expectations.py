"""What each documented command must do, keyed by the command as the READMEs print it.

A command missing here fails `test_every_documented_command_is_known`: a README cannot
gain a command nobody tests. An entry that no README has any more fails it too.

The two greeters' blocks greet wherever the robot is free to talk: their fragments
extend the default behaviour's group `free_to_talk`, so the motivator having moved the
robot on (wandering, a conversation) does not drop `greeter_greet`.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Expect:
    shows: tuple[str, ...] = ()
    """Texts its output must contain."""
    until: str | None = None
    """A command that runs until Ctrl-C: it runs until its output shows this, then gets
    SIGINT (after `hold` seconds and the watcher)."""
    ready: str | None = None
    """A background command (`&`): the next line waits until its output shows this."""
    hold: float = 0.0
    """Seconds it keeps running once `until`/`ready` showed, before the watcher."""
    timeout: float = 180.0
    stdin: str | None = None
    """Typed into it (else nothing: /dev/null, or an open pipe for `until`)."""
    prepare: str = ""
    """A shell line run before it (e.g. a recording for `cyborg listen`)."""
    then: str = ""
    """A shell line run after it, in the same shell; its output counts as the command's."""
    watch: str = ""
    """A watcher of `tests.readme.watchers` that must exit 0: for a command that ends,
    started before it (and given the time to subscribe); else once it is ready."""
    records: str = ""
    """A JSON-lines log it must leave with at least one state record."""
    skip: str = ""
    """Not run here, and why."""
    xfail: str = ""
    """Known to fail, possibly (not strict), and why."""


QUICK_START = "scripts/setup.sh && .venv/bin/cyborg demo"

EXPECT: dict[str, Expect] = {
    # README.md: the quick start (run by the fixture that makes the fresh venv)
    QUICK_START: Expect(
        shows=("setup: cyborg installed in .venv", "(start) --start--> idle"), timeout=900
    ),
    ". .venv/bin/activate": Expect(then="command -v cyborg", shows=(".venv/bin/cyborg",)),
    "scripts/test.sh": Expect(skip="the test suite itself: CI runs it as its own step"),
    # README.md: a few more things to try
    "cyborg doctor": Expect(shows=("ROS 1", "graphviz")),
    "cyborg check": Expect(shows=("default.yaml: valid:",)),
    "cyborg graph -o behaviour.svg": Expect(shows=("wrote behaviour.svg",)),
    "cyborg scenario A": Expect(shows=("PASSED",)),
    'cyborg understand "where\'s the cafeteria?" --json': Expect(shows=('"place": "cafeteria"',)),
    'cyborg understand "where can i get a coffee?"': Expect(
        shows=("place: the cafeteria is known for 'coffee'",)
    ),
    "cyborg scenario WAY": Expect(shows=("PASSED",)),
    "cyborg map route cafeteria el6 --json": Expect(shows=('"to": "el6"',)),
    "cyborg map convert src/cyborg/data/maps/glassgarden.map my.yaml": Expect(
        shows=("wrote my.yaml and my.pgm",)
    ),
    "cyborg motivator explain": Expect(),
    "cyborg demo --dashboard": Expect(
        until="dashboard: http://127.0.0.1:8765/", watch="dashboard_drop"
    ),
    "cyborg scenario C --log c.jsonl": Expect(shows=("PASSED",), records="c.jsonl"),
    "cyborg replay c.jsonl": Expect(until="replay of c.jsonl"),
    "cyborg bench --quick": Expect(shows=("system.peak_rss_mb",), timeout=1200),
    "cyborg bench conversation": Expect(
        shows=("conversation.turns_answered_percent", "conversation.passed_percent"), timeout=900
    ),
    "cyborg listen talk.wav --json": Expect(
        prepare='espeak-ng -w talk.wav "where is the cafeteria"', shows=('"cafeteria"',)
    ),
    "cyborg demo --listen": Expect(skip="needs a microphone"),
    # README.md: your own module
    "cyborg demo --add examples/node_api_module/waver.yaml --plugin "
    "cyborg_waver=examples/node_api_module/waver.py:start": Expect(
        stdin="can you wave?\n/wait 5\n", shows=('robot says: "*waves* Hello there!"',)
    ),
    # README.md: ROS 1
    "cyborg scenario A --ros": Expect(shows=("PASSED",), timeout=600),
    "cyborg up --ros": Expect(ready="nodes on ROS 1, master http://localhost:11311"),
    'eval "$(cyborg ros env)"': Expect(then="echo $PYTHONPATH", shows=("ros_overlay/python",)),
    "rostopic echo /cyborg_controller/state_change": Expect(until="to_system_state:"),
    "cyborg record --log live.jsonl": Expect(
        until="recording as /cyborg_record",
        hold=5.0,
        records="live.jsonl",
        shows=("attaching to the ROS 1 system at http://localhost:11311",),
    ),
    "cyborg behaviour apply --add examples/node_api_module/waver.yaml": Expect(
        shows=("attaching to the ROS 1 system", "cyborg: applied: revision 1", "+ state waving")
    ),
    "cyborg dashboard": Expect(
        until="dashboard: http://127.0.0.1:8765/",
        watch="dashboard_drop",
        shows=("attaching to the ROS 1 system",),
    ),
    "cyborg console": Expect(
        skip="a full-screen terminal app beside `cyborg dashboard`: tests/tools/test_console.py "
        "drives it with textual's pilot, tests/tools/test_dashboard_ros.py checks it finds "
        "the dashboard `up --ros`'s system runs"
    ),
    # README.md: ROS 2
    "cyborg ros2 setup": Expect(shows=("ROS 2 Jazzy env ready",), timeout=900),
    "cyborg scenario B --ros2": Expect(shows=("PASSED",), timeout=900),
    "cyborg up --ros2": Expect(ready="nodes on ROS 2 domain 0", timeout=300),
    "cyborg ros2 list": Expect(shows=("/cyborg_controller",)),
    "cyborg ros2 echo /cyborg_controller/state_change": Expect(until="to_system_state"),
    # examples/plain_rospy_module/README.md
    "cyborg up --ros --add examples/plain_rospy_module/greeter.yaml": Expect(
        ready="nodes on ROS 1"
    ),
    "python examples/plain_rospy_module/greeter.py _duration:=2.0": Expect(ready="greeter ready"),
    "rostopic pub -1 /text_from_speech std_msgs/String \"data: 'good morning'\"": Expect(
        watch="greeter_ros1"
    ),
    # examples/plain_rclpy_module/README.md
    "cyborg up --ros2 --add examples/plain_rclpy_module/greeter.yaml": Expect(
        ready="nodes on ROS 2", timeout=300
    ),
    "cyborg ros2 run examples/plain_rclpy_module/greeter.py --ros-args -p duration:=2.0": (
        Expect(ready="READY", watch="greeter_ros2")
    ),
}
