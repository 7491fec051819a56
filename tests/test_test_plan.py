"""Test planning: identification checked on known signals and on the engines, the coupled eigenvalues against
an engine's decay, h_min against the sensor noise, and the study's outputs."""

import json

import numpy as np
import pytest
from conftest import engine_drop, replaced, run_in_process

from compare.test_plan.coupled_modes import bare_bridge_modes, bridge_mode, coupled_modes
from compare.test_plan.identification import era, nearest, ssi_cov
from compare.test_plan.sensing import Criterion, SensorModel
from compare.test_plan.planning import PlanInputs, lowest_usable_height, window
from multibody.exudyn import ExudynSettings
from multibody.exudyn.checks import beam_free_decay as exudyn_free_decay
from multibody.mujoco import MujocoSettings
from multibody.mujoco.checks import beam_free_decay as mujoco_free_decay

# one test worker runs the module (its engine drops shared through conftest.engine_drop), and as a group it starts
# among the first (xdist schedules the groups first): its study run, ~8 s, had been the two-worker run's tail
pytestmark = pytest.mark.xdist_group(__name__)

FREQUENCY = 5e-3   # the bounds: 0.5 % in frequency,
DAMPING = 5e-2     # 5 % in damping ratio
FS = 200.0


def decaying(t, f, zeta, amplitude, phase):
    w = 2 * np.pi * f
    return amplitude * np.exp(-zeta * w * t) * np.cos(w * np.sqrt(1 - zeta**2) * t + phase)


@pytest.mark.parametrize("estimator", ["era", "ssi_cov"])
def test_both_estimators_recover_known_modes_at_20_dB(estimator):
    """Two channels, modes (3 Hz, 2 %) and (8 Hz, 3 %), white noise at 20 dB SNR (noise RMS = signal RMS / 10)."""
    t = np.arange(0, 10, 1 / FS)
    first, second = decaying(t, 3.0, 0.02, 1.0, 0.3), decaying(t, 8.0, 0.03, 0.5, 1.0)
    signals = np.column_stack([first + second, 0.7 * first - second])
    noisy = signals + np.sqrt(np.mean(signals**2)) / 10 * np.random.default_rng(3).standard_normal(signals.shape)
    poles = era(noisy, FS, 20) if estimator == "era" else ssi_cov(noisy, FS, [3.0, 8.0])
    for f, zeta in ((3.0, 0.02), (8.0, 0.03)):
        found = nearest(poles, f)
        assert found.frequency_Hz == pytest.approx(f, rel=FREQUENCY)
        assert found.damping_ratio == pytest.approx(zeta, rel=DAMPING)


def first_mode_of_decay(times, deflection, f1):
    times_, samples = SensorModel(sampling_rate_Hz=FS).acquire(times, deflection[:, None])
    return nearest(era(samples, FS, 12), f1)


@pytest.mark.parametrize("law", ["mass_proportional", "stiffness_proportional"])
@pytest.mark.parametrize("engine", ["exudyn", "mujoco"])
def test_bare_beam_decay_identifies_the_input_damping(section41, engine, law):
    """No vehicle: a mid-span load removed; ERA on the decay gives zeta_1 = 0.02 (both laws) within 5 %.

    Exudyn's Newton converges on its increment (norm at most 1e-8) here: on the residual relative to the step's
    first (its default) the steps stall as the decay dies out (the residual's round-off floor), and with
    stiffness-proportional damping they were halved and the Jacobian rebuilt ~5000 times: 4.6 s against 0.7 s, and
    0.35 % of the peak deflection off the history converged on the increment at 1e-10 (the increment's at 1e-8
    within 2e-9 of it; mass-proportional both within 2.3e-8)."""
    params = replaced(section41, "bridge", damping_ratio=0.02)
    if engine == "exudyn":
        settings = ExudynSettings(beam_damping=law, duration_s=2.0, newton_convergence="increment",
                                  newton_relative_tolerance=1e-8)
        times, deflection = exudyn_free_decay(params, settings)
    else:
        times, deflection = mujoco_free_decay(params, MujocoSettings(beam_damping=law), duration_s=2.0)
    mode = first_mode_of_decay(times, deflection, bare_bridge_modes(params)[0]["frequency_Hz"])
    assert mode.damping_ratio == pytest.approx(0.02, rel=DAMPING)
    assert mode.frequency_Hz == pytest.approx(bare_bridge_modes(params)[0]["frequency_Hz"], rel=FREQUENCY)


def test_coupled_eigenvalues_match_an_engine_with_the_truck_standing(section41):
    """h = 1 mm (below the rear tire's 15 mm static compression: no drop, a small disturbance): the bridge mode
    identified from MuJoCo's mid-span and quarter-span accelerations equals the linear model's within 1 %."""
    params = replaced(section41, "bridge", damping_ratio=0.02)
    mode = bridge_mode(coupled_modes(params), bare_bridge_modes(params)[0]["frequency_Hz"])
    response = engine_drop("mujoco", params, 1e-3, duration_s=4.0, acceleration_stations_m=(10.0, 5.0))
    assert response.contact.wheels_leaving_deck == []
    signals = window(response, PlanInputs(params, SensorModel(record_length_s=4.0)))
    found = nearest(era(signals, FS, 24), mode["frequency_Hz"])
    assert found.frequency_Hz == pytest.approx(mode["frequency_Hz"], rel=1e-2)


def test_lowest_usable_height_rises_with_the_noise(section41):
    """More sensor noise needs a higher bump: h_min(1e-2) > h_min(3e-3) (m/s^2)/sqrt(Hz)."""
    params = replaced(section41, "bridge", damping_ratio=0.02)
    target = bridge_mode(coupled_modes(params), bare_bridge_modes(params)[0]["frequency_Hz"])["frequency_Hz"]
    found = [lowest_usable_height(PlanInputs(params, SensorModel(noise_density=d), Criterion(realisations=20)),
                                  target, 0.3) for d in (3e-3, 1e-2)]
    assert None not in found and found[1] > found[0]


def test_test_plan_study_outputs(tmp_path, checked_layout):
    from compare.run import main

    done = run_in_process(main, "--study", "test-plan", "--quick", "--design-moment", "1155932", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    data = json.loads((tmp_path / "bump_audit_test_plan" / "bump_audit_test_plan.json").read_text())
    plan = data["test_plan"]["plan"]
    assert data["bare_bridge_frequencies_Hz"][0] == pytest.approx(4.0841, rel=1e-4)
    assert data["coupled_frequencies_Hz"] == pytest.approx([m["frequency_Hz"] for m in plan["coupled"]])
    window_m = data["bump_height_window_m"]
    assert window_m[0] == plan["h_min_m"] and window_m[1] == pytest.approx(data["test_plan"]["limit"]["height_m"])
    # what the test measures is the truck-on-bridge mode, not the bare bridge's
    assert data["identified_frequency_Hz"] == pytest.approx(plan["coupled_bridge_mode"]["frequency_Hz"], rel=1e-2)
    assert abs(data["identified_frequency_Hz"] / data["bare_bridge_frequencies_Hz"][0] - 1) > 0.05
    assert data["test_plan"]["tornado"]["bars"][0]["swing_m"] >= data["test_plan"]["tornado"]["bars"][-1]["swing_m"]
