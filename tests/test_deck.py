"""The 3D deck of slabs (issue: Section 5 in three dimensions): modal_deck and the engines' decks.

modal_deck is checked against the hinged-slab method (an independent formulation: hinge-force compatibility
per harmonic, models/slab_bridge.py) and the single beam; the engines against modal_deck.
"""

import dataclasses

import numpy as np
import pytest

from analytic.deck import DeckModel, DeckSettings
from analytic.deck_modes import deck_modes, static_slab_response
from models.errors import ParameterError
from models.files import SHIPPED_DIR
from models.loading import load_parameters
from models.slab_bridge import influence_matrix



def test_first_harmonic_is_the_hinged_slab_method(bridge_of_slabs, girder, decks):
    """A half-sine line load on slab j: modal_deck's shares are the hinged-slab influence ordinates eta[j]
    (to round-off: the same physics, two formulations: energy with constrained amplitudes against hinge-force
    compatibility)."""
    deck = decks["case 3"].deck
    eta = influence_matrix(bridge_of_slabs.slab_count, bridge_of_slabs.gamma(girder))
    for loaded in range(deck.slab_count):
        _, moments = static_slab_response(deck, girder.bridge.span_m, 10.0, [(10.0, deck.centres_y_m[loaded])],
                                          harmonics=1)
        assert moments[:, 0] / moments.sum() == pytest.approx(eta[loaded], rel=1e-9)


def test_point_load_is_the_hinged_slab_method_per_harmonic(bridge_of_slabs, girder, decks):
    """A point load at a slab's centre: harmonic k is the hinged-slab method at gamma k^2 (the twist's stiffness
    grows as k^2, the bending's as k^4), so the series sum_k (2 P / l) sin sin eta_k / lambda_k^2 is the slab's
    moment; and it concentrates more on the loaded slab than the half-sine's eta (why phi understates it)."""
    deck = decks["case 3"].deck
    span, gamma, count = girder.bridge.span_m, bridge_of_slabs.gamma(girder), 201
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
    from compare.deck3d.runs import deck_as_beam

    deck = dataclasses.replace(decks["case 3"].deck, joint="rigid")
    params = girder.with_deck(deck, "the test")
    modes = deck_modes(deck, girder.bridge.span_m, 2)
    assert modes.omega_rad_s[0] == pytest.approx(deck.beam_frequency_rad_s(girder.bridge.span_m), rel=1e-12)
    response = DeckModel(params).run(0.2)
    beam = model_runner("analytic[mechanics]", mode_count=80)(deck_as_beam(params), 0.2)
    # the beam's moment exact, the deck's static series to 4001 harmonics (its 1 / k tail: 2e-4 here)
    assert sum(response.slabs.peak_moments_Nm) == pytest.approx(beam.peak_midspan_moment_Nm, rel=5e-4)
    assert response.slabs.peak_deflections_m[2] == pytest.approx(beam.peak_midspan_deflection_m, rel=1e-5)


ROLL_INERTIA_KG_M2 = 4e4  # the tests' truck: about 38 t (2.5 m^2 + 2.5 m^2) / 12 (the paper gives no roll inertia)


def with_roll_inertia(params, inertia_kg_m2=ROLL_INERTIA_KG_M2):
    return params.with_deck(dataclasses.replace(params.deck, vehicle_roll_inertia_kg_m2=inertia_kg_m2), "the test")


@pytest.mark.parametrize("vehicle_roll", ["rigid", "free"])
def test_undamped_drop_conserves_energy(decks, vehicle_roll):
    """Without any damping the coupled deck-vehicle energy is constant through every contact change of the four
    compression-only tires (each phase exact; a change passes no impulse), rigid in roll and with the roll free."""
    params = with_roll_inertia(decks["case 1"]).with_values({
        "bridge.damping_ratio": 0.0, "vehicle.front_tire_damping_N_s_m": 0.0, "vehicle.rear_tire_damping_N_s_m": 0.0,
        "vehicle.front_suspension_damping_N_s_m": 0.0, "vehicle.rear_suspension_damping_N_s_m": 0.0}, "the test")
    model = DeckModel(params, DeckSettings(duration_s=1.0, vehicle_roll=vehicle_roll))
    solution = model.solve(0.3)
    assert len(solution.changes) >= 2  # the rear wheels land (at least)
    energies = [model.system.energy_J(phase.solution.state(t), phase.in_contact)
                for phase in solution.phases for t in (phase.start_s, min(phase.end_s, 1.0))]
    assert np.ptp(energies) < 1e-8 * np.max(np.abs(energies))


def test_the_vehicle_rigid_in_roll_is_tested_on_its_own(decks):
    """Every deck model keeps the paper's vehicle rigid in roll (a shared assumption). The standing truck's split:
    rigid, each axle's pair as the deck's flexibility shares it (the wheel's height common; unequal off the
    centre), free, the roll's moment balance (sum_j s_j F_j = 0); on the centred, symmetric case 3 the roll is
    not excited and free is rigid to round-off, whatever the inertia. Off the centre (cases 1 and 2) the tests'
    truck (4e4 kg m^2; 1e3, 1e5 and 1e8 too) moves the loaded slab's peak moment by under 0.1 % (measured: 0.08 %
    at most) while it shifts the front wheels' peak forces between the wheel lines (at 4e4: -0.8 / +0.8 % and
    -0.65 / +0.66 %: the roll takes part in the drop). A huge inertia does not give the rigid vehicle back: it
    keeps the free static state (the split balanced in roll), 3e-4 off rigid on the moment."""
    axle_loads = np.repeat(decks["case 1"].static_axle_loads_N(), 2)
    for case, loaded in (("case 1", 0), ("case 2", 1)):
        rigid_model = DeckModel(decks[case])
        rigid, loads = rigid_model.run(0.2), rigid_model.static_wheel_loads_N()
        assert loads[[0, 2]] + loads[[1, 3]] == pytest.approx(axle_loads[[0, 2]], rel=1e-12)
        assert abs(loads[1] - loads[0]) > 3e-3 * loads[0]  # measured 0.67 % (case 1), 0.53 % (case 2)
        for inertia in (1e3, ROLL_INERTIA_KG_M2, 1e5, 1e8):
            free_model = DeckModel(with_roll_inertia(decks[case], inertia), DeckSettings(vehicle_roll="free"))
            free = free_model.run(0.2)
            assert free.slabs.peak_moments_Nm[loaded] == pytest.approx(rigid.slabs.peak_moments_Nm[loaded], rel=1e-3)
            levers = np.array([y - decks[case].deck.vehicle_centre_y_m for _, y in free_model.wheel_points])
            assert levers @ free_model.static_wheel_loads_N() == pytest.approx(0.0, abs=1e-9 * loads.sum())
            if inertia == ROLL_INERTIA_KG_M2:
                front = np.array(free.slabs.peak_wheel_forces_N[:2]) / rigid.slabs.peak_wheel_forces_N[:2] - 1.0
                assert np.all(np.abs(front) > 3e-3) and front[0] * front[1] < 0
    rigid = DeckModel(decks["case 3"]).run(0.2)
    for inertia in (1e3, 1e8):
        free = DeckModel(with_roll_inertia(decks["case 3"], inertia), DeckSettings(vehicle_roll="free")).run(0.2)
        assert free.slabs.peak_moments_Nm == pytest.approx(rigid.slabs.peak_moments_Nm, rel=1e-9)


def test_a_free_roll_needs_the_roll_inertia(decks):
    from compare.registry import DECK_MODELS, check_model_inputs, model_entry

    for model in DECK_MODELS:
        entry = model_entry(model)
        with pytest.raises(ValueError, match=rf"{model}: vehicle_roll = 'free' needs deck.vehicle_roll_inertia_kg_m2"):
            entry.check_inputs(decks["case 1"], entry.settings(vehicle_roll="free"))
        check_model_inputs(model, with_roll_inertia(decks["case 1"]))
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ParameterError, match=r"deck.vehicle_roll_inertia_kg_m2 = .*expected a finite number > 0"):
            with_roll_inertia(decks["case 1"], bad)
    with pytest.raises(ValueError, match=r"vehicle_roll = 'wobbly': expected one of \('rigid', 'free'\)"):
        DeckSettings(vehicle_roll="wobbly")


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


SEVEN_SLABS = SHIPPED_DIR.parent / "cases" / "seven_slab_deck.toml"


def test_deck_study_on_a_users_deck(tmp_path, checked_layout, girder):
    """--study deck on a parameter file with its own [deck] (7 slabs, the truck near an edge): phi_dyn and the
    3D limit heights at the JSON's top level; the file's phi judged against the loaded (edge) slab."""
    import json

    from compare import run as run_module

    assert run_module.main(["--study", "deck", "--params", str(SEVEN_SLABS), "--quick", "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "bump_audit_deck" / "bump_audit_deck.json").read_text())
    params = load_parameters(SEVEN_SLABS)
    assert params.deck.slab_count == 7
    case = "the file's wheel lines"
    phi_dyn = data["phi_dyn"]["modal_deck"][case]
    assert list(phi_dyn) == ["0.1", "0.2", "0.3"]
    study = data["deck_study"]
    assert study["cases"] == [{"name": case, "slab": 1}]  # the edge slab under the outer wheel line governs
    reference = study["deck"]["results"]["modal_deck"][case]["heights"]["0.2"]
    assert phi_dyn["0.2"] == pytest.approx(reference["loaded_moment_Nm"]
                                           / study["deck"]["beam_references_Nm"][case]["beam"]["0.2"])
    ratio = study["deck"]["girder_over_slab"]["the file's phi"][case]["0.2"]
    girder_moment = study["deck"]["beam_references_Nm"][case]["the file's phi"]["0.2"]
    assert ratio == pytest.approx(girder_moment / reference["loaded_moment_Nm"])
    assert list(data["limit_heights_3d_m"]) == ["modal_deck"]
    roll = study["deck"]["roll_check"]  # the file gives the truck's roll inertia: the rigid roll tested on its own
    assert roll["tested"] and roll["inertia_kg_m2"] == [params.deck.vehicle_roll_inertia_kg_m2]
    row = roll["cases"][case]
    assert row["change"] == pytest.approx(row["free_Nm"] / row["rigid_Nm"] - 1.0) and abs(row["change"]) < 1e-2


def test_deck_models_are_refused_where_there_is_no_deck(tmp_path, capsys):
    from compare import run as run_module

    for argv, message in ((["--study", "deck", "--quick"], "has no [deck] table"),
                          (["--params", str(SEVEN_SLABS), "--model", "modal_deck"], "a 3D deck model runs in --study deck")):
        with pytest.raises(SystemExit) as stop:
            run_module.main(argv + ["--out", str(tmp_path)])
        assert stop.value.code == 2 and message in capsys.readouterr().err
