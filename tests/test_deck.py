"""The 3D deck of slabs (issue: Section 5 in three dimensions): modal_deck and the engines' decks.

modal_deck is checked against the hinged-slab method (an independent formulation: hinge-force compatibility
per harmonic, models/slab_bridge.py) and the single beam; the engines against modal_deck.
"""

import dataclasses

import numpy as np
import pytest

from analytic.deck import DeckModel, DeckSettings
from analytic.deck_modes import deck_modes, static_slab_response
from models.deck import Deck
from models.errors import ParameterError
from models.files import SHIPPED_DIR
from models.loading import load_parameters
from models.slab_bridge import influence_matrix
from models.slab_file import load_slab_bridge

SLABS = SHIPPED_DIR / "tan2017_section5_slabs.toml"


@pytest.fixture(scope="module")
def bridge():
    return load_slab_bridge(SLABS)


@pytest.fixture(scope="module")
def girder(bridge):
    return load_parameters(SHIPPED_DIR / bridge.parameter_file)


@pytest.fixture(scope="module")
def decks(bridge, girder):
    """{case name: the girder's parameter set with the case's deck}."""
    return {case.name: girder.with_deck(bridge.deck(girder, case), "the slab file") for case in bridge.cases}


def own_deck(girder, slabs=7, edge_m=0.5, joint="hinged"):
    """A deck of our own: 7 slabs of the Section 5 section, the outer wheel line 0.5 m from the edge."""
    d = load_slab_bridge(SLABS).deck(girder, load_slab_bridge(SLABS).cases[0], joint)
    take = lambda values: (values[0],) * slabs  # noqa: E731
    deck = Deck(take(d.slab_widths_m), take(d.slab_bending_stiffnesses_Nm2), take(d.slab_torsional_stiffnesses_Nm2),
                take(d.slab_masses_kg_m), take(d.slab_polar_inertias_kg_m), joint, edge_m + d.track_width_m / 2.0,
                d.track_width_m)
    return girder.with_deck(deck, "the test's own deck")


def test_first_harmonic_is_the_hinged_slab_method(bridge, girder, decks):
    """A half-sine line load on slab j: modal_deck's shares are the hinged-slab influence ordinates eta[j]
    (to round-off: the same physics, two formulations: energy with constrained amplitudes against hinge-force
    compatibility)."""
    deck = decks["case 3"].deck
    eta = influence_matrix(bridge.slab_count, bridge.gamma(girder))
    for loaded in range(deck.slab_count):
        _, moments = static_slab_response(deck, girder.bridge.span_m, 10.0, [(10.0, deck.centres_y_m[loaded])],
                                          harmonics=1)
        assert moments[:, 0] / moments.sum() == pytest.approx(eta[loaded], rel=1e-9)


def test_point_load_is_the_hinged_slab_method_per_harmonic(bridge, girder, decks):
    """A point load at a slab's centre: harmonic k is the hinged-slab method at gamma k^2 (the twist's stiffness
    grows as k^2, the bending's as k^4), so the series sum_k (2 P / l) sin sin eta_k / lambda_k^2 is the slab's
    moment; and it concentrates more on the loaded slab than the half-sine's eta (why phi understates it)."""
    deck = decks["case 3"].deck
    span, gamma, count = girder.bridge.span_m, bridge.gamma(girder), 201
    x_load, x = 9.0, 10.0
    _, moments = static_slab_response(deck, span, x, [(x_load, deck.centres_y_m[2])], harmonics=count)
    series = np.zeros(deck.slab_count)
    for k in range(1, count + 1):
        wavenumber = k * np.pi / span
        series += 2.0 / span * np.sin(wavenumber * x_load) * np.sin(wavenumber * x) / wavenumber**2 \
            * influence_matrix(deck.slab_count, gamma * k**2)[2]
    assert moments[:, 0] == pytest.approx(series, rel=1e-9)
    share = moments[2, 0] / moments[:, 0].sum()
    assert share > influence_matrix(deck.slab_count, gamma)[2, 2] + 0.005


def test_rigid_joints_make_one_beam(girder, decks):
    """All joints rigid: the deck's first frequency is the single beam's of sum EI and sum m; with the vehicle on
    the centre line its drop is the corrected method's on that beam (the slabs' moments sum to the beam's)."""
    from compare.registry import model_runner
    from compare.slab_bridge.deck import deck_as_beam

    deck = dataclasses.replace(decks["case 3"].deck, joint="rigid")
    params = girder.with_deck(deck, "the test")
    modes = deck_modes(deck, girder.bridge.span_m, 2)
    assert modes.omega_rad_s[0] == pytest.approx(deck.beam_frequency_rad_s(girder.bridge.span_m), rel=1e-12)
    response = DeckModel(params).run(0.2)
    beam = model_runner("analytic[mechanics]", mode_count=80)(deck_as_beam(params), 0.2)
    # the beam's moment exact, the deck's static series to 4001 harmonics (its 1 / k tail: 2e-4 here)
    assert sum(response.slabs.peak_moments_Nm) == pytest.approx(beam.peak_midspan_moment_Nm, rel=5e-4)
    assert response.slabs.peak_deflections_m[2] == pytest.approx(beam.peak_midspan_deflection_m, rel=1e-5)


def test_undamped_drop_conserves_energy(decks):
    """Without any damping the coupled deck-vehicle energy is constant through every contact change of the four
    compression-only tires (each phase exact; a change passes no impulse)."""
    params = decks["case 1"].with_values({"bridge.damping_ratio": 0.0, "vehicle.front_tire_damping_N_s_m": 0.0,
                                          "vehicle.rear_tire_damping_N_s_m": 0.0,
                                          "vehicle.front_suspension_damping_N_s_m": 0.0,
                                          "vehicle.rear_suspension_damping_N_s_m": 0.0}, "the test")
    model = DeckModel(params, DeckSettings(duration_s=1.0))
    solution = model.solve(0.3)
    assert len(solution.changes) >= 2  # the rear wheels land (at least)
    energies = [model.system.energy_J(phase.solution.state(t), phase.in_contact)
                for phase in solution.phases for t in (phase.start_s, min(phase.end_s, 1.0))]
    assert np.ptp(energies) < 1e-8 * np.max(np.abs(energies))


def test_modal_deck_converges_in_harmonics(decks):
    """The loaded slab's peak moment with 12 harmonics (the default) within 0.1 % of 24."""
    params = decks["case 2"]
    default, finer = (DeckModel(params, DeckSettings(harmonic_count=n)).run(0.2) for n in (12, 24))
    assert default.slabs.peak_moments_Nm[1] == pytest.approx(finer.slabs.peak_moments_Nm[1], rel=1e-3)


@pytest.mark.parametrize("changes, message", [
    ({"slab_widths_m": (1.25,) * 4}, r"one per slab, the same number"),
    ({"vehicle_centre_y_m": 6.0}, r"puts a wheel line at y = 6.9 m: expected on the deck \[0, 6.25\] m"),
    ({"joint": "glued"}, r"deck.joint = 'glued': expected one of hinged, rigid"),
    ({"slab_masses_kg_m": (1630.0,) * 4 + (0.0,)}, r"deck.slab_masses_kg_m = .*expected finite numbers > 0"),
])
def test_bad_deck_is_refused_by_name(decks, changes, message):
    with pytest.raises(ParameterError, match=message):
        dataclasses.replace(decks["case 3"].deck, **changes)


def test_a_deck_model_needs_a_deck(girder):
    from compare.registry import check_model_inputs

    with pytest.raises(ValueError, match=r"no \[deck\] in the parameter set"):
        check_model_inputs("modal_deck", girder)


def test_a_parameter_file_deck_needs_every_key(tmp_path, girder):
    path = tmp_path / "deck.toml"
    path.write_text('[case]\nbased_on = "%s"\n[deck]\njoint = "hinged"\ntrack_width_m = 1.8\n'
                    % (SHIPPED_DIR / "tan2017_section5.toml"))
    with pytest.raises(ParameterError, match=r"\[deck\] is given without deck.slab_widths_m"):
        load_parameters(path)


# --- the engines' decks against modal_deck -------------------------------------------------------------------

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


COARSE_EXUDYN = dict(element_count=20, max_step_s=5e-4, duration_s=0.6)  # the CI's version (-m long: the full one)


def _engine_against_modal(model, params, height_m, settings, loaded):
    from compare.registry import model_runner

    engine = model_runner(model, **settings)(params, height_m)
    reference = model_runner("modal_deck", duration_s=settings["duration_s"])(params, height_m)
    # the governing slab's peak (Eq. 18 on the deck) too: where two slabs come within the models' difference the
    # governing one may differ, its moment may not
    return ([engine.slabs.peak_deflections_m[loaded], engine.slabs.peak_moments_Nm[loaded], engine.peak_midspan_moment_Nm],
            [reference.slabs.peak_deflections_m[loaded], reference.slabs.peak_moments_Nm[loaded],
             reference.peak_midspan_moment_Nm])


@pytest.mark.parametrize("case", ["case 1", "case 2", "case 3"])
@pytest.mark.parametrize("height_m", [0.1, 0.3])
def test_exudyn_deck_drop_is_modal_decks(decks, bridge, case, height_m):
    """The loaded slab's peak deflection within 1 % and peak moment within 2 % of modal_deck (coarse: 20
    elements, 0.6 s: the peaks come within 0.4 s of the release; the mesh error of 20 linear elements is about
    -1 % on the moment, a quarter of that at 40)."""
    loaded = next(c.slab for c in bridge.cases if c.name == case) - 1
    engine, reference = _engine_against_modal("exudyn_deck", decks[case], height_m, COARSE_EXUDYN, loaded)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)


def test_exudyn_deck_on_a_deck_of_our_own(girder):
    """Seven slabs, the outer wheel line 0.5 m from the edge: the edge slab governs in both, within 1 % / 2 %."""
    params = own_deck(girder)
    engine, reference = _engine_against_modal("exudyn_deck", params, 0.2, COARSE_EXUDYN, 0)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)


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
def test_exudyn_deck_full_drop_is_modal_decks(decks, bridge, case):
    """The full version (pytest -m long; about a minute each): the default 40 elements and 2 s, within 1 % / 2 %."""
    loaded = next(c.slab for c in bridge.cases if c.name == case) - 1
    engine, reference = _engine_against_modal("exudyn_deck", decks[case], 0.2, {"duration_s": 2.0}, loaded)
    assert engine[0] == pytest.approx(reference[0], rel=1e-2)
    assert engine[1:] == pytest.approx(reference[1:], rel=2e-2)
