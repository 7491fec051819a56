"""The whole span: envelopes, deflected shapes at the peaks, Eq. 18 at every section and the critical one.

With a design envelope M_d(x) (models/span.py) Eq. 18 becomes: h_lim is the lowest h at which
max over the judged stations of M_max(x; h) / M_d(x) reaches 1, M_max(x; h) the largest
sagging moment at x over the drop; the station where it does is the critical section. With
only a mid-span M_s (the envelope "midspan") mid-span governs, as in the paper.
"""

import numpy as np

from analytic.limit import Guide, limit_height
from models.span import design_moments_Nm, envelope_kind


def peak_instants(response) -> dict[str, float]:
    """The times of the peak mid-span deflection and of the peak mid-span moment [s]."""
    return {"peak_deflection_s": float(response.time_s[np.argmax(response.midspan_deflection_m)]),
            "peak_moment_s": float(response.time_s[np.argmax(response.midspan_moment_Nm)])}


def shapes(response) -> dict:
    """The deflection and the moment along the span at each peak instant."""
    span = response.span
    result = {}
    for name, time in peak_instants(response).items():
        k = int(np.argmin(np.abs(response.time_s - time)))
        landing = response.contact.first_landing_s
        result[name] = {"time_s": time, "time_from_first_rear_landing_s": None if landing is None else time - landing,
                        "deflection_m": span.deflection_m[k].tolist(), "moment_Nm": span.moment_Nm[k].tolist()}
    return result


def critical_section(response, params, midspan_design_Nm: float | None) -> dict | None:
    """The station of the largest M_max / M_d and that ratio; None when only mid-span is judged."""
    stations = response.span.stations_m
    design = design_moments_Nm(params, stations, midspan_design_Nm)
    if design is None:
        return None
    peak = response.span.moment_Nm.max(axis=0)
    ratio = np.where(np.isfinite(design), peak / np.where(np.isfinite(design), design, 1.0), -np.inf)
    j = int(np.argmax(ratio))
    return {"x_m": float(stations[j]), "ratio": float(ratio[j]), "design_Nm": float(design[j]),
            "peak_moment_Nm": float(peak[j]), "midspan_ratio": _midspan_ratio(stations, ratio)}


def _midspan_ratio(stations, ratio) -> float | None:
    j = int(np.argmin(np.abs(stations - 0.5 * stations[-1])))
    return float(ratio[j]) if np.isfinite(ratio[j]) else None


def span_section(responses: dict, params, midspan_design_Nm: float | None) -> dict:
    """{model: {height: envelope, shapes, critical section}} and the design envelope along the span."""
    kind = envelope_kind(params)
    result = {"envelope_kind": kind, "models": {}}
    for model, by_height in responses.items():
        for h, response in by_height.items():
            if response.span is None:
                continue
            entry = {"envelope": response.span.envelope(), "shapes": shapes(response),
                     "critical": critical_section(response, params, midspan_design_Nm)}
            result["models"].setdefault(model, {})[str(h)] = entry
            stations = response.span.stations_m
    if result["models"]:
        design = design_moments_Nm(params, stations, midspan_design_Nm)
        result["stations_m"] = stations.tolist()
        result["design_moment_Nm"] = None if design is None else [None if not np.isfinite(v) else float(v)
                                                                  for v in design]
    if midspan_design_Nm is None and kind == "midspan":
        result["governs"] = "none judged (no design moment is given)"
    elif kind == "midspan":
        result["governs"] = "mid-span (only a mid-span design moment is given: Eq. 18 as the paper)"
    else:
        result["governs"] = f"the critical section of the {kind} design envelope"
    return result


def critical_limit(run, params, midspan_design_Nm: float | None, bound, guide=None, name: str = "") -> dict | None:
    """Eq. 18 at every section: the first h at which the largest M_max / M_d reaches 1, and where; run(h) ->
    Response with span outputs. None when only mid-span is judged (or there is no design moment to scale).
    guide: another model's result (its "_guide"), which places a slow model's runs (analytic/limit.py)."""
    if design_moments_Nm(params, [0.5 * params.bridge.span_m], midspan_design_Nm) is None:
        return None
    responses = {}

    def ratio(h):
        responses[h] = run(h)
        return critical_section(responses[h], params, midspan_design_Nm)["ratio"]

    found = limit_height(ratio, 1.0, bound, guide)
    result = {"status": found.status, "height_m": found.height_m, "text": found.text(),
              "searched_up_to_m": found.searched_up_to_m, "evaluations": found.evaluations,
              "exceeded_intervals_m": [list(i) for i in found.exceeded_m], "non_monotonic": found.non_monotonic,
              "intervals_text": found.intervals_text().replace("M_s", "the design envelope"),
              "_guide": Guide(name, ratio, found)}
    if found.reached:
        at = critical_section(responses.get(found.height_m) or run(found.height_m), params, midspan_design_Nm)
        result.update(critical_x_m=at["x_m"], ratio_at_midspan=at["midspan_ratio"])
    return result


def span_lines(data) -> list[str]:
    """What governs, and Eq. 18 at every section, in words."""
    section = data["span"]
    lines = [f"Governing section of Eq. 18: {section['governs']}."]
    for model, found in section.get("critical_limits", {}).items():
        where = f" at x = {found['critical_x_m']:.2f} m" if found.get("critical_x_m") is not None else ""
        lines.append(f"{model}: Eq. 18 at every section: {found['text']}{where}")
    return lines
