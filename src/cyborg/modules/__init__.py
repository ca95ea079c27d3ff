"""The behaviour and output modules of the proof-of-concept system.

One small file per module, each a class taking its node (and options):
idle, music, conversation, the five question modules (one class), text to
speech and its speaker gatekeeper. `cyborg.launch.catalog` starts them.
"""
