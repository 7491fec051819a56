"""What a bump test measures: the eigenvalues of the bridge with the truck standing on it, beside the bare bridge's.

With the vehicle on the deck (both tires in contact) the free decay is that of the coupled
linear system of the method (analytic/system.py): its modes mix the girder's with the
vehicle's (body bounce and pitch, wheel hop), the girder's frequencies drop by the added
mass and the suspension dampers add damping. Each coupled mode's girder participation is
the share of its modal kinetic energy in the girder's coordinates.
"""

import numpy as np

from analytic.system import BOTH_IN_CONTACT, VEHICLE_DOFS

from compare.registry import GUIDE_READING, method_model

MODES = 20


def bare_bridge_modes(params, count: int = 3, law: str = "mass_proportional") -> list[dict]:
    """f_n = omega_n / 2 pi and the damping ratio of mode n under the damping law (zeta on mode 1)."""
    b = params.bridge
    omega_1 = b.natural_frequency_rad_s(1)
    rows = []
    for n in range(1, count + 1):
        omega = b.natural_frequency_rad_s(n)
        zeta = b.damping_ratio * (omega_1 / omega if law == "mass_proportional" else omega / omega_1)
        rows.append({"mode": n, "frequency_Hz": omega / (2 * np.pi), "damping_ratio": zeta})
    return rows


def coupled_modes(params, mode_count: int = MODES) -> list[dict]:
    """Every oscillating mode of the truck standing on the bridge: frequency, damping ratio, girder share."""
    model = method_model(params, GUIDE_READING, mode_count=mode_count)
    system = model.system
    eigenvalues, vectors = np.linalg.eig(system.configuration(BOTH_IN_CONTACT).state_matrix)
    n = system.size
    rows = []
    for lam, vector in zip(eigenvalues, vectors.T):
        if lam.imag <= 0:
            continue
        velocity = np.abs(vector[n:]) ** 2 * np.diag(system.mass)
        rows.append({"frequency_Hz": abs(lam) / (2 * np.pi), "damping_ratio": -lam.real / abs(lam),
                     "girder_share": float(velocity[VEHICLE_DOFS:].sum() / velocity.sum())})
    return sorted(rows, key=lambda row: row["frequency_Hz"])


def second_bridge_mode(modes: list[dict], bare_first_Hz: float, band_Hz: float) -> dict | None:
    """The girder's second mode with the truck on: the lowest mode above 1.5 f_1 that is mostly the girder's
    (girder share above one half), if it lies in the band."""
    middle = [m for m in modes if 1.5 * bare_first_Hz < m["frequency_Hz"] < band_Hz and m["girder_share"] > 0.5]
    return min(middle, key=lambda m: m["frequency_Hz"]) if middle else None


def bridge_mode(modes: list[dict], bare_first_Hz: float) -> dict:
    """The coupled mode that is most the girder's first: the largest girder share below 1.5 f_1 (bare)."""
    low = [m for m in modes if m["frequency_Hz"] < 1.5 * bare_first_Hz]
    return max(low or modes, key=lambda m: m["girder_share"])
