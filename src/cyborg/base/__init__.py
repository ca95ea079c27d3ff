"""The simulated Pioneer LX base: ARNL maps, occupancy, planning and the rosarnl_node stand-in."""
