"""A multi-slab bridge reduced to one girder: load transverse distribution by the hinged-slab method.

Hinge-jointed slabs (the standard method for hollow-slab bridges with shear keys):
n identical slabs of width b, simply supported over l, joined along their edges by
hinges that carry vertical shear only. A half-sine line load on slab i makes every
response a half sine, and compatibility of the edge deflections at hinge j gives

    (1 - gamma) g_{j-1} - 2 (1 + gamma) g_j + (1 - gamma) g_{j+1} = -(delta_ij - delta_i,j+1),
    g_0 = g_n = 0,   gamma = (pi^2 E I / (4 G I_T)) (b / l)^2,

(derived in this file's docstring terms: a slab under a unit half-sine load deflects
w = l^4 / (pi^4 E I); an edge load twists it so that the same edge moves
tau = (b/2)^2 l^2 / (pi^2 G I_T); gamma = tau / w). Slab k carries the share
eta_ik = delta_ik + g_{k-1} - g_k of the unit load on slab i. The coefficient of a slab
for a vehicle follows from eta by one of the named definitions of models/distribution.py.
"""

import math
from dataclasses import dataclass

import numpy as np

from .deck import Deck
from .distribution import DEFAULT_PHI_DEFINITION, coefficient, wheel_lines_coefficient
from .errors import ParameterError


class SlabBridgeError(ParameterError):
    """A slab-bridge description or vehicle position the method cannot accept."""


@dataclass(frozen=True)
class HollowSlab:
    """A rectangular slab with one centred rectangular void [m]."""

    width_m: float
    depth_m: float
    void_width_m: float
    void_depth_m: float

    def __post_init__(self):
        for name in ("width_m", "depth_m", "void_width_m", "void_depth_m"):
            value = getattr(self, name)
            if not math.isfinite(value) or value < 0 or (value == 0 and name in ("width_m", "depth_m")):
                raise SlabBridgeError(f"slab.{name} = {value!r}: expected a finite length > 0 (>= 0 for the void)")
        if self.void_width_m >= self.width_m or self.void_depth_m >= self.depth_m:
            raise SlabBridgeError(f"slab void {self.void_width_m} x {self.void_depth_m} m: expected it inside the "
                                  f"{self.width_m} x {self.depth_m} m section")

    @property
    def area_m2(self) -> float:
        return self.width_m * self.depth_m - self.void_width_m * self.void_depth_m

    @property
    def second_moment_of_area_m4(self) -> float:
        """I = (b h^3 - b_v h_v^3) / 12 about the horizontal centroidal axis."""
        return (self.width_m * self.depth_m**3 - self.void_width_m * self.void_depth_m**3) / 12.0

    @property
    def polar_moment_of_area_m4(self) -> float:
        """I_y + I_z about the centroid: (b h^3 + h b^3 - b_v h_v^3 - h_v b_v^3) / 12 (the polar mass moment per
        length is density x this)."""
        b, h, bv, hv = self.width_m, self.depth_m, self.void_width_m, self.void_depth_m
        return (b * h**3 + h * b**3 - bv * hv**3 - hv * bv**3) / 12.0

    @property
    def torsion_constant_m4(self) -> float:
        """Bredt's closed thin-walled section: I_T = 4 A_m^2 / sum(s / t), walls' midlines.

        Webs t_w = (b - b_v) / 2, flanges t_f = (h - h_v) / 2; for a solid slab (no
        void) the rectangle's I_T = c b h^3 with the usual series for c (b >= h).
        """
        if self.void_width_m == 0 or self.void_depth_m == 0:
            return _solid_torsion_constant(self.width_m, self.depth_m)
        web = (self.width_m - self.void_width_m) / 2.0
        flange = (self.depth_m - self.void_depth_m) / 2.0
        enclosed = (self.width_m - web) * (self.depth_m - flange)
        path = 2.0 * (self.width_m - web) / flange + 2.0 * (self.depth_m - flange) / web
        return 4.0 * enclosed**2 / path


def _solid_torsion_constant(a: float, b: float) -> float:
    long, short = max(a, b), min(a, b)
    ratio = short / long
    return long * short**3 * (1.0 / 3.0 - 0.21 * ratio * (1.0 - ratio**4 / 12.0))


def stiffness_parameter(slab: HollowSlab, span_m: float, youngs_modulus_Pa: float, shear_modulus_Pa: float) -> float:
    """gamma = (pi^2 E I / (4 G I_T)) (b / l)^2."""
    ratio = slab.width_m / span_m
    return math.pi**2 * youngs_modulus_Pa * slab.second_moment_of_area_m4 / (4.0 * shear_modulus_Pa * slab.torsion_constant_m4) * ratio**2


def influence_matrix(slab_count: int, gamma: float) -> np.ndarray:
    """eta[i, k]: share of a unit half-sine load on slab i carried by slab k (rows sum to 1)."""
    if not isinstance(slab_count, int) or slab_count < 2:
        raise SlabBridgeError(f"slab_count = {slab_count!r}: expected a whole number >= 2")
    if not math.isfinite(gamma) or gamma < 0:
        raise SlabBridgeError(f"gamma = {gamma!r}: expected a finite number >= 0")
    hinges = slab_count - 1
    system = (np.diag(np.full(hinges, -2.0 * (1.0 + gamma)))
              + np.diag(np.full(hinges - 1, 1.0 - gamma), 1) + np.diag(np.full(hinges - 1, 1.0 - gamma), -1))
    loads = np.zeros((hinges, slab_count))  # column `loaded`: -1 at the hinge right of it, +1 at the one left
    loads[np.arange(hinges), np.arange(hinges)] = -1.0
    loads[np.arange(hinges), np.arange(1, slab_count)] = 1.0
    hinge_forces = np.zeros((slab_count + 1, slab_count))  # the deck's free edges carry none
    hinge_forces[1:-1] = np.linalg.solve(system, loads)
    return np.eye(slab_count) + (hinge_forces[:-1] - hinge_forces[1:]).T


@dataclass(frozen=True)
class VehiclePlacement:
    """A vehicle of track width w_v whose centreline stands y_c from the deck edge at slab 1."""

    centre_y_m: float
    width_m: float

    @property
    def wheel_lines_y_m(self) -> tuple[float, float]:
        return self.centre_y_m - self.width_m / 2.0, self.centre_y_m + self.width_m / 2.0


def distribution_coefficient(eta: np.ndarray, slab_width_m: float, slab: int, placement: VehiclePlacement) -> float:
    """phi of slab `slab` (1-based), wheel_lines definition, after checking the slab and the wheels on the deck."""
    count = eta.shape[0]
    if not isinstance(slab, int) or not 1 <= slab <= count:
        raise SlabBridgeError(f"slab = {slab!r}: expected a slab index from 1 to {count}")
    deck = count * slab_width_m
    if placement.width_m > deck:
        raise SlabBridgeError(f"vehicle width {placement.width_m} m: wider than the deck ({deck} m)")
    for y in placement.wheel_lines_y_m:
        if not 0 <= y <= deck:
            raise SlabBridgeError(f"wheel line at y = {y} m: expected on the deck [0, {deck}] m "
                                  f"(vehicle centre y = {placement.centre_y_m} m, width {placement.width_m} m)")
    return wheel_lines_coefficient(eta, slab_width_m, slab, placement.centre_y_m, placement.width_m)


def check_given_coefficients(coefficients) -> np.ndarray:
    """Per-slab coefficients given directly: each in [0, 1] and summing to 1 (within 1e-6)."""
    values = np.asarray(coefficients, float)
    if values.ndim != 1 or len(values) < 2 or not np.all(np.isfinite(values)):
        raise SlabBridgeError(f"distribution coefficients {coefficients!r}: expected one finite number per slab")
    if np.any(values < 0) or np.any(values > 1):
        raise SlabBridgeError(f"distribution coefficients {coefficients!r}: expected each in [0, 1]")
    if abs(values.sum() - 1.0) > 1e-6:
        raise SlabBridgeError(f"distribution coefficients {coefficients!r} sum to {values.sum():.6g}: expected 1 "
                              "(the slabs share the whole load)")
    return values


PLACEMENTS = {
    "vehicle_centre_y_m": "the vehicle's centre line at y from the deck edge at slab 1 [m]",
    "vehicle_centred_over_slab": "the vehicle centred over slab k: y = (k - 1/2) b",
    "outer_wheel_line_from_edge_m": "the wheel line nearer slab 1 at this distance from the deck edge [m]",
}


@dataclass(frozen=True)
class Placement:
    """Where a load case puts the vehicle, as a rule (so that it follows the slab width in a section search)."""

    kind: str
    value: float

    def centre_y_m(self, slab_width_m: float, track_m: float) -> float:
        if self.kind == "vehicle_centre_y_m":
            return self.value
        if self.kind == "vehicle_centred_over_slab":
            return (self.value - 0.5) * slab_width_m
        return self.value + track_m / 2.0


@dataclass(frozen=True)
class LoadCase:
    name: str
    slab: int
    placement: Placement
    paper_limit_height_m: float | None = None
    paper_distribution_coefficient: float | None = None
    given_coefficients: tuple[float, ...] | None = None  # per slab, instead of the hinged-slab method


@dataclass(frozen=True)
class Eq19:
    """The source's practical rule h_p = coefficient / phi, with the numbers it is built from (where given)."""

    printed_coefficient_m: float
    base_height_m: float | None = None
    base_phi: float | None = None
    reduction: float | None = None
    source: str = ""

    @property
    def rebuilt_coefficient_m(self) -> float | None:
        """base height x base phi x reduction (the paper: 0.30 x 0.215 x 0.9 = 0.05805 m), or None."""
        if None in (self.base_height_m, self.base_phi, self.reduction):
            return None
        return self.base_height_m * self.base_phi * self.reduction


@dataclass(frozen=True)
class SectionSearch:
    """Ranges [m] of the hollow-slab sections to scan, and the points per range."""

    width_m: tuple[float, float]
    depth_m: tuple[float, float]
    wall_m: tuple[float, float]
    points: int
    phi_tolerance: float  # |phi - the source's| within which a section reproduces the source's phi


@dataclass(frozen=True)
class SlabBridge:
    """The slabs, their material, the vehicle, and the cases; the source's Eq. 19 and a section search if given."""

    name: str
    parameter_file: str
    slab: HollowSlab
    slab_count: int
    poisson_ratio: float
    cases: tuple[LoadCase, ...]
    sources: dict
    vehicle_track_m: float
    edge_clearance_m: float | None = None
    phi_definition: str | None = None  # the file's choice; None: the study runs every definition
    eq19: Eq19 | None = None
    section_search: SectionSearch | None = None
    figures: tuple[tuple[str, str], ...] = ()
    files: tuple[tuple[str, str], ...] = ()

    def gamma(self, params, slab: HollowSlab | None = None) -> float:
        b = params.bridge
        shear = b.youngs_modulus_Pa / (2.0 * (1.0 + self.poisson_ratio))
        return stiffness_parameter(slab or self.slab, b.span_m, b.youngs_modulus_Pa, shear)

    def deck(self, params, case: LoadCase, joint: str = "hinged") -> Deck:
        """The deck of identical slabs of this section (EI = E I, GJ = G I_T, m = density A, I_p = density
        (I_y + I_z), G = E / (2 (1 + nu))), the vehicle placed as the case says."""
        b, slab, n = params.bridge, self.slab, self.slab_count
        shear = b.youngs_modulus_Pa / (2.0 * (1.0 + self.poisson_ratio))
        return Deck((slab.width_m,) * n, (b.youngs_modulus_Pa * slab.second_moment_of_area_m4,) * n,
                    (shear * slab.torsion_constant_m4,) * n, (b.density_kg_m3 * slab.area_m2,) * n,
                    (b.density_kg_m3 * slab.polar_moment_of_area_m4,) * n, joint,
                    self.placement(case).centre_y_m, self.vehicle_track_m)

    def placement(self, case: LoadCase, slab: HollowSlab | None = None) -> VehiclePlacement:
        width = (slab or self.slab).width_m
        return VehiclePlacement(case.placement.centre_y_m(width, self.vehicle_track_m), self.vehicle_track_m)

    def coefficients(self, params, definition: str | None = None, slab: HollowSlab | None = None) -> dict[str, float]:
        """{case name: phi of its slab} under a phi definition (default the file's): given per slab, or by
        the hinged-slab method for the file's section (or `slab`, in a section search)."""
        definition = definition or self.phi_definition or DEFAULT_PHI_DEFINITION
        section = slab or self.slab
        eta = influence_matrix(self.slab_count, self.gamma(params, section))
        result = {}
        for case in self.cases:
            if case.given_coefficients:
                result[case.name] = case.given_coefficients[case.slab - 1]
                continue
            placement = self.placement(case, section)
            distribution_coefficient(eta, section.width_m, case.slab, placement)  # the wheels on the deck
            result[case.name] = coefficient(definition, eta, section.width_m, case.slab, placement.centre_y_m,
                                            self.vehicle_track_m, self.edge_clearance_m or 0.0)
        return result
