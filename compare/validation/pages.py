"""The pages of the validation study's report, each drawn from the study's data and histories only."""

import numpy as np

from compare.keys import height_key
from compare.report.frame import (
    TEXT_PT, cover, figure_note, model_style, signed_percent, text_block, verdict_page, wrapped_text,
)
from compare.report.layout import axes_grid, table
from compare.report.parameters import parameters_page
from compare.validation.span_pages import SPAN_PAGES
from compare.validation.verdict import LIMIT_PAGE


def _models_at(histories, height):
    return [(model, columns) for (h, model), columns in histories.items() if h == height]


def _heights(histories):
    return list(dict.fromkeys(h for h, _ in histories))


TIME_LABEL = "time from the model's first rear-tire landing [s]"


def deflection_histories(figure, data, histories):
    heights = _heights(histories)
    top = wrapped_text(figure, ["Total deflection: the vehicle's static part + dynamic; the girder's self-weight excluded"
                                f"{figure_note(data, 'deflection_histories')}. Negative times: the rear falling (models "
                                "that integrate the fall); readings with a rigid stage I start at the landing."], 0.935,
                       size=TEXT_PT + 1)
    for axes, height in zip(axes_grid(figure, 1, len(heights), top=top - 0.01, sharey_rows=True)[0], heights):
        for model, columns in _models_at(histories, height):
            axes.plot(columns["time_from_first_rear_landing_s"], 1e3 * np.asarray(columns["midspan_deflection_m"]),
                      label=model, **model_style(model))
        axes.set(title=f"h = {height} m", xlabel=TIME_LABEL, ylabel="mid-span deflection, down [mm]")
        axes.grid(alpha=0.3)
        axes.legend(fontsize=TEXT_PT, loc="lower right")


def error_tables(figure, data, _histories):
    top = 0.93
    for quantity, label, scale, digits in (("peak_midspan_deflection_m", "peak mid-span deflection [mm]", 1e3, 2),
                                           ("peak_midspan_moment_Nm", "peak mid-span moment [kN m]", 1e-3, 1)):
        rows = [[row["reading"], height_key(row["height_m"]), row["engine"], f"{scale * row['method']:.{digits}f}",
                 f"{scale * row['engine_value']:.{digits}f}", signed_percent(row["method_error"], 1),
                 signed_percent(row["engine_excess"], 1)]
                for row in data["errors"] if row["quantity"] == quantity]
        top = table(figure, ["reading", "h [m]", "engine", "method", "engine", "(method - engine) / engine",
                             "(engine - method) / method"], rows, top=top, title=label)
    wrapped_text(figure, ["Readings: paper = the equations as printed; consistent = printed inconsistencies corrected; "
                          "mechanics = the method, corrected (coupled fall, no impulse, compression-only tires). The "
                          "source's claims are judged on page 1 and on the page of its FEM description."], top,
                 size=TEXT_PT + 1)


def limit_page(figure, data, _histories):
    """Eq. 18 by every model (a table, when M_s is given), M(h), and the limit height against M_s (the inverse
    of each reading's M(h): an engineer reads their own design moment off it)."""
    limit = data["limit"]
    top = 0.93
    if limit["design_moment_Nm"] is None:
        top = wrapped_text(figure, [limit["missing"] + " The limit height against M_s is drawn instead."], top,
                           size=TEXT_PT + 1)
    else:
        top = table(figure, *limit_table(limit), top=top, title=(
            f"Limit heights for M_s = {limit['design_moment_Nm'] / 1e3:.1f} kN m ({limit['design_moment_source']}); "
            f"searched up to h = {limit['searched_up_to_m']:.3g} m"))
    chart = limit.get("limit_chart") or {}
    (moments_axes, chart_axes), = axes_grid(figure, 1, 2, top=top, right=0.7 if chart else 1.0)
    styles = {model: model_style(model) for model in limit["moment_curves"]}
    for model, curve in limit["moment_curves"].items():
        if curve:
            h, m = np.asarray(curve).T
            engine = model in data["meta"]["engines"]
            number = list(data["meta"]["engines"]).index(model) if engine else 0
            moments_axes.plot(100 * h, m / 1e3, marker=ENGINE_MARKERS[number % len(ENGINE_MARKERS)] if engine else None,
                              ms=7 - 2 * number, mfc="none" if number else None, label=model,
                              **(styles[model] | ({"lw": 0} if engine else {})))
    if limit["design_moment_Nm"] is not None:
        moments_axes.axhline(limit["design_moment_Nm"] / 1e3, color="red", lw=1, label="design moment M_s")
    moments_axes.set(xlabel="bump height h [cm]", ylabel="peak mid-span moment [kN m]",
                     title="Peak moment against bump height")
    moments_axes.grid(alpha=0.3)
    moments_axes.legend(fontsize=TEXT_PT, loc="lower right")
    _limit_chart(chart_axes, chart, styles, limit["design_moment_Nm"])
    if chart:
        models = list(chart["limit_heights_m"])
        rows = [[f"{d / 1e3:.0f}"] + [("-" if h is None else f"{100 * h:.1f}") for h in
                                       (chart["limit_heights_m"][m][i] for m in models)]
                for i, d in enumerate(chart["design_moments_Nm"])]
        table(figure, ["M_s [kN m]"] + [m.removeprefix("analytic[").rstrip("]") for m in models], rows,
              top=top, left=0.72, title="h_lim [cm] by reading, against M_s", align=["right"] * (len(models) + 1))


def limit_table(limit) -> tuple[list, list]:
    columns = ["model", "h_lim (the first crossing)", "dM/dh [kN m/m]", "1 % of M_s [cm]", "runs", "where M >= M_s"]
    rows = []
    for model, found in limit["limits"].items():
        if found is None:
            rows.append([model, "FAILED", "-", "-", "-", "-"])
            continue
        reached = found["status"] == "reached"
        rows.append([model, found["text"], f"{found['moment_slope_Nm_per_m'] / 1e3:.0f}" if reached else "-",
                     f"{100 * found['height_per_percent_m']:.2f}" if reached and found["height_per_percent_m"] else "-",
                     found["evaluations"], found["intervals_text"] + ("  NON-MONOTONIC" if found["non_monotonic"] else "")])
    return columns, rows


ENGINE_MARKERS = ("v", "^", "s")  # the engines' points, each its own shape and size: coinciding ones all show


def _limit_chart(axes, chart, styles, design_Nm) -> None:
    if not chart:
        axes.set_axis_off()
        return
    design = np.asarray(chart["design_moments_Nm"]) / 1e3
    for model, heights in chart["limit_heights_m"].items():
        values = np.array([np.nan if h is None else 100 * h for h in heights])
        axes.plot(design, values, label=model, **styles[model])
    for number, (engine, points) in enumerate(chart["engine_upper_bounds"].items()):
        m, h = np.asarray(points).T
        axes.plot(m / 1e3, 100 * h, ENGINE_MARKERS[number % len(ENGINE_MARKERS)], ms=7 - 2 * number, ls="none",
                  color=styles[engine]["color"], mfc="none" if number else styles[engine]["color"],
                  label=f"{engine} runs (h_lim at most h)")
    if design_Nm is not None:
        axes.axvline(design_Nm / 1e3, color="red", lw=1, label="design moment M_s")
    axes.set(xlabel="design moment M_s [kN m]", ylabel="limit height h_lim [cm]",
             title="Limit height against the design moment")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=TEXT_PT, loc="upper left")


HEIGHT_MARKERS = ("o", "s", "^", "D")  # one marker and dash per height, the colour the model's
HEIGHT_LINES = ("-", "--", ":", "-.")


def convergence_page(figure, data, _histories):
    convergence = data["modal_convergence"]
    modes = np.asarray(convergence["modes"])
    rows = [[reading, height, signed_percent(values["moment_change_20_to_40"], 3)]
            for reading, by_height in convergence["readings"].items() for height, values in by_height.items()]
    top = table(figure, ["reading", "h [m]", "peak moment, n = 20 -> 40"], rows, top=0.93, right=0.36,
                title="The method against its mode count (unconverged above 0.1 %)")
    checks = [row for row in data.get("integrator_convergence", []) if row["engine"] == "exudyn"]
    if checks:
        right_top = table(figure, ["Exudyn variant", "moment", "deflection", "moment vs method"],
                          [[row["variant"], signed_percent(row["moment_change"]), signed_percent(row["deflection_change"]),
                            signed_percent(row["moment_against_method"])] for row in checks],
                          top=0.93, left=0.39, title=f"Exudyn's integrator, h = {checks[0]['height_m']:g} m (peaks vs "
                          "its default run; moment vs the corrected method)")
        top = min(top, right_top)
    for axes, (quantity, label, scale) in zip(axes_grid(figure, 1, 2, top=top)[0],
                                              (("peak_deflection_m", "peak deflection [mm]", 1e3),
                                               ("peak_moment_Nm", "peak moment [kN m]", 1e-3))):
        for reading, by_height in convergence["readings"].items():
            style = model_style(f"analytic[{reading}]")
            for number, (height, values) in enumerate(by_height.items()):
                axes.plot(modes, scale * np.asarray(values[quantity]), marker=HEIGHT_MARKERS[number % len(HEIGHT_MARKERS)],
                          ms=4, label=f"{reading}, h = {height} m", color=style["color"], lw=1,
                          ls=HEIGHT_LINES[number % len(HEIGHT_LINES)])
        axes.set(xscale="log", xlabel="mode count n", ylabel=label,
                 title=f"{label.split(' [')[0]} against n{figure_note(data, 'modal_convergence')}")
        axes.set_xticks(modes, [str(m) for m in modes])
        axes.minorticks_off()
        axes.grid(alpha=0.3)
    axes.legend(fontsize=TEXT_PT, loc="center left", bbox_to_anchor=(1.01, 0.5))


def energy_page(figure, data, _histories):
    rows = []
    for row in data["energy_audit"]:
        landing = sum(row["landing_kinetic_energy_J"].values())
        rows.append([row["reading"], height_key(row["height_m"]), f"{row['drop_energy_J']:.0f}", f"{landing:.0f}",
                     f"{row['after_stage_two_kinetic_energy_J']['total']:.0f}",
                     f"{row['stage_two_change_J']:.0f} ({signed_percent(row['stage_two_change_of_drop'], 0)})"])
    top = table(figure, ["reading", "h [m]", "drop energy [J]", "kinetic energy at landing [J]",
                         "after stage II [J]", "stage II change [J] (of the drop)"], rows, top=0.93,
                title="Energy audit (the drop energy g h (m_t2 + m_b r_1 / a), Eq. 9)")
    engines = list(dict.fromkeys(e for row in data["correction_ladder"] for e in row["deflection_error"]))
    ladder = [[height_key(row["height_m"]), row["step"], f"{1e3 * row['peak_deflection_m']:.2f}"]
              + [signed_percent(row["deflection_error"][e], 1) if e in row["deflection_error"] else "-" for e in engines]
              for row in data["correction_ladder"]]
    table(figure, ["h [m]", "the corrections one at a time (from consistent)", "peak deflection [mm]"]
          + [f"error vs {e}" for e in engines], ladder, top=top,
          title="The corrections one at a time: peak mid-span deflection, error = (method - engine) / engine")


def damping_page(figure, data, _histories):
    rows = data["damping"]
    models = list(dict.fromkeys(r["model"] for r in rows))
    ratios = list(dict.fromkeys(r["damping_ratio"] for r in rows))
    heights = list(dict.fromkeys(r["height_m"] for r in rows))
    (axes,), = axes_grid(figure, 1, 1, top=0.93, right=0.78)
    width = 0.8 / (len(models) * len(ratios))
    for i, (model, ratio) in enumerate((m, z) for m in models for z in ratios):
        values = [next((r["peak_deflection_m"] for r in rows if r["model"] == model and r["damping_ratio"] == ratio
                        and r["height_m"] == h), np.nan) for h in heights]
        given = ratio == ratios[0]
        bars = axes.bar(np.arange(len(heights)) + i * width, 1e3 * np.asarray(values), width,
                        label=f"{model}, zeta = {ratio}", color=model_style(model)["color"],
                        hatch=None if given else "//", edgecolor="white" if given else "k", linewidth=0.5)
        axes.bar_label(bars, fmt="%.2f", fontsize=TEXT_PT)
    axes.set_xticks(np.arange(len(heights)) + 0.4 - width / 2, [f"h = {height_key(h)} m" for h in heights])
    axes.set(ylabel="peak mid-span deflection [mm]",
             title=f"Damping ratio: the input's {ratios[0]} (plain) against a typical 0.02 (hatched)")
    axes.legend(fontsize=TEXT_PT, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    law = [[row["engine"], height_key(row["height_m"]), signed_percent(row["deflection_change"]),
            signed_percent(row["moment_change"])] for row in data["damping_law"]]
    top = table(figure, ["engine", "h [m]", "deflection", "moment"], law, top=0.45, left=0.8,
                title="Stiffness-proportional")
    wrapped_text(figure, ["Mass-proportional (Eq. 1's C dy/dt) damps mode n with zeta omega_1 / omega_n; "
                          "stiffness-proportional with zeta omega_n / omega_1. Both engines use mass-proportional, as "
                          "the method: a sensitivity, not an engine disagreement."], top, size=TEXT_PT, x=0.8)


def contact_page(figure, data, histories):
    heights = _heights(histories)
    grid = axes_grid(figure, 2, len(heights), top=0.93, sharey_rows=True)
    for column, height in enumerate(heights):
        for row, tire in enumerate(("rear", "front")):
            axes = grid[row][column]
            for model, columns in _models_at(histories, height):
                axes.plot(columns["time_from_first_rear_landing_s"], 1e-3 * np.asarray(columns[f"{tire}_tire_force_N"]),
                          label=model, **model_style(model))
            axes.axhline(0, color="k", lw=0.5)
            axes.set(title=f"{tire} tire, h = {height} m", ylabel=f"{tire} tire force [kN]")
            if row == 1:
                axes.set_xlabel(TIME_LABEL)
            axes.grid(alpha=0.3)
    grid[0][-1].legend(fontsize=TEXT_PT, loc="upper right")


def contact_words_page(figure, data, _histories):
    lines = [f"{model} h = {height} m: {contact_sentence(events)}"
             for model, by_height in data["contact"].items() for height, events in by_height.items()]
    top = text_block(figure, lines, y=0.94)
    kinds = {}
    for f in data["flags"]:
        where = f["model"] + (f" h = {height_key(f['height_m'])} m" if f["height_m"] is not None else "")
        kinds.setdefault(f["kind"], {})[where] = f["text"]
    lines = []
    for kind, runs in kinds.items():
        lines.append(f"{kind.upper()} ({len(runs)}): " + "; ".join(f"{where}: {text}" for where, text in runs.items()))
    wrapped_text(figure, lines, top - 0.01, size=TEXT_PT)


def contact_sentence(events: dict) -> str:
    """What happened at both tires, in words, from a ContactEvents summary."""
    parts = []
    for tire in ("rear", "front"):
        t = events[tire]
        text = f"{tire}: peak {t['peak_force_N'] / 1e3:.1f} kN ({t['peak_force_ratio']:.2f} x static)"
        if t["first_landing_s"]:
            text += f", lands at {t['first_landing_s']:.3f} s"
        if t["liftoff_s"]:
            text += (f", leaves the deck at {_times(t['liftoff_s'])} s, re-lands at {_times(t['relanding_s'])} s "
                     f"(airborne {t['airborne_s']:.3f} s)")
        if t["tensile_intervals_s"]:
            text += ", tensile (cannot separate) over " + "; ".join(f"{a:.3f}-{b:.3f} s" for a, b in t["tensile_intervals_s"])
        parts.append(text)
    flags = events["outside_linear_tire_range"]
    return "; ".join(parts) + (".  OUTSIDE THE LINEAR TIRE'S RANGE: " + "; ".join(flags) if flags else ".")


def _times(values):
    shown = [f"{v:.3f}" for v in values if v is not None]
    return ", ".join(shown) if shown else "none"


def audit_page(figure, data, _histories):
    heights = list(data["audit"][0]["change_vs_paper"]) if data["audit"] else []
    rows = [[row["choice"], row["equation"], ("* " if row["is_paper"] else "") + row["option"]]
            + [signed_percent(row["change_vs_paper"][h]) for h in heights] for row in data["audit"]]
    table(figure, ["choice", "equation", "option"] + [f"h = {h} m" for h in heights], rows, top=0.94,
          title="Each reading choice alone: the peak deflection's change against the paper's reading (* the paper's)")


def assumptions_page(figure, data, _histories):
    wrapped_text(figure, [f"{a['what']} ({a['equation']}): {a['reading']}" for a in data["assumptions"]], 0.93,
                 size=TEXT_PT + 1)


def claim_readings_page(figure, data, _histories):
    rows = data.get("claim_readings") or []
    if not rows:
        wrapped_text(figure, ["The input's [reference] carries no claim of the source on the method's error: nothing "
                              "to judge under the source's own FEM description."], 0.93, size=TEXT_PT + 1)
        return
    top = wrapped_text(figure, [
        "The source's FEM model is described in words only; each reading below changes one thing those words leave "
        "open (compare/validation/claims.py) and judges the claim, within 2 points, by the engine "
        f"({rows[0].get('engine', '')}; a reading's own runs at its quick settings) against the paper's reading. "
        "Total: the peak deflection; dynamic: the peak "
        "less the static deflection under the vehicle at rest. No reading is tuned to reach the claim."], 0.93,
        size=TEXT_PT + 1)
    cells = [[r["reading"], f"{r['height_m']:g}", f"{r['claimed']:.2%}", f"{r['total_excess']:.1%}",
              r["total_verdict"].upper(), f"{r['dynamic_excess']:.1%}", r["dynamic_verdict"].upper()]
             if "error" not in r else [r["reading"], f"{r['height_m']:g}", "-", "FAILED", r["error"][:60], "-", "-"]
             for r in rows]
    below = table(figure, ["reading of the FEM description", "h [m]", "claimed", "total", "verdict", "dynamic part",
                           "verdict"], cells, top=top - 0.01)
    close = [r for r in rows if "error" not in r and "reproduced" in (r["total_verdict"], r["dynamic_verdict"])]
    note = ("Within 2 points of the claim: " + ", ".join(sorted({r["reading"] for r in close}))) if close else \
        "No reading comes within 2 points of the claim."
    figure.text(0.02, below - 0.01, note, fontsize=TEXT_PT + 2, weight="bold", va="top")  # the table's conclusion


VALIDATION_PAGES = (
    ("Verdict", verdict_page), ("Cover: where this report came from", cover), ("Parameters", parameters_page),
    ("Mid-span deflection histories", deflection_histories),
    ("Peak errors: method against engines", error_tables),
    ("The source's claim under its own FEM description", claim_readings_page), (LIMIT_PAGE, limit_page),
    *SPAN_PAGES,
    ("Modal convergence of the method, every reading", convergence_page),
    ("Energy audit and the corrections one at a time", energy_page),
    ("Damping: ratio and beam damping law", damping_page),
    ("Tire contact: both tires, every model", contact_page), ("Tire contact in words, and every flag", contact_words_page),
    ("Audit: each reading choice alone", audit_page), ("Assumptions: the code's, then the input's", assumptions_page),
)
