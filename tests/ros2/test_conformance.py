"""The node API's promises (tests/conformance/promises.py) on ROS 2: all of them in one
ROS 2 process, in a private network namespace, judged one test per promise."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.conformance.promises import PROMISES, expected
from tests.ros2.netns import namespace, python_argv

pytestmark = pytest.mark.timeout(240)


@pytest.fixture(scope="module")
def verdicts(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    home: Path = tmp_path_factory.mktemp("conformance")
    for ns in namespace(home):
        run = ns.run(python_argv("run_promises.py"), timeout=200)
        assert run.returncode == 0, run.stderr[-3000:]
        found = dict(line.partition(" ")[::2] for line in run.stdout.splitlines())
        return {name: found.get(name, "not run: " + run.stderr[-1500:]) for name in PROMISES}
    raise AssertionError("no namespace")


@pytest.mark.parametrize("name", [expected("ros2", name) for name in PROMISES])
def test_ros2_keeps_the_promise(verdicts: dict[str, str], name: str) -> None:
    assert verdicts[name] == "kept", verdicts[name]
