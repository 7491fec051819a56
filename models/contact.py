"""What happened at each tire: landings, lift-offs, airborne time, peaks, validity flags.

A tire is in contact while its force is compressive (> 0). Event times are read from
sampled histories: a change of contact state between two samples is dated at their
midpoint (within half an output interval). A model that cannot separate (the linear
stage III of the method) keeps its tires attached; where such a tire's force would be
tensile, the intervals are reported instead (a real wheel would have left the deck).

Validity of the linear tire: a peak force above `force_ratio_max` times the static
tire load, or a peak compression above `compression_ratio_max` times the static
compression, is flagged as outside the linear tire's range (parameter keys
vehicle.tire_linear_force_ratio_max and vehicle.tire_linear_compression_ratio_max).
"""

from dataclasses import dataclass

import numpy as np

TIRES = ("front", "rear")


@dataclass(frozen=True)
class TireEvents:
    """One tire's contact history. Times in s from the model's t = 0, forces in N, compressions in m."""

    tire: str
    starts_in_contact: bool
    landings_s: tuple[float, ...]       # every change from out of contact to in contact
    liftoffs_s: tuple[float, ...]       # every change from in contact to out of contact
    end_s: float                        # the end of the history
    peak_force_N: float
    static_load_N: float
    peak_compression_m: float
    static_compression_m: float
    tensile_intervals_s: tuple[tuple[float, float], ...] = ()

    @property
    def first_landing_s(self) -> float | None:
        """0 for a tire that starts on the deck; None for one that never touches it."""
        if self.starts_in_contact:
            return 0.0
        return self.landings_s[0] if self.landings_s else None

    @property
    def relandings_s(self) -> tuple[float, ...]:
        """Landings after the first contact."""
        return self.landings_s if self.starts_in_contact else self.landings_s[1:]

    @property
    def airborne_intervals_s(self) -> tuple[tuple[float, float], ...]:
        """(lift-off, re-landing or end of history) after the first contact."""
        ends = list(self.relandings_s) + [self.end_s] * (len(self.liftoffs_s) - len(self.relandings_s))
        return tuple(zip(self.liftoffs_s, ends))

    @property
    def airborne_s(self) -> float:
        """Time off the deck after the first contact [s]."""
        return float(sum(end - start for start, end in self.airborne_intervals_s))

    @property
    def leaves_deck(self) -> bool:
        return bool(self.liftoffs_s)

    @property
    def peak_force_ratio(self) -> float:
        return self.peak_force_N / self.static_load_N

    @property
    def peak_compression_ratio(self) -> float:
        return self.peak_compression_m / self.static_compression_m

    def summary(self) -> dict:
        return {
            "first_landing_s": self.first_landing_s,
            "liftoff_s": list(self.liftoffs_s),
            "relanding_s": list(self.relandings_s),
            "airborne_s": self.airborne_s,
            "airborne_intervals_s": [list(item) for item in self.airborne_intervals_s],
            "peak_force_N": self.peak_force_N,
            "static_load_N": self.static_load_N,
            "peak_force_ratio": self.peak_force_ratio,
            "peak_compression_m": self.peak_compression_m,
            "static_compression_m": self.static_compression_m,
            "peak_compression_ratio": self.peak_compression_ratio,
            "tensile_intervals_s": [list(item) for item in self.tensile_intervals_s],
        }


@dataclass(frozen=True)
class ContactEvents:
    """Both tires, and the limits of the linear tire they are judged against."""

    front: TireEvents
    rear: TireEvents
    force_ratio_max: float
    compression_ratio_max: float

    @property
    def tires(self) -> tuple[TireEvents, TireEvents]:
        return self.front, self.rear

    @property
    def first_landing_s(self) -> float | None:
        """The rear tire's first landing: the time origin of every comparison."""
        return self.rear.first_landing_s

    @property
    def tensile_force_detected(self) -> bool:
        return any(tire.tensile_intervals_s for tire in self.tires)

    @property
    def wheels_leaving_deck(self) -> list[str]:
        return [tire.tire for tire in self.tires if tire.leaves_deck]

    def outside_linear_range(self) -> list[str]:
        """One sentence per tire and limit exceeded (empty if the linear tire holds)."""
        flags = []
        for tire in self.tires:
            if tire.peak_force_ratio > self.force_ratio_max:
                flags.append(f"{tire.tire} tire: peak force {tire.peak_force_ratio:.2f} x its static load "
                             f"(linear tire assumed up to {self.force_ratio_max:g} x)")
            if tire.peak_compression_ratio > self.compression_ratio_max:
                flags.append(f"{tire.tire} tire: peak compression {tire.peak_compression_ratio:.2f} x its static "
                             f"compression (linear tire assumed up to {self.compression_ratio_max:g} x)")
        return flags

    def summary(self) -> dict:
        return {
            "first_landing_s": self.first_landing_s,
            "front": self.front.summary(),
            "rear": self.rear.summary(),
            "wheels_leaving_deck": self.wheels_leaving_deck,
            "tensile_tire_force": self.tensile_force_detected,
            "outside_linear_tire_range": self.outside_linear_range(),
        }


def contact_events(params, times_s, forces_N, compressions_m, attached=()) -> ContactEvents:
    """ContactEvents from {"front": history, "rear": history} of tire forces and compressions.

    attached: the tires that cannot separate (a two-sided linear tire), whose tensile
    intervals are reported instead of lift-offs.
    """
    times = np.asarray(times_s, float)
    statics = dict(zip(TIRES, params.static_axle_loads_N()))
    static_compressions = dict(zip(TIRES, params.static_tire_compressions_m()))
    tires = {
        tire: tire_events(tire, times, np.asarray(forces_N[tire], float), np.asarray(compressions_m[tire], float),
                          statics[tire], static_compressions[tire], can_separate=tire not in attached)
        for tire in TIRES
    }
    v = params.vehicle
    return ContactEvents(tires["front"], tires["rear"], v.tire_linear_force_ratio_max,
                         v.tire_linear_compression_ratio_max)


def tire_events(tire: str, times_s: np.ndarray, force_N: np.ndarray, compression_m: np.ndarray,
                static_load_N: float, static_compression_m: float, can_separate: bool) -> TireEvents:
    """One tire's events; for a tire that cannot separate, its tensile intervals instead."""
    common = dict(tire=tire, end_s=float(times_s[-1]), peak_force_N=float(np.max(force_N)),
                  static_load_N=static_load_N, peak_compression_m=float(np.max(compression_m)),
                  static_compression_m=static_compression_m)
    if not can_separate:
        return TireEvents(starts_in_contact=True, landings_s=(), liftoffs_s=(),
                          tensile_intervals_s=tuple(negative_intervals(times_s, force_N)), **common)
    touching = force_N > 0.0
    changes = np.flatnonzero(np.diff(touching.astype(int)))
    midpoints = 0.5 * (times_s[changes] + times_s[changes + 1])
    landings = tuple(float(t) for t, i in zip(midpoints, changes) if touching[i + 1])
    liftoffs = tuple(float(t) for t, i in zip(midpoints, changes) if not touching[i + 1])
    return TireEvents(starts_in_contact=bool(touching[0]), landings_s=landings, liftoffs_s=liftoffs, **common)


def negative_intervals(times_s: np.ndarray, values: np.ndarray) -> list[tuple[float, float]]:
    """[(start, end), ...] of the sample runs where values < 0."""
    negative = np.concatenate([[False], values < 0, [False]])
    edges = np.flatnonzero(np.diff(negative.astype(int)))
    starts, ends = edges[::2], edges[1::2] - 1
    return [(float(times_s[s]), float(times_s[e])) for s, e in zip(starts, ends)]
