"""One case of a sweep, as a pure function of its CaseSpec, and the disk cache of the results.

run_case never raises: a failure (an input the model refuses, an engine that fails) is a
record with status "failed" and the message. A record holds the case's varied values
(their parameter keys, units in the names), the derived groups and the model's result:
its limit height (heights "limit") or its peak mid-span deflection and moment per height, and
whether the linear tire holds there (at the limit: one more run of the model at h_lim).
"""

import json
import math
import os
import sys
import time
from pathlib import Path

from models import interrupts
from models.scenario import Drop

from compare.registry import DEFAULT_READING, method_model, model_entry

COST_S = {"analytic": 0.15, "exudyn": 0.18, "mujoco": 0.5}  # s: one drop (engines), one limit scan (analytic)
ENGINE_LIMIT_EVALUATIONS = 11  # drops per engine limit search guided by the corrected method (the shipped sweep:
#                                9 on average, 5-22), its guide's scan, and one more at the limit for the tire check


def derived_groups(params) -> dict[str, float]:
    """The dimensionless groups a population is read along.

    mass_ratio: phi m_vehicle / (m l), the vehicle's share on the girder against its mass;
    frequency_ratio: the body bounce on a rigid deck, sqrt(sum_i k_ti k_ai / (k_ti + k_ai) / m_b) / 2 pi,
    against the girder's f_1; phi: the distribution coefficient; static_deflection_m: the girder's mid-span
    deflection under the vehicle at rest (h / it is each record's height_over_static_deflection).
    """
    b, v = params.bridge, params.vehicle
    series = sum(k_t * k_a / (k_t + k_a) for k_t, k_a in ((v.front_suspension_stiffness_N_m, v.front_tire_stiffness_N_m),
                                                       (v.rear_suspension_stiffness_N_m, v.rear_tire_stiffness_N_m)))
    body = math.sqrt(series / v.body_mass_kg) / (2 * math.pi)
    return {"mass_ratio": b.distribution_coefficient * v.total_mass_kg / (b.mass_per_length_kg_m * b.span_m),
            "frequency_ratio": body / (b.natural_frequency_rad_s(1) / (2 * math.pi)),
            "phi": b.distribution_coefficient,
            "static_deflection_m": method_model(params, DEFAULT_READING).static_midspan()[0]}


def design_moment_Nm(case, params) -> float:
    """M_s of Eq. 18 for the case: the spec's, else its multiple of the static vehicle moment at mid-span
    (exact, the vehicle at rest; self-weight excluded as in Eq. 18), else the case's bridge.design_moment_Nm."""
    if case.design_moment_Nm is not None:
        return case.design_moment_Nm
    if case.design_moment_over_static is not None:
        return case.design_moment_over_static * method_model(params, DEFAULT_READING).static_midspan()[1]
    if params.bridge.design_moment_Nm is None:
        raise ValueError("bridge.design_moment_Nm: missing; the limit height needs a design moment")
    return params.bridge.design_moment_Nm


def _tire_range(response, suffix: str) -> dict:
    """Whether the linear tire holds in this run (models/contact.py flags), and the flags themselves."""
    flags = response.contact.outside_linear_range()
    return {f"linear_tire_holds{suffix}": not flags, f"tire_range_flags{suffix}": "; ".join(flags)}


def run_case(case) -> dict:
    """The record of one case x model."""
    start = time.perf_counter()
    record = {"case": case.case, "model": case.model, "key": case.key(), **dict(case.values)}
    try:
        params = case.parameters()
        groups = derived_groups(params)
        record.update(groups)
        entry = model_entry(case.model)
        settings = entry.settings(case.quick)
        entry.check_inputs(params, settings)
        if case.heights == "limit":
            design = design_moment_Nm(case, params)
            found = entry.limit_height(params, design, settings)  # an engine: guided by the corrected method
            record.update(design_moment_Nm=design, limit_height_m=found.height_m, limit_status=found.status,
                          limit_evaluations=found.evaluations, limit_crossings=len(found.crossings_m),
                          limit_non_monotonic=found.non_monotonic, limit_intervals=found.intervals_text(),
                          limit_largest_ratio_below=found.largest_ratio_below,
                          height_over_static_deflection=(found.height_m / groups["static_deflection_m"]
                                                         if found.height_m is not None else None))
            if found.reached:
                record.update(_tire_range(entry.run(params, Drop(found.height_m), settings), "_at_limit"))
        else:
            for h in case.heights:
                response = entry.run(params, Drop(h), settings)
                record[f"peak_deflection_m@{h!r}"] = response.peak_midspan_deflection_m
                record[f"peak_moment_Nm@{h!r}"] = response.peak_midspan_moment_Nm
                record.update(_tire_range(response, f"@{h!r}"))
        record["status"] = "ok"
    except Exception as error:  # a case that fails is a result of the sweep, not its end
        record.update(status="failed", error=f"{type(error).__name__}: {error}")
    record["run_time_s"] = time.perf_counter() - start
    return record


def run_batch(cases) -> list[dict]:
    """Several cases in one task, with BLAS pinned to one thread (two workers on two cores)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return [run_case(case) for case in cases]


def estimated_cost_s(case) -> float:
    """Rough seconds of one case x model (compare.sweep.benchmark measures the real figures)."""
    analytic = case.model.startswith("analytic[")
    per = COST_S["analytic"] if analytic else COST_S.get(case.model, 1.0)
    count = (1 if analytic else ENGINE_LIMIT_EVALUATIONS) if case.heights == "limit" else len(case.heights)
    return per * count


def batches(cases, at_least_s: float = 1.0) -> list[list]:
    """Cases grouped into tasks of at least about at_least_s of work each."""
    groups, current, cost = [], [], 0.0
    for case in cases:
        current.append(case)
        cost += estimated_cost_s(case)
        if cost >= at_least_s:
            groups.append(current)
            current, cost = [], 0.0
    return groups + ([current] if current else [])


class Cache:
    """One JSON file per CaseSpec key under a folder; only the client writes."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def path(self, case) -> Path:
        return self.folder / f"{case.key()}.json"

    def get(self, case) -> dict | None:
        """The cached record of `case`, or None: none yet, or a damaged one (not JSON, not a record, or one whose
        key is not its file's), which is recomputed with a warning naming the file."""
        path = self.path(case)
        if not path.exists():
            return None
        try:
            record = json.loads(path.read_text())
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
            return self._damaged(path, f"unreadable ({type(error).__name__}: {error})")
        if not isinstance(record, dict) or record.get("key") != path.stem or "case" not in record:
            return self._damaged(path, "not the record its name says")
        return record

    @staticmethod
    def _damaged(path, why: str) -> None:
        print(f"warning: sweep cache {path}: {why}; recomputing it", file=sys.stderr)
        return None

    def put(self, record: dict) -> None:
        """The record written whole, then renamed into place: one step that a signal does not cut (raised after it),
        so an interrupted sweep keeps each finished record and leaves no '.part' file."""
        path = self.folder / f"{record['key']}.json"
        temporary = path.with_suffix(".part")
        with interrupts.deferred():
            temporary.write_text(json.dumps(record, allow_nan=False))
            os.replace(temporary, path)
