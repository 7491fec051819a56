"""The audit report as a multi-page PDF, drawn only from the study's data (JSON) and histories (CSV)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from .output import atomic_path  # noqa: E402

PAGE_SIZE_IN = (11.69, 8.27)  # A4 landscape
DEFAULT_MODEL = "analytic[paper]"


def write_report(path, data: dict, histories: dict, pages=None) -> None:
    """One page per (title, draw) in pages (default: the validation study's eight)."""
    pages = pages or VALIDATION_PAGES
    with atomic_path(path) as temporary, PdfPages(temporary) as pdf:
        for number, (title, draw) in enumerate(pages, start=1):
            figure = plt.figure(figsize=PAGE_SIZE_IN)
            figure.suptitle(title, fontsize=15, x=0.02, ha="left")
            draw(figure, data, histories)
            _footer(figure, data, number, len(pages))
            pdf.savefig(figure)
            plt.close(figure)


def _footer(figure, data, number, count):
    meta = data["meta"]
    text = f"{meta['case']}  |  commit {meta['git_commit'][:12]}  |  {meta['date']}  |  page {number}/{count}"
    figure.text(0.02, 0.01, text, fontsize=7, color="0.4")
    if meta["quick"]:
        figure.text(0.98, 0.975, "QUICK RUN: coarse engine settings, not for decisions", fontsize=11,
                    color="red", ha="right", va="top", weight="bold")
    if data.get("failures"):
        figure.text(0.98, 0.01, f"{len(data['failures'])} engine failure(s): see the cover", fontsize=8,
                    color="red", ha="right")


def _text_block(figure, lines, x, y, size=8, **kwargs):
    figure.text(x, y, "\n".join(lines), fontsize=size, va="top", family="monospace", **kwargs)


def cover(figure, data, _histories):
    meta = data["meta"]
    lines = [meta["case"], meta["citation"][:150], "",
             f"heights: {', '.join(f'{h:.3f} m' for h in meta['heights_m'])}   engines: {', '.join(meta['engines'])}",
             f"readings: {', '.join(meta['readings'])}", f"run time: {meta['run_time_s']:.1f} s",
             "software: " + ", ".join(f"{k} {v}" for k, v in meta["versions"].items()),
             f"git commit: {meta['git_commit']}   date: {meta['date']}", ""]
    for failure in data.get("failures", []):
        lines.append(f"FAILED: {failure['engine']} ({failure.get('purpose', '')}): {failure['error'][:120]}")
    for failure in data.get("slab_bridge", {}).get("failures", []):
        lines.append(f"FAILED: {failure[:140]}")
    for flag in data.get("flags", []):
        lines.append(f"FLAG ({flag['kind']}): {flag['model']}, h = {flag['height_m']:.3f} m: {flag['text']}"[:170])
    _text_block(figure, lines, 0.02, 0.93, size=9)
    rows = [f"{p['key']:<42} {p['value']!s:<22} {p['unit']:<8} {p['source'][:70]}" for p in data["parameters"]]
    _text_block(figure, [f"{'parameter':<42} {'value':<22} {'unit':<8} source", *rows], 0.02, 0.62, size=6.5)


def _models_at(histories, height):
    return [(model, columns) for (h, model), columns in histories.items() if h == height]


def _time_from_landing(data, model, height, columns):
    """Time measured from the model's first rear-tire landing (the method starts at contact)."""
    landing = data["contact"].get(model, {}).get(height, {}).get("first_landing_s") or 0.0
    return np.asarray(columns["time_s"]) - landing


def deflection_histories(figure, data, histories):
    heights = sorted({h for h, _ in histories})
    for index, height in enumerate(heights):
        axes = figure.add_subplot(1, len(heights), index + 1)
        for number, (model, columns) in enumerate(_models_at(histories, height)):
            axes.plot(_time_from_landing(data, model, height, columns), 1e3 * np.asarray(columns["midspan_deflection_m"]),
                      label=model, lw=1, **model_style(number))
        axes.set(title=f"h = {height} m (paper Figs. 4-5)", xlabel="time from the rear tire's first landing [s]",
                 ylabel="mid-span deflection, down [mm]")
        axes.grid(alpha=0.3)
        axes.legend(fontsize=8)
    figure.text(0.02, 0.895, "Total deflection: the vehicle's static part + dynamic; the girder's self-weight excluded.\n"
                "The engines start when the obstacle is removed (negative times: the rear falling); the method starts at contact.", fontsize=9)


def error_tables(figure, data, _histories):
    header = f"{'reading':<44} {'h [m]':>6} {'engine':<8} {'method':>10} {'engine':>10} {'method err':>11} {'engine excess':>14} {'paper':>7}"
    blocks = []
    for quantity, unit, scale in (("peak_midspan_deflection_m", "mm", 1e3), ("peak_midspan_moment_Nm", "kN m", 1e-3)):
        blocks += [f"{quantity} [{unit}]", header]
        for row in (r for r in data["errors"] if r["quantity"] == quantity):
            paper = f"{row['paper_engine_excess']:.2%}" if row["paper_engine_excess"] is not None and scale == 1e3 else "-"
            blocks.append(f"{row['reading'][:44]:<44} {row['height_m']:>6.3f} {row['engine']:<8} {scale * row['method']:>10.3f} "
                          f"{scale * row['engine_value']:>10.3f} {row['method_error']:>11.1%} {row['engine_excess']:>14.1%} {paper:>7}")
        blocks.append("")
    blocks.append("method err = (method - engine) / engine; engine excess = (engine - method) / method (the paper's 'FEM larger by').")
    blocks.append("Readings: paper = the equations as printed; consistent = printed inconsistencies corrected; "
                  "mechanics = the method, corrected (coupled fall, no impulse, compression-only tires).")
    blocks.append("The paper's claim (default reading, peak deflection), judged within 2 percentage points:")
    for claim in data["paper_claim"]:
        blocks.append(f"  h = {claim['height_m']:.3f} m, {claim['engine']}: paper {claim['paper_engine_excess']:.2%}, "
                      f"measured {claim['measured_engine_excess']:.1%}: {claim['verdict'].upper()}")
    _text_block(figure, blocks, 0.02, 0.92, size=7)


def reduction_page(figure, data, _histories):
    reduction = data["reduction_factor"]
    lines = ["(a) as the paper derives it: method / engine peak deflection"]
    for engine, by_height in reduction["deflection_ratio"].items():
        lines.append("    " + engine + ": " + ", ".join(f"h = {h} m: {100 * r:.1f} %" for h, r in by_height.items()))
    lines += ["", f"(b) limit heights for the design moment {reduction['design_moment_Nm'] / 1e3:.1f} kN m "
                  f"({reduction['design_moment_source']})"]
    for model, height in reduction["limit_heights_m"].items():
        ratio = reduction["height_ratio"].get(model)
        found = reduction["limit_conditioning"].get(model)
        suffix = (f"  dM/dh {found['moment_slope_Nm_per_m'] / 1e3:.0f} kN m/m, 1 % of moment = "
                  f"{100 * found['height_per_percent_m']:.2f} cm") if found else ""
        suffix += f"   h_lim(engine) / h_lim(method) = {100 * ratio:.1f} %" if ratio is not None else ""
        lines.append(f"    {model[:26]:<26} {('failed' if height is None else f'{100 * height:.1f} cm'):>10}{suffix}")
    lines += ["", "Paper: reduction 90 %.", reduction["statement"]]
    _text_block(figure, _wrap(lines, 130), 0.02, 0.92, size=9)
    axes = figure.add_axes([0.55, 0.1, 0.4, 0.45])
    names = [m for m, h in reduction["limit_heights_m"].items() if h is not None]
    axes.bar(names, [100 * reduction["limit_heights_m"][m] for m in names], color="0.6")
    method = reduction["limit_heights_m"][DEFAULT_MODEL]
    axes.axhline(90 * method, color="red", ls="--", label="90 % of the method's limit height")
    axes.set(ylabel="limit bump height [cm]", title="Limit heights for the same design moment")
    axes.legend(fontsize=8)


def _wrap(lines, width):
    wrapped = []
    for line in lines:
        while len(line) > width:
            cut = line.rfind(" ", 0, width)
            cut = cut if cut > 0 else width
            wrapped.append(line[:cut])
            line = "    " + line[cut:].lstrip()
        wrapped.append(line)
    return wrapped


def convergence_page(figure, data, _histories):
    convergence = data["modal_convergence"]
    modes = np.asarray(convergence["modes"])
    lines = []
    for column, (quantity, label, scale) in enumerate((("peak_deflection_m", "peak deflection [mm]", 1e3),
                                                        ("peak_moment_Nm", "peak moment [kN m]", 1e-3))):
        axes = figure.add_axes([0.06 + 0.48 * column, 0.1, 0.4, 0.62])
        number = 0
        for reading, by_height in convergence["readings"].items():
            for height, values in by_height.items():
                axes.plot(modes, scale * np.asarray(values[quantity]), marker="o", ms=3, lw=1,
                          label=f"{reading}, h = {height} m", **model_style(number))
                number += 1
                if column == 1:
                    change = values[quantity][-1] / values[quantity][modes.tolist().index(20)] - 1 if 20 in modes else 0
                    lines.append(f"{reading}, h = {height} m: peak moment n = 20 -> {modes[-1]}: {change:+.3%}")
        axes.set(xscale="log", xlabel="mode count n", ylabel=label, title=f"{label.split(' [')[0]} vs n (paper Figs. 6-7)")
        axes.set_xticks(modes, [str(m) for m in modes])
        axes.minorticks_off()
        axes.grid(alpha=0.3)
        axes.legend(fontsize=6)
    _text_block(figure, ["Uniform initial velocity (Eq. 13) incl. the supports: the moment keeps growing with n; "
                         "mode acceleration (mechanics) converges."] + lines, 0.02, 0.92, size=7)


def energy_page(figure, data, _histories):
    lines = ["Energy audit [J] (drop energy g h (m_t2 + m_b r_1 / a), Eq. 9):",
             f"{'reading':<44} {'h [m]':>6} {'drop':>9} {'KE landing':>11} {'KE after II':>12} {'stage II change':>16}"]
    for row in data["energy_audit"]:
        landing = sum(row["landing_kinetic_energy_J"].values())
        lines.append(f"{row['reading'][:44]:<44} {row['height_m']:>6.3f} {row['drop_energy_J']:>9.0f} {landing:>11.0f} "
                     f"{row['after_stage_two_kinetic_energy_J']['total']:>12.0f} {row['stage_two_change_J']:>9.0f} "
                     f"({row['stage_two_change_of_drop']:+.0%})")
    lines += ["", "The corrections one at a time (peak mid-span deflection; error = (method - engine) / engine):"]
    for row in data["correction_ladder"]:
        errors = ", ".join(f"{engine} {error:+.1%}" for engine, error in row["deflection_error"].items())
        lines.append(f"  h = {row['height_m']:.3f} m  {row['step']:<44} {1e3 * row['peak_deflection_m']:8.2f} mm  {errors}")
    _text_block(figure, _wrap(lines, 150), 0.02, 0.92, size=7)


def damping_page(figure, data, _histories):
    rows = data["damping"]
    models = list(dict.fromkeys(r["model"] for r in rows))
    ratios = list(dict.fromkeys(r["damping_ratio"] for r in rows))
    heights = list(dict.fromkeys(r["height_m"] for r in rows))
    axes = figure.add_axes([0.06, 0.12, 0.55, 0.72])
    width = 0.8 / (len(models) * len(ratios))
    for i, (model, ratio) in enumerate((m, z) for m in models for z in ratios):
        values = [next((r["peak_deflection_m"] for r in rows if r["model"] == model and r["damping_ratio"] == ratio
                        and r["height_m"] == h), np.nan) for h in heights]
        bars = axes.bar(np.arange(len(heights)) + i * width, 1e3 * np.asarray(values), width, label=f"{model}, zeta = {ratio}")
        axes.bar_label(bars, fmt="%.2f", fontsize=7)
    axes.set_xticks(np.arange(len(heights)) + 0.4 - width / 2, [f"h = {h} m" for h in heights])
    axes.set(ylabel="peak mid-span deflection [mm]",
             title=f"Damping ratio: the parameter file's {ratios[0]} against a typical {ratios[-1]}")
    axes.legend(fontsize=8)
    lines = ["Beam damping law (both engines, the",
             "parameter file's damping ratio on mode 1):", ""]
    for row in data.get("damping_law", []):
        lines.append(f"{row['engine']:<7} h = {row['height_m']:.3f} m: {row['other_law']}")
        lines.append(f"   instead of {row['default_law']}:")
        lines.append(f"   peak deflection {row['deflection_change']:+.2%}, moment {row['moment_change']:+.2%}")
    lines += ["", "Mass-proportional (Eq. 1's C dy/dt) damps mode n", "with zeta omega_1 / omega_n; "
              "stiffness-proportional", "with zeta omega_n / omega_1. The engines' default is", "mass-proportional, "
              "as the method's; this page is", "the sensitivity to that choice, not an engine", "disagreement."]
    _text_block(figure, lines, 0.66, 0.85, size=8)


MODEL_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")
MODEL_LINES = ("-", "--", ":", "-.")


def model_style(index: int) -> dict:
    """A distinct colour and line style per model, so that no curve hides another."""
    return {"color": MODEL_COLOURS[index % len(MODEL_COLOURS)], "ls": MODEL_LINES[index % len(MODEL_LINES)]}


def contact_page(figure, data, histories):
    heights = sorted({h for h, _ in histories})
    for index, height in enumerate(heights):
        for row, tire in enumerate(("rear", "front")):
            axes = figure.add_subplot(2, len(heights), row * len(heights) + index + 1)
            for number, (model, columns) in enumerate(_models_at(histories, height)):
                axes.plot(_time_from_landing(data, model, height, columns), 1e-3 * np.asarray(columns[f"{tire}_tire_force_N"]),
                          label=model, lw=1, **model_style(number))
            axes.axhline(0, color="k", lw=0.5)
            axes.set(title=f"{tire} tire, h = {height} m", ylabel=f"{tire} tire force, compression [kN]")
            if row == 1:
                axes.set_xlabel("time from the rear tire's first landing [s]")
            axes.grid(alpha=0.3)
            axes.legend(fontsize=7)
    figure.subplots_adjust(top=0.62, hspace=0.45)
    lines = [f"{model} h = {height}: {contact_sentence(events)}"
             for model, by_height in data["contact"].items() for height, events in by_height.items()]
    _text_block(figure, _wrap(lines, 175), 0.02, 0.93, size=6.5)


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
    lines = [f"{'choice':<21} {'eq.':<24} {'option':<20} " + " ".join(f"{'h=' + h:>10}" for h in heights) + "  (peak deflection change vs the paper's reading)"]
    for row in data["audit"]:
        mark = "*" if row["is_paper"] else " "
        lines.append(f"{row['choice']:<21} {row['equation'][:24]:<24} {mark}{row['option']:<19} "
                     + " ".join(f"{row['change_vs_paper'][h]:>10.2%}" for h in heights))
    lines += ["* = the paper's reading (default).", "", "Fixed assumptions:"]
    lines += [f"  {a['what']} ({a['equation']}): {a['reading']}" for a in data["assumptions"]]
    _text_block(figure, _wrap(lines, 150), 0.02, 0.92, size=7)


VALIDATION_PAGES = (
    ("Cover", cover), ("Mid-span deflection histories", deflection_histories),
    ("Peak errors: method against engines", error_tables), ("Reduction factor", reduction_page),
    ("Modal convergence of the method, every reading", convergence_page),
    ("Energy audit and the corrections one at a time", energy_page),
    ("Damping: ratio and beam damping law", damping_page),
    ("Tire contact: both tires, every model", contact_page), ("Audit: readings and assumptions", audit_page),
)
