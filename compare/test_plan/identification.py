"""Frequencies and damping ratios from a free decay, by two independent estimators.

- ssi_cov: covariance-driven stochastic subspace identification by pyOMA2 (package
  pyoma-2, maintained, the standard of operational modal analysis), poles extracted at
  the frequencies of interest (its stationary MPE);
- era: the eigensystem realization algorithm (Juang and Pappa 1985) on the decay itself,
  written here in numpy: block Hankel matrices H0, H1 of the samples, H0 = U S V^T
  truncated to the model order, A = S^-1/2 U^T H1 V S^-1/2, poles z = eig(A),
  lambda = ln(z) fs, f = |lambda| / 2 pi, zeta = -Re(lambda) / |lambda|.

A free decay is the response to an initial state: both estimators see sums of damped
exponentials (SSI through the decay's correlation functions, which decay alike).
signals: array (samples, channels) sampled at fs [Hz].
"""

import logging
import os
from dataclasses import dataclass

import numpy as np

os.environ.setdefault("TQDM_DISABLE", "1")  # pyOMA2's progress bars: not in a report's log

ERA_BLOCK_ROWS = 40


@dataclass(frozen=True)
class Pole:
    frequency_Hz: float
    damping_ratio: float
    amplitude: float  # the mode's share of the signal (ERA: |C psi| |initial modal state|), for ranking


def era(signals: np.ndarray, fs: float, order: int, block_rows: int = ERA_BLOCK_ROWS) -> list[Pole]:
    """Stable, oscillating poles of an order-`order` realization, largest amplitude first."""
    y = np.atleast_2d(np.asarray(signals, float).T)  # (channels, samples)
    channels, samples = y.shape
    columns = samples - block_rows - 1
    if columns < order:
        raise ValueError(f"ERA: {samples} samples are too few for {block_rows} block rows and order {order}")
    hankel = np.vstack([y[:, i:i + columns + 1] for i in range(block_rows)])
    h0, h1 = hankel[:, :-1], hankel[:, 1:]
    u, s, vt = _leading_singular_triplets(h0, order)
    root = 1.0 / np.sqrt(s)
    a = (root[:, None] * (u.T @ h1 @ vt.T)) * root[None, :]
    z, psi = np.linalg.eig(a)
    c = (u[:channels] * np.sqrt(s)) @ psi          # output matrix in modal coordinates
    x0 = np.linalg.lstsq(psi, (np.sqrt(s)[:, None] * vt)[:, 0], rcond=None)[0]  # initial modal state
    poles = []
    for k, zk in enumerate(z):
        lam = np.log(zk) * fs
        if zk.imag <= 0 or abs(zk) >= 1:
            continue
        poles.append(Pole(abs(lam) / (2 * np.pi), -lam.real / abs(lam), float(np.linalg.norm(c[:, k]) * abs(x0[k]))))
    return sorted(poles, key=lambda p: -p.amplitude)


GRAM_CONDITION = 1e-8  # the Gram route while the kept s_k^2 >= this x s_1^2 (it loses digits as (s_1 / s_k)^2 eps)


def _leading_singular_triplets(h0: np.ndarray, order: int):
    """(U, s, V^T) of h0's `order` largest singular values, h0 = U S V^T truncated. The Hankel matrix is short
    and wide (block rows x channels against the samples): the eigenpairs of its Gram matrix h0 h0^T give U and
    s^2, V^T = S^-1 U^T h0, a fifth of the full SVD's time; where the kept s span more than GRAM_CONDITION in s^2
    (a noise-free decay, its model order above its modes), the SVD itself."""
    values, vectors = np.linalg.eigh(h0 @ h0.T)
    kept = np.argsort(values)[::-1][:order]
    if values[kept[-1]] >= GRAM_CONDITION * values[kept[0]] > 0:
        s = np.sqrt(values[kept])
        u = vectors[:, kept]
        return u, s, (u.T @ h0) / s[:, None]
    u, s, vt = np.linalg.svd(h0, full_matrices=False)
    return u[:, :order], s[:order], vt[:order]


def ssi_cov(signals: np.ndarray, fs: float, frequencies_Hz, max_order: int = 20, block_rows: int = 20) -> list[Pole]:
    """pyOMA2's SSI-cov poles nearest the given frequencies (its MPE at a fixed order: max_order)."""
    from pyoma2.algorithms import SSI
    from pyoma2.setup import SingleSetup

    _quiet("pyoma2")
    setup = SingleSetup(np.asarray(signals, float).reshape(len(signals), -1), fs=fs)
    ssi = SSI(name="ssicov", method="cov", br=block_rows, ordmax=max_order, calc_unc=False,
              hc={"xi_max": 0.9, "mpc_lim": 0.0, "mpd_lim": 1.0, "CoV_max": np.inf})
    setup.add_algorithms(ssi)
    setup.run_by_name("ssicov")
    setup.mpe("ssicov", sel_freq=list(frequencies_Hz), order_in=max_order, rtol=0.2)
    result = setup["ssicov"].result
    return [Pole(float(f), float(x), np.nan) for f, x in zip(np.atleast_1d(result.Fn), np.atleast_1d(result.Xi))]


def nearest(poles: list[Pole], frequency_Hz: float, rtol: float = 0.25) -> Pole | None:
    """The strongest pole within rtol of a frequency (the nearest where amplitudes are unknown), or None."""
    close = [p for p in poles if abs(p.frequency_Hz - frequency_Hz) <= rtol * frequency_Hz]
    if not close:
        return None
    if all(np.isfinite(p.amplitude) for p in close):
        return max(close, key=lambda p: p.amplitude)
    return min(close, key=lambda p: abs(p.frequency_Hz - frequency_Hz))


def _quiet(prefix: str) -> None:
    """pyOMA2 logs every step at INFO on its own module loggers: keep only errors."""
    for name in list(logging.root.manager.loggerDict):
        if name.startswith(prefix):
            logging.getLogger(name).setLevel(logging.ERROR)
