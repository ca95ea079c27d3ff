"""The thesis's observed scenarios A-D as scripts on simulated time."""
