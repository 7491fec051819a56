"""Which hollow-slab sections reproduce the source's phi, under each phi definition, and their limit heights.

Scans the slab file's [section_search] ranges (width, depth, one wall thickness range
for webs and flanges, `points` values each): a slab of width b and depth d with webs
t_w and flanges t_f has one centred void (b - 2 t_w) x (d - 2 t_f). For each section
and phi definition (models/distribution.py) the coefficients of every case follow from
the same hinged-slab influence matrix; a section "reproduces" the source's phi where
the case that carries it is within phi_tolerance. For those, the girder takes the
section's I and A and the `paper` reading's limit heights of every case are computed;
the best section is the one closest (RMS) to the source's limit heights.

The paper reading's peak moment is exactly M_0 + D sqrt(h) (stage I's momentum goes as
sqrt(h), stages II-III are linear), monotonic in h with a single crossing, so
h_lim = ((M_s - M_0) / D)^2 from one response: the same number the first-crossing search
finds (a test checks it), three orders faster.
"""

import itertools

import numpy as np

from models.distribution import PHI_DEFINITIONS
from models.slab_bridge import HollowSlab

from compare.registry import method_model

SEARCH_READING = "paper"


def sections(search) -> list[HollowSlab]:
    """Every section of the grid with a void inside it."""
    grid = {key: np.linspace(*getattr(search, key), search.points) for key in ("width_m", "depth_m", "wall_m")}
    found = []
    for width, depth, web, flange in itertools.product(grid["width_m"], grid["depth_m"], grid["wall_m"], grid["wall_m"]):
        void_width, void_depth = width - 2 * web, depth - 2 * flange
        if void_width > 0 and void_depth > 0:
            found.append(HollowSlab(float(width), float(depth), float(void_width), float(void_depth)))
    return found


def with_section(params, slab: HollowSlab, phi: float):
    """The girder of one slab of this section, carrying phi of the vehicle."""
    return params.with_values({"bridge.second_moment_of_area_m4": slab.second_moment_of_area_m4,
                               "bridge.cross_section_area_m2": slab.area_m2, "bridge.distribution_coefficient": phi},
                              "the section search's slab")


def root_law_limit_height_m(params, design_Nm: float) -> float | None:
    """h_lim of the paper reading by M(h) = M_0 + D sqrt(h); None if M_s <= M_0 (exceeded at rest)."""
    model = method_model(params, SEARCH_READING)
    static = model.static_midspan()[1]
    per_root = model.peak_midspan_moment_Nm(1.0) - static
    if design_Nm <= static:
        return None
    return ((design_Nm - static) / per_root) ** 2


def search(params, bridge, design_Nm: float, definitions=tuple(PHI_DEFINITIONS)) -> dict:
    """For each definition: the sections reproducing the source's phi, their limit heights, the best one."""
    target_case = next((c for c in bridge.cases if c.paper_distribution_coefficient is not None), None)
    if bridge.section_search is None or target_case is None:
        return {}
    target = target_case.paper_distribution_coefficient
    given = [c.paper_limit_height_m for c in bridge.cases]
    scanned = sections(bridge.section_search)
    result = {"target_case": target_case.name, "target_phi": target, "sections_scanned": len(scanned),
              "tolerance": bridge.section_search.phi_tolerance, "definitions": {}}
    for definition in definitions:
        rows = []
        closest = None
        for slab in scanned:
            phis = bridge.coefficients(params, definition, slab)
            gap = abs(phis[target_case.name] - target)
            if closest is None or gap < closest[0]:
                closest = (gap, slab, phis)
            if gap <= bridge.section_search.phi_tolerance:
                heights = [root_law_limit_height_m(with_section(params, slab, phis[c.name]), design_Nm) for c in bridge.cases]
                rows.append({"section": _section(slab), "phi": [phis[c.name] for c in bridge.cases],
                             "limit_heights_m": heights, "rms_to_source_m": _rms(heights, given)})
        best = min((r for r in rows if r["rms_to_source_m"] is not None), key=lambda r: r["rms_to_source_m"], default=None)
        result["definitions"][definition] = {
            "matches": len(rows), "best": best, "matching": rows,
            "closest_phi": {"section": _section(closest[1]), "phi": [closest[2][c.name] for c in bridge.cases],
                            "gap": closest[0]},
        }
    return result


def _section(slab: HollowSlab) -> dict:
    return {"width_m": slab.width_m, "depth_m": slab.depth_m, "web_m": (slab.width_m - slab.void_width_m) / 2,
            "flange_m": (slab.depth_m - slab.void_depth_m) / 2, "I_m4": slab.second_moment_of_area_m4,
            "A_m2": slab.area_m2}


def _rms(heights, given) -> float | None:
    pairs = [(h, g) for h, g in zip(heights, given) if g is not None]
    if not pairs or any(h is None for h, _ in pairs):
        return None
    return float(np.sqrt(np.mean([(h - g) ** 2 for h, g in pairs])))
