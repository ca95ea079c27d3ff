"""The `cyborg` command line: one sub-command module per part of the system."""
