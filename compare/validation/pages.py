"""The pages of the validation study's report, each drawn from the study's data and histories only."""

import numpy as np

from compare.keys import height_key
from compare.report.frame import (
    TEXT_PT, cover, figure_note, model_style, signed_percent, text_block, verdict_page, wrapped_text,
)
from compare.report.layout import axes_grid, table
from compare.report.parameters import parameters_page
from compare.validation.span_pages import SPAN_PAGES


def _models_at(histories, height):
    return [(model, columns) for (h, model), columns in histories.items() if h == height]


def _heights(histories):
    return list(dict.fromkeys(h for h, _ in histories))


def _shared_axes(figure, rows: int, columns: int, top: float = 0.86):
    """A grid of axes sharing the y-scale along each row (panel pairs compare at a glance)."""
    grid = figure.add_gridspec(rows, columns, top=top, bottom=0.09, left=0.07, right=0.98, hspace=0.45, wspace=0.15)
    axes = [[None] * columns for _ in range(rows)]
    for r in range(rows):
        for c in range(columns):
            axes[r][c] = figure.add_subplot(grid[r, c], sharey=axes[r][0] if c else None)
    return axes


TIME_LABEL = "time from the model's first rear-tire landing [s]"


def deflection_histories(figure, data, histories):
    heights = _heights(histories)
    for axes, height in zip(_shared_axes(figure, 1, len(heights))[0], heights):
        for number, (model, columns) in enumerate(_models_at(histories, height)):
            axes.plot(columns["time_from_first_rear_landing_s"], 1e3 * np.asarray(columns["midspan_deflection_m"]),
                      label=model, lw=1, **model_style(number))
        axes.set(title=f"h = {height} m", xlabel=TIME_LABEL, ylabel="mid-span deflection, down [mm]")
        axes.grid(alpha=0.3)
        axes.legend(fontsize=TEXT_PT)
    text_block(figure, ["Total deflection: the vehicle's static part + dynamic; the girder's self-weight excluded"
                        f"{figure_note(data, 'deflection_histories')}. Negative times: the rear falling (models that "
                        "integrate the fall); readings with a rigid stage I start at the landing."], y=0.935)


def error_tables(figure, data, _histories):
    header = (f"{'reading':<30} {'h [m]':>7} {'engine':<8} {'method':>10} {'engine':>10} {'method err':>11} "
              f"{'engine excess':>14}")
    blocks = []
    for quantity, unit, scale in (("peak_midspan_deflection_m", "mm", 1e3), ("peak_midspan_moment_Nm", "kN m", 1e-3)):
        blocks += [f"{quantity} [{unit}]", header]
        for row in (r for r in data["errors"] if r["quantity"] == quantity):
            blocks.append(f"{row['reading'][:30]:<30} {height_key(row['height_m']):>7} {row['engine']:<8} "
                          f"{scale * row['method']:>10.3f} {scale * row['engine_value']:>10.3f} "
                          f"{row['method_error']:>11.1%} {row['engine_excess']:>14.1%}")
        blocks.append("")
    blocks.append("method err = (method - engine) / engine; engine excess = (engine - method) / method.")
    blocks.append("Readings: paper = the equations as printed; consistent = printed inconsistencies corrected; "
                  "mechanics = the method, corrected (coupled fall, no impulse, compression-only tires).")
    if data["claims"]:
        blocks.append("The source's claims (the input's [reference]), judged within 2 percentage points:")
        for claim in data["claims"]:
            blocks.append(f"  h = {height_key(claim['height_m'])} m, {claim['engine']}: claimed "
                          f"{claim['claimed_engine_excess']:.2%} ({claim['source']}), measured "
                          f"{claim['measured_engine_excess']:.1%}: {claim['verdict'].upper()}")
    text_block(figure, blocks, y=0.94)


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
    styles = {model: model_style(number) for number, model in enumerate(limit["moment_curves"])}
    for model, curve in limit["moment_curves"].items():
        if curve:
            h, m = np.asarray(curve).T
            engine = model in data["meta"]["engines"]
            number = list(data["meta"]["engines"]).index(model) if engine else 0
            moments_axes.plot(100 * h, m / 1e3, marker=ENGINE_MARKERS[number % len(ENGINE_MARKERS)] if engine else None,
                              ms=7 - 2 * number, mfc="none" if number else None, lw=0 if engine else 1.2, label=model,
                              **styles[model])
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
        axes.plot(design, values, lw=1.2, label=model, **styles[model])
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


def convergence_page(figure, data, _histories):
    convergence = data["modal_convergence"]
    modes = np.asarray(convergence["modes"])
    lines = ["Peak moment from n = 20 to the last n (a reading is flagged unconverged above 0.1 %):"]
    for column, (quantity, label, scale) in enumerate((("peak_deflection_m", "peak deflection [mm]", 1e3),
                                                        ("peak_moment_Nm", "peak moment [kN m]", 1e-3))):
        axes = figure.add_axes([0.07 + 0.48 * column, 0.09, 0.41, 0.6])
        number = 0
        for reading, by_height in convergence["readings"].items():
            for height, values in by_height.items():
                axes.plot(modes, scale * np.asarray(values[quantity]), marker="o", ms=3, lw=1,
                          label=f"{reading}, h = {height} m", **model_style(number))
                number += 1
                if column == 1:
                    lines.append(f"  {reading}, h = {height} m: {values['moment_change_20_to_40']:+.3%}")
        axes.set(xscale="log", xlabel="mode count n", ylabel=label,
                 title=f"{label.split(' [')[0]} against n{figure_note(data, 'modal_convergence')}")
        axes.set_xticks(modes, [str(m) for m in modes])
        axes.minorticks_off()
        axes.grid(alpha=0.3)
        axes.legend(fontsize=TEXT_PT)
    checks = data.get("integrator_convergence", [])
    if checks:
        lines.append(f"Exudyn's peaks at h = {checks[0]['height_m']:g} m against its default run (moment / deflection), and "
                     "its peak moment against the corrected method's (exact in time):")
        lines += [f"  {row['variant']:<42} {signed_percent(row['moment_change']):>8} / {signed_percent(row['deflection_change']):>8}"
                  f"   against the method {signed_percent(row['moment_against_method']):>8}"
                  for row in checks if row["engine"] == "exudyn"]
    text_block(figure, lines, y=0.94)


def energy_page(figure, data, _histories):
    lines = ["Energy audit [J] (drop energy g h (m_t2 + m_b r_1 / a), Eq. 9):",
             f"{'reading':<40} {'h [m]':>7} {'drop':>9} {'KE landing':>11} {'KE after II':>12} {'stage II change':>16}"]
    for row in data["energy_audit"]:
        landing = sum(row["landing_kinetic_energy_J"].values())
        lines.append(f"{row['reading'][:40]:<40} {height_key(row['height_m']):>7} {row['drop_energy_J']:>9.0f} "
                     f"{landing:>11.0f} {row['after_stage_two_kinetic_energy_J']['total']:>12.0f} "
                     f"{row['stage_two_change_J']:>9.0f} ({row['stage_two_change_of_drop']:+.0%})")
    lines += ["", "The corrections one at a time (peak mid-span deflection; error = (method - engine) / engine):"]
    for row in data["correction_ladder"]:
        errors = ", ".join(f"{engine} {error:+.1%}" for engine, error in row["deflection_error"].items())
        lines.append(f"  h = {height_key(row['height_m'])} m  {row['step']:<44} "
                     f"{1e3 * row['peak_deflection_m']:8.2f} mm  {errors}")
    text_block(figure, lines, y=0.94)


def damping_page(figure, data, _histories):
    rows = data["damping"]
    models = list(dict.fromkeys(r["model"] for r in rows))
    ratios = list(dict.fromkeys(r["damping_ratio"] for r in rows))
    heights = list(dict.fromkeys(r["height_m"] for r in rows))
    axes = figure.add_axes([0.07, 0.09, 0.55, 0.78])
    width = 0.8 / (len(models) * len(ratios))
    for i, (model, ratio) in enumerate((m, z) for m in models for z in ratios):
        values = [next((r["peak_deflection_m"] for r in rows if r["model"] == model and r["damping_ratio"] == ratio
                        and r["height_m"] == h), np.nan) for h in heights]
        bars = axes.bar(np.arange(len(heights)) + i * width, 1e3 * np.asarray(values), width,
                        label=f"{model}, zeta = {ratio}", color=model_style(i)["color"])
        axes.bar_label(bars, fmt="%.2f", fontsize=TEXT_PT)
    axes.set_xticks(np.arange(len(heights)) + 0.4 - width / 2, [f"h = {height_key(h)} m" for h in heights])
    given = next((r["damping_ratio"] for r in rows if r["is_input"]), None)
    axes.set(ylabel="peak mid-span deflection [mm]",
             title=f"Damping ratio: the input's {given} against a typical 0.02")
    axes.legend(fontsize=TEXT_PT)
    lines = ["Beam damping law (the input's damping", "ratio on mode 1):", ""]
    for row in data["damping_law"]:
        lines += [f"{row['engine']} h = {height_key(row['height_m'])} m:", f"  {row['other_law']}",
                  f"  instead of {row['default_law']}:",
                  f"  deflection {row['deflection_change']:+.2%}, moment {row['moment_change']:+.2%}"]
    lines += ["", "Mass-proportional (Eq. 1's C dy/dt)", "damps mode n with zeta omega_1 / omega_n;",
              "stiffness-proportional with", "zeta omega_n / omega_1. Both engines use", "mass-proportional, as the "
              "method:", "this is a sensitivity, not an engine", "disagreement."]
    text_block(figure, lines, x=0.66, y=0.86, width=44)


def contact_page(figure, data, histories):
    heights = _heights(histories)
    grid = _shared_axes(figure, 2, len(heights), top=0.9)
    for column, height in enumerate(heights):
        for row, tire in enumerate(("rear", "front")):
            axes = grid[row][column]
            for number, (model, columns) in enumerate(_models_at(histories, height)):
                axes.plot(columns["time_from_first_rear_landing_s"], 1e-3 * np.asarray(columns[f"{tire}_tire_force_N"]),
                          label=model, lw=1, **model_style(number))
            axes.axhline(0, color="k", lw=0.5)
            axes.set(title=f"{tire} tire, h = {height} m", ylabel=f"{tire} tire force [kN]")
            if row == 1:
                axes.set_xlabel(TIME_LABEL)
            axes.grid(alpha=0.3)
            axes.legend(fontsize=TEXT_PT)


def contact_words_page(figure, data, _histories):
    lines = [f"{model} h = {height} m: {contact_sentence(events)}"
             for model, by_height in data["contact"].items() for height, events in by_height.items()]
    lines += ["", "Flags:"] + [f"  {f['kind']}: {f['model']}" + (f", h = {height_key(f['height_m'])} m"
                                                               if f["height_m"] is not None else "") + f": {f['text']}"
                               for f in data["flags"]]
    text_block(figure, lines, y=0.94)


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
    lines = [f"{'choice':<21} {'eq.':<22} {'option':<20} " + " ".join(f"{'h=' + h:>10}" for h in heights)
             + "  (peak deflection change vs the paper's reading)"]
    for row in data["audit"]:
        mark = "*" if row["is_paper"] else " "
        lines.append(f"{row['choice']:<21} {row['equation'][:22]:<22} {mark}{row['option']:<19} "
                     + " ".join(f"{row['change_vs_paper'][h]:>10.2%}" for h in heights))
    lines += ["* = the paper's reading (default).", "", "Assumptions:"]
    lines += [f"  {a['what']} ({a['equation']}): {a['reading']}" for a in data["assumptions"]]
    text_block(figure, lines, y=0.94)


VALIDATION_PAGES = (
    ("Verdict", verdict_page), ("Cover: where this report came from", cover), ("Parameters", parameters_page),
    ("Mid-span deflection histories", deflection_histories),
    ("Peak errors: method against engines", error_tables), ("Limit heights (Eq. 18)", limit_page),
    *SPAN_PAGES,
    ("Modal convergence of the method, every reading", convergence_page),
    ("Energy audit and the corrections one at a time", energy_page),
    ("Damping: ratio and beam damping law", damping_page),
    ("Tire contact: both tires, every model", contact_page), ("Tire contact in words, and every flag", contact_words_page),
    ("Audit: readings and assumptions", audit_page),
)
