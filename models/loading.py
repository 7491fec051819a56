"""Read a parameter file (TOML), apply overrides, validate, build typed objects.

The format is documented in models/README.md. Every error is a ParameterError
whose message names the origin (file or --set), the key, the value and what was
expected; nothing is clamped or guessed.
"""

import math
import tomllib
from pathlib import Path

from .parameters import Bridge, BumpTest, ParameterError, ParameterSet, Vehicle
from .schema import ABOVE_ONE, EXPECTED, KEYS, KEYS_BY_PATH, NON_NEGATIVE, POSITIVE, RATIO, SECTIONS, SHARE

PACKAGE_DIR = Path(__file__).resolve().parent
CASE_KEYS = {"name", "citation", "notes", "based_on"}
ENTRY_KEYS = {"value", "source"}
AXLE_SPACING_TOLERANCE_M = 1e-6


def builtin_parameter_file(name: str) -> Path:
    """Path of a parameter set shipped in models/ (e.g. "tan2017_section41")."""
    path = PACKAGE_DIR / f"{name.removesuffix('.toml')}.toml"
    if not path.is_file():
        shipped = sorted(p.stem for p in PACKAGE_DIR.glob("*.toml"))
        raise ParameterError(f"no parameter set named {name!r}; shipped: {', '.join(shipped)}")
    return path


def load_parameters(path, overrides=()) -> ParameterSet:
    """Load a parameter file, apply "section.key=value" overrides, validate.

    Returns a ParameterSet; raises ParameterError naming file, key and value.
    """
    path = Path(path)
    case, entries = _read_file_with_bases(path, seen=())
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
    return _build(path, case, values, sources, origins)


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

    Returns (case table, {"section.key": (value, source, origin)}); the file's own
    entries override its base's.
    """
    if path.resolve() in seen:
        raise ParameterError(f"{path}: based_on forms a cycle through {', '.join(map(str, seen))}")
    try:
        with open(path, "rb") as handle:
            document = tomllib.load(handle)
    except FileNotFoundError:
        raise ParameterError(f"{path}: parameter file not found") from None
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(f"{path}: not valid TOML ({error})") from None
    case = document.get("case", {})
    entries = {}
    if "based_on" in case:
        base = (path.parent / case["based_on"]).resolve()
        _base_case, entries = _read_file_with_bases(base, seen + (path.resolve(),))
    entries.update(_entries_of(path, document))
    return case, entries


def _entries_of(path: Path, document: dict) -> dict:
    """The file's own "section.key" entries, with unknown names rejected."""
    entries = {}
    for section, table in document.items():
        if section == "case":
            unknown = set(table) - CASE_KEYS
            if unknown:
                raise ParameterError(f"{path}: unknown key case.{sorted(unknown)[0]}; expected one of {sorted(CASE_KEYS)}")
            continue
        if section not in SECTIONS:
            raise ParameterError(f"{path}: unknown section [{section}]; expected one of case, {', '.join(SECTIONS)}")
        if not isinstance(table, dict):
            raise ParameterError(f"{path}: {section} must be a table, got {table!r}")
        for name, entry in table.items():
            key_path = f"{section}.{name}"
            if key_path not in KEYS_BY_PATH:
                raise ParameterError(f"{path}: unknown key {key_path} (a typo?); {_known_in(section)}")
            value, source = _unpack_entry(path, key_path, entry)
            entries[key_path] = (value, source, str(path))
    return entries


def _known_in(section: str) -> str:
    return "known keys in [" + section + "]: " + ", ".join(k.name for k in KEYS if k.section == section)


def _unpack_entry(path: Path, key_path: str, entry):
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
    if key.is_list:
        if not isinstance(value, list) or not value:
            raise ParameterError(f"{origin}: {key.path} = {value!r}: expected a non-empty list of numbers, each {EXPECTED[key.kind]}")
        return tuple(_checked_number(key, item, origin) for item in value)
    return _checked_number(key, value, origin)


def _checked_number(key, value, origin: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{origin}: {key.path} = {value!r} is not a number; expected {EXPECTED[key.kind]}")
    number = float(value)
    admissible = {
        POSITIVE: lambda v: v > 0,
        NON_NEGATIVE: lambda v: v >= 0,
        RATIO: lambda v: 0 <= v < 1,
        SHARE: lambda v: 0 < v <= 1,
        ABOVE_ONE: lambda v: v > 1,
    }[key.kind]
    if not math.isfinite(number) or not admissible(number):
        raise ParameterError(f"{origin}: {key.path} = {value!r}: expected {EXPECTED[key.kind]} ({key.meaning})")
    return number


def _section_values(values: dict, section: str) -> dict:
    prefix = section + "."
    return {k.removeprefix(prefix): v for k, v in values.items() if k.startswith(prefix)}


def _build(path: Path, case: dict, values: dict, sources: dict, origins: dict) -> ParameterSet:
    bridge = Bridge(**_section_values(values, "bridge"))
    vehicle = Vehicle(**_section_values(values, "vehicle"))
    test = BumpTest(**_section_values(values, "test"))
    _check_geometry(origins, bridge, vehicle, test)
    notes = case.get("notes", ())
    return ParameterSet(
        name=str(case.get("name", path.stem)),
        bridge=bridge,
        vehicle=vehicle,
        test=test,
        sources=sources,
        citation=str(case.get("citation", "")),
        notes=tuple(notes) if isinstance(notes, list) else (str(notes),),
    )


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
    rear = test.rear_axle_position_m
    front = rear + vehicle.axle_spacing_m
    if rear > bridge.span_m or front > bridge.span_m:
        raise ParameterError(
            f"{origins['test.rear_axle_position_m']}: test.rear_axle_position_m = {rear}: the axles at "
            f"x = {rear} m and x = {front} m must lie on the span [0, {bridge.span_m}] m"
        )
