"""Build tools of the ROS 1 side: message generation and the package overlay."""
