"""The static state on the obstacle: Newton's method on qacc(q) = 0, at a stable step, tires calibrated."""

import warnings

import mujoco
import numpy as np
import scipy.linalg

from models.errors import EngineError

from .bump import BumpModel, exact_constraint_solver
from .settings import ENGINE, MujocoSettings
from .stepping import STABILITY_TOLERANCE, at_stable_step
from .tires import calibrate_tires

STATIC_TOLERANCE = 1e-12      # Newton step norm [m, rad] at which the static state is accepted
STATIC_MAX_ITERATIONS = 20
FD_STEP = 1e-7                # finite-difference step of the static Jacobian [m, rad]
CHORD_CONTRACTION = 0.1       # the Jacobian is kept while each Newton step is at most this share of the last


def solve_static(m, d, dofs=None, tolerance_m: float = STATIC_TOLERANCE, forward=mujoco.mj_forward) -> int:
    """Newton's method on qacc(q) = 0 at zero velocity over `dofs` (default all), until the Newton step is
    below tolerance_m [m, rad]; returns the iterations used. forward(m, d): the forward dynamics at a state
    (the deck's: its tires' forces applied first).

    The Jacobian d qacc / d q is finite-differenced column by column (every joint is
    a hinge or a slide, so qpos and qvel have the same size: n + 1 forward evaluations) and kept while the
    steps it gives shrink by CHORD_CONTRACTION or more an iteration (the chord method: one evaluation an
    iteration; the model is linear but for its small rotations, so the steps shrink by about 1e-3 and a deck of
    300 degrees of freedom needs one Jacobian, not three); a step that shrinks less takes a new one.
    """
    d.qvel[:] = 0.0
    dofs = np.arange(m.nv) if dofs is None else np.asarray(dofs)
    with exact_constraint_solver(m):
        return _newton_static(m, d, dofs, tolerance_m, forward)


def _newton_static(m, d, dofs, tolerance_m: float, forward) -> int:
    factors, last_norm = None, np.inf
    for iteration in range(1, STATIC_MAX_ITERATIONS + 1):
        forward(m, d)
        residual = d.qacc[dofs].copy()
        base = d.qpos.copy()
        if factors is None:
            factors = _factored_jacobian(m, d, dofs, residual, base, forward)
        step = np.zeros(m.nv)
        step[dofs] = scipy.linalg.lu_solve(factors, -residual)
        norm = float(np.linalg.norm(step))
        d.qpos[:] = base + step
        if norm < tolerance_m:
            forward(m, d)
            return iteration
        if norm > CHORD_CONTRACTION * last_norm:
            factors = None  # the kept Jacobian no longer contracts: a new one at the next iterate
        last_norm = norm
    raise EngineError(ENGINE, 0.0, f"static state not found in {STATIC_MAX_ITERATIONS} Newton iterations")


def _factored_jacobian(m, d, dofs, residual, base, forward):
    """The LU factors of d qacc / d q over dofs at qpos = base (forward differences of FD_STEP); qpos left at base."""
    jacobian = np.empty((len(dofs), len(dofs)))
    for column, j in enumerate(dofs):
        d.qpos[:] = base
        d.qpos[j] += FD_STEP
        forward(m, d)
        jacobian[:, column] = (d.qacc[dofs] - residual) / FD_STEP
    d.qpos[:] = base
    singular = EngineError(ENGINE, 0.0, "the static Newton's Jacobian is singular (a stiffness or mass so far "
                           "from the others that the finite differences lose it)")
    if not np.isfinite(jacobian).all():
        raise singular
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)  # a zero pivot: the error below names it
        factors = scipy.linalg.lu_factor(jacobian, check_finite=False)
    if np.any(np.diag(factors[0]) == 0.0):
        raise singular
    return factors


def static_model(params, height_m: float, settings: MujocoSettings) -> tuple[BumpModel, float]:
    """The model in its static state on the obstacle, at a stable step; and its spectral radius.

    A given step that is unstable is an EngineError; the automatic step halves until stable.
    """
    def static(step):
        bump = BumpModel(params, height_m, settings, step)
        calibrate_tires(bump)
        bump.set_contact(False)
        bump.initial_pose()
        try:
            solve_static(bump.model, bump.data)
        except EngineError as error:
            raise EngineError(ENGINE, 0.0, f"{error.reason} for the vehicle on the obstacle of h = {height_m:g} m "
                              f"({drive_hint(params, height_m)})") from None
        return bump

    return at_stable_step(static, settings, STABILITY_TOLERANCE,
                          f"{settings.link_count} links (the stiffest spring on the lightest mass sets the step: "
                          f"wheels of {params.vehicle.front_wheel_mass_kg:g} and {params.vehicle.rear_wheel_mass_kg:g} kg "
                          f"on tires of {params.vehicle.front_tire_stiffness_N_m:g} and "
                          f"{params.vehicle.rear_tire_stiffness_N_m:g} N/m)")


def drive_hint(params, height_m: float) -> str:
    """What drives a static failure on the obstacle: h against the models' range, else the springs."""
    from models.height_bound import pitch_bound_m

    bound = pitch_bound_m(params)
    if height_m > bound:
        return (f"h is above the models' range {bound:.3g} m, where the vehicle's initial pitch leaves the linear "
                "half-car: a lower h")
    return "check the girder's E I and mass and the tire and suspension stiffnesses"
