"""Read a parameter file (TOML), apply overrides, validate, build typed objects.

The format is documented in models/README.md. Every error is a ParameterError
whose message names the origin (file or --set), the key, the value and what was
expected; nothing is clamped or guessed.
"""

import math
from pathlib import Path

from .files import read_toml, resolve_named_file, sha256_of, shipped_file
from .errors import ParameterError
from .parameters import Bridge, BumpTest, ParameterSet, Vehicle
from .reference import Reference, parse_reference
from .schema import ABOVE_ONE, CHOICE, EXPECTED, KEYS, KEYS_BY_PATH, NON_NEGATIVE, POSITIVE, RATIO, SECTIONS, SHARE

CASE_KEYS = {"name", "citation", "notes", "based_on"}
ENTRY_KEYS = {"value", "source"}
AXLE_SPACING_TOLERANCE_M = 1e-6


def builtin_parameter_file(name: str) -> Path:
    """Path of a parameter set shipped in models/ (e.g. "tan2017_section41")."""
    return shipped_file(name)


def load_parameters(path, overrides=()) -> ParameterSet:
    """Load a parameter file, apply "section.key=value" overrides, validate.

    Returns a ParameterSet; raises ParameterError naming file, key and value.
    """
    path = Path(path)
    case, entries, reference, files = _read_file_with_bases(path, seen=())
    for text in overrides:
        key_path, value = parse_override(text)
        entries[key_path] = (value, "--set", "--set")
    values = {}
    for key in KEYS:
        if key.path not in entries and key.default is not None:
            entries[key.path] = (key.default, "default (models/schema.py)", "default")
        if key.path not in entries:
            if key.optional:
                continue
            raise ParameterError(f"{path}: missing key {key.path} ({key.meaning})")
        value, source, origin = entries[key.path]
        values[key.path] = _checked_value(key, value, origin)
    sources = {k: entries[k][1] for k in values}
    origins = {k: entries[k][2] for k in values}
    return _build(path, case, values, sources, origins, reference, files)


def parse_override(text: str) -> tuple[str, object]:
    """Split "section.key=value" into the key path and a parsed value.

    A value is a number, or a comma-separated list of numbers for list keys.
    """
    if "=" not in text:
        raise ParameterError(f"--set {text!r}: expected KEY=VALUE, e.g. bridge.damping_ratio=0.02")
    key_path, raw = (part.strip() for part in text.split("=", 1))
    key = KEYS_BY_PATH.get(key_path)
    if key is None:
        raise ParameterError(f"--set {key_path}: unknown key; known keys: {', '.join(KEYS_BY_PATH)}")
    if key.kind == CHOICE:
        return key_path, raw
    items = [item.strip() for item in raw.split(",")] if key.is_list else [raw]
    parsed = []
    for item in items:
        try:
            parsed.append(float(item))
        except ValueError:
            raise ParameterError(
                f"--set {key_path}: value {item!r} is not a number; expected {EXPECTED[key.kind]}"
            ) from None
    return key_path, parsed if key.is_list else parsed[0]


def _read_file_with_bases(path: Path, seen: tuple[Path, ...]):
    """Flatten a file and the chain of files it is `based_on` into entries.

    Returns (case table, {"section.key": (value, source, origin)}, the file's own
    Reference, ((path, sha256), ...) of every file read); the file's own entries
    override its base's. The base's case table and reference are not inherited.
    """
    if path.resolve() in seen:
        raise ParameterError(f"{path}: based_on forms a cycle through {', '.join(map(str, seen))}")
    document = read_toml(path)
    if "slabs" in document:
        raise ParameterError(f"{path}: a slab-bridge file (it has a [slabs] table), not a parameter file: give it as "
                             f"--slabs {path} (with --study slab-bridge); --params takes the file its case.parameters "
                             "names")
    case = document.get("case", {})
    if not isinstance(case, dict):
        raise ParameterError(f"{path}: case = {case!r}: expected a table [case] (name, citation, notes, based_on)")
    _check_case(path, case)
    entries, files = {}, ()
    if "based_on" in case:
        base = resolve_named_file(path, "case.based_on", case["based_on"])
        _base_case, entries, _base_reference, files = _read_file_with_bases(base, seen + (path.resolve(),))
    entries.update(_entries_of(path, document))
    reference = parse_reference(path, document["reference"]) if "reference" in document else Reference()
    return case, entries, reference, ((str(path), sha256_of(path)),) + files


def _check_case(path: Path, case: dict) -> None:
    unknown = set(case) - CASE_KEYS
    if unknown:
        raise ParameterError(f"{path}: unknown key case.{sorted(unknown)[0]}; expected one of {sorted(CASE_KEYS)}")
    for key in ("name", "citation"):
        if key in case and not isinstance(case[key], str):
            raise ParameterError(f"{path}: case.{key} = {case[key]!r}: expected text")
    notes = case.get("notes", [])
    if not isinstance(notes, list) or not all(isinstance(note, str) for note in notes):
        raise ParameterError(f"{path}: case.notes = {notes!r}: expected a list of text")


def _entries_of(path: Path, document: dict) -> dict:
    """The file's own "section.key" entries, with unknown names rejected."""
    entries = {}
    for section, table in document.items():
        if section in ("case", "reference"):
            continue
        if section not in SECTIONS:
            raise ParameterError(f"{path}: unknown section [{section}]; expected one of case, reference, "
                                 f"{', '.join(SECTIONS)}")
        if not isinstance(table, dict):
            raise ParameterError(f"{path}: {section} must be a table, got {table!r}")
        for name, entry in table.items():
            key_path = f"{section}.{name}"
            if key_path not in KEYS_BY_PATH:
                raise ParameterError(f"{path}: unknown key {key_path} (a typo?); {_known_in(section)}")
            value, source = unpack_entry(path, key_path, entry)
            entries[key_path] = (value, source, str(path))
    return entries


def _known_in(section: str) -> str:
    return "known keys in [" + section + "]: " + ", ".join(k.name for k in KEYS if k.section == section)


def unpack_entry(path: Path, key_path: str, entry):
    """An entry is a bare value or {value = ..., source = "..."}."""
    if not isinstance(entry, dict):
        return entry, f"{path.name} (no source given)"
    unknown = set(entry) - ENTRY_KEYS
    if unknown or "value" not in entry:
        raise ParameterError(
            f"{path}: {key_path} = {entry!r}: expected a number or {{ value = ..., source = \"...\" }}"
        )
    return entry["value"], str(entry.get("source", f"{path.name} (no source given)"))


def _checked_value(key, value, origin: str):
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


ADMISSIBLE = {
    POSITIVE: lambda v: v > 0,
    NON_NEGATIVE: lambda v: v >= 0,
    RATIO: lambda v: 0 <= v < 1,
    SHARE: lambda v: 0 < v <= 1,
    ABOVE_ONE: lambda v: v > 1,
}


def check_number(origin: str, key_path: str, value, kind: str, meaning: str = "") -> float:
    """value as a float if it is a finite number of the kind (schema.py), else a ParameterError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{origin}: {key_path} = {value!r} is not a number; expected {EXPECTED[kind]}")
    number = float(value)
    if not math.isfinite(number) or not ADMISSIBLE[kind](number):
        raise ParameterError(f"{origin}: {key_path} = {value!r}: expected {EXPECTED[kind]}"
                             + (f" ({meaning})" if meaning else ""))
    return number


def _section_values(values: dict, section: str) -> dict:
    prefix = section + "."
    return {k.removeprefix(prefix): v for k, v in values.items() if k.startswith(prefix)}


def _build(path: Path, case: dict, values: dict, sources: dict, origins: dict, reference, files) -> ParameterSet:
    bridge = Bridge(**_section_values(values, "bridge"))
    vehicle = Vehicle(**_section_values(values, "vehicle"))
    test = BumpTest(**_section_values(values, "test"))
    _check_geometry(origins, bridge, vehicle, test)
    return ParameterSet(
        name=str(case.get("name", path.stem)),
        bridge=bridge,
        vehicle=vehicle,
        test=test,
        sources=sources,
        citation=str(case.get("citation", "")),
        notes=tuple(case.get("notes", ())),
        reference=reference,
        files=files,
    )


def _check_design_envelope(origins: dict, bridge: Bridge) -> None:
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


MAX_STATIC_TIRE_COMPRESSION_M = 0.15  # a truck tire's static deflection is a few cm; 15 cm is already a flat tire


def _check_tire_compressions(origins: dict, vehicle: Vehicle, test: BumpTest) -> None:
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


def _check_geometry(origins: dict, bridge: Bridge, vehicle: Vehicle, test: BumpTest) -> None:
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


def check_values(params: ParameterSet, values) -> dict:
    """{"section.key": value} checked for ParameterSet.with_values: a known key, a value of its kind (None for an
    optional one: not given), and the changed set's geometry (as a file's); a ParameterError names the first bad one."""
    checked = {}
    for key_path, value in values.items():
        key = KEYS_BY_PATH.get(key_path)
        if key is None:
            raise ParameterError(f"{key_path}: expected a parameter key of models/README.md")
        if value is None and key.optional:
            checked[key_path] = None
            continue
        checked[key_path] = _checked_value(key, list(value) if isinstance(value, tuple) else value, "with_values")
    changed = {section: dict(getattr(params, section).__dict__) for section in ("bridge", "vehicle", "test")}
    for key_path, value in checked.items():
        section, name = key_path.split(".")
        changed[section][name] = value
    origins = {key_path: ("with_values" if key_path in checked else "the parameter set") for key_path in KEYS_BY_PATH}
    _check_geometry(origins, Bridge(**changed["bridge"]), Vehicle(**changed["vehicle"]), BumpTest(**changed["test"]))
    return checked
