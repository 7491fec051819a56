"""Accelerometers and the criterion of a usable identification.

An accelerometer adds white noise of spectral density D [(m/s^2)/sqrt(Hz)] over its band
up to the Nyquist frequency fs/2: a sample's standard deviation is D sqrt(fs / 2). The
acquisition (acquire) is a data logger's: a zero-phase anti-aliasing low-pass
(Butterworth, order ANTI_ALIAS_ORDER, at ANTI_ALIAS_FRACTION fs) on a model's native
samples, then sampling at fs. The
identification is usable at a bump height if, over the noise realisations, at least
`share` of them identify f1 within `frequency_tolerance` and zeta1 within
`damping_tolerance` of the noise-free values (relative).

Typical noise densities (manufacturers' data sheets, order of magnitude; give your
sensor's own with --noise-density):
- piezoelectric seismic accelerometer (IEPE): about 1 ug/sqrt(Hz) = 9.81e-6 (m/s^2)/sqrt(Hz);
- low-noise MEMS accelerometer: about 25 ug/sqrt(Hz) = 2.45e-4 (m/s^2)/sqrt(Hz).
"""

from dataclasses import dataclass

import numpy as np

G = 9.81
SENSORS = {"piezoelectric": 1e-6 * G, "mems": 25e-6 * G}
ANTI_ALIAS_FRACTION = 0.4
ANTI_ALIAS_ORDER = 8


@dataclass(frozen=True)
class SensorModel:
    noise_density: float = SENSORS["piezoelectric"]  # (m/s^2)/sqrt(Hz)
    sampling_rate_Hz: float = 200.0
    record_length_s: float = 10.0                     # the free decay after the landing

    def __post_init__(self):
        for name in ("noise_density", "sampling_rate_Hz", "record_length_s"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} = {value!r}: expected a finite number > 0")

    @property
    def noise_std(self) -> float:
        """Standard deviation of one sample [m/s^2]: D sqrt(fs / 2)."""
        return self.noise_density * np.sqrt(self.sampling_rate_Hz / 2.0)

    def acquire(self, times_s: np.ndarray, native: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(sample times, samples (samples, channels)) at fs from native samples (rows: times_s, uniform)."""
        from scipy.signal import butter, sosfiltfilt

        native_rate = 1.0 / (times_s[1] - times_s[0])
        if native_rate < 2.0 * self.sampling_rate_Hz:
            raise ValueError(f"a record at {native_rate:.4g} Hz cannot be acquired at {self.sampling_rate_Hz} Hz")
        sos = butter(ANTI_ALIAS_ORDER, ANTI_ALIAS_FRACTION * self.sampling_rate_Hz, fs=native_rate, output="sos")
        filtered = sosfiltfilt(sos, native, axis=0)
        times = np.arange(times_s[0], times_s[-1], 1.0 / self.sampling_rate_Hz)
        return times, np.column_stack([np.interp(times, times_s, filtered[:, k]) for k in range(filtered.shape[1])])

    def realisations(self, signals: np.ndarray, count: int, seed: int = 0):
        """count noisy copies of signals (samples, channels); the same seed gives the same noise."""
        rng = np.random.default_rng(seed)
        for _ in range(count):
            yield signals + self.noise_std * rng.standard_normal(signals.shape)


@dataclass(frozen=True)
class Criterion:
    frequency_tolerance: float = 0.01
    damping_tolerance: float = 0.10
    share: float = 0.95
    realisations: int = 40

    def passes(self, reference: tuple[float, float], found: list) -> bool:
        """found: (f, zeta) per realisation, None where the mode was not identified."""
        f_ref, zeta_ref = reference
        good = sum(1 for item in found if item is not None and abs(item[0] / f_ref - 1) <= self.frequency_tolerance
                   and abs(item[1] / zeta_ref - 1) <= self.damping_tolerance)
        return good >= self.share * len(found)
