"""Read a parameter file (TOML), apply overrides, validate, build typed objects.

The format is documented in models/README.md. Every error is a ParameterError
whose message names the origin (file or --set), the key, the value and what was
expected; nothing is clamped or guessed.
"""

from pathlib import Path

from .files import read_toml, resolve_named_file, sha256_of, shipped_file
from .errors import ParameterError
from .deck import Deck
from .parameters import Bridge, BumpTest, ParameterSet, Vehicle
from .reference import Reference, parse_reference
from .checks import check_geometry, checked_value
from .schema import CHOICE, DECK_OPTIONAL, EXPECTED, KEYS, KEYS_BY_PATH, SECTIONS

CASE_KEYS = {"name", "citation", "notes", "based_on"}
ENTRY_KEYS = {"value", "source"}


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
        values[key.path] = checked_value(key, value, origin)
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


def _section_values(values: dict, section: str) -> dict:
    prefix = section + "."
    return {k.removeprefix(prefix): v for k, v in values.items() if k.startswith(prefix)}


def _build(path: Path, case: dict, values: dict, sources: dict, origins: dict, reference, files) -> ParameterSet:
    bridge = Bridge(**_section_values(values, "bridge"))
    vehicle = Vehicle(**_section_values(values, "vehicle"))
    test = BumpTest(**_section_values(values, "test"))
    check_geometry(origins, bridge, vehicle, test)
    deck = _deck(path, values)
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
        deck=deck,
    )


def _deck(path: Path, values: dict):
    """The [deck] when the file (or a base) gives one: then every deck key is required."""
    given = _section_values(values, "deck")
    if not given:
        return None
    missing = [k.path for k in KEYS if k.section == "deck" and k.name not in given and k.name not in DECK_OPTIONAL]
    if missing:
        raise ParameterError(f"{path}: [deck] is given without {', '.join(missing)} (a deck needs every key: "
                             "models/README.md)")
    return Deck(**given)
