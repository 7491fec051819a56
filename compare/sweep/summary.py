"""A sweep's numbers: every method reading against the verified model of its case, and their statistics.

The verified model of a case is the first model of spec.reference, other than the one
compared, with a result there (an engine on the engine cases, else e.g. analytic[mechanics];
an engine is compared with the other engine). Errors are fractions, signed
as (method - verified) / verified:

    heights "limit":  limit_height_error = h_lim,method / h_lim,verified - 1; the reduction
                      rule is unconservative where factor * h_lim,method > h_lim,verified
                      (the rule's height would still overload the verified bridge);
    heights [h...]:   peak_deflection_error and peak_moment_error at each h.

A reading is "within 10 %" on a case where every error of the row is within +-10 %.
"""

import math
from collections import defaultdict

import numpy as np

GROUPS = ("mass_ratio", "frequency_ratio", "phi", "height_over_static_deflection")
WITHIN = 0.10
GROUP_BINS = 4


def _by_case(records):
    cases = defaultdict(dict)
    for record in records:
        cases[record["case"]][record["model"]] = record
    return cases


def _verified(spec, models: dict, compared: str):
    for name in spec.reference:
        record = models.get(name) if name != compared else None
        if record is not None and record["status"] == "ok":
            return record
    return None


def error_rows(spec, records) -> list[dict]:
    """One row per case x compared model (x height for a heights list) against its verified model: every
    reading, and an engine against the other (their disagreement over the population)."""
    rows = []
    compared = spec.models + spec.engines
    carried = [v.key for v in spec.vary] + [g for g in GROUPS if g != "height_over_static_deflection"]
    for case, models in sorted(_by_case(records).items()):
        for name in compared:
            method, verified = models.get(name), _verified(spec, models, name)
            if method is None or method["status"] != "ok" or verified is None:
                continue
            base = {"case": case, "reading": name, "verified_model": verified["model"],
                    **{k: method[k] for k in carried + ["static_deflection_m"]}}
            if spec.heights == "limit":
                rows.append(base | _limit_errors(spec, method, verified))
            else:
                rows += [base | _height_errors(method, verified, h) for h in spec.heights]
    return rows


def _limit_errors(spec, method, verified) -> dict:
    h_m, h_v = method["limit_height_m"], verified["limit_height_m"]
    row = {"limit_height_method_m": h_m, "limit_height_verified_m": h_v, "limit_status_method": method["limit_status"],
           "limit_status_verified": verified["limit_status"],
           "height_over_static_deflection": verified.get("height_over_static_deflection")}
    row["verified_linear_tire_holds"] = verified.get("linear_tire_holds_at_limit")
    both = h_m is not None and h_v is not None and method["limit_status"] == verified["limit_status"] == "reached"
    row["limit_height_error"] = h_m / h_v - 1 if both else None
    row["rule_unconservative"] = (spec.reduction_factor * h_m > h_v) if both and spec.reduction_factor else None
    row["within_10_percent"] = abs(row["limit_height_error"]) <= WITHIN if both else None
    return row


def _height_errors(method, verified, h) -> dict:
    errors = {}
    for quantity in ("deflection", "moment"):
        unit = "m" if quantity == "deflection" else "Nm"
        mine, theirs = method[f"peak_{quantity}_{unit}@{h!r}"], verified[f"peak_{quantity}_{unit}@{h!r}"]
        errors[f"peak_{quantity}_error"] = mine / theirs - 1
    return {"height_m": h, "height_over_static_deflection": h / method["static_deflection_m"], **errors,
            "within_10_percent": all(abs(e) <= WITHIN for e in errors.values())}


def varying_groups(rows) -> list[str]:
    """The derived groups that take more than one value over the rows (a constant one explains nothing)."""
    return [g for g in GROUPS if len({row[g] for row in rows if row.get(g) is not None}) > 1]


def error_names(spec) -> tuple[str, ...]:
    return ("limit_height_error",) if spec.heights == "limit" else ("peak_deflection_error", "peak_moment_error")


def summary(spec, records, errors) -> dict:
    """Counts, failures, and per reading: the error statistics, the within-10 % fraction overall and per
    quartile bin of each derived group, and the fraction where the reduction rule is unconservative."""
    failed = [r for r in records if r["status"] == "failed"]
    per_model = defaultdict(lambda: {"ok": 0, "failed": 0})
    for record in records:
        per_model[record["model"]][record["status"]] += 1
        if record.get("limit_non_monotonic"):  # M(h) falls back below M_s inside the bound: limit = first crossing
            per_model[record["model"]]["non_monotonic"] = per_model[record["model"]].get("non_monotonic", 0) + 1
    readings = {}
    for name in dict.fromkeys(row["reading"] for row in errors):
        rows = [row for row in errors if row["reading"] == name]
        readings[name] = _reading_summary(spec, rows)
    return {"cases": len({r["case"] for r in records}), "records": len(records), "models": dict(per_model),
            "failures": [{"case": r["case"], "model": r["model"], "error": r["error"]} for r in failed],
            "readings": readings, "within": WITHIN, "reduction_factor": spec.reduction_factor,
            "heights": spec.heights if spec.heights == "limit" else list(spec.heights)}


def _reading_summary(spec, rows) -> dict:
    verified = [row["verified_model"] for row in rows]
    result = {"rows": len(rows), "verified_models": {m: verified.count(m) for m in sorted(set(verified))}, "errors": {}}
    for name in error_names(spec):
        values = np.array([row[name] for row in rows if row.get(name) is not None], dtype=float)
        result["errors"][name] = _statistics(values)
    judged = [row["within_10_percent"] for row in rows if row["within_10_percent"] is not None]
    result["within_10_percent_fraction"] = float(np.mean(judged)) if judged else None
    result["judged_rows"] = len(judged)
    result["within_10_percent_by_group"] = {g: _binned(rows, g) for g in varying_groups(rows)}
    if spec.heights == "limit":
        outside = [row for row in rows if row.get("verified_linear_tire_holds") is False]
        result["verified_limit_outside_linear_tire"] = len(outside)
        rule = [row["rule_unconservative"] for row in rows if row["rule_unconservative"] is not None]
        result["rule_unconservative_fraction"] = float(np.mean(rule)) if rule else None
        result["rule_judged_rows"] = len(rule)
    return result


def _statistics(values) -> dict:
    if values.size == 0:
        return {"count": 0}
    p5, p50, p95 = np.percentile(values, [5, 50, 95])
    return {"count": int(values.size), "median": float(p50), "p5": float(p5), "p95": float(p95),
            "min": float(values.min()), "max": float(values.max()), "mean": float(values.mean())}


def _binned(rows, group) -> list[dict]:
    """The within-10 % fraction in GROUP_BINS bins of equal count along one derived group."""
    pairs = [(row[group], row["within_10_percent"]) for row in rows
             if row.get(group) is not None and row["within_10_percent"] is not None and math.isfinite(row[group])]
    if not pairs:
        return []
    pairs.sort()
    bins = []
    for chunk in np.array_split(np.arange(len(pairs)), min(GROUP_BINS, len(pairs))):
        values = [pairs[i] for i in chunk]
        bins.append({"low": values[0][0], "high": values[-1][0], "count": len(values),
                     "within_10_percent_fraction": float(np.mean([w for _, w in values]))})
    return bins
