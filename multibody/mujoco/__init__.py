"""MuJoCo model: chain-of-links beam, spring-damper half-car, contact rear tire."""

from .model import simulate_drop
from .settings import ENGINE, MujocoSettings

__all__ = ["ENGINE", "MujocoSettings", "simulate_drop"]
