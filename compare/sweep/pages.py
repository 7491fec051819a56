"""The sweep report (PDF): the method's error over the population, where each reading holds, the reduction rule."""

import numpy as np

from compare.report.frame import TEXT_PT, model_style, signed_percent, text_block, verdict_page, write_report
from compare.sweep.summary import WITHIN, error_names, varying_groups

GROUP_LABELS = {"mass_ratio": "vehicle / bridge mass, phi m_v / (m l) [-]",
                "frequency_ratio": "body bounce / bridge f1 [-]", "phi": "distribution coefficient phi [-]",
                "height_over_static_deflection": "h / static mid-span deflection [-]"}


def summary_lines(spec, data) -> list[str]:
    lines = [f"Sweep {spec.name}: {data['cases']} cases from {spec.base_file}; {data['records']} case x model "
             f"results ({data['computed']} computed in this run, {data['cached']} from the cache).",
             f"Sampling: {spec.plan}" + (f", {spec.cases} cases, seed {spec.seed}" if spec.plan != "grid"
                                         else f", {spec.points} points per range") + "; varied: "
             + ", ".join(_vary_text(v) for v in spec.vary) + ".",
             "Heights: " + (f"each model's own limit height (Eq. 18) for {design_text(spec)}"
                            if spec.heights == "limit" else ", ".join(f"{h:g} m" for h in spec.heights)) + ".",
             ("Verified model per case: the first available of " + ", ".join(spec.reference) + "." if spec.reference
              else "Verified model per case: none named (sweep.reference is empty): no reading is judged."), ""]
    for name, result in data["readings"].items():
        against = ", ".join(f"{model} on {count}" for model, count in result["verified_models"].items())
        lines.append(f"{name} ({result['rows']} rows; verified model: {against}):")
        for error, stats in result["errors"].items():
            if stats["count"]:
                lines.append(f"    {error}: median {stats['median']:+.1%}, 5-95 % {stats['p5']:+.1%} .. "
                             f"{stats['p95']:+.1%}, range {stats['min']:+.1%} .. {stats['max']:+.1%} "
                             f"({stats['count']} values)")
            else:
                lines.append(f"    {error}: no comparable values")
        fraction = result["within_10_percent_fraction"]
        lines.append(f"    within {WITHIN:.0%} of the verified model: "
                     + (f"{fraction:.0%} of {result['judged_rows']}" if fraction is not None else "not judged"))
        if result.get("verified_limit_outside_linear_tire"):
            lines.append(f"    {result['verified_limit_outside_linear_tire']} of these verified limits lie outside the "
                         "linear tire's range (vehicle.tire_linear_*): read them as far, not as safe drops")
        if "rule_unconservative_fraction" in result:
            rule = result["rule_unconservative_fraction"]
            lines.append(f"    the {spec.reduction_factor:.0%} rule is unconservative (factor x method limit > "
                         "verified limit) in " + (f"{rule:.0%} of {result['rule_judged_rows']} cases"
                                                  if rule is not None else "no judged case"))
    if not data["readings"]:
        lines.append("No method reading could be compared with a verified model.")
    lines += ["", "Results per model: " + "; ".join(f"{m} {c['ok']} ok, {c['failed']} failed"
                                                    for m, c in data["models"].items())]
    non_monotonic = {m: c["non_monotonic"] for m, c in data["models"].items() if c.get("non_monotonic")}
    if non_monotonic:
        lines.append("NON-MONOTONIC MOMENT (M(h) falls back below M_s inside the bound; each limit is the first "
                     "crossing): " + "; ".join(f"{m} in {n} cases" for m, n in non_monotonic.items()))
    for failure in data["failures"][:12]:
        lines.append(f"FAILED case {failure['case']} {failure['model']}: {failure['error'][:140]}")
    if len(data["failures"]) > 12:
        lines.append(f"... {len(data['failures']) - 12} more failures in sweep.json")
    return lines


def design_text(spec) -> str:
    if spec.design_moment_Nm is not None:
        return f"the design moment M_s = {spec.design_moment_Nm:.4g} N m"
    if spec.design_moment_over_static is not None:
        return (f"M_s = {spec.design_moment_over_static:g} x the case's static mid-span moment of the vehicle at rest "
                "(vehicle-induced, self-weight excluded)")
    return "each case's bridge.design_moment_Nm"


def _vary_text(vary) -> str:
    if vary.kind == "fraction_of":
        return f"{vary.key} = {vary.values[1]:g} x {vary.values[0]}"
    if vary.kind == "choice":
        return f"{vary.key} in {{{', '.join(f'{v:g}' for v in vary.values)}}}"
    return f"{vary.key} {vary.kind.replace('_', '-')} [{vary.values[0]:g}, {vary.values[1]:g}]"


def _readings(errors):
    return list(dict.fromkeys(row["reading"] for row in errors))


def _values(rows, name, group=None):
    chosen = [row for row in rows if row.get(name) is not None and (group is None or row.get(group) is not None)]
    return chosen


def distribution_page(spec, errors):
    def draw(figure, _data, _histories):
        names = error_names(spec)
        for column, name in enumerate(names):
            axes = figure.add_axes([0.07 + 0.47 * column, 0.12, 0.4 if len(names) > 1 else 0.86, 0.74])
            for index, reading in enumerate(_readings(errors)):
                values = [row[name] for row in _values([r for r in errors if r["reading"] == reading], name)]
                if values:
                    axes.hist(np.array(values) * 100, bins=30, histtype="step", lw=1.5, label=reading,
                              color=model_style(index)["color"])
            for edge in (-WITHIN, WITHIN):
                axes.axvline(edge * 100, color="0.5", ls=":")
            axes.set(xlabel=f"{name} [%]  (method - verified) / verified", ylabel="rows")
            axes.legend(fontsize=TEXT_PT)
    return "The method's error over the population, per reading", draw


def _log_x_if_wide(axes, values) -> None:
    """A log x scale where the values span a decade or more; a narrower range stays linear (a log axis labels it by
    its minor ticks, whose labels run into each other)."""
    positive = [v for v in values if v > 0]
    if positive and max(positive) >= 10 * min(positive):
        axes.set_xscale("log")


def groups_page(spec, errors):
    name = error_names(spec)[-1]

    def draw(figure, _data, _histories):
        present = varying_groups(errors)
        for slot, group in enumerate(present):
            axes = figure.add_axes([0.07 + 0.47 * (slot % 2), 0.56 - 0.44 * (slot // 2), 0.4, 0.33])
            shown = []
            for index, reading in enumerate(_readings(errors)):
                rows = _values([r for r in errors if r["reading"] == reading], name, group)
                shown += [row[group] for row in rows]
                axes.scatter([row[group] for row in rows], [100 * row[name] for row in rows], s=8,
                             color=model_style(index)["color"], label=reading)
            axes.axhspan(-100 * WITHIN, 100 * WITHIN, color="0.9", zorder=0)
            axes.set(xlabel=GROUP_LABELS[group], ylabel=f"{name} [%]")
            if group in ("mass_ratio", "height_over_static_deflection"):
                _log_x_if_wide(axes, shown)
        if present:  # one legend of the readings for every panel, in the free corner right of the title
            figure.legend(*figure.axes[0].get_legend_handles_labels(), loc="upper right", fontsize=TEXT_PT,
                          bbox_to_anchor=(0.98, 0.93), ncol=min(4, len(_readings(errors))))
    return f"{name} against the derived groups (grey band: within {WITHIN:.0%})", draw


def region_page(spec, errors):
    def draw(figure, _data, _histories):
        readings = _readings(errors)
        for slot, reading in enumerate(readings[:4]):
            axes = figure.add_axes([0.07 + 0.47 * (slot % 2), 0.56 - 0.44 * (slot // 2), 0.4, 0.33])
            rows = [r for r in errors if r["reading"] == reading and r["within_10_percent"] is not None]
            for within, marker, label in ((True, "o", f"within {WITHIN:.0%}"), (False, "x", "outside")):
                chosen = [r for r in rows if r["within_10_percent"] is within]
                axes.scatter([r["mass_ratio"] for r in chosen], [r["frequency_ratio"] for r in chosen], s=14,
                             marker=marker, color="tab:green" if within else "tab:red", label=label)
            axes.set(xlabel=GROUP_LABELS["mass_ratio"], ylabel=GROUP_LABELS["frequency_ratio"], title=reading)
            _log_x_if_wide(axes, [r["mass_ratio"] for r in rows])
            axes.title.set_fontsize(9)
            axes.legend(fontsize=TEXT_PT)
        if len(readings) > 4:
            figure.text(0.02, 0.02, f"{len(readings) - 4} more readings: sweep.json", fontsize=TEXT_PT)
    return f"Where each reading is within {WITHIN:.0%} of the verified model", draw


def rule_page(spec, errors):
    def draw(figure, _data, _histories):
        axes = figure.add_axes([0.08, 0.1, 0.55, 0.76])
        top = 0.0
        for index, reading in enumerate(_readings(errors)):
            rows = _values([r for r in errors if r["reading"] == reading], "limit_height_error")
            x = np.array([r["limit_height_verified_m"] for r in rows])
            y = spec.reduction_factor * np.array([r["limit_height_method_m"] for r in rows])
            axes.scatter(100 * x, 100 * y, s=10, color=model_style(index)["color"], label=reading)
            top = max(top, *(100 * x), *(100 * y)) if rows else top
        axes.plot([0, top], [0, top], color="0.3", lw=1, label="rule height = verified limit")
        axes.set(xlabel="verified limit height [cm]", ylabel=f"{spec.reduction_factor:.0%} x method limit height [cm]")
        axes.legend(fontsize=TEXT_PT)
        text_block(figure, ["Above the line the rule's height would overload", "the verified bridge (unconservative)."],
                   x=0.66, y=0.85)
    return f"The {spec.reduction_factor:.0%} reduction rule over the population", draw


def sweep_verdict(spec, data) -> dict:
    """Page 1 and stdout: the headline (how often each reading is within WITHIN of the verified model), the
    table of each reading's error statistics, the failures."""
    readings = data["readings"]
    judged = {name: r["within_10_percent_fraction"] for name, r in readings.items()
              if r["within_10_percent_fraction"] is not None}
    if judged:
        headline = (f"Over {data['cases']} cases, within {WITHIN:.0%} of the verified model: "
                    + ", ".join(f"{name} {fraction:.0%}" for name, fraction in judged.items()))
    else:
        headline = f"Over {data['cases']} cases: no reading judged (no verified model result to judge it by)"
    rows = []
    for name, result in readings.items():
        for error, stats in result["errors"].items():
            rows.append([name, error] + ([signed_percent(stats[k], 1) for k in ("median", "p5", "p95", "min", "max")]
                                         + [stats["count"]] if stats["count"] else ["-"] * 5 + [0]))
    failures = data.get("failures") or []
    flags = [f"FAILED ({len(failures)} case x model results; sweep.json: failures)"] if failures else ["Failures: none."]
    return {"headline": headline, "answer": summary_lines(spec, data)[:3],
            "table": {"title": "Each reading's error against the verified model (method - verified) / verified",
                      "columns": ["reading", "error", "median", "5 %", "95 %", "min", "max", "values"], "rows": rows},
            "flags": flags}


def write_sweep_report(path, spec, data, errors) -> None:
    pages = [("Verdict: sweep", verdict_page),
             ("Sweep summary", lambda figure, d, _h: text_block(figure, summary_lines(spec, d), y=0.94))]
    if errors:
        pages += [distribution_page(spec, errors), groups_page(spec, errors), region_page(spec, errors)]
        if spec.heights == "limit" and spec.reduction_factor:
            pages.append(rule_page(spec, errors))
    write_report(path, data, {}, pages)
