"""Putting the system together: which modules exist, how each starts on a node.

`catalog` lists every module of the proof-of-concept system as a `ModuleSpec`
(node name + start function); the embedded launcher runs them all in one
process, the ROS launcher runs each in its own process. Module code is the same.
"""
