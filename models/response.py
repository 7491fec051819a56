"""The result type every model returns, so that compare/ never asks which model made it.

Sign conventions (all models):
- deflection: positive downward, total = vehicle's static part + dynamic part,
  the girder's self-weight excluded (as the paper reports it);
- bending moment: sagging positive, total = static + dynamic (Eq. 17);
- tire force: the whole vehicle's tire force, compression positive (a negative
  value is a tensile force, which a real tire cannot carry).
"""

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class ContactEvents:
    """What happened at the rear tire.

    first_landing_s: when the rear tire first touches the deck (0 for the analytic
    method, which starts at contact). liftoff_s / relanding_s: later separations and
    landings. tensile_intervals_s: (start, end, tire) where a tire force would be
    tensile; only a model that cannot separate (the analytic one) reports these.
    """

    first_landing_s: float | None
    peak_rear_tire_force_N: float
    liftoff_s: tuple[float, ...] = ()
    relanding_s: tuple[float, ...] = ()
    tensile_intervals_s: tuple[tuple[float, float, str], ...] = ()

    @property
    def tensile_force_detected(self) -> bool:
        return bool(self.tensile_intervals_s)

    def summary(self) -> dict:
        return {
            "first_landing_s": self.first_landing_s,
            "liftoff_s": list(self.liftoff_s),
            "relanding_s": list(self.relanding_s),
            "peak_rear_tire_force_N": self.peak_rear_tire_force_N,
            "tensile_tire_force": self.tensile_force_detected,
            "tensile_intervals_s": [list(item) for item in self.tensile_intervals_s],
        }


@dataclass(frozen=True)
class Response:
    """Mid-span histories and tire forces of one run of one model.

    The peaks may be sharper than the samples (a model that can evaluate its
    response between samples refines them), never smaller than the samples' max.
    """

    model: str
    height_m: float
    time_s: np.ndarray
    midspan_deflection_m: np.ndarray
    midspan_moment_Nm: np.ndarray
    front_tire_force_N: np.ndarray
    rear_tire_force_N: np.ndarray
    contact: ContactEvents
    peak_midspan_deflection_m: float
    peak_midspan_moment_Nm: float
    settings: dict = field(default_factory=dict)

    def __post_init__(self):
        length = len(self.time_s)
        for name in ("midspan_deflection_m", "midspan_moment_Nm", "front_tire_force_N", "rear_tire_force_N"):
            if len(getattr(self, name)) != length:
                raise ValueError(f"Response.{name} has {len(getattr(self, name))} samples, time_s has {length}")

    def summary(self) -> dict:
        """The JSON summary every model's command line prints."""
        return {
            "model": self.model,
            "height_m": self.height_m,
            "peak_midspan_deflection_m": self.peak_midspan_deflection_m,
            "peak_midspan_moment_Nm": self.peak_midspan_moment_Nm,
            "time_of_peak_deflection_s": float(self.time_s[np.argmax(self.midspan_deflection_m)]),
            "duration_s": float(self.time_s[-1]),
            "contact": self.contact.summary(),
            "settings": self.settings,
        }
