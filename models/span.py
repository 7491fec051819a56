"""Outputs along the whole span, and the design-moment envelope they are judged against.

Stations: every l / SPAN_DIVISIONS from the pin (supports included) plus each axle's position
at rest (c and c + a). A model asked for span outputs (settings span_outputs = True) gives
the deflection [m, down] and the girder's bending moment [N m, sagging] at every station
and time, as SpanHistories; CSV columns "span_deflection_m@x{x}" and "span_moment_Nm@x{x}".

The design envelope M_d(x) of Eq. 18 along the span (bridge.design_moment_envelope):
- "midspan" (the default without a table): only the mid-span design moment M_s is given,
  Eq. 18 is judged at mid-span (the paper's reading);
- "constant": M_d(x) = M_s at every section;
- "parabolic": M_d(x) = M_s 4 x (l - x) / l^2, the shape of a uniform load's moment, zero at the
  supports (the supports themselves are not judged: 0 / 0);
- "table" (the default when the table is given): linear between the points of
  bridge.design_moment_envelope_x_m and bridge.design_moment_envelope_Nm; stations outside
  the table are not judged.
M_s and the table are the vehicle-induced (live-load) design moments, as Eq. 18's.
"""

from dataclasses import dataclass

import numpy as np

SPAN_DIVISIONS = 20


def span_stations_m(params, divisions: int = SPAN_DIVISIONS) -> np.ndarray:
    """Every l / divisions from 0 to l, with the rear and front axle positions at rest."""
    span = params.bridge.span_m
    points = np.concatenate([np.linspace(0.0, span, divisions + 1), [params.rear_axle_x_m, params.front_axle_x_m]])
    points = np.unique(np.round(points, 12))
    return points[(points >= 0.0) & (points <= span)]


def station_label(x_m: float) -> str:
    return f"x{float(x_m):.4g}"


@dataclass(frozen=True)
class SpanHistories:
    """Deflection [m, down] and moment [N m, sagging] at each station (columns) and time (rows)."""

    stations_m: np.ndarray
    deflection_m: np.ndarray
    moment_Nm: np.ndarray
    vehicle_m: dict | None = None  # {"front_wheel_m", "rear_wheel_m", "body_front_m", "body_rear_m"}: the wheel
    #                                centres and the body above each axle, down, from the level unloaded reference

    def __post_init__(self):
        for name in ("deflection_m", "moment_Nm"):
            values = getattr(self, name)
            if values.ndim != 2 or values.shape[1] != len(self.stations_m):
                raise ValueError(f"SpanHistories.{name} has shape {values.shape}: expected (time, "
                                 f"{len(self.stations_m)} stations)")
            if not np.all(np.isfinite(values)):
                raise ValueError(f"SpanHistories.{name} is not finite")

    def columns(self) -> dict[str, np.ndarray]:
        result = {}
        for j, x in enumerate(self.stations_m):
            result[f"span_deflection_m@{station_label(x)}"] = self.deflection_m[:, j]
            result[f"span_moment_Nm@{station_label(x)}"] = self.moment_Nm[:, j]
        return result

    def envelope(self) -> dict[str, list[float]]:
        """Per station: the largest sagging and hogging moment [N m] and the largest deflection [m]."""
        return {"stations_m": self.stations_m.tolist(), "max_moment_Nm": self.moment_Nm.max(axis=0).tolist(),
                "min_moment_Nm": self.moment_Nm.min(axis=0).tolist(),
                "max_deflection_m": self.deflection_m.max(axis=0).tolist()}


def interpolated(nodes_m, values, x_m) -> np.ndarray:
    """values (time, node) given at the positions nodes_m (increasing), linear at x_m: (time, len(x_m))."""
    nodes, values, x = np.asarray(nodes_m, float), np.asarray(values, float), np.asarray(x_m, float)
    right = np.clip(np.searchsorted(nodes, x, side="right"), 1, len(nodes) - 1)
    weight = (x - nodes[right - 1]) / (nodes[right] - nodes[right - 1])
    return values[:, right - 1] * (1.0 - weight) + values[:, right] * weight


def envelope_kind(params) -> str:
    b = params.bridge
    if b.design_moment_envelope is not None:
        return b.design_moment_envelope
    return "table" if b.design_moment_envelope_x_m is not None else "midspan"


def design_moments_Nm(params, stations_m, midspan_design_Nm: float | None) -> np.ndarray | None:
    """M_d at each station (NaN where a station is not judged), or None when only mid-span is judged."""
    kind = envelope_kind(params)
    x = np.asarray(stations_m, float)
    span = params.bridge.span_m
    if kind == "midspan":
        return None
    if kind == "table":
        b = params.bridge
        table_x, table_m = np.asarray(b.design_moment_envelope_x_m), np.asarray(b.design_moment_envelope_Nm)
        values = np.interp(x, table_x, table_m)
        return np.where((x >= table_x[0]) & (x <= table_x[-1]), values, np.nan)
    if midspan_design_Nm is None:
        return None
    if kind == "constant":
        return np.full_like(x, midspan_design_Nm)
    shape = 4.0 * x * (span - x) / span**2
    return np.where((x > 0) & (x < span), midspan_design_Nm * shape, np.nan)
