"""Exudyn model: ANCF cable beam, spring-damper half-car, unilateral rear tire."""

from .model import ENGINE, ExudynSettings, simulate_drop

__all__ = ["ENGINE", "ExudynSettings", "simulate_drop"]
