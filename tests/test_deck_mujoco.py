"""MuJoCo's 3D deck against modal_deck (issue: Section 5 in three dimensions); Exudyn's: tests/test_deck_engines.py.
The suite runs four of the Section 5 drops and the own deck; pytest -m long every case at both heights."""

import dataclasses

import numpy as np
import pytest

from analytic.deck import DeckModel
from analytic.deck_modes import deck_modes
from conftest import own_deck
from test_deck_engines import _engine_against_modal

COARSE_MUJOCO = dict(duration_s=0.45)  # its default 20 links at 0.2 ms (about 10 s per 2 s drop); the peaks by 0.39 s


@pytest.mark.parametrize("case, height_m", [("case 3", 0.3), pytest.param("case 1", 0.3, marks=pytest.mark.long),
                                             pytest.param("case 2", 0.3, marks=pytest.mark.long),
                                             pytest.param("case 3", 0.1, marks=pytest.mark.long)])
def test_mujoco_deck_drop_is_modal_decks(decks, bridge_of_slabs, case, height_m):
    """MuJoCo's chains (20 links per slab: the chain's lumped twist and bending converge like 1 / n^2, -1.2 % on
    case 3's slab 3 statically at 20 links, -0.55 % at 34) within 1 % / 2 % of modal_deck (the suite runs case 3, the
    governing one of the largest error, at 0.3 m; pytest -m long the others; measured on all six at 0.45 s:
    moments -1.53 .. -0.51 %, deflections +0.41 .. +0.45 %)."""
    loaded = next(c.slab for c in bridge_of_slabs.cases if c.name == case) - 1
    engine, reference = _engine_against_modal("mujoco_deck", decks[case], height_m, COARSE_MUJOCO, loaded)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)


def test_mujoco_deck_on_a_deck_of_our_own(girder):
    """Seven slabs, the outer wheel line 0.5 m from the edge: within 1 % / 2 % of modal_deck."""
    engine, reference = _engine_against_modal("mujoco_deck", own_deck(girder), 0.2, COARSE_MUJOCO, 0)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)


def test_mujoco_deck_twist_is_the_hinged_slabs_at_low_torsional_stiffness(decks):
    """GJ x 1e-3: the hinged slabs' statics nearly by the lever rule (case 3's wheels on slabs 2 and 4: slab 3 takes
    over half); MuJoCo's chains with their end links' twist springs give modal_deck's shares within 0.01 (holding
    the end links rigidly gave 0.38 instead of 0.52: a twist span one link short)."""
    from compare.registry import model_runner

    deck = decks["case 3"].deck
    soft = dataclasses.replace(deck, slab_torsional_stiffnesses_Nm2=tuple(1e-3 * g
                                                                          for g in deck.slab_torsional_stiffnesses_Nm2))
    params = decks["case 3"].with_deck(soft, "the test")
    response = model_runner("mujoco_deck", duration_s=0.002)(params, 0.0)
    exact = DeckModel(params).static_slab_moments_Nm()
    assert response.slabs.moment_Nm[0] / exact.sum() == pytest.approx(exact / exact.sum(), abs=1e-2)


def test_mujoco_deck_frequencies_are_modal_decks(decks):
    """The deck's first ten frequencies: MuJoCo's chains (20 links per slab, each link's twist hinge at its
    middle so that deflection and twist meet at the stations) within 0.5 % of the harmonic-exact ones, hinged
    and rigid (measured: 0.21 % and 0.37 % at most; with the twist one-sided at the stations they were 1-2 %
    high); all joints rigid, the first is the single beam's of sum EI and sum m (0.015 %: the chain's own error)."""
    from multibody.mujoco.deck import deck_frequencies_Hz

    params = decks["case 3"]
    rigid = params.with_deck(dataclasses.replace(params.deck, joint="rigid"), "the test")
    for deck in (params, rigid):
        exact = deck_modes(deck.deck, deck.bridge.span_m, 6).omega_rad_s[:10] / (2.0 * np.pi)
        assert deck_frequencies_Hz(deck) == pytest.approx(exact, rel=5e-3)
    beam_Hz = params.deck.beam_frequency_rad_s(params.bridge.span_m) / (2.0 * np.pi)
    assert deck_frequencies_Hz(rigid, count=1)[0] == pytest.approx(beam_Hz, rel=1e-3)


def test_mujoco_deck_refuses_what_it_does_not_model(decks):
    from compare.registry import model_entry

    entry = model_entry("mujoco_deck")
    with pytest.raises(ValueError, match=r"needs a step <= .* s"):
        entry.check_inputs(decks["case 3"], entry.settings(link_count=60))
    with pytest.raises(ValueError, match="a two-sided front tire are not modelled on the deck"):
        entry.check_inputs(decks["case 3"], entry.settings(front_tire="two_sided"))


@pytest.mark.long
@pytest.mark.parametrize("case", ["case 1", "case 2", "case 3"])
@pytest.mark.parametrize("height_m", [0.1, 0.3])
def test_mujoco_deck_full_drop_is_modal_decks(decks, bridge_of_slabs, case, height_m):
    """The full version (pytest -m long): every case at both heights, 2 s."""
    loaded = next(c.slab for c in bridge_of_slabs.cases if c.name == case) - 1
    engine, reference = _engine_against_modal("mujoco_deck", decks[case], height_m, {"duration_s": 2.0}, loaded)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)


@pytest.mark.long
@pytest.mark.parametrize("case", ["case 1", "case 3"])
def test_mujoco_deck_rigid_drop_is_modal_decks(decks, case):
    """Rigid joints (the twists equal too): every slab's peaks within 1 % / 2 % of modal_deck (measured at 0.2 m,
    0.45 s: deflections +0.44..0.46 %, moments -0.64..+0.97 %)."""
    from compare.registry import model_runner

    params = decks[case].with_deck(dataclasses.replace(decks[case].deck, joint="rigid"), "the test")
    engine = model_runner("mujoco_deck", **COARSE_MUJOCO)(params, 0.2)
    reference = model_runner("modal_deck", **COARSE_MUJOCO)(params, 0.2)
    assert engine.slabs.peak_deflections_m == pytest.approx(reference.slabs.peak_deflections_m, rel=1e-2)
    assert engine.slabs.peak_moments_Nm == pytest.approx(reference.slabs.peak_moments_Nm, rel=2e-2)
