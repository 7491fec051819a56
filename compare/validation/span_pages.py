"""Report pages of the whole span: deflected shapes at the peaks, moment envelopes against the design envelope."""

import numpy as np

from compare.report.frame import TEXT_PT, model_style, text_block
from compare.validation.span_results import span_lines

SHAPE_STYLE = {"peak_deflection_s": "-", "peak_moment_s": "--"}


def _heights(section) -> list[str]:
    return list(dict.fromkeys(h for by_height in section["models"].values() for h in by_height))


def _span_section(figure, data):
    """(the span section, its stations [m], its heights), or None with the page saying that no model gave any."""
    section = data["span"]
    if not section["models"]:
        text_block(figure, ["No model gave span outputs."], y=0.9)
        return None
    return section, np.array(section["stations_m"]), _heights(section)


def shapes_page(figure, data, _histories):
    found = _span_section(figure, data)
    if found is None:
        return
    section, stations, heights = found
    grid = figure.add_gridspec(2, len(heights), top=0.86, bottom=0.09, left=0.07, right=0.98, hspace=0.35, wspace=0.2)
    for column, h in enumerate(heights):
        top, bottom = figure.add_subplot(grid[0, column]), figure.add_subplot(grid[1, column])
        for index, (model, by_height) in enumerate(section["models"].items()):
            entry = by_height.get(h)
            if entry is None:
                continue
            colour = model_style(index)["color"]
            for instant, shape in entry["shapes"].items():
                label = f"{model} at t = {shape['time_s']:.3f} s" if instant == "peak_deflection_s" else None
                top.plot(stations, 1e3 * np.array(shape["deflection_m"]), color=colour, ls=SHAPE_STYLE[instant], lw=1,
                         label=label)
                bottom.plot(stations, 1e-3 * np.array(shape["moment_Nm"]), color=colour, ls=SHAPE_STYLE[instant], lw=1)
        top.invert_yaxis()
        top.set(title=f"h = {h} m", ylabel="deflection, down [mm]")
        bottom.set(xlabel="x from the pin [m]", ylabel="moment, sagging [kN m]")
        for axes in (top, bottom):
            axes.grid(alpha=0.3)
        top.legend(fontsize=TEXT_PT)
    text_block(figure, ["Solid: at the instant of the peak mid-span deflection; dashed: at the peak mid-span moment "
                        "(each model's own instants). Stations every l/20 and at both axles."], y=0.935)


def envelope_page(figure, data, _histories):
    found = _span_section(figure, data)
    if found is None:
        return
    section, stations, heights = found
    grid = figure.add_gridspec(1, len(heights), top=0.8, bottom=0.1, left=0.07, right=0.98, wspace=0.2)
    design = section["design_moment_Nm"]
    for column, h in enumerate(heights):
        axes = figure.add_subplot(grid[0, column])
        for index, (model, by_height) in enumerate(section["models"].items()):
            entry = by_height.get(h)
            if entry is None:
                continue
            style = model_style(index)
            axes.plot(stations, 1e-3 * np.array(entry["envelope"]["max_moment_Nm"]), lw=1, label=model, **style)
            critical = entry["critical"]
            if critical:
                axes.plot(critical["x_m"], 1e-3 * critical["peak_moment_Nm"], marker="v", color=style["color"], ms=7)
        if design is not None:
            values = np.array([np.nan if v is None else v for v in design], float)
            axes.plot(stations, 1e-3 * values, color="k", lw=1.6, label=f"design envelope ({section['envelope_kind']})")
        elif data["limit"].get("design_moment_Nm"):
            axes.plot(0.5 * stations[-1], 1e-3 * data["limit"]["design_moment_Nm"], "k*", ms=10,
                      label="design moment M_s at mid-span")
        axes.set(title=f"h = {h} m", xlabel="x from the pin [m]", ylabel="largest sagging moment over the drop [kN m]")
        axes.grid(alpha=0.3)
        axes.legend(fontsize=TEXT_PT)
    text_block(figure, span_lines(data) + ["Triangles: each model's critical section (its largest M_max / M_d)."],
               y=0.94)


SPAN_PAGES = (("The whole span: deflected shapes at the peaks", shapes_page),
              ("Moment envelopes against the design envelope; the critical section", envelope_page))
