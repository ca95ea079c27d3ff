"""Spinning an rclpy executor that survives a failing callback.

`Executor.spin()` re-raises, from `spin_once`, the exception of any callback it
ran (rclpy's own included: a result taken for an action client destroyed a
moment earlier raises "action client pointer is invalid"). A thread running
`spin()` would end there and leave its node deaf for the rest of the process.
This loop logs the exception and goes on.
"""

from __future__ import annotations

import logging
from typing import Any

from cyborg.node.ratelimit import RateLimitedLog

log = logging.getLogger("cyborg.ros2")
_rl = RateLimitedLog(log, first=3, every=100)


def spin_until_shutdown(executor: Any, context: Any) -> None:
    """Run `executor` until its context shuts down or the executor is shut down."""
    from rclpy.executors import ExternalShutdownException, ShutdownException

    while context.ok() and not getattr(executor, "_is_shutdown", False):
        try:
            executor.spin_once(timeout_sec=0.5)
        except (ExternalShutdownException, ShutdownException, KeyboardInterrupt):
            return
        except Exception as exc:
            if getattr(executor, "_is_shutdown", False) or not context.ok():
                return
            _rl.log(logging.WARNING, type(exc).__name__, "a ROS 2 callback failed: %r", exc)
