"""Adapters of the node API: `embedded` (one process, the default), `ros` (ROS 1) and
`ros2` (ROS 2). Each maps the node API onto its middleware and nothing more."""
