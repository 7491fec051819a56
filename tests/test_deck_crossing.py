"""The deck's crossings: modal_deck's (analytic/deck_crossing.py), the truck or a moving force over the deck of
slabs at speed, checked against the girder's modal crossing (an independent assembly of the same stepping) and the
drop; the engines' decks (multibody/mujoco/deck.py, multibody/exudyn/deck_crossing.py) against modal_deck."""

import dataclasses

import pytest

from compare.deck3d.runs import deck_as_beam
from compare.registry import model_entry
from models.scenario import Crossing, Drop, MovingForce, Obstacle

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

SLOW_SPEED_M_S = 0.02
SLOW_LIMIT = 3e-3  # the creep (0.02 m/s over the 1 s to the peak), as on the girder (tests/test_crossing.py)
QUICK_DECK = dict(harmonic_count=6)  # 36 modes: the slow crossing's peaks move 0.1 % from 12 harmonics
AFTER_S = 0.6      # simulated after the edge (the drop's peaks come by 0.39 s)


def test_a_moving_force_on_a_rigid_deck_is_the_beams_crossing(decks):
    """Rigid joints, no damping, 100 kN on the centre line at 20 m/s: the slabs' summed mid-span moment is the
    girder crossing's on the deck as one beam within 1e-4 (measured 1.4e-5: 4001 static harmonics against the
    closed form) and every slab's deflection the beam's within 1e-5 (both: the modes of one beam)."""
    params = decks["case 3"].with_values({"bridge.damping_ratio": 0.0}, "the test")
    rigid = params.with_deck(dataclasses.replace(params.deck, joint="rigid"), "the test")
    crossing = Crossing(20.0, 0.0, 1.3, load=MovingForce(1e5))
    deck, girder = model_entry("modal_deck"), model_entry("modal")
    beam_settings = girder.settings()
    slabs = deck.run(rigid, crossing, deck.settings(output_step_s=1e-3, crossing_step_s=beam_settings.step_s)).slabs
    beam = girder.run(deck_as_beam(rigid), crossing, beam_settings)  # the same Newmark step in both
    assert slabs.moment_Nm.sum(axis=1).max() == pytest.approx(beam.midspan_moment_Nm.max(), rel=1e-4)
    assert max(slabs.peak_deflections_m) == pytest.approx(beam.peak_midspan_deflection_m, rel=1e-5)
    assert min(slabs.peak_deflections_m) == pytest.approx(beam.peak_midspan_deflection_m, rel=1e-5)


@pytest.mark.parametrize("vehicle_roll", ["rigid", "free"])
def test_a_slow_crossing_of_a_drop_edge_is_the_deck_drop(decks, vehicle_roll):
    """The rear axle 2 mm before a vertical drop edge at c, creeping at 0.02 m/s: every slab's peak moment and
    deflection within 0.3 % of modal_deck's drop (measured: 0.06 % and 0.02 % at most, rigid in roll); standing on
    the block, the deck's deflections and the front tires' force are the drop's static state on the obstacle (the
    drop's first sample is the instant after the release: the moment under the rear wheels already gone)."""
    from test_deck import with_roll_inertia

    params = with_roll_inertia(decks["case 3"])
    h = 0.2
    block = Obstacle(h, params.rear_axle_x_m - 2.0, 1.0, 1.0)
    crossing = Crossing(SLOW_SPEED_M_S, params.rear_axle_x_m - 0.002, AFTER_S + 0.002 / SLOW_SPEED_M_S, block)
    entry = model_entry("modal_deck")
    settings = entry.settings(vehicle_roll=vehicle_roll, duration_s=AFTER_S, **QUICK_DECK)
    crossing_run, drop_run = entry.run(params, crossing, settings), entry.run(params, Drop(h), settings)
    crossed, dropped = crossing_run.slabs, drop_run.slabs
    assert crossed.peak_moments_Nm == pytest.approx(dropped.peak_moments_Nm, rel=SLOW_LIMIT)
    assert crossed.peak_deflections_m == pytest.approx(dropped.peak_deflections_m, rel=SLOW_LIMIT)
    assert crossed.deflection_m[0] == pytest.approx(dropped.deflection_m[0], rel=1e-3)  # 2 mm apart: 2.4e-4
    assert crossing_run.front_tire_force_N[0] == pytest.approx(drop_run.front_tire_force_N[0], rel=1e-6)


def test_the_deck_crossing_refuses_what_it_does_not_carry(decks):
    from models.scenario import SprungMass

    entry = model_entry("modal_deck")
    crossing = Crossing(5.0, 0.5, 1.0, load=SprungMass(1e4, 4e6, 2e4))
    with pytest.raises(ValueError, match="the deck carries the vehicle or a MovingForce"):
        entry.run(decks["case 3"], crossing, entry.settings())
    with pytest.raises(ValueError, match="output_step_s = 0.0006 s: expected a multiple of crossing_step_s"):
        entry.run(decks["case 3"], Crossing(5.0, 0.5, 1.0), entry.settings(output_step_s=6e-4))


def test_the_crossing_study_crosses_the_deck_where_the_file_has_one(girder):
    """--study crossing on a parameter set with a [deck]: modal_deck crosses beside the girder models and is judged
    against its own drop (the governing slab's), and it is kept out of the girder models' disagreement flag (it
    differs from them by phi, the assumption the deck study tests)."""
    from compare.crossing.study import CrossingInputs, run_crossing_study
    from conftest import own_deck

    params = own_deck(girder).with_values({"test.obstacle_up_ramp_m": 0.6, "test.obstacle_top_m": 0.3,
                                           "test.obstacle_down_ramp_m": 0.0, "test.crossing_speeds_m_s": (2.78,),
                                           "test.bump_heights_m": (0.1,)}, "the test")
    inputs = CrossingInputs(params, ("modal", "modal_deck"), quick=True).check()
    results, histories = run_crossing_study(inputs, lambda text: None)
    row = results["cases"][0]
    assert set(row["models"]) == {"modal", "modal_deck"}
    deck = histories[(0.1, 2.78, "modal_deck")]
    assert row["models"]["modal_deck"]["peak_moment_Nm"] == max(deck.slabs.peak_moments_Nm)
    assert "modal_deck" in results["drops"]["0.1"]
    assert any(line.startswith("h = 0.1 m, modal_deck") for line in results["verdict"]["lines"])
    assert not any("modal_deck" in flag["model"] for flag in results["flags"] if flag["kind"] == "models disagree")


@pytest.fixture(scope="module")
def block_crossing(girder):
    """The truck at 20 km/h over a 0.1 m block (0.6 m up, 0.3 m top, a vertical edge) on the 7-slab deck, until
    0.5 s after the rear drops off the edge; (the parameters, the crossing, modal_deck's quick run)."""
    from compare.crossing.study import obstacle_for
    from conftest import own_deck

    params = own_deck(girder).with_values({"test.obstacle_up_ramp_m": 0.6, "test.obstacle_top_m": 0.3,
                                           "test.obstacle_down_ramp_m": 0.0}, "the test")
    speed, block = 20 / 3.6, obstacle_for(params, 0.1)
    start = block.start_x_m - params.vehicle.axle_spacing_m - 0.3
    crossing = Crossing(speed, start, (block.edge_x_m - start) / speed + 0.5, block)
    return params, crossing, model_entry("modal_deck").run(params, crossing, model_entry("modal_deck").settings(quick=True))


@pytest.mark.parametrize("engine", ["mujoco_deck", "exudyn_deck"])
def test_the_engines_cross_the_deck_as_modal_deck(block_crossing, engine):
    """The block crossing (block_crossing) at the engines' quick settings (MuJoCo: 16 links, its moving tire points
    on the slabs' bodies; Exudyn: 20 elements per slab, its tires force elements over the slab's nodes) and
    modal_deck's: every slab's peak moment within 2 % and deflection within 1 %, the front tires' lift-offs within
    5 ms (the girder crossing's own check, tests/test_crossing.py, at the same bounds), the front tires' force at
    the start within 2e-5 (the static states equal; the first sample is at speed, its dampers carrying d v w_x with
    each model's slope under the wheel: measured 8e-6 Exudyn, 5e-6 MuJoCo, against 1e-15 without that term).
    Measured (2026-12-23): MuJoCo moments +0.3..+1.6 %, deflections +0.04..+0.19 %, lift-offs within 0.1 ms; Exudyn
    -0.6..+1.8 % / -0.3..-0.2 %, within 0.9 ms (at fine settings, against modal_deck at 24 harmonics: both within
    0.24 %, measured earlier).
    At 30 km/h MuJoCo's two slabs farthest from the truck part by 3-5 % at these settings, both models'
    discretisation: modal_deck converges to 342.3 kN m (48 harmonics at 0.1 ms; 338 at its default, 333 quick),
    MuJoCo from above like 1 / n (351.6 / 348.7 / 347.0 / 345.9 kN m at 16 / 20 / 26 / 34 links: extrapolated
    342.3), the governing slab within 0.1 % at 34 links."""
    params, crossing, reference = block_crossing
    run = model_entry(engine).run(params, crossing, model_entry(engine).settings(quick=True))
    assert run.slabs.peak_moments_Nm == pytest.approx(reference.slabs.peak_moments_Nm, rel=2e-2)
    assert run.slabs.peak_deflections_m == pytest.approx(reference.slabs.peak_deflections_m, rel=1e-2)
    assert run.contact.front.liftoffs_s == pytest.approx(reference.contact.front.liftoffs_s, abs=5e-3)
    assert run.front_tire_force_N[0] == pytest.approx(reference.front_tire_force_N[0], rel=2e-5)


def test_the_crossing_study_takes_the_deck_models_that_cross(girder, section41):
    """--deck-model for --study crossing: modal_deck always where the file has a [deck], the engines' decks on
    request; a deck model without a [deck] refused by name, before any computation."""
    from compare.crossing.job import deck_crossing_models
    from compare.registry import DECK_MODELS
    from conftest import own_deck
    from models.errors import ParameterError

    deck = own_deck(girder)
    assert deck_crossing_models(deck, None) == ("modal_deck",)
    assert deck_crossing_models(deck, ["mujoco_deck"]) == ("modal_deck", "mujoco_deck")
    assert deck_crossing_models(section41, None) == ()
    assert deck_crossing_models(deck, ["mujoco_deck", "exudyn_deck"]) == DECK_MODELS
    with pytest.raises(ParameterError, match=r"--deck-model mujoco_deck: .* has no \[deck\]"):
        deck_crossing_models(section41, ["mujoco_deck"])
