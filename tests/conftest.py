"""Shared fixtures: the paper's parameter sets."""

import contextlib
import dataclasses
import os
import sys

from threadpoolctl import threadpool_limits

# Test workers on two cores: BLAS pinned to one thread each, here and in the runs the tests start (two
# threads per process make the small SVDs of the identification pathologically slow: compare/sweep/command.py pins
# its workers for the same reason).
for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"
threadpool_limits(limits=1)

# The suite's processes (this one, the test workers, and the commands, pool and cluster workers the tests start)
# write and reuse compiled bytecode even where the environment says not to (PYTHONDONTWRITEBYTECODE, set on this
# machine): else each of them compiles the suite's modules again (0.1-0.2 s a process; the process-heavy test files run
# side by side with and without this: 1.1-1.4 s of CPU less). The bytecode goes to __pycache__ (ignored by git).
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
sys.dont_write_bytecode = False

import numpy as np
import pytest

from models import builtin_parameter_file, load_parameters


@pytest.fixture(scope="session")
def section41():
    return load_parameters(builtin_parameter_file("tan2017_section41"))


@pytest.fixture(scope="session")
def section5():
    return load_parameters(builtin_parameter_file("tan2017_section5"))


def vbi2d_girder(params):
    """VBI-2D's verification girder (its published sprung-mass examples): 25 m, undamped, E = 3.5e10 Pa,
    I = 1.3901 m^4, 18358 kg/m, phi = 1; the rear axle at mid-span. The rest of params (the vehicle) kept."""
    return params.with_values({
        "bridge.span_m": 25.0, "bridge.youngs_modulus_Pa": 3.5e10, "bridge.second_moment_of_area_m4": 1.3901,
        "bridge.density_kg_m3": 2500.0, "bridge.cross_section_area_m2": 18358.0 / 2500.0, "bridge.damping_ratio": 0.0,
        "bridge.distribution_coefficient": 1.0, "test.rear_axle_position_m": 12.5}, "VBI-2D's verification girder")


def replaced(params, section, **values):
    """The parameter set with some values of one section changed (ParameterSet.with_values: checked)."""
    return params.with_values({f"{section}.{name}": value for name, value in values.items()}, "the test")


def assert_phi_is_a_beam_of_m_over_phi(simulate, params, settings):
    """phi = 0.5 equals phi = 1 on a beam of 2m and 2EI: same deflection, half the girder moment."""
    b = params.bridge
    shared = simulate(replaced(params, "bridge", distribution_coefficient=0.5), 0.2, settings)
    doubled = replaced(params, "bridge", density_kg_m3=2 * b.density_kg_m3, youngs_modulus_Pa=2 * b.youngs_modulus_Pa)
    full = simulate(doubled, 0.2, settings)
    assert shared.midspan_deflection_m == pytest.approx(full.midspan_deflection_m, rel=1e-6, abs=1e-9)
    assert shared.midspan_moment_Nm == pytest.approx(0.5 * full.midspan_moment_Nm, rel=1e-6, abs=1e-3)


_ENGINE_RUNS = {}


def engine_drop(engine: str, params, height_m: float, **settings):
    """An engine's drop, run once per test session for the same inputs (tests share the slow runs)."""
    from compare.registry import model_runner, model_settings

    chosen = model_settings(engine, **settings)
    key = (params.name, tuple(params.values().items()), height_m, chosen)
    if key not in _ENGINE_RUNS:
        _ENGINE_RUNS[key] = model_runner(engine, **settings)(params, height_m)
    return _ENGINE_RUNS[key]


EVENT_TIME_S = 2e-3          # the issues' bound on contact event times between models
GRAZING = 1e-2               # an unmatched event is a grazing one if the other force stays within 1 % of W_i
GRAZING_WINDOW_S = 5e-3


def contact_changes(response, tire):
    """[(time, kind)] of a tire's landings and lift-offs."""
    events = getattr(response.contact, tire)
    return sorted([(t, "landing") for t in events.landings_s] + [(t, "lift-off") for t in events.liftoffs_s])


def is_grazing(response, tire, time_s):
    """The tire's force comes within GRAZING of zero around time_s (a near-contact, not a clear event)."""
    force = getattr(response, f"{tire}_tire_force_N")
    near = np.abs(response.time_s - time_s) <= GRAZING_WINDOW_S
    return np.min(force[near]) < GRAZING * getattr(response.contact, tire).static_load_N


def assert_same_events(first, second, tire, time_shift_s=0.0):
    """Every landing and lift-off of one model has its twin in the other within EVENT_TIME_S,
    unless it is a grazing contact that the other model passes within GRAZING of zero force.

    time_shift_s: second's time origin minus first's (0 when both start at the obstacle's removal).
    """
    pairs = ((first, second, time_shift_s), (second, first, -time_shift_s))
    for this, other, shift in pairs:
        twins = [(t + shift, k) for t, k in contact_changes(other, tire)]
        for time_s, kind in contact_changes(this, tire):
            matched = any(k == kind and abs(t - time_s) <= EVENT_TIME_S for t, k in twins)
            assert matched or is_grazing(other, tire, time_s - shift), (this.model, tire, kind, time_s, twins)


@dataclasses.dataclass
class Finished:
    """A command's outcome, as subprocess.run gives it."""
    returncode: int
    stdout: str
    stderr: str


def run_in_process(main, *argv, umask: int | None = None) -> Finished:
    """A command's main(argv) in this test process (no interpreter and library start-up per run): its exit
    code (a SystemExit's too) and what it printed. The command's own process (signals, exit codes at start)
    is tested by the subprocess tests."""
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    previous = os.umask(umask) if umask is not None else None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(argv)) or 0  # a main returning None exits 0, as sys.exit(None)
            except SystemExit as ended:
                code = ended.code
    finally:
        if previous is not None:
            os.umask(previous)
    return Finished(code, out.getvalue(), err.getvalue())


def signal_after(function):
    """function, then a SIGTERM to this process, whose handler runs as the wrapper returns: inside the caller's step
    (the window between a file's or folder's making or renaming and its record). Also a method's replacement
    (monkeypatch.setattr(Path, "write_text", signal_after(Path.write_text)))."""
    import signal

    def signalled(*args, **kwargs):
        result = function(*args, **kwargs)
        os.kill(os.getpid(), signal.SIGTERM)
        return result

    return signalled


@contextlib.contextmanager
def layout_checked():
    """Every report page written inside is checked for its layout (compare/report/layout.py: overlapping axes,
    text off the page or in the footer, a legend over its axes); a bad page fails the run. Each study's report
    test writes inside one (the validation report on the shipped and the user's case, the slab bridge, the test
    plan, the crossing, the sweep)."""
    before = os.environ.get("BUMP_AUDIT_CHECK_LAYOUT")
    os.environ["BUMP_AUDIT_CHECK_LAYOUT"] = "1"
    try:
        yield
    finally:
        if before is None:
            del os.environ["BUMP_AUDIT_CHECK_LAYOUT"]
        else:
            os.environ["BUMP_AUDIT_CHECK_LAYOUT"] = before


@pytest.fixture
def checked_layout():
    with layout_checked():
        yield


SECTION5_SLABS = __import__("models.files", fromlist=["SHIPPED_DIR"]).SHIPPED_DIR / "tan2017_section5_slabs.toml"


@pytest.fixture(scope="session")
def bridge_of_slabs():
    """The Section 5 slab bridge (its slab file)."""
    from models.slab_file import load_slab_bridge

    return load_slab_bridge(SECTION5_SLABS)


@pytest.fixture(scope="session")
def girder(bridge_of_slabs):
    """The Section 5 girder: one slab of that bridge."""
    from models.files import SHIPPED_DIR

    return load_parameters(SHIPPED_DIR / bridge_of_slabs.parameter_file)


@pytest.fixture(scope="session")
def decks(bridge_of_slabs, girder):
    """{case name: the girder's parameter set with the case's deck}."""
    return {case.name: girder.with_deck(bridge_of_slabs.deck(girder, case), "the slab file")
            for case in bridge_of_slabs.cases}


def own_deck(girder, slabs=7, edge_m=0.5, joint="hinged"):
    """A deck of our own: 7 slabs of the Section 5 section, the outer wheel line 0.5 m from the edge."""
    from models.deck import Deck
    from models.slab_file import load_slab_bridge

    bridge = load_slab_bridge(SECTION5_SLABS)
    d = bridge.deck(girder, bridge.cases[0], joint)
    take = lambda values: (values[0],) * slabs  # noqa: E731
    deck = Deck(take(d.slab_widths_m), take(d.slab_bending_stiffnesses_Nm2), take(d.slab_torsional_stiffnesses_Nm2),
                take(d.slab_masses_kg_m), take(d.slab_polar_inertias_kg_m), joint, edge_m + d.track_width_m / 2.0,
                d.track_width_m)
    return girder.with_deck(deck, "the test's own deck")


def report_block_crossing(section41, height_m: float, speed_km_h: float):
    """(parameters, crossing) of the crossing study's block (0.6 m ramp, 0.3 m top, a vertical edge at c) on the
    Section 4.1 girder, until 1 s after the rear axle's edge instead of the study's 2 s after it leaves the block:
    the peaks come before the rear's edge (the rear axle on the ramp: 1.15 / 1.95 / 1.09 s at 0.1 m and 0.2 m at
    10 km/h, 0.25 m at 20 km/h; the same peaks and first lift-offs as the whole crossing in the modal model)."""
    import dataclasses

    from compare.crossing.study import axle_events, crossing_case

    params = section41.with_values({"test.obstacle_up_ramp_m": 0.6, "test.obstacle_top_m": 0.3,
                                    "test.obstacle_down_ramp_m": 0.0})
    crossing = crossing_case(params, height_m, speed_km_h / 3.6)
    return params, dataclasses.replace(crossing, duration_s=axle_events(params, crossing)["rear"]["edge_s"] + 1.0)
