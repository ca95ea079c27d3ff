"""Maps and planning on them: ARNL `.map` and map_server files, the occupancy grid, the
cheapest collision-free path, whether a place is reachable, and drawing.

A library, not a node: the simulated base drives on it, and navigation reads the same
map to tell the way and check a trip before it asks the base (or Nav2) to drive it.
"""
