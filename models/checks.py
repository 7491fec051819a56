"""The checks of parameter values: each by its key's kind (models/schema.py), and the geometry of a whole set.

Every way a parameter set is made goes through them: a file (loading.py) and a change of values
(ParameterSet.with_values); a ParameterError names the origin, the key, its value and what was expected.
"""

import math

from .errors import ParameterError
from .schema import ABOVE_ONE, CHOICE, EXPECTED, NON_NEGATIVE, POSITIVE, RATIO, SHARE

AXLE_SPACING_TOLERANCE_M = 1e-6
ADMISSIBLE = {
    POSITIVE: lambda v: v > 0,
    NON_NEGATIVE: lambda v: v >= 0,
    RATIO: lambda v: 0 <= v < 1,
    SHARE: lambda v: 0 < v <= 1,
    ABOVE_ONE: lambda v: v > 1,
}
MAX_STATIC_TIRE_COMPRESSION_M = 0.15  # a truck tire's static deflection is a few cm; 15 cm is already a flat tire


def checked_value(key, value, origin: str):
    """Check one value against its key's kind; lists are checked item by item."""
    if key.kind == CHOICE:
        if value not in key.choices:
            raise ParameterError(f"{origin}: {key.path} = {value!r}: expected one of {', '.join(key.choices)}")
        return value
    if key.is_list:
        if not isinstance(value, list) or not value:
            raise ParameterError(f"{origin}: {key.path} = {value!r}: expected a non-empty list of numbers, each {EXPECTED[key.kind]}")
        return tuple(check_number(origin, key.path, item, key.kind, key.meaning) for item in value)
    return check_number(origin, key.path, value, key.kind, key.meaning)


def check_number(origin: str, key_path: str, value, kind: str, meaning: str = "") -> float:
    """value as a float if it is a finite number of the kind (schema.py), else a ParameterError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{origin}: {key_path} = {value!r} is not a number; expected {EXPECTED[kind]}")
    number = float(value)
    if not math.isfinite(number) or not ADMISSIBLE[kind](number):
        raise ParameterError(f"{origin}: {key_path} = {value!r}: expected {EXPECTED[kind]}"
                             + (f" ({meaning})" if meaning else ""))
    return number


def _check_design_envelope(origins: dict, bridge) -> None:
    """The design-moment envelope (models/span.py): a table is increasing, within the span, of equal lengths,
    and given exactly when the envelope is a table; constant and parabolic scale the mid-span M_s."""
    xs, ms, kind = bridge.design_moment_envelope_x_m, bridge.design_moment_envelope_Nm, bridge.design_moment_envelope
    table = xs is not None or ms is not None
    where = origins.get("bridge.design_moment_envelope_x_m") or origins.get("bridge.design_moment_envelope_Nm") or \
        origins.get("bridge.design_moment_envelope", "")
    if table and (xs is None or ms is None or len(xs) != len(ms) or len(xs) < 2):
        raise ParameterError(f"{where}: bridge.design_moment_envelope_x_m and _Nm: expected two lists of the same "
                             "length, at least 2 points each")
    if table and (any(b <= a for a, b in zip(xs, xs[1:])) or xs[-1] > bridge.span_m):
        raise ParameterError(f"{where}: bridge.design_moment_envelope_x_m = {list(xs)}: expected increasing "
                             f"stations within [0, {bridge.span_m}] m")
    if table and kind not in (None, "table"):
        raise ParameterError(f"{where}: bridge.design_moment_envelope = {kind!r} with a table given: expected "
                             "\"table\" (or leave the table out)")
    if kind == "table" and not table:
        raise ParameterError(f"{where}: bridge.design_moment_envelope = 'table' needs design_moment_envelope_x_m "
                             "and design_moment_envelope_Nm")


def _check_tire_compressions(origins: dict, vehicle, test) -> None:
    """Each tire's static compression W_i / k_ai within MAX_STATIC_TIRE_COMPRESSION_M: a softer tire (or a
    stiffness in the wrong unit) puts the linear tire law far outside any tire's range."""
    loads = vehicle.static_axle_loads_N(test.gravity_m_s2)
    for tire, load, stiffness in (("front", loads[0], vehicle.front_tire_stiffness_N_m),
                                  ("rear", loads[1], vehicle.rear_tire_stiffness_N_m)):
        compression = load / stiffness
        if compression > MAX_STATIC_TIRE_COMPRESSION_M:
            key = f"vehicle.{tire}_tire_stiffness_N_m"
            raise ParameterError(
                f"{origins.get(key, '')}: {key} = {stiffness:g} N/m: the static {tire} tire load {load / 1e3:.4g} kN "
                f"compresses it by {compression:.4g} m; expected at most {MAX_STATIC_TIRE_COMPRESSION_M} m, i.e. a "
                f"stiffness of at least {load / MAX_STATIC_TIRE_COMPRESSION_M:.4g} N/m")


def check_geometry(origins: dict, bridge, vehicle, test) -> None:
    """a = r_1 + r_2, and both axles on the span: 0 <= c and c + a <= l."""
    r_sum = vehicle.front_axle_to_body_centre_m + vehicle.rear_axle_to_body_centre_m
    if abs(vehicle.axle_spacing_m - r_sum) > AXLE_SPACING_TOLERANCE_M:
        raise ParameterError(
            f"{origins['vehicle.axle_spacing_m']}: vehicle.axle_spacing_m = {vehicle.axle_spacing_m}: "
            f"expected r_1 + r_2 = {r_sum} (within {AXLE_SPACING_TOLERANCE_M} m)"
        )
    for height in test.bump_heights_m:
        if height >= vehicle.axle_spacing_m:
            raise ParameterError(
                f"{origins['test.bump_heights_m']}: test.bump_heights_m holds h = {height} m: expected each "
                f"below the axle spacing vehicle.axle_spacing_m = {vehicle.axle_spacing_m} m"
            )
    _check_design_envelope(origins, bridge)
    _check_tire_compressions(origins, vehicle, test)
    rear = test.rear_axle_position_m
    front = rear + vehicle.axle_spacing_m
    if rear > bridge.span_m or front > bridge.span_m:
        raise ParameterError(
            f"{origins['test.rear_axle_position_m']}: test.rear_axle_position_m = {rear}: the axles at "
            f"x = {rear} m and x = {front} m must lie on the span [0, {bridge.span_m}] m"
        )
