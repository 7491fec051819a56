"""The engine models compare/ runs, by name, at full or quick settings."""

from functools import partial

ENGINE_NAMES = ("exudyn", "mujoco")


def engine_runner(name: str, quick: bool = False):
    """A function (params, height_m) -> Response for engine `name`.

    Quick settings are coarser (fewer elements or links, larger steps, 1.5 s) for a
    fast look; every report page made with them says so.
    """
    if name == "exudyn":
        from multibody.exudyn import ExudynSettings, simulate_drop

        settings = ExudynSettings(element_count=20, step_s=2e-3, duration_s=1.5) if quick else ExudynSettings()
        return partial(_run, simulate_drop, settings)
    if name == "mujoco":
        from multibody.mujoco import MujocoSettings, simulate_drop

        settings = MujocoSettings(link_count=20, step_s=2e-4, duration_s=1.5) if quick else MujocoSettings()
        return partial(_run, simulate_drop, settings)
    raise ValueError(f"engine {name!r}: expected one of {ENGINE_NAMES}")


def _run(simulate, settings, params, height_m):
    return simulate(params, height_m, settings)
