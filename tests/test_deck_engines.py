"""The engines' 3D decks against modal_deck (issue: Section 5 in three dimensions); modal_deck's own tests:
tests/test_deck.py. The suite runs coarse versions; pytest -m long the full ones."""

import dataclasses

import numpy as np
import pytest

from analytic.deck import DeckModel
from analytic.deck_modes import deck_modes, static_slab_response
from conftest import own_deck
from models.slab_bridge import influence_matrix


def test_exudyn_deck_frequencies_are_modal_decks(decks):
    """The deck's first ten frequencies: Exudyn's 40 beam elements per slab within 0.5 % of the harmonic-exact
    ones (the linear element's mesh error, +0.5 % at most on the third harmonic, less the shear and rotary
    inertia's few tenths); all joints rigid: the first is the single beam's."""
    from multibody.exudyn.deck import ExudynDeckSettings, deck_frequencies_Hz

    params = decks["case 3"]
    exact = deck_modes(params.deck, params.bridge.span_m, 6).omega_rad_s[:10] / (2.0 * np.pi)
    assert deck_frequencies_Hz(params, ExudynDeckSettings(element_count=40)) == pytest.approx(exact, rel=5e-3)
    rigid = params.with_deck(dataclasses.replace(params.deck, joint="rigid"), "the test")
    first = deck_frequencies_Hz(rigid, ExudynDeckSettings(element_count=40), count=1)[0]
    assert first == pytest.approx(params.deck.beam_frequency_rad_s(params.bridge.span_m) / (2.0 * np.pi), rel=2e-3)


# the CI's version (-m long: the full one): 20 elements instead of 40, 0.45 s (the peaks come by 0.39 s)
COARSE_EXUDYN = dict(element_count=20, duration_s=0.45)


def _engine_against_modal(model, params, height_m, settings, loaded):
    from compare.registry import model_runner

    engine = model_runner(model, **settings)(params, height_m)
    reference = model_runner("modal_deck", duration_s=settings["duration_s"])(params, height_m)
    # the governing slab's peak (Eq. 18 on the deck) too: where two slabs come within the models' difference the
    # governing one may differ, its moment may not
    return ([engine.slabs.peak_deflections_m[loaded], engine.slabs.peak_moments_Nm[loaded], engine.peak_midspan_moment_Nm],
            [reference.slabs.peak_deflections_m[loaded], reference.slabs.peak_moments_Nm[loaded],
             reference.peak_midspan_moment_Nm])


@pytest.mark.parametrize("case, height_m", [("case 3", 0.1), ("case 3", 0.3),
                                             *(pytest.param(case, height, marks=pytest.mark.long)
                                               for height in (0.1, 0.3) for case in ("case 1", "case 2"))])
def test_exudyn_deck_drop_is_modal_decks(decks, bridge_of_slabs, case, height_m):
    """The loaded slab's peak deflection within 1 % and peak moment within 2 % of modal_deck (coarse: 20
    elements, a step of at most 1 ms, 0.45 s: the peaks come by 0.39 s after the release; the mesh error of 20
    linear elements is about -1 % on the moment, a quarter of that at 40). The suite runs case 3, the largest
    errors of the six in both quantities, at both heights; pytest -m long cases 1 and 2 (as MuJoCo's,
    tests/test_deck_mujoco.py). Measured (moment, deflection): case 1 -1.07 / -0.27 % at 0.1 m, -0.85 / -0.20 %
    at 0.3 m; case 2 -1.36 / -0.17 %, -1.35 / -0.20 %; case 3 -1.59 / -0.45 %, -1.63 / -0.21 %."""
    loaded = next(c.slab for c in bridge_of_slabs.cases if c.name == case) - 1
    engine, reference = _engine_against_modal("exudyn_deck", decks[case], height_m, COARSE_EXUDYN, loaded)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)


def test_exudyn_deck_on_a_deck_of_our_own(girder):
    """Seven slabs, the outer wheel line 0.5 m from the edge: the edge slab governs in both, within 1 % / 2 %."""
    params = own_deck(girder)
    engine, reference = _engine_against_modal("exudyn_deck", params, 0.2, COARSE_EXUDYN, 0)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)


ENGINE_DECKS = ("exudyn_deck", "mujoco_deck")
COARSE = {"exudyn_deck": COARSE_EXUDYN, "mujoco_deck": dict(duration_s=0.45)}  # MuJoCo: its default 20 links


@pytest.mark.parametrize("model", ENGINE_DECKS)
def test_the_engines_free_roll_is_modal_decks(decks, model):
    """vehicle_roll = "free" (MuJoCo: the roll hinge; Exudyn: a roll coordinate in the tire elements; both moved by
    the tires' forces times their offsets): case 1 at 0.2 m over 0.45 s, the four wheels' largest forces within
    1 % of modal_deck's, the loaded slab's moment within 2 %, and each wheel's roll shift (free against rigid,
    relative) within ROLL_SHIFT of modal_deck's. Measured: the wheels within 0.11 %, the moment -0.4 % (MuJoCo) /
    -0.7 % (Exudyn); the shifts +0.93 / -0.92 % (front left / right), +0.24 / -0.24 % (rear) in all three, the
    engines within 5e-5 of modal_deck's. The rear's are their landing peaks; the front wheels' forces are still
    rising at 0.45 s (the body's pitch), so theirs are the window's end: over 2 s modal_deck's front peaks come
    later and the roll shifts them the other way (-0.80 / +0.81 %). (modal_deck's front shift was +0.61 % while its
    reference state shared each axle's load half and half between the wheel lines: for a rigid axle the deck's
    flexibility shares it, as the engines' static solves do; DeckModel._standing_wheel_loads_N.)"""
    from compare.registry import model_runner
    from test_deck import with_roll_inertia

    params = with_roll_inertia(decks["case 1"])
    slabs = {}
    for name, settings in ((model, COARSE[model]), ("modal_deck", {"duration_s": 0.45})):
        for roll in ("rigid", "free"):
            slabs[name, roll] = model_runner(name, vehicle_roll=roll, **settings)(params, 0.2).slabs
    engine, reference = slabs[model, "free"], slabs["modal_deck", "free"]
    assert engine.peak_wheel_forces_N == pytest.approx(reference.peak_wheel_forces_N, rel=1e-2)
    assert engine.peak_moments_Nm[0] == pytest.approx(reference.peak_moments_Nm[0], rel=2e-2)
    shifts = {name: np.divide(slabs[name, "free"].peak_wheel_forces_N, slabs[name, "rigid"].peak_wheel_forces_N) - 1.0
              for name in (model, "modal_deck")}
    assert np.all(np.abs(shifts["modal_deck"]) > 2e-3)  # the roll acts: every wheel moves by 0.2 % or more
    assert shifts[model] == pytest.approx(shifts["modal_deck"], rel=0, abs=ROLL_SHIFT)


ROLL_SHIFT = 2e-4  # a wheel's roll shift against modal_deck's: 2 % of the front's 0.93 %, the engines' are within 5e-5


def _line_load_moments(model, params, slab):
    from multibody.exudyn.deck import line_load_slab_moments_Nm as exudyn
    from multibody.mujoco.deck import line_load_slab_moments_Nm as mujoco

    return {"exudyn_deck": exudyn, "mujoco_deck": mujoco}[model](params, slab)


@pytest.mark.parametrize("model", ENGINE_DECKS)
def test_a_half_sine_line_load_gives_the_hinged_slab_ordinates(bridge_of_slabs, girder, decks, model):
    """p sin(pi x / l) on one slab's centre line (lumped on the nodes or stations) excites the first harmonic only:
    the slabs' mid-span moments share out as the hinged-slab influence ordinates eta[j] of models/slab_bridge.py,
    within 1 % (measured: 0.07 % at most, Exudyn's 40 elements 0.01 %, MuJoCo's 20 links 0.03 %); an edge slab and
    the middle one (the deck is symmetric; slab 2 measured alike)."""
    eta = influence_matrix(bridge_of_slabs.slab_count, bridge_of_slabs.gamma(girder))
    for slab in (0, 2):
        moments = _line_load_moments(model, decks["case 3"], slab)
        assert moments / moments.sum() == pytest.approx(eta[slab], rel=1e-2)


@pytest.mark.parametrize("model", ENGINE_DECKS)
def test_the_standing_truck_shares_out_as_its_point_loads_not_as_the_ordinates(bridge_of_slabs, girder, decks, model):
    """The truck standing on the deck (h = 0, the first sample): the loaded slab's share of the slabs' moments is
    modal_deck's point-load series within 3 % (measured: Exudyn -0.55 % at most at 40 elements, MuJoCo -1.24 %
    at 20 links; both converge with the mesh: MuJoCo -0.55 % at 34 links, Exudyn's worst slab 2.2 / 1.0 / 0.6 % at
    20 / 40 / 80 elements), and it is more than 3 % above the hinged-slab method's wheel_lines phi in every case
    (measured: modal_deck 6.5-7.2 %, Exudyn 6.2-6.6 %, MuJoCo 5.8-5.9 %): the method spreads a half-sine load, and
    a point wheel's higher harmonics (the twist's stiffness grows as k^2, the bending's as k^4) stay on the loaded
    slab. The three models share the point wheel and the slabs' beam theory, not the half-sine: the gap is the
    half-sine's (the test above: given a half-sine, they give the ordinates)."""
    from compare.registry import model_runner

    phi = bridge_of_slabs.coefficients(girder, "wheel_lines")
    for case in bridge_of_slabs.cases:
        params, loaded = decks[case.name], case.slab - 1
        exact = DeckModel(params).static_slab_moments_Nm()
        moments = model_runner(model, duration_s=0.002)(params, 0.0).slabs.moment_Nm[0]
        share = moments[loaded] / moments.sum()
        assert share == pytest.approx(exact[loaded] / exact.sum(), rel=3e-2)
        assert share > 1.03 * phi[case.name]


def test_exudyn_deck_static_state_is_the_series(decks):
    """h = 0: the first sample is the vehicle standing on the deck: every slab's deflection within 0.3 % of
    modal_deck's exact series (20 linear elements: -0.2 %, -0.05 % at 40) and its moment within 2.5 % (the
    moment from element curvatures converges like 1 / n on the slabs the hinges load at every node: 2.2 / 1.0 /
    0.6 % at 20 / 40 / 80 on the worst), the slabs' total moment within 0.5 %; the axle loads carried whole."""
    from compare.registry import model_runner

    params = decks["case 1"]
    model = DeckModel(params)
    response = model_runner("exudyn_deck", **COARSE_EXUDYN | {"duration_s": 0.05})(params, 0.0)
    exact = model.static_slab_moments_Nm()
    deflection, _ = static_slab_response(params.deck, params.bridge.span_m, model.midspan_m, model.wheel_points)
    assert response.slabs.deflection_m[0] == pytest.approx(deflection @ model.static_wheel_loads_N(), rel=3e-3)
    assert response.slabs.moment_Nm[0] == pytest.approx(exact, rel=2.5e-2)
    assert response.slabs.moment_Nm[0].sum() == pytest.approx(exact.sum(), rel=5e-3)
    front, rear = params.static_axle_loads_N()
    assert response.front_tire_force_N[0] == pytest.approx(front, rel=1e-6)
    assert response.rear_tire_force_N[0] == pytest.approx(rear, rel=1e-6)


@pytest.mark.long
@pytest.mark.parametrize("case", ["case 1", "case 3"])
def test_exudyn_deck_full_drop_is_modal_decks(decks, bridge_of_slabs, case):
    """The full version (pytest -m long; about a minute each): the default 40 elements and 2 s, within 1 % / 2 %."""
    loaded = next(c.slab for c in bridge_of_slabs.cases if c.name == case) - 1
    engine, reference = _engine_against_modal("exudyn_deck", decks[case], 0.2, {"duration_s": 2.0}, loaded)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)
