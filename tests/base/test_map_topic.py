"""The simulated base publishes its map on `/map` as map_server does (issue 15): a
latched nav_msgs/OccupancyGrid that a node joining later still gets."""

from __future__ import annotations

import numpy as np

from cyborg.base.simulator import BaseSimulator
from cyborg.maps.default_map import load_default_map
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.msgs.nav_msgs import OCCUPIED, OccupancyGrid
from cyborg.names import MAP
from cyborg.node.api import MessageInfo


def grid_of(msg: OccupancyGrid) -> np.ndarray:
    return np.array(msg.data, dtype=np.int8).reshape(msg.info.height, msg.info.width)


def test_a_late_subscriber_gets_the_map_with_its_walls() -> None:
    with EmbeddedSystem(seed=1) as system:
        base = BaseSimulator(system.node("rosarnl_node"), load_default_map())
        system.run_for(2.0)
        got: list[OccupancyGrid] = []
        late = system.node("late")

        def on_map(msg: OccupancyGrid, info: MessageInfo) -> None:
            got.append(msg)

        late.subscribe(MAP, OccupancyGrid, on_map)
        assert system.run_until(lambda: bool(got), 2.0)
        msg = got[0]
        assert msg.header.frame_id == "map"
        assert (msg.info.height, msg.info.width) == base.grid.shape
        assert msg.info.resolution == np.float32(base.grid.resolution)
        origin = msg.info.origin.position
        assert (origin.x, origin.y) == base.grid.origin
        cells = grid_of(msg)
        assert np.array_equal(cells == OCCUPIED, base.grid.obstacles)
        # row 0 is at the origin (min y): the atrium's south wall at y = 0 m is occupied
        row, col = base.grid.cell_of(10.0, 0.0)
        assert cells[row, col] == OCCUPIED
        assert set(np.unique(cells).tolist()) == {0, OCCUPIED}
