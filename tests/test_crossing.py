"""A truck crossing the block at speed: the verification ladder of every crossing model, and the study.

1. A constant force crossing the undamped girder against Fryba's closed form.
2. A sprung mass on a smooth girder: the engines against the independent modal model.
3. A very slow crossing of a vertical drop edge tends to the stationary drop.
4. The engines agree on a crossing of the report.
"""

import json
import math

import numpy as np
import pytest

from compare.registry import CROSSING_MODELS, model_entry
from compare.run import main as run_main
from models.errors import ParameterError
from models.scenario import Crossing, Drop, MovingForce, Obstacle, SprungMass

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

FORCE_N = 1e5
CLOSED_FORM_DAF = 2e-3    # the engines' discretisations (40 elements, 34 links, 10-20 modes) on the amplification
SLOW_SPEED_M_S = 0.02
SLOW_LIMIT = 3e-3         # the creep: 0.02 m/s over the 1 s to the peak
ENGINES_AGREE = 1e-2      # the issue's bound on the engines' peak deflection in the report's crossings


def closed_form_midspan_m(params, alpha: float, times_s, modes: int = 200) -> np.ndarray:
    """Fryba: w(l/2, t) = sum_n 2F / (m l w_n^2) [sin(n W t) - a_n sin(w_n t)] / (1 - a_n^2) sin(n pi / 2),
    W = pi v / l, a_n = n W / w_n, undamped, the force entering at x = 0 at t = 0 (valid until it leaves)."""
    b = params.bridge
    speed = alpha * 2 * b.natural_frequency_rad_s(1) / (2 * math.pi) * b.span_m
    big_omega = math.pi * speed / b.span_m
    total = np.zeros_like(times_s)
    for n in range(1, modes + 1):
        omega = b.natural_frequency_rad_s(n)
        a = n * big_omega / omega
        total += (2 * FORCE_N / (b.mass_per_length_kg_m * b.span_m * omega**2) / (1 - a * a)
                  * (np.sin(n * big_omega * times_s) - a * np.sin(omega * times_s)) * math.sin(n * math.pi / 2))
    return total


def _run(name, params, scenario):
    entry = model_entry(name)
    return entry.run(params, scenario, entry.settings())


@pytest.fixture(scope="module")
def undamped(section41):
    return section41.with_values({"bridge.damping_ratio": 0.0})


@pytest.mark.parametrize("name", CROSSING_MODELS)
@pytest.mark.parametrize("alpha", [0.1, 1 / 3])
def test_a_moving_force_gives_frybas_amplification_and_residual(undamped, name, alpha):
    """DAF = max w(l/2) / (F l^3 / 48 EI) while the force is on the span within 0.2 % of the closed form; after
    it leaves, the free vibration vanishes at alpha = 1/3 (below 1 % of the static deflection) and not at 0.1."""
    b = undamped.bridge
    speed = alpha * 2 * b.natural_frequency_rad_s(1) / (2 * math.pi) * b.span_m
    on_span_s = b.span_m / speed
    response = _run(name, undamped, Crossing(speed, 0.0, 1.3 * on_span_s, load=MovingForce(FORCE_N)))
    static = FORCE_N * b.span_m**3 / (48 * b.bending_stiffness_Nm2)
    while_on = response.time_s <= on_span_s
    expected = closed_form_midspan_m(undamped, alpha, response.time_s[while_on]).max() / static
    assert response.midspan_deflection_m[while_on].max() / static == pytest.approx(expected, rel=CLOSED_FORM_DAF)
    residual = np.abs(response.midspan_deflection_m[response.time_s > on_span_s * 1.02]).max() / static
    assert (residual < 0.01) if alpha > 0.3 else (residual > 0.1)


def test_a_sprung_mass_in_the_engines_matches_the_modal_model(section41):
    """One 10 t mass on a 4 MN/m spring (20 kN s/m) at 10 km/h over a smooth girder: the three models' peak
    mid-span deflections within 0.5 % (the modal model is written from the equations, not from an engine)."""
    crossing = Crossing(10 / 3.6, 0.5, 4.0, load=SprungMass(1e4, 4e6, 2e4))
    peaks = {name: _run(name, section41, crossing).peak_midspan_deflection_m for name in CROSSING_MODELS}
    for name in ("exudyn", "mujoco"):
        assert peaks[name] == pytest.approx(peaks["modal"], rel=5e-3), peaks


@pytest.fixture(scope="module")
def slow_edge(section41):
    """The rear axle 2 mm before a vertical drop edge at c, creeping at 0.02 m/s: the paper's drop."""
    h = 0.2
    obstacle = Obstacle(h, section41.rear_axle_x_m - 2.0, 1.0, 1.0)
    start = section41.rear_axle_x_m - 0.002
    return h, Crossing(SLOW_SPEED_M_S, start, 2.0 + 0.002 / SLOW_SPEED_M_S, obstacle)


@pytest.mark.parametrize("name", CROSSING_MODELS)
def test_a_slow_crossing_of_a_drop_edge_is_the_stationary_drop(section41, slow_edge, name):
    h, crossing = slow_edge
    drop_model = "analytic[mechanics]" if name == "modal" else name
    crossed = _run(name, section41, crossing).peak_midspan_deflection_m
    dropped = _run(drop_model, section41, Drop(h)).peak_midspan_deflection_m
    assert crossed == pytest.approx(dropped, rel=SLOW_LIMIT)


@pytest.mark.parametrize("height_m, speed_km_h", [(0.2, 10), (0.25, 20)])
def test_the_engines_agree_on_a_crossing_of_the_report(section41, height_m, speed_km_h):
    """The report's block (ramp 0.6 m, top 0.3 m, vertical edge at c) at 10 km/h, and the fastest drop off its
    edge that the foot's step rule was measured on (0.25 m at 20 km/h): peak deflections within 1 %, the
    front wheel's lift-offs within 5 ms (conftest.report_block_crossing: 3.2 and 2.1 s of the study's 4.6 and
    3.3 s)."""
    from conftest import report_block_crossing

    params, crossing = report_block_crossing(section41, height_m, speed_km_h)
    responses = {name: _run(name, params, crossing) for name in CROSSING_MODELS}
    reference = responses["exudyn"]
    for name in ("mujoco", "modal"):
        assert responses[name].peak_midspan_deflection_m == pytest.approx(reference.peak_midspan_deflection_m,
                                                                        rel=ENGINES_AGREE)
        first = reference.contact.front.liftoffs_s[0]
        assert responses[name].contact.front.liftoffs_s[0] == pytest.approx(first, abs=5e-3)


def test_a_crossing_step_beyond_the_travel_rule_is_refused(section41):
    """30 km/h over a block: the wheel may travel 0.7 mm a step, so 0.1 ms (0.83 mm) is refused before any
    computation, with the largest step allowed; on a smooth deck (no profile to resolve) the drop's 0.25 ms."""
    from multibody.mujoco import MujocoSettings
    from multibody.mujoco.crossing import CROSSING_MAX_STEP_S, crossing_largest_step_s, simulate_crossing

    block = Crossing(8.333, 0.5, 1.0, Obstacle(0.1, 8.0, 0.6, 0.3))
    with pytest.raises(ValueError, match=r"step_s = 0\.0001 s: expected at most 8\.4e-05 s for a crossing at 8\.333"):
        simulate_crossing(section41, block, MujocoSettings(step_s=1e-4))
    assert crossing_largest_step_s(Crossing(8.333, 0.5, 1.0)) == CROSSING_MAX_STEP_S


@pytest.mark.parametrize("make, message", [
    (lambda: Obstacle(0.2, 5.0, 0.0), "obstacle.up_ramp_m"),
    (lambda: Obstacle(-0.1, 5.0, 1.0), "obstacle.height_m"),
    (lambda: Crossing(0.0, 0.0, 1.0), "crossing.speed_m_s"),
    (lambda: Crossing(1.0, float("nan"), 1.0), "crossing.rear_axle_start_m"),
])
def test_bad_crossings_are_named(make, message):
    with pytest.raises(ParameterError, match=message):
        make()


def test_a_start_on_a_ramp_is_refused(section41):
    crossing = Crossing(1.0, 5.5, 1.0, Obstacle(0.2, 5.0, 1.0))
    with pytest.raises(ParameterError, match="rear axle starts on a ramp"):
        crossing.check_start(section41)
    with pytest.raises(ValueError, match="Crossing: expected one of Drop"):
        model_entry("analytic[mechanics]").run(section41, crossing, model_entry("analytic[mechanics]").settings())


def test_the_study_needs_the_blocks_shape_and_says_so(tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:
        run_main(["--study", "crossing", "--out", str(tmp_path)])
    assert stop.value.code == 2
    assert "test.obstacle_up_ramp_m" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_the_crossing_study_writes_its_verdict(tmp_path, checked_layout):
    shape = ["--set", "test.obstacle_up_ramp_m=0.6", "--set", "test.obstacle_top_m=0.3", "--set",
             "test.obstacle_down_ramp_m=0", "--set", "test.crossing_speeds_m_s=2.78", "--set", "test.bump_heights_m=0.1"]
    assert run_main(["--study", "crossing", "--quick", "--out", str(tmp_path), *shape]) == 0
    folder = tmp_path / "bump_audit_crossing"
    data = json.loads((folder / "bump_audit_crossing.json").read_text())
    row = data["crossing"]["cases"][0]
    assert set(row["models"]) == set(CROSSING_MODELS)
    drop = data["crossing"]["drops"]["0.1"]["exudyn"]["peak_moment_Nm"]
    ratio = row["models"]["exudyn"]["peak_moment_Nm"] / drop
    line = next(line for line in data["verdict"]["lines"] if line.startswith("h = 0.1 m, exudyn"))
    assert ("NOT conservative" in line) == (ratio > 1.0)
    assert (folder / "bump_audit_crossing.pdf").read_bytes().startswith(b"%PDF")
    assert len(data["crossing"]["histories_csv"]) == len(CROSSING_MODELS)
