"""Pieces shared by the Exudyn and MuJoCo models: mesh stations, contact events, results.

Both engines simulate the drop itself: a static state with the rear tire on the
obstacle of height h at x = c, then the obstacle is removed, the rear falls, lands on a
compression-only tire and the system rings down. The distribution coefficient phi is
carried by a beam of mass m/phi and stiffness EI/phi under the full wheel loads; the
girder's deflection is that beam's, its moment phi times that beam's (= EI kappa).
"""

import math

import numpy as np

from models.response import ContactEvents, Response


class EngineError(RuntimeError):
    """An engine failed; the message names the engine and the time it reached."""

    def __init__(self, engine: str, time_s: float, reason: str):
        super().__init__(f"{engine}: {reason} (simulation reached t = {time_s:.6g} s)")
        self.engine = engine
        self.time_s = time_s


def equivalent_beam(params) -> tuple[float, float]:
    """(mass per length [kg/m], bending stiffness [N m^2]) of the beam carrying full loads: m/phi, EI/phi."""
    b = params.bridge
    phi = b.distribution_coefficient
    return b.mass_per_length_kg_m / phi, b.bending_stiffness_Nm2 / phi


def check_axles_inside_span(params, engine: str) -> None:
    """The engines need both axles strictly inside the span (a wheel on a support loads nothing)."""
    span, rear, front = params.bridge.span_m, params.rear_axle_x_m, params.front_axle_x_m
    if not (0 < rear < span and 0 < front < span):
        raise ValueError(
            f"{engine}: axles at x = {rear} m and {front} m: expected both strictly inside (0, {span}) m"
        )


def stations_with_nodes_at(span_m: float, element_count: int, required_x_m) -> np.ndarray:
    """Node positions: element_count elements, nodes at 0, l and each required x.

    Each segment between required points gets elements in proportion to its length
    (at least one), uniform within the segment.
    """
    breaks = np.unique(np.concatenate([[0.0, span_m], np.asarray(required_x_m, float)]))
    lengths = np.diff(breaks)
    if element_count < len(lengths):
        raise ValueError(f"element_count = {element_count}: expected at least {len(lengths)} to put nodes at {list(breaks)}")
    counts = np.maximum(1, np.round(element_count * lengths / span_m).astype(int))
    counts[np.argmax(lengths)] += element_count - counts.sum()
    pieces = [np.linspace(a, b, n + 1)[:-1] for a, b, n in zip(breaks[:-1], breaks[1:], counts)]
    return np.concatenate(pieces + [[span_m]])


def contact_events(times_s: np.ndarray, rear_force_N: np.ndarray) -> ContactEvents:
    """Landing, lift-off and re-landing times from the rear tire force (> 0 in contact)."""
    touching = rear_force_N > 0.0
    changes = np.flatnonzero(np.diff(touching.astype(int)))
    landings = [float(times_s[i + 1]) for i in changes if touching[i + 1]]
    liftoffs = [float(times_s[i + 1]) for i in changes if not touching[i + 1]]
    first = 0.0 if touching[0] else (landings[0] if landings else None)
    relandings = landings[1:] if not touching[0] else landings
    return ContactEvents(
        first_landing_s=first,
        peak_rear_tire_force_N=float(np.max(rear_force_N)),
        liftoff_s=tuple(liftoffs),
        relanding_s=tuple(relandings),
    )


def engine_response(model: str, height_m: float, times_s, deflection_m, moment_Nm, front_N, rear_N, settings) -> Response:
    """Assemble a Response from sampled histories; peaks are the samples' maxima."""
    return Response(
        model=model,
        height_m=float(height_m),
        time_s=np.asarray(times_s, float),
        midspan_deflection_m=np.asarray(deflection_m, float),
        midspan_moment_Nm=np.asarray(moment_Nm, float),
        front_tire_force_N=np.asarray(front_N, float),
        rear_tire_force_N=np.asarray(rear_N, float),
        contact=contact_events(np.asarray(times_s, float), np.asarray(rear_N, float)),
        peak_midspan_deflection_m=float(np.max(deflection_m)),
        peak_midspan_moment_Nm=float(np.max(moment_Nm)),
        settings=settings,
    )


def check_positive(name: str, value, integer: bool = False) -> None:
    """Raise ValueError naming the setting unless value is a finite number > 0 (an int if asked)."""
    if integer and (not isinstance(value, int) or isinstance(value, bool)):
        raise ValueError(f"{name} = {value!r}: expected a whole number > 0")
    if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} = {value!r}: expected a finite number > 0")
