"""The MuJoCo chain model against closed forms, its own refinement, and the Exudyn model."""

import json
import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from conftest import assert_phi_is_a_beam_of_m_over_phi, replaced

from analytic.beam import static_state
from multibody.exudyn import ExudynSettings
from multibody.exudyn import simulate_drop as exudyn_drop
from multibody.mujoco import MujocoSettings, simulate_drop
from multibody.mujoco.checks import (
    beam_modes, beam_natural_frequencies_hz, beam_point_load_deflection_m, resting_on_contact,
)

CLOSED_FORM = 5e-3      # 0.5 %: frequencies, static state with the vehicle
POINT_LOAD = 1e-2       # 1 %: the chain's mid-span deflection under a point load
CROSS_ENGINE_PEAK = 5e-3
CROSS_ENGINE_RMS = 2e-2


def test_beam_frequencies_match_closed_form(section41):
    frequencies = beam_natural_frequencies_hz(section41, MujocoSettings(), 3)
    closed = [section41.bridge.natural_frequency_rad_s(n) / (2 * math.pi) for n in (1, 2, 3)]
    assert frequencies == pytest.approx(closed, rel=CLOSED_FORM)


def test_hinge_damping_gives_zeta_on_mode_one(section41):
    """Stiffness-proportional hinge damping: zeta_1 = zeta, zeta_2 = zeta omega_2 / omega_1 = 4 zeta."""
    modes = beam_modes(section41, MujocoSettings(), 2, hinge_damping_ratio=0.2)
    ratios = -modes.real / np.abs(modes)
    assert ratios[0] == pytest.approx(0.2, rel=1e-2)
    assert ratios[1] == pytest.approx(0.8, rel=2e-2)


def test_beam_static_point_load(section41):
    ei = section41.bridge.bending_stiffness_Nm2
    deflection = beam_point_load_deflection_m(section41, MujocoSettings(), 1e5)
    assert deflection == pytest.approx(1e5 * 20.0**3 / (48 * ei), rel=POINT_LOAD)


def test_contact_calibration_static_tire_compression(section41):
    """The calibrated contact carries the rear axle load with compression W2 / k_a2 (1 %)."""
    rest = resting_on_contact(section41, MujocoSettings())
    front, rear = section41.static_axle_loads_N()
    assert rest["rear_compression_m"] == pytest.approx(rear / 4.6e6, rel=1e-2)
    assert rest["front_compression_m"] == pytest.approx(front / 3.74e6, rel=1e-2)
    deflection = static_state(10.0, [(14.27, front), (10.0, rear)], 20.0, section41.bridge.bending_stiffness_Nm2)[0]
    assert rest["midspan_deflection_m"] == pytest.approx(deflection, rel=CLOSED_FORM)


def test_zero_height_gives_no_motion(section41):
    """h = 0: the obstacle tendon hands over to the contact; the contact's impedance
    d = 1e-4 leaves a force mismatch of order d, so the bound is 1e-4 of the static deflection."""
    response = simulate_drop(section41, 0.0, MujocoSettings(duration_s=0.3))
    front, rear = section41.static_axle_loads_N()
    assert response.rear_tire_force_N[0] == pytest.approx(rear, rel=CLOSED_FORM)
    assert np.ptp(response.midspan_deflection_m) < 1e-4 * response.midspan_deflection_m[0]
    moment = static_state(10.0, [(14.27, front), (10.0, rear)], 20.0, section41.bridge.bending_stiffness_Nm2)[1]
    assert response.midspan_moment_Nm[0] == pytest.approx(moment, rel=CLOSED_FORM)


def test_phi_scales_the_moment_not_the_definition(section41):
    """phi = 0.5 equals phi = 1 on a chain of 2m and 2EI: same deflection, half the moment."""
    assert_phi_is_a_beam_of_m_over_phi(simulate_drop, section41, MujocoSettings(duration_s=0.5))


@pytest.fixture(scope="module")
def drops(section41):
    """MuJoCo and Exudyn (stiffness-proportional beam damping, as the chain's hinges) per case."""
    results = {}
    for zeta in (0.0, section41.bridge.damping_ratio):
        params = replaced(section41, "bridge", damping_ratio=zeta)
        for height in (0.20, 0.25):
            results[zeta, height] = (
                simulate_drop(params, height),
                exudyn_drop(params, height, ExudynSettings(beam_damping="stiffness_proportional")),
            )
    return results


def test_converged_in_links_and_step(section41, drops):
    """Default (30 links, 0.1 ms) against 60 links and 0.05 ms: peak within 0.2 %."""
    refined = simulate_drop(section41, 0.25, MujocoSettings(link_count=60, step_s=5e-5))
    default = drops[section41.bridge.damping_ratio, 0.25][0]
    assert default.peak_midspan_deflection_m == pytest.approx(refined.peak_midspan_deflection_m, rel=2e-3)


@pytest.mark.parametrize("zeta", [0.0, 0.2])
@pytest.mark.parametrize("height", [0.20, 0.25])
def test_mujoco_and_exudyn_agree(drops, zeta, height):
    """Peaks within 0.5 %; mid-span histories over the first second within 2 % of the peak (RMS)."""
    chain, ancf = drops[zeta, height]
    assert chain.peak_midspan_deflection_m == pytest.approx(ancf.peak_midspan_deflection_m, rel=CROSS_ENGINE_PEAK)
    first = chain.time_s <= 1.0
    ancf_on_chain_times = np.interp(chain.time_s[first], ancf.time_s, ancf.midspan_deflection_m)
    rms = np.sqrt(np.mean((chain.midspan_deflection_m[first] - ancf_on_chain_times) ** 2))
    assert rms < CROSS_ENGINE_RMS * ancf.peak_midspan_deflection_m
    assert chain.contact.first_landing_s == pytest.approx(ancf.contact.first_landing_s, abs=2e-3)
    # peak moments (high modes, damped alike by both): within 1 % (measured at most 0.53 %)
    assert chain.peak_midspan_moment_Nm == pytest.approx(ancf.peak_midspan_moment_Nm, rel=1e-2)


@pytest.mark.parametrize("settings, message", [
    (dict(link_count=3), "at least 6"),
    (dict(link_count=0), "link_count"),
    (dict(step_s=3.0), "output_step_s"),
    (dict(output_step_s=1.5e-4), "multiple of step_s"),
])
def test_bad_settings_are_refused(settings, message):
    with pytest.raises(ValueError, match=message):
        MujocoSettings(**settings)


def test_unstable_step_is_refused(section41):
    with pytest.raises(ValueError, match="unstable for 30 links"):
        simulate_drop(section41, 0.2, MujocoSettings(step_s=1e-3, duration_s=0.1, output_step_s=1e-3))


def test_export_is_a_loadable_model_with_sources(tmp_path):
    path = tmp_path / "bump.xml"
    done = subprocess.run([sys.executable, "-m", "multibody.mujoco", "--export", str(path), "--height", "0.2"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    text = path.read_text()
    assert "bridge.span_m = 20.0  [Sec. 4.1]" in text
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=100)
    assert all(warning.number == 0 for warning in data.warning)
    assert model.pair_solref[0][0] < 0  # the calibrated direct stiffness


def test_cli_json_summary():
    done = subprocess.run([sys.executable, "-m", "multibody.mujoco", "--height", "0.2", "--duration", "0.6", "--json"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["model"] == "mujoco" and summary["first_landing_s"] > 0
    assert summary["peak_midspan_deflection_m"] > 0 and summary["peak_midspan_moment_Nm"] > 0
