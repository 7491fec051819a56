"""The MuJoCo chain model against closed forms, its damping laws, and its step guard."""

import json
import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from conftest import assert_phi_is_a_beam_of_m_over_phi, replaced, run_in_process

from analytic.beam import static_state
from multibody.mujoco import MujocoSettings, simulate_drop
from multibody.mujoco.__main__ import main as cli_main  # python -m multibody.mujoco (its own process: test_cli_json_summary)
from models.errors import EngineError
from multibody.mujoco.bump import CONTACT_IMPEDANCE
from multibody.mujoco.checks import (
    beam_modes, beam_natural_frequencies_hz, beam_point_load_deflection_m, resting_on_contact,
)

CLOSED_FORM = 5e-3      # 0.5 %: frequencies, static state with the vehicle
POINT_LOAD = 1e-2       # 1 %: the chain's mid-span deflection under a point load


def test_beam_frequencies_match_closed_form(section41):
    frequencies = beam_natural_frequencies_hz(section41, MujocoSettings(), 3)
    closed = [section41.bridge.natural_frequency_rad_s(n) / (2 * math.pi) for n in (1, 2, 3)]
    assert frequencies == pytest.approx(closed, rel=CLOSED_FORM)


@pytest.mark.parametrize("law, second_mode_factor", [("stiffness_proportional", 4.0), ("mass_proportional", 0.25)])
def test_beam_damping_laws_give_zeta_on_mode_one(section41, law, second_mode_factor):
    """zeta_1 = zeta for both laws; zeta_2 = zeta omega_2 / omega_1 = 4 zeta (stiffness) or zeta / 4 (mass).

    Bounds: 1 % on mode 1, 2 % on mode 2 (the chain's discretisation moves omega_2 by ~0.5 %).
    """
    modes = beam_modes(section41, MujocoSettings(beam_damping=law), 2)
    ratios = -modes.real / np.abs(modes)
    assert ratios[0] == pytest.approx(0.2, rel=1e-2)
    assert ratios[1] == pytest.approx(0.2 * second_mode_factor, rel=2e-2)


def test_beam_static_point_load(section41):
    ei = section41.bridge.bending_stiffness_Nm2
    deflection = beam_point_load_deflection_m(section41, MujocoSettings(), 1e5)
    assert deflection == pytest.approx(1e5 * 20.0**3 / (48 * ei), rel=POINT_LOAD)


@pytest.mark.parametrize("front_tire", ["compression_only", "two_sided"])
def test_contact_calibration_static_tire_compression(section41, front_tire):
    """The calibrated contacts carry the axle loads with compressions W_i / k_ai (1 %)."""
    rest = resting_on_contact(section41, MujocoSettings(front_tire=front_tire))
    front, rear = section41.static_axle_loads_N()
    assert rest["rear_compression_m"] == pytest.approx(rear / 4.6e6, rel=1e-2)
    assert rest["front_compression_m"] == pytest.approx(front / 3.74e6, rel=1e-2)
    assert rest["rear_force_N"] == pytest.approx(rear, rel=1e-3)
    assert rest["front_force_N"] == pytest.approx(front, rel=1e-3)
    deflection = static_state(10.0, [(14.27, front), (10.0, rear)], 20.0, section41.bridge.bending_stiffness_Nm2)[0]
    assert rest["midspan_deflection_m"] == pytest.approx(deflection, rel=CLOSED_FORM)


def test_zero_height_gives_no_motion(section41):
    """h = 0: both static tendons hand over to their contacts; each contact's impedance
    d = 1e-4 leaves a force mismatch of order d, so the bound is 2 d of the static deflection."""
    response = simulate_drop(section41, 0.0, MujocoSettings(duration_s=0.3))
    front, rear = section41.static_axle_loads_N()
    assert response.rear_tire_force_N[0] == pytest.approx(rear, rel=CLOSED_FORM)
    assert response.front_tire_force_N[0] == pytest.approx(front, rel=CLOSED_FORM)
    assert np.ptp(response.midspan_deflection_m) < 2 * CONTACT_IMPEDANCE * response.midspan_deflection_m[0]
    moment = static_state(10.0, [(14.27, front), (10.0, rear)], 20.0, section41.bridge.bending_stiffness_Nm2)[1]
    assert response.midspan_moment_Nm[0] == pytest.approx(moment, rel=CLOSED_FORM)


def test_phi_scales_the_moment_not_the_definition(section41):
    """phi = 0.5 equals phi = 1 on a chain of 2m and 2EI: same deflection, half the moment."""
    assert_phi_is_a_beam_of_m_over_phi(simulate_drop, section41, MujocoSettings(duration_s=0.5))


@pytest.mark.parametrize("settings, message", [
    (dict(link_count=3), "expected 6 to 400 links"),
    (dict(link_count=0), "link_count"),
    (dict(step_s=3.0), "step_s = 3.0 s is larger than duration_s"),
    (dict(step_s=1.5e-3), "output_step_s"),
    (dict(output_step_s=1.5e-4, step_s=1e-4), "multiple of step_s"),
    (dict(beam_damping="rayleigh"), "beam_damping"),
    (dict(front_tire="sticky"), "front_tire"),
    (dict(curvature_armature_ratio=-1.0), "curvature_armature_ratio = -1.0"),
    (dict(curvature_armature_ratio=float("nan")), "curvature_armature_ratio = nan"),
    (dict(solver="CG"), "solver = 'CG'"),
])
def test_bad_settings_are_refused(settings, message):
    with pytest.raises(ValueError, match=message):
        MujocoSettings(**settings)


def test_unstable_given_step_is_an_engine_error(section41):
    with pytest.raises(EngineError, match=r"mujoco: step_s = 0\.001 s is unstable for 34 links"):
        simulate_drop(section41, 0.2, MujocoSettings(step_s=1e-3, duration_s=0.1, output_step_s=1e-3))


def test_undamped_chain_at_a_fine_step_passes_the_stability_check(section41):
    """An undamped system has spectral radius 1 up to round-off (60 links at 5 us: ~1e-9 above 1)."""
    undamped = replaced(section41, "bridge", damping_ratio=0.0)
    response = simulate_drop(undamped, 0.2, MujocoSettings(link_count=60, step_s=5e-6, duration_s=0.01))
    assert abs(response.settings["transition_spectral_radius"] - 1.0) < 1e-6


def test_short_stiff_undamped_girder_gets_a_stable_step(section41):
    """12 m light girder, damping 0: the default largest step (0.25 ms) is unstable for the default chain; the
    model halves it and says so."""
    light = section41.with_values({"bridge.span_m": 12.0, "bridge.density_kg_m3": 1000.0, "bridge.damping_ratio": 0.0,
                                   "test.rear_axle_position_m": 6.0})
    with pytest.raises(EngineError, match="unstable"):
        simulate_drop(light, 0.2, MujocoSettings(step_s=MujocoSettings().max_step_s, duration_s=0.01))
    response = simulate_drop(light, 0.2, MujocoSettings(duration_s=0.3))
    assert response.settings["step_used_s"] < MujocoSettings().max_step_s
    assert response.settings["transition_spectral_radius"] <= 1.0 + 1e-6
    assert response.peak_midspan_deflection_m > response.midspan_deflection_m[0]


def test_the_exported_model_drops_in_the_viewer_as_the_cli_does(tmp_path, section41):
    """The viewer-ready file (multibody/mujoco/viewer.py): sources kept, reset to its keyframe, the obstacle's
    control set to 0, 2 s stepped: the peak mid-span deflection is the CLI's within 0.5 % (the issue's bound)."""
    path = tmp_path / "bump.xml"
    done = run_in_process(cli_main, "--export", str(path), "--height", "0.2")
    assert done.returncode == 0, done.stderr
    assert "bridge.span_m = 20.0  [Sec. 4.1]" in path.read_text()
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("static_on_obstacle").id)
    assert data.ctrl[model.actuator("obstacle").id] == 1.0
    data.ctrl[model.actuator("obstacle").id] = 0.0
    site = model.site("midspan").id
    per_sample = int(round(1e-3 / model.opt.timestep))
    peak = 0.0
    for _ in range(2000):
        mujoco.mj_step(model, data, nstep=per_sample)
        mujoco.mj_forward(model, data)
        peak = max(peak, -data.site_xpos[site][2])
    assert all(warning.number == 0 for warning in data.warning)
    cli = json.loads(run_in_process(cli_main, "--height", "0.2", "--json").stdout)
    assert peak == pytest.approx(cli["peak_midspan_deflection_m"], rel=5e-3)
    visual_geoms = int(np.sum(model.geom_group == 1))  # the deck of every link, two supports, obstacle, body
    assert visual_geoms >= MujocoSettings().link_count + 4 and model.ncam == 1 and model.nlight >= 1


def test_cli_json_summary():
    """The command as its own process (the one test that starts python -m multibody.mujoco)."""
    done = subprocess.run([sys.executable, "-m", "multibody.mujoco", "--height", "0.2", "--duration", "0.6", "--json"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["model"] == "mujoco" and summary["first_landing_s"] > 0
    assert summary["settings"]["step_used_s"] == 2.5e-4  # the default largest step is stable on Sec. 4.1
    assert summary["peak_midspan_deflection_m"] > 0 and summary["peak_midspan_moment_Nm"] > 0


def test_height_at_or_above_axle_spacing_is_refused_before_any_computation(section41):
    with pytest.raises(ValueError, match=r"bump height h = 4\.27 m.*vehicle\.axle_spacing_m"):
        simulate_drop(section41, 4.27)


def test_curvature_armature_moves_the_low_modes_as_its_formula_says(section41):
    """Selective mass scaling (mjcf.curvature_armature_mjcf): mode n's frequency falls by half its kinetic-energy
    share beta pi^4 n^4 / (12 N^4) (2 sin(n pi / (2 N)))^4: 4e-5 on mode 5, 4e-3 on mode 9 of the default chain.
    Bound: 10 % of that shift on modes 3-9 (below mode 3 the shift, < 1e-6, is finite-difference noise); modes
    1-2 move by less than 1e-6."""
    undamped = replaced(section41, "bridge", damping_ratio=0.0)
    fine = dict(max_step_s=5e-5)  # stable with and without the armature
    beta, links = MujocoSettings().curvature_armature_ratio, MujocoSettings().link_count
    plain = beam_natural_frequencies_hz(undamped, MujocoSettings(curvature_armature_ratio=0.0, **fine), 9)
    scaled = beam_natural_frequencies_hz(undamped, MujocoSettings(**fine), 9)
    modes = np.arange(1, 10)
    predicted = -beta * math.pi**4 * modes**4 / (24 * links**4) * (2 * np.sin(modes * math.pi / (2 * links)))**4
    shift = scaled / plain - 1
    assert shift[2:] == pytest.approx(predicted[2:], rel=0.1)
    assert np.all(np.abs(shift[:2]) < 1e-6)


def test_curvature_armature_makes_the_default_step_stable(section41):
    """Without the armature the default chain is unstable at the default largest step (its zig-zag mode,
    omega^2 = 48 EI / (m dx^4), needs omega dt < 2); with it the step is stable."""
    step = dict(step_s=MujocoSettings().max_step_s, duration_s=0.01)
    with pytest.raises(EngineError, match="unstable"):
        simulate_drop(section41, 0.2, MujocoSettings(curvature_armature_ratio=0.0, **step))
    response = simulate_drop(section41, 0.2, MujocoSettings(**step))
    assert response.settings["transition_spectral_radius"] <= 1.0 + 1e-6


def test_pgs_and_newton_solvers_give_the_same_drop(section41):
    """Pin and two frictionless contacts have one set of constraint forces: both solvers reach it to their
    tolerance (1e-8), so the histories agree to 1e-6 of their peaks, lift-off included (h = 0.25 m)."""
    pgs, newton = (simulate_drop(section41, 0.25, MujocoSettings(solver=solver, duration_s=1.0))
                   for solver in ("PGS", "Newton"))
    for name in ("midspan_deflection_m", "midspan_moment_Nm", "front_tire_force_N", "rear_tire_force_N"):
        a, b = getattr(pgs, name), getattr(newton, name)
        assert np.max(np.abs(a - b)) < 1e-6 * np.max(np.abs(b)), name
    assert pgs.contact.front.liftoffs_s == newton.contact.front.liftoffs_s


def test_sampling_reuses_the_steps_forward_pass(section41):
    """sampled_steps (the sample's forward evaluation is its first Euler step's) visits the states of plain
    mj_step stepping, to round-off."""
    from multibody.mujoco.static import static_model
    from multibody.mujoco.stepping import sampled_steps

    states = []
    for sampled in (True, False):
        bump, _ = static_model(section41, 0.2, MujocoSettings(duration_s=0.05))
        bump.release()
        m, d = bump.model, bump.data
        if sampled:
            states = [d.qpos.copy() for _ in sampled_steps(m, d, 20, 4)]
        else:
            plain = [d.qpos.copy()]
            for _ in range(19):
                mujoco.mj_step(m, d, nstep=4)
                plain.append(d.qpos.copy())
    assert np.max(np.abs(np.array(states) - np.array(plain))) < 1e-12


def test_the_static_state_is_solved_exactly_whatever_the_stepping_solver(section41):
    """A 30 m girder with a 39 t truck (a shipped-sweep case): with PGS's tolerance in its finite differences
    the static Newton did not converge; the static phases use MuJoCo's Newton solver, so both stepping solvers
    start from the same state (1e-9)."""
    heavy = replaced(replaced(section41, "bridge", span_m=30.48, cross_section_area_m2=1.6157,
                              second_moment_of_area_m4=0.1334, damping_ratio=0.0279),
                     "vehicle", body_mass_kg=39339.0)
    heavy = replaced(heavy, "test", rear_axle_position_m=15.24)
    pgs, newton = (simulate_drop(heavy, 0.1, MujocoSettings(solver=solver, duration_s=0.05))
                   for solver in ("PGS", "Newton"))
    assert pgs.midspan_deflection_m[0] == pytest.approx(newton.midspan_deflection_m[0], rel=1e-9)
    assert pgs.peak_midspan_deflection_m == pytest.approx(newton.peak_midspan_deflection_m, rel=1e-6)


class _Algebraic:
    """A stand-in for (MjModel, MjData): qacc = g(qpos) for the static Newton (static._newton_static) alone."""

    def __init__(self, residual, size):
        self.nv, self.qpos, self.qvel, self.qacc = size, np.zeros(size), np.zeros(size), np.zeros(size)
        self.residual, self.evaluations = residual, 0

    def forward(self, m, d):
        self.evaluations += 1
        self.qacc[:] = self.residual(self.qpos)


def test_the_static_newton_takes_a_new_jacobian_where_the_kept_one_stops_contracting():
    """qacc = 1 - q - q^3 per coordinate from q = 0 (strongly nonlinear: the first Jacobian's steps shrink by
    about 0.3, not CHORD_CONTRACTION): the root 0.6823278 to 1e-12, in fewer than the 20 iterations and with
    more than one Jacobian (3 evaluations each); on a linear qacc one Jacobian: its finite differences are exact
    to about 1e-9 (FD_STEP's round-off), so the second step is about 1e-9 and the third below the tolerance."""
    from multibody.mujoco.static import _newton_static

    cubic = _Algebraic(lambda q: 1.0 - q - q**3, 3)
    iterations = _newton_static(cubic, cubic, np.arange(3), 1e-12, cubic.forward)
    assert cubic.qpos == pytest.approx(np.full(3, 0.6823278038280193), abs=1e-12)
    assert iterations < 20 and cubic.evaluations > iterations + 1 + 2 * 3
    linear = _Algebraic(lambda q: np.array([2.0, -1.0]) - np.array([[3.0, 1.0], [1.0, 2.0]]) @ q, 2)
    assert _newton_static(linear, linear, np.arange(2), 1e-12, linear.forward) == 3
    assert linear.qpos == pytest.approx(np.linalg.solve([[3.0, 1.0], [1.0, 2.0]], [2.0, -1.0]), abs=1e-12)
    assert linear.evaluations == 3 + 2 + 1  # three residuals, one Jacobian (two columns), the final forward


def test_a_singular_static_jacobian_is_a_named_engine_error():
    from multibody.mujoco.static import _newton_static

    free = _Algebraic(lambda q: np.array([1.0 - q[0], 0.0]), 2)  # the second coordinate moves nothing
    with pytest.raises(EngineError, match="the static Newton's Jacobian is singular"):
        _newton_static(free, free, np.arange(2), 1e-12, free.forward)


def test_the_health_check_names_a_non_finite_state_and_a_warning():
    """Every sample's check (stepping._check_health): a NaN coordinate, then any MuJoCo warning, is an EngineError."""
    from multibody.mujoco.stepping import _check_health

    m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><body><joint type="slide"/><geom size="0.1"/></body>'
                                       '</worldbody></mujoco>')
    d = mujoco.MjData(m)
    _check_health(m, d)
    d.qpos[0] = np.nan
    with pytest.raises(EngineError, match="the state became non-finite"):
        _check_health(m, d)
    d.qpos[0] = 0.0
    d.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 1
    with pytest.raises(EngineError, match="MuJoCo warning mjWARN_BADQACC"):
        _check_health(m, d)
