"""Section 5: the phi definitions, the hinged-slab matrix checked by an independent derivation, the section
search and the Eq. 19 audit."""

import math

import numpy as np
import pytest

from analytic import AnalyticModel
from compare.slab_bridge.section_search import root_law_limit_height_m, search, sections, with_section
from compare.slab_bridge.study import eq19_audit
from models import load_parameters
from models.distribution import coefficient, most_unfavourable_coefficient
from models.slab_bridge import HollowSlab, SectionSearch, influence_matrix, stiffness_parameter
from models.slab_file import load_slab_bridge

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

SLABS = "models/data/papers/tan2017_section5_slabs.toml"


def displacement_method_shares(count: int, width_m: float, bending: float, torsion: float) -> np.ndarray:
    """eta by the displacement method: each slab a half-sine beam with deflection w_i and twist theta_i,
    vertical stiffness k_w = pi^4 EI / l^4 and torsional k_t = pi^2 G I_T / l^2 (per unit length, l = 1),
    the hinges rigid links for the edge deflections: w_j + (b/2) theta_j = w_{j+1} - (b/2) theta_{j+1}.
    Solved as K x + C^T lambda = f, C x = 0; slab k carries k_w w_k of a unit load on slab i."""
    size = 2 * count
    stiffness = np.diag([bending, torsion] * count)
    links = np.zeros((count - 1, size))
    for j in range(count - 1):
        links[j, [2 * j, 2 * j + 1, 2 * j + 2, 2 * j + 3]] = [1.0, width_m / 2, -1.0, width_m / 2]
    system = np.block([[stiffness, links.T], [links, np.zeros((count - 1, count - 1))]])
    shares = np.empty((count, count))
    for loaded in range(count):
        load = np.zeros(size + count - 1)
        load[2 * loaded] = 1.0
        solution = np.linalg.solve(system, load)
        shares[loaded] = bending * solution[0:size:2]
    return shares


@pytest.mark.parametrize("count", [3, 5])
@pytest.mark.parametrize("torsion_ratio", [0.3, 1.0, 25.0])
def test_influence_matrix_equals_the_displacement_method(count, torsion_ratio):
    """The force method of models/slab_bridge.py against the displacement method, to 1e-12."""
    width, span = 1.25, 20.0
    bending = math.pi**4 * 1.0 / span**4            # EI = 1
    torsion = torsion_ratio * math.pi**2 / span**2  # G I_T = torsion_ratio
    gamma = bending * width**2 / (4 * torsion)
    expected = displacement_method_shares(count, width, bending, torsion)
    eta = influence_matrix(count, gamma)
    np.testing.assert_allclose(eta, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(eta.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(eta, eta.T, rtol=0, atol=1e-12)


def test_gamma_is_the_ratio_of_the_slab_stiffnesses():
    slab = HollowSlab(1.0, 0.8, 0.7, 0.5)
    e, g, span = 3.0e10, 1.25e10, 18.0
    bending = math.pi**4 * e * slab.second_moment_of_area_m4 / span**4
    torsion = math.pi**2 * g * slab.torsion_constant_m4 / span**2
    assert stiffness_parameter(slab, span, e, g) == pytest.approx(bending * slab.width_m**2 / (4 * torsion), rel=1e-12)


def test_each_definition_on_a_hand_worked_three_slab_case():
    """n = 3, gamma = 1, b = 1 m: eta = [[3/4, 1/4, 0], [1/4, 1/2, 1/4], [0, 1/4, 3/4]] (slab_bridge docstring).

    Slab 2, vehicle of track 0.5 m centred over it (wheels at 1.25 and 1.75 m, ordinates 3/8 + ... ):
    wheel_lines = 1/2 (0.4375 + 0.4375) = 0.4375; own_ordinate = eta_22 = 1/2; most_unfavourable = the same
    0.4375 (the tent-shaped line is symmetric). Slab 1, track 1 m, clearance 0: the wheel lines at 0 and 1 m give
    1/2 (3/4 + 1/2) = 0.625, the largest of any position (at y = 0.5 and 1.5: 1/2 (3/4 + 1/4) = 0.5).
    """
    eta = influence_matrix(3, 1.0)
    np.testing.assert_allclose(eta, [[0.75, 0.25, 0.0], [0.25, 0.5, 0.25], [0.0, 0.25, 0.75]], atol=1e-12)
    assert coefficient("wheel_lines", eta, 1.0, 2, 1.5, 0.5, 0.0) == pytest.approx(0.4375, abs=1e-12)
    assert coefficient("own_ordinate", eta, 1.0, 2, 1.5, 0.5, 0.0) == pytest.approx(0.5, abs=1e-12)
    assert coefficient("most_unfavourable", eta, 1.0, 2, 0.3, 0.5, 0.0) == pytest.approx(0.4375, abs=1e-12)
    value, where = most_unfavourable_coefficient(eta, 1.0, 1, 1.0, 0.0)
    assert value == pytest.approx(0.625, abs=1e-12) and where == pytest.approx(0.5, abs=1e-12)
    assert coefficient("wheel_lines", eta, 1.0, 1, 1.0, 1.0, 0.0) == pytest.approx(0.5, abs=1e-12)
    with pytest.raises(ValueError, match="does not fit"):
        most_unfavourable_coefficient(eta, 1.0, 1, 2.5, 0.5)


@pytest.fixture(scope="module")
def bridge():
    return load_slab_bridge(SLABS)


@pytest.fixture(scope="module")
def params(bridge):
    return load_parameters(bridge.parameter_file)


def test_most_unfavourable_is_never_below_the_cases_placement(bridge, params):
    placed = bridge.coefficients(params, "wheel_lines")
    worst = bridge.coefficients(params, "most_unfavourable")
    for case in placed:
        assert worst[case] >= placed[case] - 1e-12


def test_root_law_limit_height_equals_the_bracketing_search(params):
    """The section search's closed form ((M_s - M_0) / D)^2 is the same h_lim as Eq. 18's search (1 mm)."""
    design = params.bridge.design_moment_Nm
    assert root_law_limit_height_m(params, design) == pytest.approx(AnalyticModel(params).limit_height(design).height_m,
                                                                     abs=1e-3)


def test_section_search_finds_a_planted_section(bridge, params):
    """Target the phi that one grid section gives: the search must list it, with its limit heights."""
    grid = SectionSearch(width_m=(1.0, 1.2), depth_m=(0.8, 1.0), wall_m=(0.1, 0.2), points=3, phi_tolerance=1e-9)
    planted = sections(grid)[7]
    target = bridge.coefficients(params, "own_ordinate", planted)["case 3"]
    cases = tuple(c if c.name != "case 3" else type(c)(c.name, c.slab, c.placement, c.paper_limit_height_m, target)
                  for c in bridge.cases)
    custom = type(bridge)(**{**bridge.__dict__, "cases": cases, "section_search": grid})
    found = search(params, custom, params.bridge.design_moment_Nm, ("own_ordinate",))
    rows = found["definitions"]["own_ordinate"]["matching"]
    assert any(row["section"]["width_m"] == planted.width_m and row["section"]["depth_m"] == planted.depth_m
               for row in rows)
    row = next(r for r in rows if r["section"]["I_m4"] == pytest.approx(planted.second_moment_of_area_m4))
    phis = bridge.coefficients(params, "own_ordinate", planted)
    girder = with_section(params, planted, phis["case 1"])
    assert row["limit_heights_m"][0] == pytest.approx(root_law_limit_height_m(girder, params.bridge.design_moment_Nm))


def test_eq19_audit_numbers(bridge, params):
    """The printed 5.8 cm, rebuilt 0.30 x 0.215 x 0.9 = 5.805 cm, and with the source's own case-3 limit of
    32 cm: 0.32 x 0.215 x 0.9 = 6.192 cm; predictions h_p = 0.058 / phi."""
    phis = {"wheel_lines": bridge.coefficients(params, "wheel_lines")}
    heights = {"wheel_lines": {"m": [0.30, 0.30, 0.30]}}
    audit = eq19_audit(bridge, phis, heights)
    assert audit["rebuilt_coefficient_m"] == pytest.approx(0.05805, rel=1e-12)
    assert audit["coefficient_from_source_case_limit_m"] == pytest.approx(0.32 * 0.215 * 0.9, rel=1e-12)
    assert audit["predictions_m"]["wheel_lines"] == pytest.approx([0.058 / p for p in phis["wheel_lines"].values()])
    assert audit["h_times_phi_m"]["wheel_lines"]["m"] == pytest.approx([0.3 * p for p in phis["wheel_lines"].values()])
    assert audit["safe"]["wheel_lines"] == {f"{c}, m": 0.058 / p <= 0.30 for c, p in phis["wheel_lines"].items()}


def test_bad_phi_definition_and_placement_are_refused(tmp_path):
    from models.slab_bridge import SlabBridgeError

    text = open(SLABS).read()
    path = tmp_path / "slabs.toml"
    path.write_text(text.replace("[slabs]", '[slabs]\nphi_definition = "average"', 1))
    with pytest.raises(SlabBridgeError, match="slabs.phi_definition = 'average'"):
        load_slab_bridge(path)
    path.write_text(text.replace("vehicle_centred_over_slab = { value = 2,", "vehicle_centre_y_m = 1.0\nvehicle_centred_over_slab = { value = 2,"))
    with pytest.raises(SlabBridgeError, match="expected exactly one of"):
        load_slab_bridge(path)
