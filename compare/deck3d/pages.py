"""The page of the deck in 3D (a study's data[key] holds cases, phi, limit_heights_m, design_moment_Nm, deck)."""

import numpy as np

from compare.deck3d.runs import deck_verdict, roll_line
from compare.report.frame import TEXT_PT, model_style, wrapped_text
from compare.report.layout import axes_grid, table

DEFINITION_LINES = ("-", "--", ":")  # one dash per phi definition (as the slab-bridge pages)


def deck_page(figure, data, _histories, key: str = "slab_bridge"):
    """The deck in 3D: phi_dyn against h per case and 3D model beside the phi definitions and the static share;
    every slab's peak moment at the middle height beside each definition's phi x girder; the limits in 3D; what the
    3D models share."""
    slab = data[key]
    deck = slab["deck"]
    names = [c["name"] for c in slab["cases"]]
    top = wrapped_text(figure, deck_verdict(deck), 0.935, size=TEXT_PT + 1)
    top = wrapped_text(figure, ["Shared by every 3D model here (their agreement says nothing of it): "
                                + "; ".join(deck["shared_assumptions"]) + ".", roll_line(deck["roll_check"])],
                       top - 0.025, size=TEXT_PT)
    rows = [[model] + ["not reached" if h is None else f"{100 * h:.1f}" for h in heights]
            for model, heights in deck["limit_heights_3d_m"].items()]
    rows += [[f"{model} ({d}, phi x girder)"] + ["not reached" if h is None else f"{100 * h:.1f}" for h in heights]
             for d, by_model in slab["limit_heights_m"].items() for model, heights in by_model.items()
             if model == "analytic[mechanics]"]
    top = table(figure, ["model", *names], rows, top=top - 0.03,
                title=f"Limit heights [cm]: the governing slab in 3D, and by phi (M_s = "
                      f"{slab['design_moment_Nm'] / 1e3:.1f} kN m on every slab)")
    grid = axes_grid(figure, 2, len(names), top=top, sharey_rows=True)
    middle = deck["heights_m"][len(deck["heights_m"]) // 2]
    for index, (case, upper, lower) in enumerate(zip(slab["cases"], grid[0], grid[1])):
        name = case["name"]
        for model, by_case in deck["phi_dyn"].items():
            if name in by_case:
                heights = [float(h) for h in by_case[name]]
                upper.plot(100 * np.asarray(heights), list(by_case[name].values()), marker="o", label=model,
                           **model_style(model))
        upper.plot([0.0], [deck["static_shares"][name][case["slab"] - 1]], "k*", ms=8, label="static share (3D)")
        for number, (definition, phis) in enumerate(slab["phi"].items()):
            upper.axhline(phis[index], color="grey", ls=DEFINITION_LINES[number % len(DEFINITION_LINES)], lw=1,
                          label=f"phi ({definition})")
        upper.set(xlabel="bump height h [cm]", ylabel="M_slab / M_beam",
                  title=f"{name}: phi_dyn of slab {case['slab']}")
        upper.margins(y=0.15)  # the markers clear of the axes' edges
        upper.grid(alpha=0.3)
        reference = deck["results"][deck["reference_model"]][name]
        if "heights" in reference:
            moments = np.asarray(reference["heights"][middle]["peak_moments_Nm"]) / 1e3
            lower.bar(np.arange(1, len(moments) + 1), moments, color="lightgrey", label=f"{deck['reference_model']}")
            lower.set_xticks(np.arange(1, len(moments) + 1))  # every slab numbered
            for number, definition in enumerate(slab["phi"]):
                girder = deck["beam_references_Nm"][name][definition][middle]
                lower.axhline(girder / 1e3, color="black", ls=DEFINITION_LINES[number % len(DEFINITION_LINES)],
                              lw=1, label=f"phi x girder ({definition})")
        lower.set(xlabel="slab", ylabel="peak moment [kN m]", title=f"every slab at h = {100 * middle:g} cm")
        lower.grid(alpha=0.3, axis="y")
        if index == len(names) - 1:  # one legend per row, right of its last panel: no panel's data under it
            for axes in (upper, lower):
                axes.legend(fontsize=TEXT_PT, loc="upper left", bbox_to_anchor=(1.02, 1.0))
