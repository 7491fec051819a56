"""How sure the limit height is: its change over stated ranges of the uncertain inputs (a tornado chart).

Each input is set to the low and the high end of its range alone, the rest as given, and
h_lim is computed by the fast corrected method (`mechanics`); the widest bar's two ends
are confirmed by one engine. RANGES are this suite's statement of typical uncertainty
before a test, not data of any bridge: (low, high) multipliers of the input's value.
"""



from compare.registry import GUIDE_MODEL, model_runner

RANGES = {
    "bridge.distribution_coefficient": (0.8, 1.2),
    "vehicle.rear_tire_stiffness_N_m": (0.7, 1.3),
    "vehicle.body_mass_kg": (0.8, 1.2),
    "test.rear_axle_position_m": (0.9, 1.1),
    "bridge.damping_ratio": (0.5, 2.0),
    "design moment": (0.9, 1.1),
}


def varied(params, key: str, factor: float):
    """params with one value scaled (kept admissible: phi <= 1, damping < 1, the axles on the span)."""
    section, name = key.split(".")
    value = getattr(getattr(params, section), name) * factor
    if key == "bridge.distribution_coefficient":
        value = min(value, 1.0)
    if key == "bridge.damping_ratio":
        value = min(value, 0.99)
    if key == "test.rear_axle_position_m":
        value = min(value, params.bridge.span_m - params.vehicle.axle_spacing_m - 1e-3)
    return params.with_values({key: value}, f"the tornado's {key} x {factor:g}")


def tornado(params, design_Nm: float, engine: str | None = None, quick: bool = False) -> dict:
    """{"bars": [{input, low, high, h_low, h_high, swing, moved_branch}], "base_m", "confirmation"}; widest first.

    Every end is the first crossing of its case (analytic/limit.py). An end whose first crossing and the base's
    are not each other's nearest up-crossings moved to another branch of a non-monotonic M(h): its bar is
    flagged (moved_branch), since its swing is a jump, not a sensitivity.
    """
    method = model_runner(GUIDE_MODEL)
    base_scan = method.limit_height(params, design_Nm)
    base = base_scan.height_m
    bars = []
    for key, (low, high) in RANGES.items():
        ends, moved = [], []
        for factor in (low, high):
            case, moment = _case(params, design_Nm, key, factor)
            found = method.limit_height(case, moment)
            ends.append(found.height_m)
            moved.append(moved_branch(base_scan, found))
        swing = None if None in ends else abs(ends[1] - ends[0])
        bars.append({"input": key, "low": low, "high": high, "h_low_m": ends[0], "h_high_m": ends[1], "swing_m": swing,
                     "moved_branch": moved})
    bars.sort(key=lambda bar: -(bar["swing_m"] or 0.0))
    result = {"base_m": base, "base_intervals": base_scan.intervals_text(), "base_non_monotonic": base_scan.non_monotonic,
              "bars": bars, "ranges": {k: list(v) for k, v in RANGES.items()}, "confirmation": None}
    if engine is not None and bars and bars[0]["swing_m"] is not None:
        result["confirmation"] = confirm(params, design_Nm, bars[0], engine, quick)
    return result


def _case(params, design_Nm: float, key: str, factor: float):
    """(parameters, design moment) of one bar end."""
    if key == "design moment":
        return params, design_Nm * factor
    return varied(params, key, factor), design_Nm


def moved_branch(base, found) -> bool:
    """True when the first crossings of `base` and `found` (LimitHeights) are not each other's nearest
    up-crossings: the varied case's limit jumped to another branch of a non-monotonic M(h) (an interval of
    exceedance appeared below the base limit, or the one the base limit opens vanished)."""
    if not (base.reached and found.reached):
        return False
    ups = lambda result: [start for start, _ in result.exceeded_m if start > 0]
    nearest = lambda heights, h: min(heights, key=lambda x: abs(x - h))
    return nearest(ups(found), base.height_m) != found.height_m or nearest(ups(base), found.height_m) != base.height_m


def confirm(params, design_Nm: float, bar: dict, engine: str, quick: bool) -> dict:
    """The widest bar's two ends by an engine's limit search (guided by the corrected method)."""
    run = model_runner(engine, quick)
    ends = []
    for factor in (bar["low"], bar["high"]):
        case, moment = _case(params, design_Nm, bar["input"], factor)
        ends.append(run.limit_height(case, moment).height_m)
    return {"engine": engine, "input": bar["input"], "h_low_m": ends[0], "h_high_m": ends[1]}
