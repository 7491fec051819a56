"""The paper's analytic method (Tan et al. 2017): stages I-III and the limit bump height."""

from models import interrupts

interrupts.guard_start()  # first: a signal while a command starts is an interrupt (exit 130)

from .limit import limit_height, practical_limit_height_m
from .method import AnalyticModel, MethodSettings
from .readings import CHOICES, PRESETS, Reading, reading

__all__ = [
    "AnalyticModel", "CHOICES", "MethodSettings", "PRESETS", "Reading",
    "limit_height", "practical_limit_height_m", "reading",
]
