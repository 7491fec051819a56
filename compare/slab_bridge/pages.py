"""Report pages of the slab-bridge study (drawn from data["slab_bridge"]); the source's values only where given."""

import numpy as np

from compare.report.frame import TEXT_PT, cover, model_style, text_block, verdict_page, wrapped_text
from compare.report.layout import axes_grid, table
from compare.report.parameters import parameters_page
from compare.deck3d.pages import deck_page

MARKERS = ("o", "s", "D", "^", "v", "P")
DEFINITION_LINES = ("-", "--", ":")  # one dash per phi definition, the colour the model's


def coefficients_page(figure, data, _histories):
    slab = data["slab_bridge"]
    section = slab["slab"]
    lines = [f"Slab (the slab file's): {section['width_m']} m wide, {section['depth_m']} m deep, void {section['void_width_m']} x "
             f"{section['void_depth_m']} m: A = {section['A_m2']:.4f} m^2, I = {section['I_m4']:.5f} m^4, "
             f"I_T = {section['I_T_m4']:.5f} m^4 (Bredt)",
             f"Hinged-slab method: gamma = (pi^2 E I / (4 G I_T)) (b / l)^2 = {slab['gamma']:.5f}"]
    top = wrapped_text(figure, lines, 0.935, size=TEXT_PT + 1)
    rows = [[case["name"], case["slab"], f"{case['vehicle_centre_y_m']:.3f}", f"{case['phi']:.4f}",
             f"{case['paper_phi']:.3f}" if case["paper_phi"] is not None else "not given",
             f"{100 * case['eq19_height_m']:.1f}" if case["eq19_height_m"] is not None else "not given"]
            for case in slab["cases"]]
    top = table(figure, ["case", "slab", "vehicle centre y [m]", "phi (this suite)", "phi (source)", "Eq. 19 h_p [cm]"],
                rows, top=top - 0.01, right=0.7)
    (axes,), = axes_grid(figure, 1, 1, top=top, right=0.7)
    eta = np.asarray(slab["influence_matrix"])
    for k in range(eta.shape[0]):
        axes.plot(np.arange(1, eta.shape[0] + 1), eta[:, k], "o-", label=f"slab {k + 1}")
    axes.set(xlabel="loaded slab", ylabel="share of the load", title="Influence lines of the slabs (hinged-slab method)")
    axes.legend(fontsize=TEXT_PT)
    axes.grid(alpha=0.3)


def moment_curves_page(figure, data, _histories):
    slab = data["slab_bridge"]
    cases = [c["name"] for c in slab["cases"]]
    for index, (name, axes) in enumerate(zip(cases, axes_grid(figure, 1, len(cases), sharey_rows=True)[0])):
        for number, (model, result) in enumerate(slab["results"][name].items()):
            if "curve" in result:
                h, m = np.asarray(result["curve"]).T
                axes.plot(100 * h, m / 1e3, marker=MARKERS[number % len(MARKERS)], label=model, ms=4, **model_style(model))
        axes.axhline(slab["design_moment_Nm"] / 1e3, color="red", ls=":", label="design moment")
        note = slab["figures"].get("moment_curves")
        axes.set(xlabel="bump height h [cm]", ylabel="peak mid-span moment [kN m]",
                 title=name + (f" (source: {note})" if note else ""))
        if index == 0:
            axes.legend(fontsize=TEXT_PT, loc="upper left")
        axes.grid(alpha=0.3)


def limit_heights_page(figure, data, _histories):
    slab = data["slab_bridge"]
    (axes,), = axes_grid(figure, 1, 1, right=0.58)
    phis = [c["phi"] for c in slab["cases"]]
    sens = slab["sensitivity"]
    for number, model in enumerate(next(iter(slab["results"].values()))):
        points = [(c["phi"], slab["results"][c["name"]][model].get("limit_height_m")) for c in slab["cases"]]
        points = [(p, h) for p, h in points if h is not None]
        style = model_style(model)
        if points:
            axes.plot(*np.asarray(points).T * [[1], [100]], marker=MARKERS[number % len(MARKERS)], ls="none",
                      color=style["color"], label=model)
        fit = slab["fits"].get(model)
        if fit and points:
            span = np.linspace(min(p for p, _ in points) - 0.01, max(p for p, _ in points) + 0.01, 10)
            axes.plot(span, 100 * (fit["intercept_m"] + fit["slope_m"] * span), lw=0.7, color=style["color"], ls=":")
    given = [(c["paper_phi"] if c["paper_phi"] is not None else c["phi"], c["paper_limit_height_m"])
             for c in slab["cases"] if c["paper_limit_height_m"] is not None]
    if given:
        axes.plot(*np.asarray(given).T * [[1], [100]], "k*", ms=10, ls="none",
                  label="the source's limit heights (phi: the source's where given, else this suite's)")
    if slab["eq19_coefficient_m"] is not None:
        grid = np.linspace(0.9 * min(phis + sens["phi"]), 1.05 * max(phis + sens["phi"]), 50)
        axes.plot(grid, 100 * slab["eq19_coefficient_m"] / grid, "r-",
                  label=f"Eq. 19: h_p = {100 * slab['eq19_coefficient_m']:.1f} / phi cm")
    valid = [(p, h) for p, h in zip(sens["phi"], sens["limit_height_m"]) if h is not None]
    if valid:
        axes.plot(*np.asarray(valid).T * [[1], [100]], "b:", label="method (paper reading) against phi")
    note = slab["figures"].get("limit_heights")
    axes.set(xlabel="load transverse distribution coefficient phi", ylabel="limit bump height [cm]",
             title="Limit height against phi" + (f" (source: {note})" if note else "") + "; dotted: linear fits")
    axes.legend(fontsize=TEXT_PT)
    axes.grid(alpha=0.3)
    lines = [f"{c['name']}: phi {c['phi']:.4f}" + (f", the source {100 * c['paper_limit_height_m']:.0f} cm"
                                                     if c["paper_limit_height_m"] is not None else "")
             for c in slab["cases"]]
    text_block(figure, [f"phi definition: {slab['primary_definition']}", *lines], x=0.6, y=0.88)


def histories_page(figure, data, _histories):
    slab = data["slab_bridge"]
    cases = [c["name"] for c in slab["cases"]]
    for name, axes in zip(cases, axes_grid(figure, 1, len(cases), sharey_rows=True)[0]):
        for model, result in slab["results"][name].items():
            if "at_limit" in result:
                history = result["at_limit"]
                time = np.asarray(history["time_s"]) - (history["first_landing_s"] or 0.0)
                axes.plot(time, 1e3 * np.asarray(history["midspan_deflection_m"]),
                          label=f"{model} (h = {100 * result['limit_height_m']:.1f} cm)", **model_style(model))
        axes.set(xlabel="time from the model's first rear-tire landing [s]", ylabel="mid-span deflection, down [mm]",
                 title=f"{name} at each model's limit height")
        axes.legend(fontsize=TEXT_PT, loc="lower right")
        axes.grid(alpha=0.3)


def definitions_page(figure, data, _histories):
    slab = data["slab_bridge"]
    names = [c["name"] for c in slab["cases"]]
    source = [c["paper_limit_height_m"] for c in slab["cases"]]
    lines = ["phi definitions (the same hinged-slab influence matrix):"]
    lines += [f"  {name}: {text}" for name, text in slab["phi_definitions"].items()]
    lines += ["phi of the cases: " + "; ".join(f"{d} " + ", ".join(f"{p:.4f}" for p in values)
                                             for d, values in slab["phi"].items())]
    top = text_block(figure, lines, y=0.94)
    (axes,), = axes_grid(figure, 1, 1, top=top - 0.01, right=0.72)
    number = 0
    for definition, by_model in slab["limit_heights_m"].items():
        for model, heights in by_model.items():
            values = [np.nan if h is None else 100 * h for h in heights]
            axes.plot(names, values, marker=MARKERS[number % len(MARKERS)], label=f"{definition}: {model}",
                      **(model_style(model) | {"ls": DEFINITION_LINES[list(slab["limit_heights_m"]).index(definition) % 3]}))
            number += 1
    if any(h is not None for h in source):
        axes.plot(names, [np.nan if h is None else 100 * h for h in source], "k*", ms=12, ls="none",
                  label="the source's limit heights")
    axes.set(ylabel="limit bump height [cm]", title="Limit heights by phi definition and model")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=TEXT_PT, ncol=1, loc="upper left", bbox_to_anchor=(1.02, 1.0))


def section_search_page(figure, data, _histories):
    found = data["slab_bridge"]["section_search"]
    if not found:
        text_block(figure, ["No section search: the slab file has no [section_search] table or no case with the "
                            "source's phi."], y=0.94)
        return
    slab = data["slab_bridge"]
    names = [c["name"] for c in slab["cases"]]
    top = _search_detail(figure, found)
    (axes,), = axes_grid(figure, 1, 1, top=top - 0.01, right=0.75)
    source = [c["paper_limit_height_m"] for c in slab["cases"]]
    axes.plot(names, [np.nan if h is None else 100 * h for h in source], "k*", ms=14, ls="none",
              label="the source's limit heights")
    for number, (definition, result) in enumerate(found["definitions"].items()):
        best = result["best"]
        if best is not None:
            axes.plot(names, [100 * h for h in best["limit_heights_m"]], marker=MARKERS[number], lw=1,
                      label=f"{definition}: best section (paper reading)", color=model_style(number)["color"],
                      ls=DEFINITION_LINES[number % 3])
    axes.set(ylabel="limit bump height [cm]",
             title=f"Sections with phi({found['target_case']}) = {found['target_phi']}: best per definition")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=TEXT_PT, loc="upper left")


def _search_detail(figure, found) -> float:
    """The search's matches per definition and the three sections closest to the source, as a table; returns
    the y below it."""
    top = wrapped_text(figure, [f"{found['sections_scanned']} sections scanned; a match: |phi({found['target_case']}) - "
                                f"{found['target_phi']}| <= {found['tolerance']}."], 0.935, size=TEXT_PT + 1)
    rows = []
    for definition, result in found["definitions"].items():
        closest = sorted((r for r in result["matching"] if r["rms_to_source_m"] is not None),
                         key=lambda r: r["rms_to_source_m"])[:3]
        if not closest:
            rows.append([definition, result["matches"], f"none (closest phi {result['closest_phi']['gap']:.4f} away)",
                         "-", "-", "-", "-"])
        for row in closest:
            s = row["section"]
            rows.append([definition, result["matches"], f"{s['width_m']:.3f} x {s['depth_m']:.3f}",
                         f"{100 * s['web_m']:.1f} / {100 * s['flange_m']:.1f}", f"{s['I_m4']:.4f}",
                         ", ".join(f"{100 * h:.1f}" for h in row["limit_heights_m"]),
                         f"{100 * row['rms_to_source_m']:.1f}"])
    return table(figure, ["phi definition", "matches", "section b x d [m]", "webs / flanges [cm]", "I [m^4]",
                          "limit heights [cm]", "RMS to the source [cm]"], rows, top=top - 0.005,
                 title="The three matching sections closest to the source's limit heights, per definition")


def eq19_page(figure, data, _histories):
    slab = data["slab_bridge"]
    audit = slab["eq19"]
    if audit is None:
        text_block(figure, ["The slab file carries no Eq. 19 ([reference] eq19): nothing to audit."], y=0.94)
        return
    names = [c["name"] for c in slab["cases"]]
    top = wrapped_text(figure, [line.strip() for line in slab["verdict"] if line.startswith(("Eq. 19", "  with the source", "  ("))],
                       0.935, size=TEXT_PT + 1)

    def cells(values):
        return ["-" if v is None else f"{100 * v:.2f}" for v in values]

    rows = []
    if any(v is not None for v in audit["source_h_times_phi_m"]):
        rows.append(["the source", ""] + cells(audit["source_h_times_phi_m"]))
    rows += [[definition, model] + cells(values) for definition, by_model in audit["h_times_phi_m"].items()
             for model, values in by_model.items()]
    top = table(figure, ["phi definition", "model"] + names, rows, top=top - 0.01,
                title="h_lim x phi per case [cm] (a constant would make Eq. 19 exact)")
    table(figure, ["phi definition"] + names,
          [[definition] + [f"{100 * p:.1f}" for p in predictions] for definition, predictions in audit["predictions_m"].items()],
          top=top, title="Eq. 19's prediction of each case's limit height [cm]")




SLAB_PAGES = (
    ("Verdict: slab bridge", verdict_page), ("Cover: where this report came from", cover),
    ("Parameters", parameters_page), ("Transverse distribution coefficients", coefficients_page),
    ("Peak mid-span moment against bump height", moment_curves_page),
    ("Limit bump height against phi", limit_heights_page),
    ("The phi definitions: limit heights by each", definitions_page),
    ("Which section and definition reproduce the source's phi", section_search_page),
    ("Eq. 19 audited", eq19_page),
    ("Mid-span deflection at the limit height", histories_page),
    ("The deck in 3D: is phi x the girder safe for the drop?", deck_page),
)
