"""A population sweep as data: the base parameter file, what varies, how it is sampled, which models run.

    [sweep]
    name = "..."
    parameters = "tan2017_section41"          # base parameter file (path relative to the spec, or shipped)
    models = ["analytic[paper]", "analytic[mechanics]"]   # run on every case
    engines = ["exudyn", "mujoco"]            # run on the first `engine_cases` cases
    engine_cases = 50
    reference = ["exudyn", "mujoco", "analytic[mechanics]"]  # the verified models, in order of preference
    heights_m = "limit"                       # each model's own limit height, or a list [0.1, 0.2]
    design_moment_Nm = 1.2e6                  # for "limit": M_s of Eq. 18 (else the base file's), or
    design_moment_over_static = 3.0           #   M_s as a multiple of each case's static vehicle moment
    reduction_factor = 0.9                    # optional: the rule judged (else the base file's [reference])
    quick = false

    [sampling]
    plan = "latin_hypercube"                  # or "grid" (`points` per varied key)
    cases = 1000
    seed = 1

    [vary]                                    # "section.key" = one of:
    "bridge.span_m" = { uniform = [15.0, 35.0] }
    "bridge.damping_ratio" = { log_uniform = [0.01, 0.05] }
    "vehicle.body_mass_kg" = { choice = [10000.0, 20000.0, 38000.0] }
    "test.rear_axle_position_m" = { fraction_of = "bridge.span_m", value = 0.5 }

Every case is a frozen, picklable CaseSpec; its hash keys the cache.
"""

import functools
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from models.errors import ParameterError, check_known_keys
from models.files import read_toml, resolve_named_file, sha256_of
from models.loading import load_parameters
from models.schema import KEYS_BY_PATH

from compare.registry import ENGINE_NAMES, model_entry

DISTRIBUTIONS = ("uniform", "log_uniform", "choice", "fraction_of")
PLANS = ("latin_hypercube", "grid")
SWEEP_KEYS = ("name", "parameters", "models", "engines", "engine_cases", "reference", "heights_m", "design_moment_Nm",
              "design_moment_over_static", "reduction_factor", "quick")


@dataclass(frozen=True)
class Vary:
    key: str
    kind: str
    values: tuple  # (low, high) for uniform / log_uniform; the choices; (other key, fraction) for fraction_of


@dataclass(frozen=True)
class SweepSpec:
    name: str
    path: str
    base_file: str
    base_sha256: str
    models: tuple[str, ...]
    engines: tuple[str, ...]
    engine_cases: int
    reference: tuple[str, ...]
    heights: object             # "limit" or a tuple of heights [m]
    design_moment_Nm: float | None
    design_moment_over_static: float | None
    reduction_factor: float | None
    quick: bool
    plan: str
    cases: int
    points: int
    seed: int
    vary: tuple[Vary, ...]


@dataclass(frozen=True)
class CaseSpec:
    """One case x model: everything that decides its result (and so its cache key)."""

    case: int
    values: tuple[tuple[str, float], ...]
    base_file: str
    base_sha256: str
    model: str
    heights: object
    design_moment_Nm: float | None          # None: design_moment_over_static, else the case's bridge.design_moment_Nm
    design_moment_over_static: float | None
    quick: bool

    def parameters(self):
        """The base parameter file (and every file it is based on) with the case's values, validated as --set
        overrides are."""
        return load_parameters(self.base_file, [f"{key}={value!r}" for key, value in self.values])

    def key(self) -> str:
        """The hash of everything that decides the result: every resolved parameter value (after based_on and
        the case's values, so a changed parent file changes it), the model, the scenario, the settings and the
        model code; computed once per CaseSpec (the cache, the run and the records ask for it)."""
        return self._key

    @functools.cached_property
    def _key(self) -> str:
        from compare.report.provenance import model_code_sha256

        try:
            resolved = sorted(self.parameters().values().items())
        except ValueError:  # a case the models refuse: its values and every file of the base's chain
            resolved = [self.values, load_parameters(self.base_file).files]
        text = json.dumps([resolved, self.model, self.heights, self.design_moment_Nm, self.design_moment_over_static,
                           self.quick, model_code_sha256()], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:32]


def load_spec(path) -> SweepSpec:
    """A checked SweepSpec; a ParameterError names the file, the key and the value."""
    path = Path(path)
    document = read_toml(path, "sweep spec")
    unknown = sorted(set(document) - {"sweep", "sampling", "vary"})
    if unknown:
        raise ParameterError(f"{path}: unknown table [{unknown[0]}]; expected sweep, sampling, vary")
    sweep, sampling, vary = (document.get(name, {}) for name in ("sweep", "sampling", "vary"))
    _known(path, sweep, SWEEP_KEYS, "sweep")
    _known(path, sampling, ("plan", "cases", "points", "seed"), "sampling")
    base = resolve_named_file(path, "sweep.parameters", sweep.get("parameters"))
    params = load_parameters(base)
    models = _names(path, sweep, "models", ())
    engines = _names(path, sweep, "engines", ())
    for name in models + engines:
        _model(path, name)
    if any(e not in ENGINE_NAMES for e in engines):
        raise ParameterError(f"{path}: sweep.engines = {list(engines)}: expected some of {', '.join(ENGINE_NAMES)}")
    if not models + engines:
        raise ParameterError(f"{path}: sweep.models and sweep.engines are both empty: nothing to run")
    reference = _names(path, sweep, "reference", tuple(engines))
    heights = _heights(path, sweep.get("heights_m", "limit"), params)
    design, over_static = _design_moment(path, sweep, heights, params, _flat(vary))
    factor = sweep.get("reduction_factor", params.reference.reduction_factor)
    if factor is not None and not (_number(factor) and 0 < factor <= 1):
        raise ParameterError(f"{path}: sweep.reduction_factor = {factor!r}: expected a number in (0, 1]")
    plan = sampling.get("plan", "latin_hypercube")
    if plan not in PLANS:
        raise ParameterError(f"{path}: sampling.plan = {plan!r}: expected one of {', '.join(PLANS)}")
    counts = {key: sampling.get(key, default) for key, default in (("cases", 20), ("points", 3), ("seed", 0))}
    for key, value in counts.items():
        lowest = 0 if key == "seed" else 1
        if isinstance(value, bool) or not isinstance(value, int) or value < lowest:
            raise ParameterError(f"{path}: sampling.{key} = {value!r}: expected a whole number >= {lowest}")
    engine_cases = sweep.get("engine_cases", counts["cases"])
    if isinstance(engine_cases, bool) or not isinstance(engine_cases, int) or engine_cases < 0:
        raise ParameterError(f"{path}: sweep.engine_cases = {engine_cases!r}: expected a whole number >= 0")
    quick = sweep.get("quick", False)
    if not isinstance(quick, bool):
        raise ParameterError(f"{path}: sweep.quick = {quick!r}: expected true or false")
    return SweepSpec(str(sweep.get("name", path.stem)), str(path), str(base), sha256_of(base), models, engines,
                     engine_cases, reference, heights, design, over_static, factor, quick, plan, counts["cases"], counts["points"],
                     counts["seed"], tuple(_vary(path, key, entry) for key, entry in _flat(vary).items()))


def _design_moment(path, sweep, heights, params, vary) -> tuple[float | None, float | None]:
    """(design_moment_Nm, design_moment_over_static): at most one given; for "limit" one of them, or the
    base file's bridge.design_moment_Nm, or a varied bridge.design_moment_Nm."""
    design, over_static = sweep.get("design_moment_Nm"), sweep.get("design_moment_over_static")
    if design is not None and over_static is not None:
        raise ParameterError(f"{path}: sweep.design_moment_Nm and sweep.design_moment_over_static are both given; "
                             "expected one")
    for key, value in (("design_moment_Nm", design), ("design_moment_over_static", over_static)):
        if value is not None and not _positive(value):
            raise ParameterError(f"{path}: sweep.{key} = {value!r}: expected a number > 0")
    from_cases = params.bridge.design_moment_Nm is not None or "bridge.design_moment_Nm" in vary
    if heights == "limit" and design is None and over_static is None and not from_cases:
        raise ParameterError(f"{path}: sweep.heights_m = \"limit\" needs a design moment: sweep.design_moment_Nm [N m], "
                             "sweep.design_moment_over_static, or bridge.design_moment_Nm in the base file or [vary]")
    return (None if design is None else float(design)), (None if over_static is None else float(over_static))


def _flat(table: dict, prefix: str = "") -> dict:
    """[vary] with dotted keys as TOML nests them (bridge.span_m = {...}) or quoted ("bridge.span_m" = {...})."""
    flat = {}
    for key, entry in table.items():
        name = f"{prefix}{key}"
        if isinstance(entry, dict) and entry and not set(entry) & set(DISTRIBUTIONS) and \
                all(isinstance(v, dict) for v in entry.values()):
            flat |= _flat(entry, name + ".")
        else:
            flat[name] = entry
    return flat


def _known(path, table, keys, where):
    if not isinstance(table, dict):
        raise ParameterError(f"{path}: [{where}] must be a table")
    check_known_keys(path, table, keys, where)


def _names(path, table, key, default) -> tuple[str, ...]:
    value = table.get(key, list(default))
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value) or len(set(value)) != len(value):
        raise ParameterError(f"{path}: sweep.{key} = {value!r}: expected a list of distinct model names")
    return tuple(value)


def _model(path, name):
    try:
        model_entry(name)
    except ValueError as error:
        raise ParameterError(f"{path}: {error}") from None


def _heights(path, value, params):
    if value == "limit":
        return "limit"
    if not isinstance(value, list) or not value or not all(_number(v) for v in value):
        raise ParameterError(f"{path}: sweep.heights_m = {value!r}: expected \"limit\" or a list of heights [m]")
    for h in value:
        try:
            params.check_bump_height(float(h))
        except ValueError as error:
            raise ParameterError(f"{path}: sweep.heights_m: {error}") from None
    if len(set(value)) != len(value):
        raise ParameterError(f"{path}: sweep.heights_m = {value!r}: each height once, please")
    return tuple(float(h) for h in value)


def _vary(path, key, entry) -> Vary:
    if key not in KEYS_BY_PATH or KEYS_BY_PATH[key].is_list or KEYS_BY_PATH[key].choices:
        raise ParameterError(f"{path}: vary.{key}: expected a parameter key with one number (models/README.md)")
    if not isinstance(entry, dict) or len(entry) not in (1, 2) or not set(entry) & set(DISTRIBUTIONS):
        raise ParameterError(f"{path}: vary.{key} = {entry!r}: expected one of {', '.join(DISTRIBUTIONS)}")
    given = [k for k in DISTRIBUTIONS if k in entry]
    if len(given) > 1:
        raise ParameterError(f"{path}: vary.{key} = {entry!r} gives {' and '.join(given)}: expected one distribution")
    extra = set(entry) - set(DISTRIBUTIONS) - ({"value"} if "fraction_of" in entry else set())
    if extra:
        raise ParameterError(f"{path}: vary.{key}: unknown entry {sorted(extra)[0]!r} beside {given[0]}")
    kind = next(k for k in DISTRIBUTIONS if k in entry)
    values = entry[kind]
    if kind == "fraction_of":
        if values not in KEYS_BY_PATH or not _number(entry.get("value")):
            raise ParameterError(f"{path}: vary.{key}: fraction_of = {values!r} needs a parameter key and a number value")
        return Vary(key, kind, (values, float(entry["value"])))
    if not isinstance(values, list) or not values or not all(_number(v) for v in values):
        raise ParameterError(f"{path}: vary.{key}.{kind} = {values!r}: expected a list of numbers")
    if kind in ("uniform", "log_uniform") and (len(values) != 2 or not values[0] < values[1]
                                              or (kind == "log_uniform" and values[0] <= 0)):
        raise ParameterError(f"{path}: vary.{key}.{kind} = {values!r}: expected [low, high] with low < high"
                             + (" and low > 0" if kind == "log_uniform" else ""))
    return Vary(key, kind, tuple(float(v) for v in values))


def _number(value) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)


def _positive(value) -> bool:
    return _number(value) and value > 0


def case_count(spec: SweepSpec) -> int:
    """How many cases the spec makes (before any is built: a grid's size is the product of its axes)."""
    if spec.plan != "grid":
        return spec.cases
    count = 1
    for vary in spec.vary:
        if vary.kind != "fraction_of":
            count *= len(vary.values) if vary.kind == "choice" else spec.points
    return count


def result_count(spec: SweepSpec) -> int:
    """How many case x model results the spec makes."""
    cases = case_count(spec)
    return cases * len(spec.models) + min(cases, spec.engine_cases) * len(spec.engines)


def sample(spec: SweepSpec) -> list[dict[str, float]]:
    """The cases' varied values: a Latin hypercube (seeded) or a full grid; fraction_of keys follow."""
    free = [v for v in spec.vary if v.kind != "fraction_of"]
    if spec.plan == "grid":
        axes = [_grid_values(v, spec.points) for v in free]
        units = np.array(np.meshgrid(*axes, indexing="ij")).reshape(len(free), -1).T if free else np.zeros((1, 0))
        cases = [dict(zip((v.key for v in free), row)) for row in units]
    else:
        from scipy.stats import qmc

        unit = qmc.LatinHypercube(d=max(1, len(free)), seed=spec.seed).random(spec.cases)
        cases = [{v.key: _from_unit(v, u) for v, u in zip(free, row)} for row in unit]
    base = load_parameters(spec.base_file).values()
    return [_with_fractions(spec, case, base) for case in cases]


def _grid_values(vary: Vary, points: int) -> list[float]:
    if vary.kind == "choice":
        return list(vary.values)
    return [_from_unit(vary, u) for u in np.linspace(0.0, 1.0, points)]


def _from_unit(vary: Vary, u: float) -> float:
    """A value of the distribution at the quantile u in [0, 1]."""
    if vary.kind == "uniform":
        return float(vary.values[0] + u * (vary.values[1] - vary.values[0]))
    if vary.kind == "log_uniform":
        low, high = np.log(vary.values)
        return float(np.exp(low + u * (high - low)))
    return float(vary.values[min(int(u * len(vary.values)), len(vary.values) - 1)])


def _with_fractions(spec: SweepSpec, case: dict, base: dict) -> dict:
    """The case's values with each fraction_of key, a fraction of its key's value in the case (else the base
    file's: `base`, its flat values)."""
    for vary in spec.vary:
        if vary.kind == "fraction_of":
            other, fraction = vary.values
            case[vary.key] = fraction * case.get(other, base[other])
    return {key: float(value) for key, value in case.items()}


def case_specs(spec: SweepSpec) -> list[CaseSpec]:
    """Every case x model: the models on every case, the engines on the first engine_cases."""
    specs = []
    for index, values in enumerate(sample(spec)):
        names = spec.models + (spec.engines if index < spec.engine_cases else ())
        items = tuple(sorted(values.items()))
        specs += [CaseSpec(index, items, spec.base_file, spec.base_sha256, name, spec.heights, spec.design_moment_Nm,
                           spec.design_moment_over_static, spec.quick) for name in names]
    return specs
