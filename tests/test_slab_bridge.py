"""Section 5: hinged-slab distribution coefficients, limit heights by every model, bad input."""

import json

import numpy as np
import pytest

from analytic import AnalyticModel
from compare import run as run_module
from compare.slab_bridge.study import engine_case, with_phi
from models import load_parameters
from compare.slab_bridge.pages import SLAB_PAGES
from models.slab_bridge import (
    HollowSlab, SlabBridgeError, VehiclePlacement, check_given_coefficients, distribution_coefficient,
    influence_matrix,
)
from models.slab_file import load_slab_bridge

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

SLABS = run_module.DEFAULT_SLABS


@pytest.fixture(scope="module")
def bridge():
    return load_slab_bridge(SLABS)


@pytest.fixture(scope="module")
def slab_params(bridge):
    return load_parameters(bridge.parameter_file)


@pytest.mark.parametrize("gamma", [0.0, 0.0127, 0.5, 3.0])
def test_shares_sum_to_one_and_are_symmetric(gamma):
    eta = influence_matrix(5, gamma)
    assert np.allclose(eta.sum(axis=1), 1.0, atol=1e-9, rtol=0)
    assert np.allclose(eta, eta.T, atol=1e-12)                   # reciprocity
    assert np.allclose(eta, eta[::-1, ::-1], atol=1e-12)         # a symmetric bridge


def test_hand_checked_three_slabs():
    """n = 3, gamma = 1: the hinge equations decouple, -4 g_j = -(delta_ij - delta_i,j+1).

    Load on slab 1: g_1 = 1/4, g_2 = 0, so the shares are 3/4, 1/4, 0; a vehicle with its
    wheels over the centres of slabs 1 and 2 puts phi_1 = (3/4 + 1/4) / 2 = 1/2 on slab 1.
    """
    eta = influence_matrix(3, 1.0)
    assert eta[0] == pytest.approx([0.75, 0.25, 0.0], abs=1e-12)
    width = 1.0
    placement = VehiclePlacement(centre_y_m=1.0, width_m=1.0)    # wheel lines at y = 0.5 and 1.5
    assert distribution_coefficient(eta, width, 1, placement) == pytest.approx(0.5, abs=1e-12)


def test_extreme_torsional_stiffness():
    """gamma = 0 (no twist): equal shares; gamma large (no torsion): the loaded slab keeps almost all."""
    assert influence_matrix(4, 0.0)[0] == pytest.approx([0.25] * 4, abs=1e-12)
    assert influence_matrix(4, 1e6)[0, 0] > 0.999


def test_hollow_slab_section_is_the_girder_of_the_section5_file(bridge, slab_params):
    assert slab_params.bridge.second_moment_of_area_m4 == pytest.approx(bridge.slab.second_moment_of_area_m4, rel=1e-12)
    assert slab_params.bridge.cross_section_area_m2 == pytest.approx(bridge.slab.area_m2, rel=1e-12)
    box = HollowSlab(1.0, 1.0, 0.8, 0.8)  # square tube, wall 0.1: Bredt 4 (0.9^2)^2 / (4 * 0.9 / 0.1)
    assert box.torsion_constant_m4 == pytest.approx(4 * 0.81**2 / 36.0, rel=1e-12)


def test_case_coefficients_decrease_towards_the_centre(bridge, slab_params):
    phis = bridge.coefficients(slab_params)
    assert phis["case 1"] > phis["case 2"] > phis["case 3"]
    total = sum(distribution_coefficient(influence_matrix(5, bridge.gamma(slab_params)), bridge.slab.width_m, k,
                                         bridge.placement(bridge.cases[2])) for k in range(1, 6))
    assert total == pytest.approx(1.0, abs=1e-9)


def test_method_limit_height_reaches_design_and_falls_with_phi(slab_params):
    design = slab_params.bridge.design_moment_Nm
    heights = []
    for phi in (0.2, 0.25, 0.3):
        model = AnalyticModel(with_phi(slab_params, phi))
        found = model.limit_height(design)
        assert found.peak_moment_Nm == pytest.approx(design, rel=5e-3)
        heights.append(found.height_m)
    assert heights[0] > heights[1] > heights[2]


def test_engine_limit_height_reaches_design_and_falls_with_phi(slab_params):
    """The slab study's engine search (engine_case) on Exudyn, the cheaper engine: the search itself is each
    engine's in tests/test_limit_search.py (MuJoCo's here cost 10 s of the suite for the same code path)."""
    design = 1.2e6  # below the file's 1580.8 kN m: limits of 0.2-0.4 m, a shorter search
    results = [engine_case("exudyn", True, with_phi(slab_params, phi), design) for phi in (0.22, 0.30)]
    for result in results:
        assert "error" not in result, result
        assert result["moment_at_limit_Nm"] == pytest.approx(design, rel=5e-3)
    assert results[0]["limit_height_m"] > results[1]["limit_height_m"]


@pytest.mark.parametrize("placement, slab, message", [
    (VehiclePlacement(3.0, 7.0), 1, "wider than the deck"),
    (VehiclePlacement(0.5, 1.8), 1, "expected on the deck"),
    (VehiclePlacement(3.0, 1.8), 6, "slab index from 1 to 5"),
    (VehiclePlacement(3.0, 1.8), 0, "slab index from 1 to 5"),
])
def test_bad_vehicle_or_slab_is_refused(placement, slab, message):
    with pytest.raises(SlabBridgeError, match=message):
        distribution_coefficient(influence_matrix(5, 0.01), 1.25, slab, placement)


def test_given_coefficients_must_sum_to_one():
    assert check_given_coefficients([0.3, 0.3, 0.2, 0.1, 0.1]).sum() == pytest.approx(1.0)
    with pytest.raises(SlabBridgeError, match="sum to 0.9"):
        check_given_coefficients([0.3, 0.3, 0.1, 0.1, 0.1])
    with pytest.raises(SlabBridgeError, match=r"each in \[0, 1\]"):
        check_given_coefficients([1.2, -0.2])


def test_bad_slab_file_names_file_and_key(tmp_path):
    text = SLABS.read_text().replace("slab = 3", "slab = 9")
    path = tmp_path / "slabs.toml"
    path.write_text(text)
    with pytest.raises(SlabBridgeError, match="slab index from 1 to 5"):
        load_slab_bridge(path)
    path.write_text(SLABS.read_text().replace("depth_m = { value = 0.95", "depht_m = { value = 0.95", 1))
    with pytest.raises(SlabBridgeError, match=r"unknown key slabs.depht_m"):
        load_slab_bridge(path)


def test_slab_study_report_quick(tmp_path, checked_layout):
    code = run_module.main(["--study", "slab-bridge", "--quick", "--model", "exudyn", "--phi-definition", "wheel_lines",
                            "--out", str(tmp_path)])
    assert code == 0
    folder = tmp_path / "bump_audit_slab_bridge"
    data = json.loads((folder / "bump_audit_slab_bridge.json").read_text())
    # the top-level keys: limit heights per definition, model and case; phi per definition and case
    assert list(data["limit_heights_m"]) == ["wheel_lines"] and list(data["phi"]) == ["wheel_lines"]
    # the report's case (page 1, the footers) is the slab bridge of all its cases, then its girder's parameter set
    assert data["meta"]["case"].startswith(load_slab_bridge(SLABS).name + "; girder: ")
    assert set(data["limit_heights_m"]["wheel_lines"]) == {"analytic[paper]", "analytic[consistent]",
                                                           "analytic[mechanics]", "exudyn"}
    phis = data["phi"]["wheel_lines"]
    assert phis == pytest.approx([c["phi"] for c in data["slab_bridge"]["cases"]])
    found = data["slab_bridge"]["section_search"]["definitions"]["wheel_lines"]
    assert found["matches"] == len(found["matching"])
    slab = data["slab_bridge"]
    assert [c["name"] for c in slab["cases"]] == ["case 1", "case 2", "case 3"]
    for index, case in enumerate(slab["cases"]):
        for model, result in slab["results"][case["name"]].items():
            assert data["limit_heights_m"]["wheel_lines"][model][index] == result["limit_height_m"]
            if result["limit"]["status"] == "not reached":  # beyond the models' range: no limit, nothing judged
                assert result["limit_height_m"] is None and f"{case['name']}, {model}" not in slab["eq19_safe"]
                continue
            assert result["moment_at_limit_Nm"] == pytest.approx(slab["design_moment_Nm"], rel=5e-3), model
            # Eq. 19 (the slab file's coefficient) is judged against each model's limit height
            safe = case["eq19_height_m"] <= result["limit_height_m"]
            assert slab["eq19_safe"][f"{case['name']}, {model}"] is safe
    assert case["eq19_height_m"] == pytest.approx(0.058 / case["phi"], rel=1e-12)
    # the drop's flags of every run at a limit height, named by definition and case (none for these runs)
    expected = [flag for by_case in slab["results_by_definition"].values() for by_model in by_case.values()
                for result in by_model.values() for flag in result.get("flags_at_limit", [])]
    assert len(data["flags"]) == len(expected) and all(flag["phi_definition"] for flag in data["flags"])
    # the deck in 3D (a --quick run: modal_deck only, said so): phi_dyn = the loaded slab's peak over the deck-beam's
    deck = slab["deck"]
    assert list(data["phi_dyn"]) == ["modal_deck"] and deck["not_run"] == ["exudyn_deck", "mujoco_deck"]
    assert list(data["limit_heights_3d_m"]) == ["modal_deck"] and len(data["limit_heights_3d_m"]["modal_deck"]) == 3
    for case in slab["cases"]:
        result = deck["results"]["modal_deck"][case["name"]]
        for height, value in data["phi_dyn"]["modal_deck"][case["name"]].items():
            at = result["heights"][height]
            assert at["loaded_moment_Nm"] == at["peak_moments_Nm"][case["slab"] - 1]
            assert value == pytest.approx(at["loaded_moment_Nm"] / deck["beam_references_Nm"][case["name"]]["beam"][height])
        # the first crossing of the governing slab: M_s reached there, not below (the search's certificate)
        limit = result["limit"]
        if limit["status"] != "not reached":
            assert limit["height_m"] == data["limit_heights_3d_m"]["modal_deck"][slab["cases"].index(case)]
    assert any(line.startswith("  wheel_lines: ") for line in data["verdict"]["answer"])
    pdf = (folder / "bump_audit_slab_bridge.pdf").read_bytes()
    assert pdf.startswith(b"%PDF") and len(__import__("re").findall(rb"/Type\s*/Page[^s]", pdf)) == len(SLAB_PAGES)


def test_coefficients_given_per_slab_are_used_and_checked(tmp_path, slab_params):
    anchor = "vehicle_centred_over_slab = { value = 3"
    given = f'distribution_coefficients = [0.1, 0.2, 0.4, 0.2, 0.1]\n{anchor}'
    path = tmp_path / "slabs.toml"
    path.write_text(SLABS.read_text().replace(anchor, given))
    assert load_slab_bridge(path).coefficients(slab_params)["case 3"] == 0.4
    path.write_text(SLABS.read_text().replace(anchor, given.replace("0.4", "0.5")))
    with pytest.raises(SlabBridgeError, match=r"cases\[2\].distribution_coefficients.*sum to 1.1"):
        load_slab_bridge(path)
