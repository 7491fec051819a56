"""MuJoCo model: chain-of-links beam, spring-damper half-car, contact rear tire."""

from .model import ENGINE, MujocoSettings, simulate_drop

__all__ = ["ENGINE", "MujocoSettings", "simulate_drop"]
