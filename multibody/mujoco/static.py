"""The static state on the obstacle: Newton's method on qacc(q) = 0, at a stable step, tires calibrated."""

import mujoco
import numpy as np

from models.errors import EngineError

from .bump import BumpModel, exact_constraint_solver
from .settings import ENGINE, MujocoSettings
from .stepping import STABILITY_TOLERANCE, at_stable_step
from .tires import calibrate_tires

STATIC_TOLERANCE = 1e-12      # Newton step norm [m, rad] at which the static state is accepted
STATIC_MAX_ITERATIONS = 20
FD_STEP = 1e-7                # finite-difference step of the static Jacobian [m, rad]


def solve_static(m, d, dofs=None, tolerance_m: float = STATIC_TOLERANCE, forward=mujoco.mj_forward) -> int:
    """Newton's method on qacc(q) = 0 at zero velocity over `dofs` (default all), until the Newton step is
    below tolerance_m [m, rad]; returns the iterations used. forward(m, d): the forward dynamics at a state
    (the deck's: its tires' forces applied first).

    The Jacobian d qacc / d q is finite-differenced column by column (every joint is
    a hinge or a slide, so qpos and qvel have the same size).
    """
    d.qvel[:] = 0.0
    dofs = np.arange(m.nv) if dofs is None else np.asarray(dofs)
    with exact_constraint_solver(m):
        return _newton_static(m, d, dofs, tolerance_m, forward)


def _newton_static(m, d, dofs, tolerance_m: float, forward) -> int:
    for iteration in range(1, STATIC_MAX_ITERATIONS + 1):
        forward(m, d)
        residual = d.qacc[dofs].copy()
        jacobian = np.empty((len(dofs), len(dofs)))
        base = d.qpos.copy()
        for column, j in enumerate(dofs):
            d.qpos[:] = base
            d.qpos[j] += FD_STEP
            forward(m, d)
            jacobian[:, column] = (d.qacc[dofs] - residual) / FD_STEP
        step = np.zeros(m.nv)
        try:
            step[dofs] = np.linalg.solve(jacobian, -residual)
        except np.linalg.LinAlgError:
            raise EngineError(ENGINE, 0.0, "the static Newton's Jacobian is singular (a stiffness or mass so far "
                              "from the others that the finite differences lose it)") from None
        d.qpos[:] = base + step
        if np.linalg.norm(step) < tolerance_m:
            forward(m, d)
            return iteration
    raise EngineError(ENGINE, 0.0, f"static state not found in {STATIC_MAX_ITERATIONS} Newton iterations")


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
