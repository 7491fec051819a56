"""Report pages of the whole span: deflected shapes at the peaks, moment envelopes against the design envelope."""

import numpy as np

from compare.report.frame import TEXT_PT, model_style, text_block, wrapped_text
from compare.report.layout import axes_grid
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
    top = wrapped_text(figure, ["Solid: at the instant of the peak mid-span deflection; dashed: at the peak mid-span "
                                "moment (each model's own instants; the legend's time from its first rear-tire landing). Stations every l/20 and "
                                "at both axles."], 0.935, size=TEXT_PT + 1)
    grid = axes_grid(figure, 2, len(heights), top=top - 0.01, sharey_rows=True)
    for column, h in enumerate(heights):
        upper, lower = grid[0][column], grid[1][column]
        for model, by_height in section["models"].items():
            entry = by_height.get(h)
            if entry is None:
                continue
            style = model_style(model)
            for instant, shape in entry["shapes"].items():
                after = shape.get("time_from_first_rear_landing_s")
                label = (f"{model} at {after:.3f} s" if after is not None else f"{model} (no landing)") \
                    if instant == "peak_deflection_s" else None
                line = {"color": style["color"], "lw": style["lw"], "ls": SHAPE_STYLE[instant]}
                upper.plot(stations, 1e3 * np.array(shape["deflection_m"]), label=label, **line)
                lower.plot(stations, 1e-3 * np.array(shape["moment_Nm"]), **line)
        if column == 0:
            upper.invert_yaxis()
        upper.set(title=f"h = {h} m", ylabel="deflection, down [mm]")
        lower.set(xlabel="x from the pin [m]", ylabel="moment, sagging [kN m]")
        for axes in (upper, lower):
            axes.grid(alpha=0.3)
        upper.legend(fontsize=TEXT_PT, loc="lower center")


def envelope_page(figure, data, _histories):
    found = _span_section(figure, data)
    if found is None:
        return
    section, stations, heights = found
    design = section["design_moment_Nm"]
    critical_drawn = any(entry.get("critical") for by_height in section["models"].values() for entry in by_height.values())
    caption = span_lines(data)
    if critical_drawn:
        caption.append("Triangles: each model's critical section (its largest M_max / M_d).")
    if design is not None:
        caption.append(f"Black: the design envelope ({section['envelope_kind']}).")
    elif data["limit"].get("design_moment_Nm"):
        caption.append("Star: the design moment M_s at mid-span (the only design moment given).")
    else:
        caption.append("No design moment is given: the envelopes are shown without one.")
    top = wrapped_text(figure, caption, 0.935, size=TEXT_PT + 1)
    for axes, h in zip(axes_grid(figure, 1, len(heights), top=top - 0.01, sharey_rows=True)[0], heights):
        for model, by_height in section["models"].items():
            entry = by_height.get(h)
            if entry is None:
                continue
            style = model_style(model)
            axes.plot(stations, 1e-3 * np.array(entry["envelope"]["max_moment_Nm"]), label=model, **style)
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
        axes.legend(fontsize=TEXT_PT, loc="lower center")


SPAN_PAGES = (("The whole span: deflected shapes at the peaks", shapes_page),
              ("Moment envelopes over the span; the critical section where a design envelope is given", envelope_page))
