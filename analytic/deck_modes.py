"""The deck's free vibration and static response, harmonic by harmonic (models/deck.py's deck).

Every slab is uniform and simply supported over l, so each harmonic sin(k pi x / l) separates: slab i's
deflection w_i(x) = sum_k W_ik sin(k pi x / l) and twist theta_i(x) = sum_k T_ik sin(k pi x / l). Per
harmonic, with lambda = k pi / l and the amplitudes a = [W_1, T_1, .., W_n, T_n]:

    kinetic energy   (l/2) a'^T D_m a',      D_m = diag(m_i, I_p,i)
    strain energy    (l/2) a^T D_k a,        D_k = diag(EI_i lambda^4, GJ_i lambda^2)

and the joints are linear constraints C a = 0 (the same for every harmonic): a hinged joint makes the
edges' deflections equal, w_i + (b_i / 2) theta_i = w_(i+1) - (b_(i+1) / 2) theta_(i+1); a rigid one also
the twists. With a = T r (T an orthonormal basis of C's null space) each harmonic is the small symmetric
eigenproblem (T^T D_k T) r = omega^2 (T^T D_m T) r: n + 1 modes per harmonic for hinged slabs, 2 for
rigid joints. The mode shapes are scaled to unit generalised mass, (l/2) a^T D_m a = 1 [kg].

A point load P at (x_p, y_p) on slab j does the work P sin(k pi x_p / l) (W_jk + (y_p - yc_j) T_jk) per
harmonic: its static response per harmonic is a = T (T^T (l/2) D_k T)^-1 T^T g P sin(k pi x_p / l).
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg

STATIC_HARMONICS = 4001  # the static series: a point load's mid-span moment converges like 1/k (4e-4 here)


@dataclass(frozen=True)
class DeckModes:
    """The deck's modes up to a harmonic count, sorted by frequency.

    harmonic[n]: k of mode n; omega_rad_s[n]; shapes[n]: [W_1, T_1, .., W_n, T_n] at unit generalised mass.
    """

    span_m: float
    harmonic: np.ndarray
    omega_rad_s: np.ndarray
    shapes: np.ndarray

    @property
    def count(self) -> int:
        return len(self.omega_rad_s)

    def point_values(self, deck, x_m: float, y_m: float) -> np.ndarray:
        """Every mode's deflection [m per unit modal coordinate] at (x, y) of the deck."""
        return np.sin(self.harmonic * np.pi * x_m / self.span_m) * (self.shapes @ load_vector(deck, y_m))

    def slab_rows(self, deck, x_m: float) -> tuple[np.ndarray, np.ndarray]:
        """(deflection, sagging moment) of each slab's axis at x per unit modal coordinate, (slabs, modes):
        sin(k pi x / l) W_i and EI_i lambda^2 sin(k pi x / l) W_i."""
        wavenumber = self.harmonic * np.pi / self.span_m
        along = np.sin(wavenumber * x_m)
        deflection = (self.shapes[:, 0::2] * along[:, None]).T
        stiffness = np.asarray(deck.slab_bending_stiffnesses_Nm2)[:, None]
        return deflection, stiffness * deflection * wavenumber[None, :] ** 2


def constraint_matrix(deck) -> np.ndarray:
    """C of C a = 0: one row per hinged joint (edge deflections equal), two per rigid one (and the twists)."""
    n = deck.slab_count
    widths = deck.slab_widths_m
    rows = []
    for j in range(n - 1):
        row = np.zeros(2 * n)
        row[[2 * j, 2 * j + 1, 2 * j + 2, 2 * j + 3]] = [1.0, widths[j] / 2.0, -1.0, widths[j + 1] / 2.0]
        rows.append(row)
        if deck.joint == "rigid":
            twist = np.zeros(2 * n)
            twist[[2 * j + 1, 2 * j + 3]] = [1.0, -1.0]
            rows.append(twist)
    return np.array(rows)


def load_vector(deck, y_m: float) -> np.ndarray:
    """g of a unit point load at y: 1 on its slab's W and (y - yc) on its T (the work per unit amplitude)."""
    slab = deck.slab_at(y_m)
    g = np.zeros(2 * deck.slab_count)
    g[2 * slab], g[2 * slab + 1] = 1.0, y_m - deck.centres_y_m[slab]
    return g


def _reduced_terms(deck):
    """(T, T^T D_m T, T^T diag(EI, 0) T, T^T diag(0, GJ) T): D_k = lambda^4 (bending) + lambda^2 (torsion)."""
    basis = scipy.linalg.null_space(constraint_matrix(deck))
    mass = np.ravel(np.column_stack([deck.slab_masses_kg_m, deck.slab_polar_inertias_kg_m]))
    bending = np.ravel(np.column_stack([deck.slab_bending_stiffnesses_Nm2, np.zeros(deck.slab_count)]))
    torsion = np.ravel(np.column_stack([np.zeros(deck.slab_count), deck.slab_torsional_stiffnesses_Nm2]))
    reduce = lambda diagonal: basis.T @ (diagonal[:, None] * basis)  # noqa: E731
    return basis, reduce(mass), reduce(bending), reduce(torsion)


def deck_modes(deck, span_m: float, harmonic_count: int) -> DeckModes:
    """The modes of harmonics 1..harmonic_count (every mode of each), sorted by frequency."""
    if not isinstance(harmonic_count, int) or harmonic_count < 1:
        raise ValueError(f"harmonic_count = {harmonic_count!r}: expected a whole number >= 1")
    basis, mass, bending, torsion = _reduced_terms(deck)
    harmonics, omegas, shapes = [], [], []
    for k in range(1, harmonic_count + 1):
        wavenumber = k * np.pi / span_m
        squares, vectors = scipy.linalg.eigh(wavenumber**4 * bending + wavenumber**2 * torsion, mass)
        harmonics += [k] * len(squares)
        omegas.append(np.sqrt(squares))
        shapes.append((basis @ vectors).T / np.sqrt(span_m / 2.0))
    order = np.argsort(np.concatenate(omegas), kind="stable")
    return DeckModes(span_m, np.array(harmonics)[order], np.concatenate(omegas)[order],
                     np.vstack(shapes)[order])


def _harmonic_solutions(deck, span_m: float, y_values, harmonics: int):
    """(wavenumbers lambda_k, the reduced basis T, the loads h = T^T g(y) (r, line), S_k^-1 h (k, r, line)): each
    harmonic's static solution for a unit point load on each line y, S_k = (l / 2)(lambda_k^4 B + lambda_k^2 J)."""
    basis, _, bending, torsion = _reduced_terms(deck)
    wavenumber = np.arange(1, harmonics + 1) * np.pi / span_m
    stiffness = (span_m / 2.0) * (wavenumber[:, None, None] ** 4 * bending + wavenumber[:, None, None] ** 2 * torsion)
    loads = np.array([basis.T @ load_vector(deck, y) for y in y_values]).T
    return wavenumber, basis, loads, np.linalg.solve(stiffness, np.broadcast_to(loads, (harmonics,) + loads.shape))


def static_influence(deck, span_m: float, x_m: float, y_values, harmonics: int = STATIC_HARMONICS):
    """(deflection, moment) coefficients of each slab's axis at x per unit point load on the lines y_values,
    arrays (harmonic k, slab, line): a load P at (x_p, y_j) gives slab i P sum_k sin(k pi x_p / l) c[k, i, j]
    (the harmonic series up to `harmonics`; deflection [m/N] down, sagging moment [N m/N])."""
    wavenumber, basis, _, reduced = _harmonic_solutions(deck, span_m, y_values, harmonics)
    amplitudes = np.einsum("ar,krl->kal", basis, reduced)[:, 0::2, :]                     # (k, slabs, lines)
    deflection = amplitudes * np.sin(wavenumber * x_m)[:, None, None]
    moment = np.asarray(deck.slab_bending_stiffnesses_Nm2)[None, :, None] * deflection * wavenumber[:, None, None] ** 2
    return deflection, moment


def point_flexibility(deck, span_m: float, points, harmonics: int = STATIC_HARMONICS) -> np.ndarray:
    """G [m/N]: the static deflection (down) at point j = (x_j, y_j) of the deck (its slab's axis deflection plus
    the twist's lever y_j - y_c) per unit point load (down) at point i, from the harmonic series:
    G_ji = sum_k sin(k pi x_j / l) sin(k pi x_i / l) h_j^T S_k^-1 h_i, h = T^T g(y) (load_vector), S_k the
    harmonic's reduced stiffness (l / 2)(lambda_k^4 B + lambda_k^2 J). Symmetric (Maxwell)."""
    wavenumber, _, loads, reduced = _harmonic_solutions(deck, span_m, [y for _, y in points], harmonics)
    along = np.sin(np.multiply.outer(wavenumber, [x for x, _ in points]))                   # (k, points)
    return np.einsum("kj,rj,kri,ki->ji", along, loads, reduced, along)


def static_slab_response(deck, span_m: float, x_m: float, loads, harmonics: int = STATIC_HARMONICS):
    """(deflection [m], sagging moment [N m]) of each slab's axis at x under unit point loads at
    loads = [(x_p, y_p), ...], shape (slabs, loads), from the harmonic series up to `harmonics`."""
    deflection, moment = static_influence(deck, span_m, x_m, [y for _, y in loads], harmonics)
    along = np.sin(np.multiply.outer(np.arange(1, harmonics + 1) * np.pi / span_m, [x for x, _ in loads]))  # (k, loads)
    return np.einsum("kil,kl->il", deflection, along), np.einsum("kil,kl->il", moment, along)
