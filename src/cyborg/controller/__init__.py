"""The controller: behaviour files, the statechart engine, the controller node, gatekeepers."""
