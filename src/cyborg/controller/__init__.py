"""The controller: the statechart engine over a behaviour, the node that runs it, its
runners of states' goals and its live changes."""
