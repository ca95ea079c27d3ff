# ruff: noqa
# fmt: off
from ._EmotionalStateService import *
