"""The MuJoCo chain alone, for verification against closed forms (used by the tests)."""

import mujoco
import numpy as np

from .mjcf import CONNECT_TIMECONST_STEPS, NEAR_HARD_IMPEDANCE, _n, beam_mjcf, body_name, chain_layout
from .model import solve_static

START_PENETRATION_M = 0.01


def beam_model(params, settings, hinge_damping_ratio: float = 0.0):
    """(model, data, layout) of the supported chain with no vehicle and no gravity load."""
    layout = chain_layout(params, settings.link_count)
    xml = f"""<mujoco>
  <option timestep="{_n(settings.step_s)}" integrator="implicitfast"/>
  <worldbody>{beam_mjcf(params, layout, hinge_damping_ratio)}</worldbody>
  <equality><connect body1="{body_name(0)}" anchor="{_n(-layout.lengths_m[0])} 0 0"
    solref="{_n(CONNECT_TIMECONST_STEPS * settings.step_s)} 1" solimp="{NEAR_HARD_IMPEDANCE} {NEAR_HARD_IMPEDANCE} 0.001"/></equality>
</mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    return model, mujoco.MjData(model), layout


def beam_modes(params, settings, count: int, hinge_damping_ratio: float = 0.0) -> np.ndarray:
    """Lowest `count` continuous-time eigenvalues lambda (Im > 0) of the chain [1/s].

    From the one-step transition matrix: each eigenvalue z is exp(lambda dt). The
    support constraint's own modes lie far above the bending ones.
    """
    model, data, _ = beam_model(params, settings, hinge_damping_ratio)
    mujoco.mj_forward(model, data)
    transition = np.zeros((2 * model.nv, 2 * model.nv))
    mujoco.mjd_transitionFD(model, data, 1e-8, True, transition, None, None, None)
    eigenvalues = np.log(np.linalg.eigvals(transition).astype(complex)) / settings.step_s
    oscillating = eigenvalues[eigenvalues.imag > 1e-6]
    return oscillating[np.argsort(np.abs(oscillating))][:count]


def beam_natural_frequencies_hz(params, settings, count: int) -> np.ndarray:
    """Lowest `count` frequencies of the undamped chain [Hz]."""
    return np.abs(beam_modes(params, settings, count)) / (2 * np.pi)


def beam_point_load_deflection_m(params, settings, load_N: float) -> float:
    """Static mid-span deflection (down) under a downward point load at mid-span."""
    model, data, layout = beam_model(params, settings)
    mid = layout.station(params.bridge.span_m / 2.0)
    body = model.body(body_name(mid - 1)).id
    mujoco.mj_forward(model, data)
    mujoco.mj_applyFT(model, data, np.array([0.0, 0.0, -load_N]), np.zeros(3), data.xpos[body].copy(), body, data.qfrc_applied)
    solve_static(model, data)
    return -float(data.xpos[body][2])


def resting_on_contact(params, settings) -> dict:
    """Static state of the vehicle standing on the deck through the calibrated contact (h = 0).

    Returns tire compressions [m] (rear: contact penetration; front: tendon) and the
    mid-span deflection [m], down.
    """
    from .mjcf import WHEEL_HEIGHT_M
    from .model import BumpModel, calibrate_rear_tire

    bump = BumpModel(params, 0.0, settings)
    calibrate_rear_tire(bump)
    bump.initial_pose()
    bump.remove_obstacle()
    bump.data.qpos[bump.rear_wheel_z] = -START_PENETRATION_M  # Newton needs the tire in contact
    solve_static(bump.model, bump.data)
    data = bump.data
    if data.ncon != 1:
        raise AssertionError(f"expected one rear tire contact, found {data.ncon}")
    return {
        "rear_compression_m": -float(data.contact[0].dist),
        "front_compression_m": WHEEL_HEIGHT_M - float(data.ten_length[bump.tendon["front_tire"]]),
        "midspan_deflection_m": -float(data.xpos[bump.midspan_body][2]),
    }
