"""The node API on ROS 2 (rclpy): one rclpy node per process, callbacks on an asyncio loop.

Only the mapping of the node API onto rclpy lives here; launching, scenarios
and benchmarks over ROS 2 are in `cyborg.launch`, `cyborg.scenarios` and
`cyborg.bench`. rclpy is imported lazily: it exists only in the ROS 2 venv
(`cyborg ros2 setup`), never in the main one.
"""
