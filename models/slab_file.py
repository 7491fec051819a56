"""Read a slab-bridge file (format: models/README.md) through the parameter files' reader and checks.

Every error is a SlabBridgeError (a ParameterError) naming the file, the key, the value
and what was expected, raised before any computation.
"""

from pathlib import Path

from .distribution import PHI_DEFINITIONS
from .errors import check_known_keys
from .files import read_toml, resolve_named_file, sha256_of
from .checks import check_number
from .loading import unpack_entry
from .schema import NON_NEGATIVE, POSITIVE, SHARE
from .slab_bridge import (
    PLACEMENTS, Eq19, HollowSlab, LoadCase, Placement, SectionSearch, SlabBridge, SlabBridgeError, VehiclePlacement,
    check_given_coefficients, distribution_coefficient, influence_matrix,
)

SECTIONS = ("case", "slabs", "vehicle", "cases", "reference", "section_search")
CASE_TABLE_KEYS = ("name", "parameters", "notes")
SLAB_KEYS = {"width_m": POSITIVE, "depth_m": POSITIVE, "void_width_m": NON_NEGATIVE, "void_depth_m": NON_NEGATIVE}
LOAD_CASE_KEYS = ("name", "slab", *PLACEMENTS, "paper_limit_height_m", "paper_distribution_coefficient",
                  "distribution_coefficients")
REFERENCE_KEYS = ("eq19", "figures")
EQ19_KEYS = ("printed_coefficient_m", "base_height_m", "base_phi", "reduction", "source")
FIGURE_KEYS = ("moment_curves", "limit_heights")
SEARCH_RANGES = ("width_m", "depth_m", "wall_m")


class _Reader:
    """The file's entries with their sources; each getter checks one key."""

    def __init__(self, path: Path):
        self.path, self.sources = path, {}

    def known(self, table, keys, where):
        if not isinstance(table, dict):
            raise SlabBridgeError(f"{self.path}: {where} = {table!r}: expected a table")
        check_known_keys(self.path, table, keys, where, SlabBridgeError)

    def raw(self, table, key, where):
        if key not in table:
            raise SlabBridgeError(f"{self.path}: missing key {where}.{key}")
        value, source = unpack_entry(self.path, f"{where}.{key}", table[key])
        self.sources[f"{where}.{key}"] = source
        return value

    def number(self, table, key, where, kind) -> float:
        try:
            return check_number(str(self.path), f"{where}.{key}", self.raw(table, key, where), kind)
        except SlabBridgeError:
            raise
        except ValueError as error:
            raise SlabBridgeError(str(error)) from None

    def integer(self, table, key, where, minimum: int) -> int:
        value = self.raw(table, key, where)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise SlabBridgeError(f"{self.path}: {where}.{key} = {value!r}: expected a whole number >= {minimum}")
        return value

    def text(self, table, key, where) -> str:
        value = self.raw(table, key, where)
        if not isinstance(value, str):
            raise SlabBridgeError(f"{self.path}: {where}.{key} = {value!r}: expected text")
        return value


def load_slab_bridge(path) -> SlabBridge:
    """The slab bridge of `path`; a SlabBridgeError names the file, the key and the value."""
    path = Path(path)
    try:
        document = read_toml(path, "slab-bridge file")
    except SlabBridgeError:
        raise
    except ValueError as error:
        raise SlabBridgeError(str(error)) from None
    reader = _Reader(path)
    reader.known(document, SECTIONS, "the file")
    case = document.get("case", {})
    reader.known(case, CASE_TABLE_KEYS, "case")
    try:
        parameter_file = resolve_named_file(path, "case.parameters", case.get("parameters"))
    except ValueError as error:
        raise SlabBridgeError(str(error)) from None
    slabs = document.get("slabs", {})
    reader.known(slabs, ("count", "poisson_ratio", "phi_definition", *SLAB_KEYS), "slabs")
    count = reader.integer(slabs, "count", "slabs", 2)
    poisson = reader.number(slabs, "poisson_ratio", "slabs", NON_NEGATIVE)
    if poisson >= 0.5:
        raise SlabBridgeError(f"{path}: slabs.poisson_ratio = {poisson!r}: expected a number in [0, 0.5)")
    slab = HollowSlab(*(reader.number(slabs, key, "slabs", kind) for key, kind in SLAB_KEYS.items()))
    definition = reader.text(slabs, "phi_definition", "slabs") if "phi_definition" in slabs else None
    if definition is not None and definition not in PHI_DEFINITIONS:
        raise SlabBridgeError(f"{path}: slabs.phi_definition = {definition!r}: expected one of {', '.join(PHI_DEFINITIONS)}")
    vehicle = document.get("vehicle", {})
    reader.known(vehicle, ("width_m", "edge_clearance_m"), "vehicle")
    track = reader.number(vehicle, "width_m", "vehicle", POSITIVE)
    clearance = reader.number(vehicle, "edge_clearance_m", "vehicle", NON_NEGATIVE) if "edge_clearance_m" in vehicle else None
    tables = document.get("cases", [])
    if not isinstance(tables, list) or not tables:
        raise SlabBridgeError(f"{path}: no [[cases]] given")
    cases = tuple(_load_case(reader, table, f"cases[{i}]", count, slab, track) for i, table in enumerate(tables))
    eq19, figures = _reference(reader, document.get("reference", {}))
    search = _section_search(reader, document["section_search"]) if "section_search" in document else None
    return SlabBridge(str(case.get("name", path.stem)), str(parameter_file), slab, count, poisson, cases,
                      reader.sources, track, clearance, definition, eq19, search, figures,
                      ((str(path), sha256_of(path)),))


def _load_case(reader: _Reader, table, where: str, count: int, slab: HollowSlab, track: float) -> LoadCase:
    reader.known(table, LOAD_CASE_KEYS, where)
    optional = {}
    for key, kind in (("paper_limit_height_m", NON_NEGATIVE), ("paper_distribution_coefficient", SHARE)):
        if key in table:
            optional[key] = reader.number(table, key, where, kind)
    if "distribution_coefficients" in table:
        given = reader.raw(table, "distribution_coefficients", where)
        try:
            values = check_given_coefficients(given)
        except SlabBridgeError as error:
            raise SlabBridgeError(f"{reader.path}: {where}.distribution_coefficients: {error}") from None
        if len(values) != count:
            raise SlabBridgeError(f"{reader.path}: {where}.distribution_coefficients has {len(values)} values: "
                                  f"expected {count}, one per slab")
        optional["given_coefficients"] = tuple(values)
    given = [key for key in PLACEMENTS if key in table]
    if len(given) != 1:
        raise SlabBridgeError(f"{reader.path}: {where}: expected exactly one of {', '.join(PLACEMENTS)} "
                              f"(where the vehicle stands), got {given or 'none'}")
    kind = given[0]
    value = (reader.integer(table, kind, where, 1) if kind == "vehicle_centred_over_slab"
             else reader.number(table, kind, where, NON_NEGATIVE))
    case = LoadCase(reader.text(table, "name", where), reader.integer(table, "slab", where, 1), Placement(kind, value),
                    **optional)
    placement = VehiclePlacement(case.placement.centre_y_m(slab.width_m, track), track)
    try:
        distribution_coefficient(influence_matrix(count, 0.0), slab.width_m, case.slab, placement)  # slab, wheels
    except SlabBridgeError as error:
        raise SlabBridgeError(f"{reader.path}: {where}: {error}") from None
    return case


def _reference(reader: _Reader, table) -> tuple[Eq19 | None, tuple]:
    reader.known(table, REFERENCE_KEYS, "reference")
    eq19 = None
    if "eq19" in table:
        rule = table["eq19"]
        reader.known(rule, EQ19_KEYS, "reference.eq19")
        parts = {key: reader.number(rule, key, "reference.eq19", POSITIVE) for key in EQ19_KEYS[1:4] if key in rule}
        eq19 = Eq19(reader.number(rule, "printed_coefficient_m", "reference.eq19", POSITIVE),
                    source=str(rule.get("source", "")), **parts)
    figures = table.get("figures", {})
    reader.known(figures, FIGURE_KEYS, "reference.figures")
    if not all(isinstance(v, str) for v in figures.values()):
        raise SlabBridgeError(f"{reader.path}: reference.figures = {figures!r}: expected figure names (text)")
    return eq19, tuple(sorted(figures.items()))


def _section_search(reader: _Reader, table) -> SectionSearch:
    """[section_search]: width_m, depth_m, wall_m = [low, high] [m]; points per range; phi_tolerance."""
    reader.known(table, (*SEARCH_RANGES, "points", "phi_tolerance"), "section_search")
    ranges = {}
    for key in SEARCH_RANGES:
        value = reader.raw(table, key, "section_search")
        if (not isinstance(value, list) or len(value) != 2
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
                or not 0 < value[0] <= value[1]):
            raise SlabBridgeError(f"{reader.path}: section_search.{key} = {value!r}: expected [low, high] with "
                                  "0 < low <= high (m)")
        ranges[key] = (float(value[0]), float(value[1]))
    return SectionSearch(**ranges, points=reader.integer(table, "points", "section_search", 2),
                         phi_tolerance=reader.number(table, "phi_tolerance", "section_search", POSITIVE))
