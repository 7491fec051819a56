"""Pieces shared by the Exudyn and MuJoCo models: mesh stations, contact events, results.

Both engines simulate the drop itself: a static state with the rear tire on the
obstacle of height h at x = c, then the obstacle is removed, the rear falls, lands on a
compression-only tire and the system rings down. The distribution coefficient phi is
carried by a beam of mass m/phi and stiffness EI/phi under the full wheel loads; the
girder's deflection is that beam's, its moment phi times that beam's (= EI kappa).

Shared settings, with one meaning in both engines:
- beam damping (BEAM_DAMPING), both matched to the damping ratio zeta on mode 1:
  "mass_proportional" (default): the paper's Eq. 1 term C dy/dt with C = 2 zeta omega_1 m,
  mode n damped with zeta omega_1 / omega_n (as the method's eq5_damping default);
  "stiffness_proportional": a bending damper 2 zeta EI / omega_1, mode n damped with
  zeta omega_n / omega_1.
- front tire law (TIRE_LAWS): "compression_only" (default; the rear tire's law: a
  force only while compressed and compressive, the damper never pulls) or
  "two_sided" (a linear spring-damper that can pull, kept to show
  what the unilateral law changes).
"""

import numpy as np

from models.contact import contact_events
from models.deck import SlabHistories, axle_histories
from models.errors import EngineError
from models.response import HISTORIES, Response

WHEEL_HEIGHT_M = 0.5   # wheel centre above the deck line in the reference state (geometry only; MuJoCo's tire sphere radius)
BODY_HEIGHT_M = 1.5    # body mass centre above the deck line in the reference state



def float_sign(value: float) -> float:
    """sign(x) of a float: 1, 0 or -1 (exudyn.symbolic's sign, for the Python law)."""
    return float((value > 0.0) - (value < 0.0))


def released_tire_force(compression, rate, stiffness, damping, sign=float_sign):
    """The compression-only tire law, one definition for every engine tire (Exudyn's Python and symbolic user
    functions, its crossing's profile tire, MuJoCo's deck tires): f = (k c + d c') (sign(c) + 1)(sign(f) + 1) / 4
    [N], c the compression [m] (positive pressed), c' its rate [m/s]: k c + d c' while compressed and compressive,
    else 0 (the damper never pulls). `sign`: float_sign for floats, numpy.sign for arrays, exudyn.symbolic.sign
    for a symbolic law (which has no branches)."""
    force = stiffness * compression + damping * rate
    return force * (sign(compression) + 1.0) * (sign(force) + 1.0) * 0.25 + 0.0  # + 0.0: no -0.0 force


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


LINE_LOAD_N_M = 1e5  # the static test's half-sine amplitude: a truck's order (Exudyn's static Newton stalls at a
                     # residual of a few mN: at 1e4 N/m that is above its tolerance)


def half_sine_nodal_loads_N(stations_m, amplitude_N_m: float) -> np.ndarray:
    """The line load p sin(pi x / l) [N/m] lumped on the stations (l the last one): p sin(pi x_j / l) times the
    station's tributary length, half the two neighbouring intervals (the supports' shares included: they go into
    the bearings). The static test of the decks' transverse distribution (a half-sine load excites the first
    harmonic only: the hinged-slab influence ordinates)."""
    stations = np.asarray(stations_m, dtype=float)
    halves = np.diff(stations) / 2.0
    tributary = np.concatenate(([halves[0]], halves[:-1] + halves[1:], [halves[-1]]))
    return amplitude_N_m * np.sin(np.pi * stations / stations[-1]) * tributary


def engine_response(engine: str, params, height_m: float, histories: dict, settings: dict,
                    model: str | None = None, attached=(), sensors=None, span=None, slabs=None) -> Response:
    """A Response from sampled histories {"time_s": .., and each of HISTORIES}; peaks are the samples' maxima.

    attached: tires that cannot separate (a two-sided front tire); slabs: a deck model's SlabHistories. A non-finite sample
    is an EngineError, never a number.
    """
    columns = {name: np.asarray(histories[name], float) for name in ("time_s", *HISTORIES)}
    sensors = sensors or {}
    for name, values in (columns | sensors).items():
        if not np.all(np.isfinite(values)):
            first = int(np.flatnonzero(~np.isfinite(values))[0])
            raise EngineError(engine, float(columns["time_s"][first]) if name != "time_s" else 0.0,
                              f"non-finite {name} (a failed or unstable solve)")
    contact = contact_events(
        params, columns["time_s"],
        {"front": columns["front_tire_force_N"], "rear": columns["rear_tire_force_N"]},
        {"front": columns["front_tire_compression_m"], "rear": columns["rear_tire_compression_m"]},
        attached=attached,
    )
    return Response(
        model=model or engine,
        height_m=float(height_m),
        **columns,
        contact=contact,
        peak_midspan_deflection_m=float(np.max(columns["midspan_deflection_m"])),
        peak_midspan_moment_Nm=float(np.max(columns["midspan_moment_Nm"])),
        settings=settings,
        sensors=sensors,
        span=span,
        slabs=slabs,
    )


def attached_tires(front_tire: str) -> tuple[str, ...]:
    """The tires a front tire law keeps attached to the deck."""
    return ("front",) if front_tire == "two_sided" else ()


def deck_response(model: str, params, height_m: float, time_s, deflections_m, moments_Nm, wheel_forces_N,
                  wheel_compressions_m, settings: dict) -> Response:
    """The shared Response of a deck model from every slab's mid-span histories (time, slab) and each of
    models.deck.DECK_WHEELS' force and compression (wheel, time): the governing slab's (the largest peak moment)
    as the mid-span histories, each axle's two tires summed (force) and averaged (compression) (models.deck.
    axle_histories), every slab in `slabs`."""
    for name, values in (("slab deflections", deflections_m), ("slab moments", moments_Nm),
                         ("wheel forces", wheel_forces_N)):
        if not np.all(np.isfinite(values)):
            raise EngineError(model, 0.0, f"non-finite {name} (a failed or unstable solve)")
    slabs = SlabHistories.of(deflections_m, moments_Nm, wheel_forces_N)
    forces, compressions = axle_histories(wheel_forces_N, wheel_compressions_m)
    histories = {"time_s": time_s, "midspan_deflection_m": slabs.deflection_m[:, slabs.governing],
                 "midspan_moment_Nm": slabs.moment_Nm[:, slabs.governing],
                 "front_tire_force_N": forces["front"], "rear_tire_force_N": forces["rear"],
                 "front_tire_compression_m": compressions["front"], "rear_tire_compression_m": compressions["rear"]}
    return engine_response(model, params, height_m, histories, settings, slabs=slabs)
