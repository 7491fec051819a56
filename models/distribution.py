"""Load transverse distribution coefficients of a slab from the hinged-slab influence matrix: named definitions.

The hinge-jointed slab method gives eta[i, k], the share slab k carries of a unit
half-sine line load on slab i (models/slab_bridge.py). Slab k's influence line eta_k(y)
is interpolated linearly between the slab centres and held constant from the outer
centres to the deck edges. A vehicle has two wheel lines a track width w apart, each
carrying half its load. "The load transverse distribution coefficient" then has more
than one meaning in the method's practice (physics.md point 17):

- wheel_lines: phi_k = 1/2 sum_j eta_k(y_j) with the vehicle where the case puts it;
- own_ordinate: phi_k = eta_kk, the share of a unit load on the slab's own centre line
  (the influence line's ordinate at its own slab, a single line load);
- most_unfavourable: phi_k = max over vehicle positions of 1/2 sum_j eta_k(y_j), the
  wheel lines at least the edge clearance from the deck edges: the design placement
  of the method (the vehicle moved across the deck to the worst place for slab k).

All three use the same influence matrix.
"""

import numpy as np

PHI_DEFINITIONS = {
    "wheel_lines": "phi_k = 1/2 sum over the two wheel lines of eta_k(y), the vehicle at the case's position",
    "own_ordinate": "phi_k = eta_kk: the share slab k carries of a unit load on its own centre line",
    "most_unfavourable": "phi_k = max over the vehicle's positions (wheel lines at least the edge clearance from the "
                         "deck edges) of 1/2 sum over the wheel lines of eta_k(y)",
}
DEFAULT_PHI_DEFINITION = "wheel_lines"


def influence_line(eta: np.ndarray, slab_width_m: float, slab: int):
    """eta_k(y) for slab k (1-based): a function of the positions y [m] from the deck edge at slab 1."""
    count = eta.shape[0]
    centres = (np.arange(count) + 0.5) * slab_width_m
    ordinates = eta[:, slab - 1]  # eta[i, k]: load on slab i, share of slab k
    return lambda y: np.interp(y, centres, ordinates)


def wheel_lines_coefficient(eta, slab_width_m, slab, centre_y_m, track_m) -> float:
    line = influence_line(eta, slab_width_m, slab)
    return float(0.5 * (line(centre_y_m - track_m / 2.0) + line(centre_y_m + track_m / 2.0)))


def most_unfavourable_coefficient(eta, slab_width_m, slab, track_m, clearance_m) -> tuple[float, float]:
    """(max over the vehicle centre of the wheel-lines coefficient, the centre y [m] where it occurs).

    1/2 (eta(y - w/2) + eta(y + w/2)) is piecewise linear in y, so its maximum lies at a
    bound or where a wheel line crosses a slab centre: those candidates are checked exactly.
    """
    count = eta.shape[0]
    deck = count * slab_width_m
    low, high = clearance_m + track_m / 2.0, deck - clearance_m - track_m / 2.0
    if low > high:
        raise ValueError(f"a vehicle of track {track_m} m with {clearance_m} m edge clearance does not fit on the "
                         f"{deck} m deck")
    centres = (np.arange(count) + 0.5) * slab_width_m
    candidates = np.concatenate([[low, high], centres - track_m / 2.0, centres + track_m / 2.0])
    candidates = candidates[(candidates >= low) & (candidates <= high)]
    values = [wheel_lines_coefficient(eta, slab_width_m, slab, y, track_m) for y in candidates]
    best = int(np.argmax(values))
    return values[best], float(candidates[best])


def coefficient(definition: str, eta, slab_width_m, slab, centre_y_m, track_m, clearance_m) -> float:
    """phi of slab `slab` under the named definition (PHI_DEFINITIONS)."""
    if definition == "wheel_lines":
        return wheel_lines_coefficient(eta, slab_width_m, slab, centre_y_m, track_m)
    if definition == "own_ordinate":
        return float(eta[slab - 1, slab - 1])
    if definition == "most_unfavourable":
        return most_unfavourable_coefficient(eta, slab_width_m, slab, track_m, clearance_m)[0]
    raise ValueError(f"phi definition {definition!r}: expected one of {', '.join(PHI_DEFINITIONS)}")
