"""The engine models compare/ runs, by name, at full or quick settings."""

import dataclasses
from functools import partial

ENGINE_NAMES = ("exudyn", "mujoco")


def engine_settings(name: str, quick: bool = False, **overrides):
    """The settings object of engine `name`; quick settings are coarser (fewer elements
    or links, steps chosen up to twice the full ones, 1.5 s) for a fast look, and every
    page made with them says so.
    """
    if name == "exudyn":
        from multibody.exudyn import ExudynSettings

        settings = ExudynSettings(element_count=20, max_step_s=2e-3, duration_s=1.5) if quick else ExudynSettings()
    elif name == "mujoco":
        from multibody.mujoco import MujocoSettings

        settings = MujocoSettings(link_count=20, max_step_s=2e-4, duration_s=1.5) if quick else MujocoSettings()
    else:
        raise ValueError(f"engine {name!r}: expected one of {ENGINE_NAMES}")
    return dataclasses.replace(settings, **overrides)


def engine_runner(name: str, quick: bool = False, **overrides):
    """A function (params, height_m) -> Response for engine `name` (settings as engine_settings)."""
    settings = engine_settings(name, quick, **overrides)
    if name == "exudyn":
        from multibody.exudyn import simulate_drop
    else:
        from multibody.mujoco import simulate_drop
    return partial(_run, simulate_drop, settings)


def check_engine_inputs(name: str, params, quick: bool = False) -> None:
    """What an engine would refuse for this parameter set, raised before any computation (ValueError)."""
    engine_settings(name, quick).check_inputs(params)


def _run(simulate, settings, params, height_m):
    return simulate(params, height_m, settings)
