"""Read a slab-bridge file (format: models/README.md) through the parameter files' reader and checks.

Every error is a SlabBridgeError (a ParameterError) naming the file, the key, the value
and what was expected, raised before any computation.
"""

from pathlib import Path

import numpy as np

from .files import read_toml, resolve_named_file, sha256_of
from .loading import check_number, unpack_entry
from .schema import NON_NEGATIVE, POSITIVE, SHARE
from .slab_bridge import (
    HollowSlab, LoadCase, SlabBridge, SlabBridgeError, VehiclePlacement, check_given_coefficients,
    distribution_coefficient,
)

SECTIONS = ("case", "slabs", "vehicle", "cases", "reference")
CASE_TABLE_KEYS = ("name", "parameters", "notes")
SLAB_KEYS = {"width_m": POSITIVE, "depth_m": POSITIVE, "void_width_m": NON_NEGATIVE, "void_depth_m": NON_NEGATIVE}
LOAD_CASE_KEYS = ("name", "slab", "vehicle_centre_y_m", "paper_limit_height_m", "paper_distribution_coefficient",
                  "distribution_coefficients")
REFERENCE_KEYS = ("eq19_coefficient_m", "figures")
FIGURE_KEYS = ("moment_curves", "limit_heights")


class _Reader:
    """The file's entries with their sources; each getter checks one key."""

    def __init__(self, path: Path):
        self.path, self.sources = path, {}

    def known(self, table, keys, where):
        if not isinstance(table, dict):
            raise SlabBridgeError(f"{self.path}: {where} = {table!r}: expected a table")
        unknown = sorted(set(table) - set(keys))
        if unknown:
            raise SlabBridgeError(f"{self.path}: unknown key {where}.{unknown[0]}; expected some of {', '.join(keys)}")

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
    reader.known(slabs, ("count", "poisson_ratio", *SLAB_KEYS), "slabs")
    count = reader.integer(slabs, "count", "slabs", 2)
    poisson = reader.number(slabs, "poisson_ratio", "slabs", NON_NEGATIVE)
    if poisson >= 0.5:
        raise SlabBridgeError(f"{path}: slabs.poisson_ratio = {poisson!r}: expected a number in [0, 0.5)")
    slab = HollowSlab(*(reader.number(slabs, key, "slabs", kind) for key, kind in SLAB_KEYS.items()))
    vehicle = document.get("vehicle", {})
    reader.known(vehicle, ("width_m",), "vehicle")
    width = reader.number(vehicle, "width_m", "vehicle", POSITIVE)
    tables = document.get("cases", [])
    if not isinstance(tables, list) or not tables:
        raise SlabBridgeError(f"{path}: no [[cases]] given")
    cases = tuple(_load_case(reader, table, f"cases[{i}]", count, slab, width) for i, table in enumerate(tables))
    coefficient, figures = _reference(reader, document.get("reference", {}))
    return SlabBridge(str(case.get("name", path.stem)), str(parameter_file), slab, count, poisson, cases,
                      reader.sources, coefficient, figures, ((str(path), sha256_of(path)),))


def _load_case(reader: _Reader, table, where: str, count: int, slab: HollowSlab, width: float) -> LoadCase:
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
    placement = VehiclePlacement(reader.number(table, "vehicle_centre_y_m", where, NON_NEGATIVE), width)
    case = LoadCase(reader.text(table, "name", where), reader.integer(table, "slab", where, 1), placement, **optional)
    try:
        distribution_coefficient(np.eye(count), slab.width_m, case.slab, case.placement)  # slab index and wheels
    except SlabBridgeError as error:
        raise SlabBridgeError(f"{reader.path}: {where}: {error}") from None
    return case


def _reference(reader: _Reader, table) -> tuple[float | None, tuple]:
    reader.known(table, REFERENCE_KEYS, "reference")
    coefficient = reader.number(table, "eq19_coefficient_m", "reference", POSITIVE) \
        if "eq19_coefficient_m" in table else None
    figures = table.get("figures", {})
    reader.known(figures, FIGURE_KEYS, "reference.figures")
    if not all(isinstance(v, str) for v in figures.values()):
        raise SlabBridgeError(f"{reader.path}: reference.figures = {figures!r}: expected figure names (text)")
    return coefficient, tuple(sorted(figures.items()))
