"""The test-plan study: what a bump test identifies, the bump-height window, and how sure its upper end is.

For a bump height h the fast corrected method (`mechanics`) gives the accelerations at the
sensor stations for the record after the landing. The identification window is the
linear free decay: it starts IMPACT_SKIP_S after the last tire contact change (both
wheels then stay on the deck) and ends the sensor's record length after the rear
tire's first landing.
f1, zeta1 are the identified pole nearest the coupled bridge mode (coupled_modes.py):
noise-free, then over noise realisations by ERA (the h_min search) and by pyOMA2's
SSI-cov and ERA at the test height. h_min is the smallest height whose identification
meets the criterion (sensing.py); the window is [h_min, h_lim x margin], h_lim the
lowest engine limit height (or the corrected method's if no engine reached it). One
engine confirms: its record at the test height is identified the same way.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from models.height_bound import height_bound

from compare.test_plan.coupled_modes import bare_bridge_modes, bridge_mode, coupled_modes, second_bridge_mode
from compare.test_plan.sensing import ANTI_ALIAS_FRACTION
from compare.registry import GUIDE_MODEL, model_runner
from compare.flags import contact_flags
from compare.test_plan.identification import era, nearest, ssi_cov
from compare.test_plan.sensing import Criterion, SensorModel

IMPACT_SKIP_S = 0.1      # the identification window starts this long after the first landing
SEARCH_LOW_M = 1e-3      # h_min is searched between this and the window's top (log bisection)
SEARCH_STEPS = 6      # h_min to about 10 %
NO_LIMIT_SEARCH_M = 0.5  # without a limit height (no design moment, or none reached) h_min is sought up to 0.5 m
ERA_ORDER = 24
FINAL_REALISATIONS = 20  # SSI-cov and ERA realisations at the test height
QUICK_FINAL_REALISATIONS = 6  # a quick run's (a preview: its scatter is coarse, the report says how many)
NATIVE_RATE_FACTOR = 4   # the method's record is computed at 4 fs, with the girder modes below fs


@dataclass(frozen=True)
class PlanInputs:
    params: object
    sensor: SensorModel = SensorModel()
    criterion: Criterion = Criterion()
    engine: str = "exudyn"
    design_moment_Nm: float | None = None
    design_moment_source: str = ""
    margin: float = 1.0
    quick: bool = False
    seed: int = 0

    @property
    def final_realisations(self) -> int:
        return QUICK_FINAL_REALISATIONS if self.quick else FINAL_REALISATIONS

    def stations(self) -> tuple[float, float]:
        span = self.params.bridge.span_m
        return span / 2.0, span / 4.0


def record_modes(params, sampling_rate_Hz: float) -> int:
    """The girder modes below the sampling rate (the band an accelerometer record can hold, and some)."""
    return max(2, sum(1 for n in range(1, 200) if params.bridge.natural_frequency_rad_s(n) / (2 * np.pi) < sampling_rate_Hz))


def method_record(inputs: PlanInputs, height_m: float):
    """The corrected method's response with the station accelerations, at NATIVE_RATE_FACTOR fs."""
    fs = inputs.sensor.sampling_rate_Hz
    run = model_runner(GUIDE_MODEL, mode_count=record_modes(inputs.params, fs),
                       output_step_s=1.0 / (NATIVE_RATE_FACTOR * fs), duration_s=2.0 + inputs.sensor.record_length_s,
                       acceleration_stations_m=inputs.stations())
    return run(inputs.params, height_m)


def window_start_s(response) -> float:
    """IMPACT_SKIP_S after the last landing or lift-off of either tire (or after the first landing)."""
    contact = response.contact
    changes = [contact.first_landing_s or 0.0]
    for tire in contact.tires:
        changes += list(tire.landings_s) + list(tire.liftoffs_s)
    return max(changes) + IMPACT_SKIP_S


def window(response, inputs: PlanInputs) -> np.ndarray:
    """(samples, channels) of the station accelerations as the sensors acquire them, in the window."""
    names = [n for n in response.sensors if n.startswith("acceleration")]
    times, samples = inputs.sensor.acquire(response.time_s, np.column_stack([response.sensors[n] for n in names]))
    end = (response.contact.first_landing_s or 0.0) + inputs.sensor.record_length_s
    chosen = (times >= window_start_s(response)) & (times <= end)
    return samples[chosen]


def first_mode(signals, fs: float, target_Hz: float, estimator: str = "era"):
    """(f, zeta) of the pole nearest target_Hz, or None."""
    poles = era(signals, fs, ERA_ORDER) if estimator == "era" else ssi_cov(signals, fs, [target_Hz])
    found = nearest(poles, target_Hz)
    return None if found is None else (found.frequency_Hz, found.damping_ratio)


def usable(inputs: PlanInputs, height_m: float, target_Hz: float) -> bool:
    """The criterion at h by ERA over the realisations, against ERA's noise-free values."""
    signals = window(method_record(inputs, height_m), inputs)
    fs = inputs.sensor.sampling_rate_Hz
    reference = first_mode(signals, fs, target_Hz)
    if reference is None:
        return False
    found = [first_mode(noisy, fs, target_Hz)
             for noisy in inputs.sensor.realisations(signals, inputs.criterion.realisations, inputs.seed)]
    return inputs.criterion.passes(reference, found)


def lowest_usable_height(inputs: PlanInputs, target_Hz: float, top_m: float) -> float | None:
    """h_min by bisection in log h between SEARCH_LOW_M and top_m (None if even top_m is not usable)."""
    if usable(inputs, SEARCH_LOW_M, target_Hz):
        return SEARCH_LOW_M
    if not usable(inputs, top_m, target_Hz):
        return None
    low, high = np.log(SEARCH_LOW_M), np.log(top_m)
    for _ in range(SEARCH_STEPS):
        middle = 0.5 * (low + high)
        low, high = (low, middle) if usable(inputs, float(np.exp(middle)), target_Hz) else (middle, high)
    return float(np.exp(high))


def scatter(inputs: PlanInputs, signals, target_Hz: float, estimator: str) -> dict:
    """Noise-free value and mean / standard deviation over inputs.final_realisations noisy copies."""
    fs = inputs.sensor.sampling_rate_Hz
    clean = first_mode(signals, fs, target_Hz, estimator)
    found = [first_mode(noisy, fs, target_Hz, estimator)
             for noisy in inputs.sensor.realisations(signals, inputs.final_realisations, inputs.seed + 1)]
    values = np.array([f for f in found if f is not None]) if any(found) else np.empty((0, 2))
    return {"estimator": estimator, "noise_free": clean, "identified": len(values), "realisations": len(found),
            "frequency_Hz": _stats(values[:, 0]) if len(values) else None,
            "damping_ratio": _stats(values[:, 1]) if len(values) else None}


def _stats(values) -> dict:
    return {"mean": float(np.mean(values)), "std": float(np.std(values))}


def spectrum(signals, fs: float) -> dict:
    """Welch power spectral density of the first channel (mid-span) [(m/s^2)^2/Hz]."""
    from scipy.signal import welch

    frequencies, density = welch(signals[:, 0], fs=fs, nperseg=min(len(signals), 1024))
    return {"frequency_Hz": frequencies, "psd": density}


def run_test_plan(inputs: PlanInputs, limit_height_m: float | None, progress) -> dict:
    """The study's data; limit_height_m: the verified h_lim (None: no design moment or none reached)."""
    params = inputs.params
    bare = bare_bridge_modes(params)
    coupled = coupled_modes(params)
    target = bridge_mode(coupled, bare[0]["frequency_Hz"])
    bound = height_bound(params).height_m  # h_min is searched below the window's top, never beyond the models' range
    top = min(limit_height_m * inputs.margin, bound) if limit_height_m else min(NO_LIMIT_SEARCH_M, bound)
    progress(f"test plan: h_min search ({inputs.criterion.realisations} noise realisations per height, ERA)")
    h_min = lowest_usable_height(inputs, target["frequency_Hz"], top)
    window_m = [h_min, limit_height_m * inputs.margin] if (h_min and limit_height_m and h_min <= top) else None
    h_test = window_m[1] if window_m else (h_min or top)
    progress(f"test plan: identification at h = {h_test:.3f} m (SSI-cov and ERA)")
    record = method_record(inputs, h_test)
    signals = window(record, inputs)
    identified = {name: scatter(inputs, signals, target["frequency_Hz"], name) for name in ("ssi_cov", "era")}
    second = second_bridge_mode(coupled, bare[0]["frequency_Hz"], ANTI_ALIAS_FRACTION * inputs.sensor.sampling_rate_Hz)
    identified_second = ({name: scatter(inputs, signals, second["frequency_Hz"], name) for name in ("ssi_cov", "era")}
                         if second else None)
    progress(f"test plan: {inputs.engine} record at h = {h_test:.3f} m (confirmation)")
    confirmation = engine_confirmation(inputs, h_test, target["frequency_Hz"])
    return {
        "bare_bridge": bare, "coupled": coupled, "coupled_bridge_mode": target, "search_up_to_m": top,
        "h_min_m": h_min, "limit_height_m": limit_height_m, "margin": inputs.margin, "bump_height_window_m": window_m,
        "test_height_m": h_test, "identified": identified, "engine_confirmation": confirmation,
        "coupled_second_mode": second, "identified_second": identified_second,
        "wheel_lift_off_in_record": record.contact.wheels_leaving_deck,
        "record": {"time_s": record.time_s, **{k: v for k, v in record.sensors.items()}},
        "record_first_landing_s": record.contact.first_landing_s,
        "noise_std_m_s2": inputs.sensor.noise_std, "spectrum": spectrum(signals, inputs.sensor.sampling_rate_Hz),
        "sensor": dataclasses.asdict(inputs.sensor), "criterion": dataclasses.asdict(inputs.criterion),
    }


def engine_confirmation(inputs: PlanInputs, height_m: float, target_Hz: float) -> dict:
    """One engine's record at the test height, identified (noise-free) by ERA and SSI-cov."""
    duration = 2.0 + inputs.sensor.record_length_s
    run = model_runner(inputs.engine, inputs.quick, duration_s=duration, acceleration_stations_m=inputs.stations())
    response = run(inputs.params, height_m)
    signals = window(response, inputs)
    fs = inputs.sensor.sampling_rate_Hz
    return {"engine": inputs.engine, "height_m": height_m,
            "era": first_mode(signals, fs, target_Hz), "ssi_cov": first_mode(signals, fs, target_Hz, "ssi_cov"),
            "flags": contact_flags({inputs.engine: {height_m: response}})}
