"""Navigation: known places, a schedule, speech understanding and the planning,
moving and talking states of the robot."""
