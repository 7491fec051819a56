"""Report pages of the Section 5 slab-bridge study (drawn from data["slab_bridge"])."""

import numpy as np

from .report import _text_block, _wrap, cover

MODEL_STYLES = {"analytic[paper]": "o-", "analytic[consistent]": "s--", "exudyn": "^-", "mujoco": "v-"}


def coefficients_page(figure, data, _histories):
    slab = data["slab_bridge"]
    section = slab["slab"]
    lines = [f"Slab (assumed): {section['width_m']} m wide, {section['depth_m']} m deep, void {section['void_width_m']} x "
             f"{section['void_depth_m']} m: A = {section['A_m2']:.4f} m^2, I = {section['I_m4']:.5f} m^4, "
             f"I_T = {section['I_T_m4']:.5f} m^4 (Bredt)",
             f"Hinged-slab method: gamma = (pi^2 E I / (4 G I_T)) (b / l)^2 = {slab['gamma']:.5f}", "",
             f"{'case':<8} {'slab':>4} {'vehicle centre y [m]':>21} {'phi (this suite)':>17} {'phi (paper)':>12} "
             f"{'Eq. 19 h_p [cm]':>16}"]
    for case in slab["cases"]:
        paper = f"{case['paper_phi']:.3f}" if case["paper_phi"] is not None else "not given"
        lines.append(f"{case['name']:<8} {case['slab']:>4} {case['vehicle_centre_y_m']:>21.3f} {case['phi']:>17.4f} "
                     f"{paper:>12} {100 * case['eq19_height_m']:>16.1f}")
    _text_block(figure, lines, 0.02, 0.92, size=9)
    axes = figure.add_axes([0.08, 0.1, 0.5, 0.45])
    eta = np.asarray(slab["influence_matrix"])
    for k in range(eta.shape[0]):
        axes.plot(np.arange(1, eta.shape[0] + 1), eta[:, k], "o-", label=f"slab {k + 1}")
    axes.set(xlabel="loaded slab", ylabel="share of the load", title="Influence lines of the slabs (hinged-slab method)")
    axes.legend(fontsize=8)
    axes.grid(alpha=0.3)


def moment_curves_page(figure, data, _histories):
    slab = data["slab_bridge"]
    cases = [c["name"] for c in slab["cases"]]
    for index, name in enumerate(cases):
        axes = figure.add_subplot(1, len(cases), index + 1)
        for model, result in slab["results"][name].items():
            if "curve" in result:
                h, m = np.asarray(result["curve"]).T
                axes.plot(100 * h, m / 1e3, MODEL_STYLES.get(model, "o-"), label=model, ms=4)
        axes.axhline(slab["design_moment_Nm"] / 1e3, color="red", ls=":", label="design moment")
        axes.set(xlabel="bump height h [cm]", ylabel="peak mid-span moment [kN m]", title=f"{name} (paper Figs. 14, 22, 27)")
        axes.legend(fontsize=7)
        axes.grid(alpha=0.3)


def limit_heights_page(figure, data, _histories):
    slab = data["slab_bridge"]
    axes = figure.add_axes([0.07, 0.1, 0.5, 0.75])
    phis = [c["phi"] for c in slab["cases"]]
    grid = np.linspace(0.9 * min(phis + slab["sensitivity"]["phi"]), 1.05 * max(phis + slab["sensitivity"]["phi"]), 50)
    for model in next(iter(slab["results"].values())):
        points = [(c["phi"], slab["results"][c["name"]][model].get("limit_height_m")) for c in slab["cases"]]
        points = [(p, h) for p, h in points if h is not None]
        if points:
            axes.plot(*np.asarray(points).T * [[1], [100]], MODEL_STYLES.get(model, "o")[0], ls="none", label=model)
        fit = slab["fits"].get(model)
        if fit and points:
            span = np.linspace(min(p for p, _ in points) - 0.01, max(p for p, _ in points) + 0.01, 10)
            axes.plot(span, 100 * (fit["intercept_m"] + fit["slope_m"] * span), lw=0.7, color="0.5")
    paper = [(c["paper_phi"] if c["paper_phi"] is not None else c["phi"], c["paper_limit_height_m"]) for c in slab["cases"]]
    axes.plot(*np.asarray(paper).T * [[1], [100]], "k*", ms=10, ls="none", label="paper (phi of cases 1-2 not given: ours)")
    axes.plot(grid, 100 * 0.058 / grid, "r-", label="Eq. 19: h_p = 5.8 / phi cm")
    sens = slab["sensitivity"]
    axes.plot(sens["phi"], 100 * np.asarray(sens["limit_height_m"]), "b:", label="method (paper reading) vs phi")
    axes.set(xlabel="load transverse distribution coefficient phi", ylabel="limit bump height [cm]",
             title="Limit height against phi (paper Fig. 31); grey: linear fits over the cases")
    axes.legend(fontsize=7)
    axes.grid(alpha=0.3)
    lines = ["Limit heights [cm] (design moment {:.1f} kN m)".format(slab["design_moment_Nm"] / 1e3)]
    for case in slab["cases"]:
        row = slab["results"][case["name"]]
        lines.append(f"{case['name']}: paper {100 * case['paper_limit_height_m']:.0f}, Eq. 19 {100 * case['eq19_height_m']:.1f}")
        lines += [f"   {m}: " + (f"{100 * r['limit_height_m']:.1f}" if "limit_height_m" in r else "FAILED") for m, r in row.items()]
    unsafe = [k for k, safe in slab["eq19_safe"].items() if safe is False]
    lines += ["", "Eq. 19 is " + ("safe against every model's limit height." if not unsafe else
                                  "NOT safe for: " + "; ".join(unsafe))]
    _text_block(figure, _wrap(lines, 60), 0.62, 0.88, size=8)


def histories_page(figure, data, _histories):
    slab = data["slab_bridge"]
    cases = [c["name"] for c in slab["cases"]]
    for index, name in enumerate(cases):
        axes = figure.add_subplot(1, len(cases), index + 1)
        for model, result in slab["results"][name].items():
            if "at_limit" in result:
                history = result["at_limit"]
                time = np.asarray(history["time_s"]) - (history["first_landing_s"] or 0.0)
                axes.plot(time, 1e3 * np.asarray(history["midspan_deflection_m"]), lw=1,
                          label=f"{model} (h = {100 * result['limit_height_m']:.1f} cm)")
        axes.set(xlabel="time from the rear tire's first landing [s]", ylabel="mid-span deflection, down [mm]",
                 title=f"{name} at each model's limit height")
        axes.legend(fontsize=7)
        axes.grid(alpha=0.3)


SLAB_PAGES = (
    ("Cover: Section 5 slab bridge", cover), ("Transverse distribution coefficients", coefficients_page),
    ("Peak mid-span moment against bump height", moment_curves_page),
    ("Limit bump height against phi, and Eq. 19", limit_heights_page),
    ("Mid-span deflection at the limit height", histories_page),
)
