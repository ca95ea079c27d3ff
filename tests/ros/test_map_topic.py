"""The simulated base on ROS 1 publishes `/map` (nav_msgs/OccupancyGrid, latched) as
map_server does (issue 15), here from a map_server map given with --map."""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
import pytest

from cyborg.maps.default_map import DEFAULT_MAP_SERVER_PATH
from cyborg.maps.map_files import load_map
from cyborg.maps.occupancy import grid_from_map
from cyborg.msgs.geometry_msgs import PoseWithCovarianceStamped
from cyborg.msgs.nav_msgs import OCCUPIED, OccupancyGrid

pytestmark = pytest.mark.ros


def test_the_base_publishes_its_map_latched(ros: Any, peers: Any) -> None:
    pytest.importorskip("nav_msgs.msg", reason="python3-nav-msgs is not installed")
    base = peers.command(
        [sys.executable, "-m", "cyborg.cli.main", "ros", "node", "base", "--map",
         str(DEFAULT_MAP_SERVER_PATH)]
    )  # fmt: skip
    poses: list[Any] = []
    up = ros.node.subscribe(
        "/rosarnl_node/amcl_pose", PoseWithCovarianceStamped, lambda m, i: poses.append(m)
    )
    try:  # the base is running and has published its map before we subscribe to it
        assert ros.run_until(lambda: bool(poses), 30.0), base.output()
    finally:
        up.close()
    got: list[OccupancyGrid] = []
    sub = ros.node.subscribe("/map", OccupancyGrid, lambda msg, info: got.append(msg))
    try:
        assert ros.run_until(lambda: bool(got), 10.0), base.output()
    finally:
        sub.close()
    msg = got[0]
    grid = grid_from_map(load_map(DEFAULT_MAP_SERVER_PATH))
    assert msg.header.frame_id == "map"
    assert (msg.info.height, msg.info.width) == grid.shape
    cells = np.array(msg.data, dtype=np.int8).reshape(grid.shape)
    assert np.array_equal(cells == OCCUPIED, grid.obstacles)
