"""How an operator's tool asks the navigation module to take the robot to a place.

The dashboard's map sends a place name on `GO_TO`; the module handles it as it does a
spoken "go to the cafeteria": the place becomes the commanded one and it sends the
controller `navigation_command`, so the trip runs through the behaviour (planning, moving,
talking on arrival) and the controller decides whether it is taken now. A constant of its
own (not in `node.py`), so that a tool can name the topic without importing the module.
"""

from __future__ import annotations
