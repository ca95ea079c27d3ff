"""The node API on ROS 1 (Debian's rospy), and everything that runs the system on it.

`node`, `topics`, `services`, `actions`, `clock`, `convert`: the mapping of the node API
onto rospy and actionlib. `system`: the `ProcessMiddleware` (a master if none runs, a
process per module); `sim_clock`: the simulated `/clock` of `up --sim-time`;
`roslaunch_node`: what a roslaunch file starts; `build`: the cyborg_controller message
types (genmsgs, the overlay Debian's tools read); `bench_nodes`: the benchmark's
processes. rospy is imported where it is used, so the build runs without it.
"""
