"""What a source claims about its case: the `[reference]` table of a parameter file.

The suite's own numbers never depend on it; the report shows a claim beside them only
where the input carries it, and judges it by the suite's numbers. A file `based_on`
another does not inherit the base's claims (they belong to the case that states them).

    [reference]
    peak_deflection_engine_excess = [        # "FEM larger than the method by ..." at a height
      { height_m = 0.20, value = 0.0902, source = "Sec. 4.1" },
    ]
    reduction_factor = { value = 0.90, source = "Sec. 4.1" }  # the source's h_lim reduction
    figures = { deflection_histories = "Figs. 4-5", modal_convergence = "Figs. 6-7" }
"""

import math
from dataclasses import dataclass

from .errors import ParameterError, check_known_keys

FIGURE_KEYS = ("deflection_histories", "modal_convergence")
REFERENCE_KEYS = ("peak_deflection_engine_excess", "reduction_factor", "figures")
HEIGHT_MATCH_M = 1e-9  # a claim applies to a height only if it names that height


@dataclass(frozen=True)
class Claim:
    height_m: float
    value: float
    source: str


@dataclass(frozen=True)
class Reference:
    peak_deflection_engine_excess: tuple[Claim, ...] = ()
    reduction_factor: float | None = None
    reduction_factor_source: str = ""
    figures: tuple[tuple[str, str], ...] = ()

    def claim_at(self, height_m: float) -> Claim | None:
        return next((c for c in self.peak_deflection_engine_excess if abs(c.height_m - height_m) <= HEIGHT_MATCH_M), None)

    def figure(self, key: str) -> str:
        """The source's figure for a report page (e.g. "Figs. 4-5"), or "" when the input names none."""
        return dict(self.figures).get(key, "")

    def summary(self) -> dict:
        return {"peak_deflection_engine_excess": [vars(c) for c in self.peak_deflection_engine_excess],
                "reduction_factor": self.reduction_factor, "reduction_factor_source": self.reduction_factor_source,
                "figures": dict(self.figures)}


def parse_reference(path, table) -> Reference:
    """The [reference] table of `path`, validated; a ParameterError names the key and the value."""
    if not isinstance(table, dict):
        raise ParameterError(f"{path}: [reference] must be a table, got {table!r}")
    check_known_keys(path, table, REFERENCE_KEYS, "reference")
    claims = tuple(_claim(path, i, item) for i, item in enumerate(_list(path, table.get("peak_deflection_engine_excess", []))))
    factor, factor_source = None, ""
    if "reduction_factor" in table:
        entry = table["reduction_factor"]
        factor, factor_source = _value_and_source(path, "reference.reduction_factor", entry)
        if not 0 < factor <= 1:
            raise ParameterError(f"{path}: reference.reduction_factor = {factor!r}: expected a number in (0, 1]")
    figures = table.get("figures", {})
    if not isinstance(figures, dict) or not all(isinstance(v, str) for v in figures.values()):
        raise ParameterError(f"{path}: reference.figures = {figures!r}: expected a table of figure names (text)")
    check_known_keys(path, figures, FIGURE_KEYS, "reference.figures")
    return Reference(claims, factor, factor_source, tuple(sorted(figures.items())))


def _list(path, value):
    if not isinstance(value, list):
        raise ParameterError(f"{path}: reference.peak_deflection_engine_excess = {value!r}: expected a list of tables")
    return value


def _claim(path, index, item) -> Claim:
    where = f"reference.peak_deflection_engine_excess[{index}]"
    if not isinstance(item, dict) or set(item) - {"height_m", "value", "source"} or not {"height_m", "value"} <= set(item):
        raise ParameterError(f"{path}: {where} = {item!r}: expected {{ height_m = ..., value = ..., source = \"...\" }}")
    height, value = (_number(path, f"{where}.{key}", item[key]) for key in ("height_m", "value"))
    if height < 0:
        raise ParameterError(f"{path}: {where}.height_m = {height!r}: expected a height >= 0 m")
    return Claim(height, value, str(item.get("source", "")))


def _value_and_source(path, where, entry) -> tuple[float, str]:
    if isinstance(entry, dict):
        if set(entry) - {"value", "source"} or "value" not in entry:
            raise ParameterError(f"{path}: {where} = {entry!r}: expected a number or {{ value = ..., source = \"...\" }}")
        return _number(path, where, entry["value"]), str(entry.get("source", ""))
    return _number(path, where, entry), ""


def _number(path, where, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"{path}: {where} = {value!r}: expected a finite number")
    return float(value)
