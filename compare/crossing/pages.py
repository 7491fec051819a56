"""Report pages of --study crossing (drawn from data["crossing"] and the crossing histories)."""


from compare.report.frame import TEXT_PT, cover, model_style, verdict_page
from compare.report.layout import axes_grid, table
from compare.report.parameters import parameters_page

EVENT_STYLE = {"front": dict(color="0.35", ls="--"), "rear": dict(color="0.35", ls=":")}


def peaks_page(figure, data, _histories):
    crossing = data["crossing"]
    heights = list(dict.fromkeys(row["height_m"] for row in crossing["cases"]))
    grid = axes_grid(figure, len(heights), 2)
    for column, (quantity, label, scale) in enumerate((("peak_deflection_m", "peak mid-span deflection [mm]", 1e3),
                                                       ("peak_moment_Nm", "peak mid-span moment [kN m]", 1e-3))):
        for row_index, h in enumerate(heights):
            axes = grid[row_index][column]
            rows = [r for r in crossing["cases"] if r["height_m"] == h]
            for name in crossing["models"]:
                points = [(r["speed_km_h"], scale * r["models"][name][quantity]) for r in rows if name in r["models"]]
                if points:
                    axes.plot(*zip(*points), marker="o", label=f"{name} crossing", **model_style(name))
            for name, peaks in crossing["drops"].get(str(h), {}).items():
                axes.axhline(scale * peaks[quantity], label=f"{name} stationary drop",
                             **(model_style(name) | {"ls": ":", "lw": 1.0}))
            axes.set(xlabel="speed [km/h]", ylabel=label, title=f"h = {h:g} m")
            axes.grid(alpha=0.3)
            if row_index == 0 and column == 1:
                axes.legend(fontsize=TEXT_PT, loc="upper left", bbox_to_anchor=(1.01, 1.0))


def histories_page_for(height_m: float):
    def draw(figure, data, histories):
        crossing = data["crossing"]
        rows = [r for r in crossing["cases"] if r["height_m"] == height_m]
        grid = axes_grid(figure, len(rows), 1)
        for slot, row in enumerate(rows):
            axes = grid[slot][0]
            for name in crossing["models"]:
                response = histories.get((height_m, row["speed_m_s"], name))
                if response is not None:
                    axes.plot(response.time_s, 1e3 * response.midspan_deflection_m, label=name, **model_style(name))
            for axle, events in row["axle_events_s"].items():
                for what, time in events.items():
                    if what != "leaves_block_s":
                        axes.axvline(time, lw=0.8, **EVENT_STYLE[axle])
            axes.set(title=f"{row['speed_km_h']:.3g} km/h: dashed = front axle at the block / its edge, "
                     "dotted = rear axle", ylabel="deflection [mm]")
            axes.title.set_fontsize(TEXT_PT + 1)
            axes.grid(alpha=0.3)
            if slot == 0:
                axes.legend(fontsize=TEXT_PT, ncol=3, loc="lower right")
        axes.set_xlabel("time from the crossing's start [s]")
    return f"Mid-span deflection through the crossing, h = {height_m:g} m", draw


def contact_page(figure, data, _histories):
    rows = []
    for row in data["crossing"]["cases"]:
        for name, peaks in row["models"].items():
            contact = peaks["contact"]
            rows.append([f"{row['height_m']:g}", f"{row['speed_km_h']:.3g}", name]
                        + [_times(contact[tire][kind]) for tire in ("front", "rear") for kind in ("liftoff_s", "relanding_s")])
    table(figure, ["h [m]", "speed [km/h]", "model", "front lift-offs [s]", "front re-landings [s]", "rear lift-offs [s]",
                   "rear re-landings [s]"], rows, top=0.93,
          title="Contact events of each crossing (time from the crossing's start)")


def _times(values) -> str:
    return "none" if not values else ", ".join(f"{t:.3f}" for t in values[:6]) + (" ..." if len(values) > 6 else "")


def crossing_pages(data) -> tuple:
    heights = list(dict.fromkeys(row["height_m"] for row in data["crossing"]["cases"]))
    return (("Verdict: the crossing against the stationary drop", verdict_page),
            ("Cover: where this report came from", cover), ("Parameters", parameters_page),
            ("Peaks against speed, beside the stationary drop", peaks_page),
            *(histories_page_for(h) for h in heights),
            ("Contact events of the crossings", contact_page))
