"""Operator tools: the bridge node, the web dashboard and the terminal console."""
