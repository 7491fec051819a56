"""Peaks of a response that can be evaluated at any time, not only at its samples."""

import numpy as np

CANDIDATES = 3
POINTS_PER_INTERVAL = 16


def refined_maximum(signal, times_s: np.ndarray, samples: np.ndarray) -> tuple[float, float]:
    """(time, value) of the largest maximum of signal(t), refined between samples.

    signal maps an array of times to values. Around each of the CANDIDATES largest
    sampled maxima, the two neighbouring intervals are resampled
    POINTS_PER_INTERVAL times finer (one vectorised call), and the best fine sample
    is polished by the vertex of the parabola through it and its neighbours. The
    sampled maximum is a floor.
    """
    best = int(np.argmax(samples))
    if len(samples) < 3:
        return float(times_s[best]), float(samples[best])
    interior = np.flatnonzero((samples[1:-1] >= samples[:-2]) & (samples[1:-1] >= samples[2:])) + 1
    centres = interior[np.argsort(samples[interior])[::-1][:CANDIDATES]]
    if len(centres) == 0:
        return float(times_s[best]), float(samples[best])
    fractions = np.linspace(-1.0, 1.0, 2 * POINTS_PER_INTERVAL + 1)
    step = times_s[1] - times_s[0]
    fine_times = (times_s[centres][:, None] + fractions[None, :] * step).ravel()
    fine = np.asarray(signal(fine_times), float).reshape(len(centres), -1)
    row, column = np.unravel_index(np.argmax(fine), fine.shape)
    time, value = _parabola_vertex(fine_times.reshape(fine.shape)[row], fine[row], column)
    if value < samples[best]:
        return float(times_s[best]), float(samples[best])
    return time, value


def _parabola_vertex(times, values, index) -> tuple[float, float]:
    """Vertex of the parabola through samples index-1, index, index+1 (uniform spacing)."""
    if index == 0 or index == len(values) - 1:
        return float(times[index]), float(values[index])
    left, centre, right = values[index - 1:index + 2]
    curvature = left - 2.0 * centre + right
    if curvature >= 0:
        return float(times[index]), float(centre)
    shift = 0.5 * (left - right) / curvature
    spacing = times[index + 1] - times[index]
    return float(times[index] + shift * spacing), float(centre - 0.25 * (left - right) * shift)
