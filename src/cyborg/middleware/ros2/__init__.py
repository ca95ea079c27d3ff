"""The node API on ROS 2 (rclpy), callbacks on an asyncio loop, and everything that runs
the system on it.

`node`, `topics`, `services`, `actions`, `qos`, `spin`, `convert`: the mapping of the
node API onto rclpy. `system`: the `ProcessMiddleware` (a process per module, or
composed); `ready`: the probe that says when every action server answers; `env`: the
ROS 2 env (`cyborg ros2 setup`: a venv of a distribution's wheels, or a sourced install,
with the project's interfaces built in); `bench_nodes`: the benchmark's processes.
rclpy is imported lazily: it exists only in the ROS 2 env, never in the main one.
"""
