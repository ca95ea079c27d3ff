"""Adapters of the node API: `embedded` (one process, the default) and `ros` (ROS 1)."""
