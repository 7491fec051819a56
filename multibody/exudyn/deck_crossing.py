"""Exudyn model of a crossing of the deck of slabs (deck.py): the half-car at a constant speed over the block.

Each tire's deck point moves with the truck, x_j(t) = x_rear(t) + its axle's offset, on its wheel line (the tires:
deck_tires.py, force elements over the slab's nodes, since Exudyn has no sliding joint for its 3D beams); its
road the block's profile r(x_j) with the rate r'(x_j) v. The start is the static state at t = 0 with every tire
two-sided on the road (Exudyn's static solver runs its own load-step time: the path is held at t = 0 until the
release), then the dynamic solve from t = 0 with the tires compression-only.
"""

import dataclasses

import exudyn as exu

from models.deck import wheel_points
from models.scenario import Crossing

from .deck import ENGINE, ExudynDeckSettings, build_deck, vehicle_on_deck
from .model import CROSSING_MAX_STEP_S


def simulate_deck_crossing(params, crossing: Crossing, settings: ExudynDeckSettings = ExudynDeckSettings()):
    """The truck crossing the deck at speed over the block: the static state at the start with every tire on
    the road, then the crossing; the shared Response of the governing slab (every slab's in `slabs`)."""
    settings.check_inputs(params)
    crossing.check_start(params)
    if crossing.load is not None:
        raise ValueError(f"{ENGINE}_deck: a crossing's load {type(crossing.load).__name__}: the deck carries the vehicle")
    settings = dataclasses.replace(settings, duration_s=crossing.duration_s)
    step = settings.step_for(params, CROSSING_MAX_STEP_S)
    mbs = exu.SystemContainer().AddSystem()
    stations, slabs = build_deck(mbs, params, settings, [params.bridge.span_m / 2.0])
    offsets = crossing.axle_offsets_m(params)
    paths = {name: _moving(crossing, offsets[axle]) for name, (axle, _, _) in wheel_points(params).items()}
    height = crossing.obstacle.height_m if crossing.obstacle else 0.0
    return vehicle_on_deck(mbs, params, settings, step, stations, slabs, 0.0, paths, lambda axle: _profile(crossing),
                           height, "crossing")


def _moving(crossing: Crossing, offset_m: float):
    """(x_j(t) [m], x_j' [m/s]): at t = 0 and at rest until the release (the static state), then x_rear(t) + the
    axle's offset at the crossing's speed."""
    def path(t: float, released: bool) -> tuple[float, float]:
        if not released:
            return crossing.axle_x_m(0.0, offset_m), 0.0
        return crossing.axle_x_m(t, offset_m), crossing.speed_m_s
    return path


def _profile(crossing: Crossing):
    """(r(x) [m], r'(x) v [m/s]) of the block (its rate 0 in the static state)."""
    def road(x_m: float, released: bool) -> tuple[float, float]:
        if crossing.obstacle is None:
            return 0.0, 0.0
        height, slope = crossing.obstacle.height_slope(x_m)
        return height, slope * crossing.speed_m_s if released else 0.0
    return road
