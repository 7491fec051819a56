"""Time stepping: the stable-step search by the one-step transition's spectral radius, sampled Euler steps,
the health check."""

import mujoco
import numpy as np

from models.errors import EngineError

from .bump import exact_constraint_solver
from .settings import ENGINE, MujocoSettings

MIN_STEP_S = 1e-7             # the automatic step gives up below this
STABILITY_TOLERANCE = 1e-6    # an undamped system's spectral radius is 1 up to finite-difference round-off


def transition_spectral_radius(m, d) -> float:
    """Largest |eigenvalue| of the one-step transition matrix at the current state (> 1: unstable)."""
    transition = np.zeros((2 * m.nv, 2 * m.nv))
    with exact_constraint_solver(m):
        mujoco.mjd_transitionFD(m, d, 1e-6, True, transition, None, None, None)
    return float(np.max(np.abs(np.linalg.eigvals(transition))))


def at_stable_step(static, settings: MujocoSettings, tolerance: float, what: str):
    """(static(step), its transition spectral radius) at the settings' step, or the first of first_step_s / 2^k
    whose radius is <= 1 + tolerance; static(step) -> a model in its static state (.model, .data).

    A given step that is unstable is an EngineError, as is no stable step down to MIN_STEP_S.
    """
    step = settings.first_step_s
    while True:
        built = static(step)
        radius = transition_spectral_radius(built.model, built.data)
        if radius <= 1.0 + tolerance:
            return built, radius
        if settings.step_s is not None:
            raise EngineError(ENGINE, 0.0, f"step_s = {step} s is unstable for {what} (transition spectral radius "
                              f"{radius:.6f} > 1): use a smaller step, fewer links, or leave the step to the model")
        step /= 2.0
        if step < MIN_STEP_S:
            raise EngineError(ENGINE, 0.0, f"no stable step down to {MIN_STEP_S} s for {what}")


def sampled_steps(m, d, count: int, steps_per_sample: int):
    """Yield k = 0 .. count - 1 with the state at sample k and its forward dynamics computed (positions,
    velocities, constraint forces of that instant); between samples, steps_per_sample Euler steps.

    The sample's forward evaluation is its first step's (mj_Euler integrates from it), so
    sampling costs no evaluation of its own; the health check runs at every sample.
    """
    if m.opt.integrator != mujoco.mjtIntegrator.mjINT_EULER:
        raise EngineError(ENGINE, d.time, "sampled_steps integrates with mj_Euler: the integrator must be Euler")
    for k in range(count):
        if k and steps_per_sample > 1:
            mujoco.mj_step(m, d, nstep=steps_per_sample - 1)
        mujoco.mj_forward(m, d)
        _check_health(m, d)
        yield k
        if k < count - 1:
            mujoco.mj_Euler(m, d)


def _check_health(m, d) -> None:
    """An EngineError on a non-finite state or on any MuJoCo warning so far (MuJoCo resets the state on a
    bad acceleration and only warns: a warning is a failure, caught at the sample it happened before)."""
    if not np.isfinite(d.qpos).all():  # the method, not np.all: 2 us against 5 us a sample
        raise EngineError(ENGINE, d.time, "the state became non-finite (unstable step?)")
    counts = d.warning.number  # one array read (~1 us; a loop over the warnings costs ~0.1 ms)
    if counts.any():
        kind = int(np.flatnonzero(counts)[0])
        raise EngineError(ENGINE, d.time, f"MuJoCo warning {mujoco.mjtWarning(kind).name} (count {counts[kind]})")
