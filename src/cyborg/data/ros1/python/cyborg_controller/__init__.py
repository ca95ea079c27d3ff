"""Generated ROS message classes of the cyborg_controller package (do not edit)."""
