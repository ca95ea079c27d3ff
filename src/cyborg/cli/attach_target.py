"""Which running system `cyborg record`, `cyborg dashboard` and `cyborg behaviour`
attach to, and the node they attach as.

An explicit choice wins: `--ros2` (with `--domain-id` or the environment's
ROS_DOMAIN_ID), or `--ros` (with `--master`, else ROS_MASTER_URI, else the system
this machine's run file names, else the default master). Without one: ROS_MASTER_URI
in the environment, then the system `cyborg ros up` / `ros2 up` announced in its run
file (`cyborg.launch.run_file`), and the command says which it found; without either,
none (`record` then says how to start one, `dashboard` runs the embedded demo).
Whatever was found is put into this process's environment (ROS_MASTER_URI,
ROS_DOMAIN_ID), which is where rospy and rclpy read it, also after a re-run under the
ROS 2 env's interpreter.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass

from cyborg.errors import CyborgError
from cyborg.launch import run_file
from cyborg.launch.processes import NodeProcess

START_ONE = (
    "start one with `cyborg ros up` or `cyborg ros2 up` (or set ROS_MASTER_URI, or give "
    "--ros or --ros2)"
)


@dataclass(frozen=True)
class Target:
    """The middleware to attach over, and how it was found."""

    middleware: str | None
    """"ros1", "ros2", or None: no running system found."""
    domain_id: int | None = None
    found: str = ""
    """How it was found, a line for the user ("" when the command line named it)."""
    chosen_by: str = ""
    """What chose it, to begin an error with ("--ros2", "ROS_MASTER_URI is set", ...)."""


def find_target(middleware: str | None, domain_id: int | None, master: str | None = None) -> Target:
    """The system to attach to (see the module's docstring)."""
    if middleware == "ros2":
        return Target("ros2", domain_id, chosen_by="--ros2")
    if middleware == "ros1" and master:
        os.environ["ROS_MASTER_URI"] = master
        return Target("ros1", chosen_by="--ros")
    if middleware not in (None, "ros1"):
        return Target(None)
    env_uri = os.environ.get("ROS_MASTER_URI")
    if env_uri:
        found = f"attaching to the ROS 1 system at {env_uri} (from ROS_MASTER_URI)"
        return Target("ros1", found=found, chosen_by="ROS_MASTER_URI is set")
    entry = run_file.read(run_file.SYSTEM)
    if entry is not None:
        how = f"(from {entry.path}, written by pid {entry.pid})"
        kind = entry.get_str("middleware")
        uri = entry.get_str("master_uri")
        if kind == "ros1" and uri:
            os.environ["ROS_MASTER_URI"] = uri
            found = f"attaching to the ROS 1 system at {uri} {how}"
            return Target("ros1", found=found, chosen_by=f"{entry.path} names it")
        domain = entry.get_int("domain_id")
        if kind == "ros2" and domain is not None and middleware is None:
            os.environ["ROS_DOMAIN_ID"] = str(domain)
            found = f"attaching to the ROS 2 system in domain {domain} {how}"
            return Target("ros2", domain, found, f"{entry.path} names it")
    if middleware == "ros1":
        return Target("ros1", chosen_by="--ros")
    return Target(None)


def require_target(
    middleware: str | None, domain_id: int | None, none_found: str, master: str | None = None
) -> Target:
    """The running system to attach to; raises CyborgError(`none_found`) when there is none."""
    target = find_target(middleware, domain_id, master)
    if target.middleware is None:
        raise CyborgError(none_found)
    return target


def attach(target: Target, node_name: str) -> NodeProcess:
    """This process as the node `node_name` of `target`'s system, saying how it was found
    (once: a ROS 2 command says it after its re-run under the ROS 2 env's interpreter)."""
    from cyborg.launch.middlewares import attach_process

    assert target.middleware is not None
    if target.middleware == "ros2":
        from cyborg.cli.ros2_system_commands import in_ros2_env

        in_ros2_env()
    if target.found:
        print(f"cyborg: {target.found}", file=sys.stderr, flush=True)
    try:
        return attach_process(target.middleware, node_name, domain_id=target.domain_id)
    except CyborgError as exc:
        error = CyborgError(f"{target.chosen_by}, but: {exc}")
        error.exit_code = exc.exit_code
        raise error from exc
