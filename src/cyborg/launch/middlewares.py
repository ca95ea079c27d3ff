"""The middlewares a system of processes runs over, registered in one place.

A command that starts a system (`cyborg scenario --ros`) or attaches a node to a
running one (`cyborg record`, `cyborg dashboard`, `cyborg behaviour apply`) asks
here for the middleware by its name, instead of branching on it itself: a new
adapter is one more entry, not one more branch in every command.
"""

from __future__ import annotations

from cyborg.launch.processes import NodeProcess, ProcessMiddleware

PROCESS_MIDDLEWARES: tuple[str, ...] = ("ros1", "ros2")
"""Every middleware whose modules run as processes of their own, by its name."""


def process_middleware(
    name: str, *, master: str | None = None, domain_id: int | None = None
) -> ProcessMiddleware:
    """The middleware `name` ("ros1" or "ros2"); `master` is ROS 1's, `domain_id` ROS 2's
    (each: default the environment's)."""
    if name == "ros1":
        from cyborg.middleware.ros1.system import Ros1Middleware

        return Ros1Middleware(master)
    if name == "ros2":
        from cyborg.middleware.ros2.system import Ros2Middleware

        return Ros2Middleware(domain_id)
    raise ValueError(f"no middleware '{name}': one of {', '.join(PROCESS_MIDDLEWARES)}")


def attach_process(name: str, node_name: str, *, domain_id: int | None = None) -> NodeProcess:
    """This process as the node `node_name` of the system running over `name` (its clock:
    the system's, as its parameter says)."""
    middleware = process_middleware(name, domain_id=domain_id)
    return middleware.open_process(node_name, sim_time=None, seed=0)
