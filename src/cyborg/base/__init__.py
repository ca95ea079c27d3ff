"""The simulated Pioneer LX base behind the rosarnl_node interface: its motion model,
its wander behaviour and its control ticks, on the maps of `cyborg.maps`."""
