"""cyborg: a behaviour controller for modular social robots."""

__version__ = "0.1.0"
