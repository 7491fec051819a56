"""The result type every model returns, so that compare/ never asks which model made it.

Sign conventions (all models):
- deflection: positive downward, total = vehicle's static part + dynamic part,
  the girder's self-weight excluded (as the paper reports it);
- bending moment: sagging positive, total = static + dynamic (Eq. 17);
- tire force: the whole vehicle's tire force, compression positive (a negative
  value is a tensile force, which a real tire cannot carry);
- tire compression: positive when compressed, from the unloaded tire; a negative
  value is the gap between a lifted wheel and the deck.
"""

from dataclasses import dataclass, field

import numpy as np

from .contact import ContactEvents
from .deck import SlabHistories
from .span import SpanHistories

HISTORIES = ("midspan_deflection_m", "midspan_moment_Nm", "front_tire_force_N", "rear_tire_force_N",
             "front_tire_compression_m", "rear_tire_compression_m")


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
    front_tire_compression_m: np.ndarray
    rear_tire_compression_m: np.ndarray
    contact: ContactEvents
    peak_midspan_deflection_m: float
    peak_midspan_moment_Nm: float
    settings: dict = field(default_factory=dict)
    sensors: dict = field(default_factory=dict)  # {column: samples}: models/sensors.py
    span: SpanHistories | None = None            # along the span, when the settings ask (models/span.py)
    slabs: SlabHistories | None = None           # every slab of a deck model (models/deck.py): the mid-span
                                                 # histories above are then its governing slab's

    def __post_init__(self):
        """Every history as long as time_s; every number finite (a NaN is a failure, never a result)."""
        length = len(self.time_s)
        for name in HISTORIES:
            if len(getattr(self, name)) != length:
                raise ValueError(f"Response.{name} has {len(getattr(self, name))} samples, time_s has {length}")
        for name in ("time_s", *HISTORIES, "peak_midspan_deflection_m", "peak_midspan_moment_Nm"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f"{self.model}: Response.{name} is not finite at h = {self.height_m} m (an overflow "
                                 "or a failed solve: a stiffness, mass or damping far outside a bridge's and a "
                                 "truck's ranges drives it; the parameters page lists what was given)")
        if self.span is not None and self.span.deflection_m.shape[0] != length:
            raise ValueError(f"{self.model}: span histories have {self.span.deflection_m.shape[0]} samples, time_s {length}")
        if self.slabs is not None and not (self.slabs.moment_Nm.shape[0] == length and np.all(np.isfinite(
                self.slabs.moment_Nm)) and np.all(np.isfinite(self.slabs.deflection_m))):
            raise ValueError(f"{self.model}: slab histories are not finite or not as long as time_s ({length})")
        for name, samples in self.sensors.items():
            if len(samples) != length or not np.all(np.isfinite(samples)):
                raise ValueError(f"{self.model}: sensor {name} has {len(samples)} samples (time_s {length}) or is not finite")

    def histories(self) -> dict[str, np.ndarray]:
        """{column name with unit: samples}, time first (the CSV columns)."""
        span = self.span.columns() if self.span is not None else {}
        slabs = self.slabs.columns() if self.slabs is not None else {}
        return {"time_s": self.time_s, **{name: getattr(self, name) for name in HISTORIES}, **self.sensors, **span,
                **slabs}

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
        } | ({"slabs": self.slabs.summary()} if self.slabs is not None else {})
