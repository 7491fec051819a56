"""The MuJoCo chain alone, for verification against closed forms (used by the tests)."""

import mujoco
import numpy as np

from .mjcf import (
    CONNECT_TIMECONST_STEPS, NEAR_HARD_IMPEDANCE, _n, beam_mjcf, body_name, chain_layout, curvature_armature_mjcf,
    damper_anchors_mjcf, damper_tendons_mjcf,
)
from .static import solve_static

START_PENETRATION_M = 0.01


def beam_model(params, settings):
    """(model, data, layout) of the supported chain with no vehicle and no gravity load.

    The beam is damped by the parameter set's damping ratio with settings.beam_damping.
    """
    layout = chain_layout(params, settings.link_count)
    step = settings.first_step_s
    zeta = params.bridge.damping_ratio
    dampers = settings.beam_damping == "mass_proportional" and zeta > 0
    xml = f"""<mujoco>
  <option timestep="{_n(step)}" integrator="Euler" solver="{settings.solver}"/>
  <worldbody>{beam_mjcf(params, layout, zeta, settings.beam_damping)}{damper_anchors_mjcf(layout) if dampers else ""}</worldbody>
  <equality><connect body1="{body_name(0)}" anchor="{_n(-layout.lengths_m[0])} 0 0"
    solref="{_n(CONNECT_TIMECONST_STEPS * step)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"/></equality>
  <tendon>{damper_tendons_mjcf(params, layout, zeta) if dampers else ""}
    {curvature_armature_mjcf(params, layout, settings.curvature_armature_ratio)}</tendon>
</mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    return model, mujoco.MjData(model), layout


def beam_modes(params, settings, count: int) -> np.ndarray:
    """Lowest `count` continuous-time eigenvalues lambda (Im > 0) of the chain [1/s].

    From the one-step transition matrix: each eigenvalue z is exp(lambda dt). The
    support constraint's own modes lie far above the bending ones.
    """
    model, data, _ = beam_model(params, settings)
    mujoco.mj_forward(model, data)
    transition = np.zeros((2 * model.nv, 2 * model.nv))
    mujoco.mjd_transitionFD(model, data, 1e-8, True, transition, None, None, None)
    eigenvalues = np.log(np.linalg.eigvals(transition).astype(complex)) / model.opt.timestep
    oscillating = eigenvalues[eigenvalues.imag > 1e-6]
    return oscillating[np.argsort(np.abs(oscillating))][:count]


def beam_natural_frequencies_hz(params, settings, count: int) -> np.ndarray:
    """Lowest `count` frequencies of the undamped chain [Hz]."""
    return np.abs(beam_modes(params, settings, count)) / (2 * np.pi)


def beam_point_load_deflection_m(params, settings, load_N: float) -> float:
    """Static mid-span deflection (down) under a downward point load at mid-span (undamped chain)."""
    model, data, layout = beam_model(params, settings)
    mid = layout.station(params.bridge.span_m / 2.0)
    body = model.body(body_name(mid - 1)).id
    mujoco.mj_forward(model, data)
    mujoco.mj_applyFT(model, data, np.array([0.0, 0.0, -load_N]), np.zeros(3), data.xpos[body].copy(), body, data.qfrc_applied)
    solve_static(model, data)
    return -float(data.xpos[body][2])


def beam_free_decay(params, settings, load_N: float = 1e5, duration_s: float = 2.0):
    """Mid-span deflection (down) after a static mid-span point load is removed at t = 0.

    Returns (times [s], deflection [m]) at the settings' output step; the decay shows the
    first mode's damping under the settings' beam damping law.
    """
    model, data, layout = beam_model(params, settings)
    body = model.body(body_name(layout.station(params.bridge.span_m / 2.0) - 1)).id
    mujoco.mj_forward(model, data)
    mujoco.mj_applyFT(model, data, np.array([0.0, 0.0, -load_N]), np.zeros(3), data.xpos[body].copy(), body, data.qfrc_applied)
    solve_static(model, data)
    data.qfrc_applied[:] = 0.0
    steps = int(round(settings.output_step_s / model.opt.timestep))
    count = int(round(duration_s / settings.output_step_s)) + 1
    deflection = np.empty(count)
    for k in range(count):
        if k:
            mujoco.mj_step(model, data, nstep=steps)
        deflection[k] = -data.xpos[body][2]
    return np.arange(count) * settings.output_step_s, deflection


def resting_on_contact(params, settings) -> dict:
    """Static state of the vehicle standing on the deck through the calibrated contact (h = 0).

    Returns tire compressions [m] (contact penetrations, or the front tendon's if it is
    two-sided), the tire forces [N] and the mid-span deflection [m], down.
    """
    from .bump import BumpModel
    from .tires import calibrate_tires

    bump = BumpModel(params, 0.0, settings)
    calibrate_tires(bump)
    bump.initial_pose()
    bump.release()
    for joint in bump.wheel_z.values():
        bump.data.qpos[joint] = -START_PENETRATION_M  # Newton needs the tires in contact
    solve_static(bump.model, bump.data)
    if bump.data.ncon != len(bump.contact_tires):
        raise AssertionError(f"expected {len(bump.contact_tires)} tire contacts, found {bump.data.ncon}")
    compressions, forces = bump.tire_compressions_m(), bump.tire_forces_N()
    return {
        "rear_compression_m": compressions["rear"], "front_compression_m": compressions["front"],
        "rear_force_N": forces["rear"], "front_force_N": forces["front"],
        "midspan_deflection_m": -float(bump.data.xpos[bump.midspan_body][2]),
    }
