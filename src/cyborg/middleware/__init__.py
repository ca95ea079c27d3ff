"""Adapters of the node API: `embedded` (one process, the default), `ros1` (ROS 1) and
`ros2` (ROS 2).

Each package is the whole adapter: its transport (node, topics, services, actions,
clock), its system (`system.py`: how its processes start and find each other, the
`ProcessMiddleware` that `cyborg.launch.middlewares` names), and what only it needs:
ROS 1's message build (`ros1.build`) and simulated clock, ROS 2's env (`ros2.env`) and
readiness probe, the benchmark nodes of each. Shared pieces (the loop, the goal client,
the ticker) are the modules beside them. Nothing outside `cyborg.launch`, the CLI, the
scenarios and the benchmarks imports an adapter (tests/test_layers.py)."""
