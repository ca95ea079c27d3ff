"""Which running system `cyborg record` and `cyborg dashboard` attach to.

An explicit choice wins: `--ros2` (with `--domain-id` or the environment's
ROS_DOMAIN_ID), or ROS_MASTER_URI in the environment. Without one, the system
`cyborg ros up` / `ros2 up` announced in its run file (`cyborg.launch.run_file`)
on this machine; without that either, none (`record` then says how to start
one, `dashboard` runs the embedded demo). Whatever was found is put into this
process's environment (ROS_MASTER_URI, ROS_DOMAIN_ID), which is where rospy and
rclpy read it, also after a re-run under the ROS 2 env's interpreter.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from cyborg.errors import CyborgError
from cyborg.launch import run_file

START_ONE = (
    "start one with `cyborg ros up` or `cyborg ros2 up` (or set ROS_MASTER_URI, or give --ros2)"
)


@dataclass(frozen=True)
class Target:
    """The middleware to attach over, and how it was found (a line for the user, or "")."""

    middleware: str | None
    """"ros1", "ros2", or None: no running system found."""
    domain_id: int | None = None
    found: str = ""


def find_target(ros2: bool, domain_id: int | None) -> Target:
    """The system to attach to (see the module's docstring)."""
    if ros2:
        return Target("ros2", domain_id)
    if os.environ.get("ROS_MASTER_URI"):
        uri = os.environ["ROS_MASTER_URI"]
        return Target("ros1", found=f"attaching to the ROS 1 system at {uri} (from ROS_MASTER_URI)")
    entry = run_file.read(run_file.SYSTEM)
    if entry is None:
        return Target(None)
    how = f"(from {entry.path}, written by pid {entry.pid})"
    if entry.get_str("middleware") == "ros1" and entry.get_str("master_uri"):
        uri = str(entry.get_str("master_uri"))
        os.environ["ROS_MASTER_URI"] = uri
        return Target("ros1", found=f"attaching to the ROS 1 system at {uri} {how}")
    if entry.get_str("middleware") == "ros2" and entry.get_int("domain_id") is not None:
        domain = int(entry.get_int("domain_id") or 0)
        os.environ["ROS_DOMAIN_ID"] = str(domain)
        return Target("ros2", domain, f"attaching to the ROS 2 system in domain {domain} {how}")
    return Target(None)


def require_target(ros2: bool, domain_id: int | None, none_found: str) -> Target:
    """The running system to attach to; raises CyborgError(`none_found`) when there is none
    (and for `--domain-id` without `--ros2`)."""
    if domain_id is not None and not ros2:
        raise CyborgError("--domain-id is for ROS 2: give --ros2 too")
    target = find_target(ros2, domain_id)
    if target.middleware is None:
        raise CyborgError(none_found)
    return target
