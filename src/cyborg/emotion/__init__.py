"""The emotion system: the PAD model, its table, and the node that keeps the robot's mood."""
