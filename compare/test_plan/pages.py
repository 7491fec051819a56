"""Report pages of the test-plan study (drawn from data["test_plan"])."""

import numpy as np

from compare.report.frame import TEXT_PT, cover, model_style, text_block, verdict_page, wrapped_text
from compare.report.layout import axes_grid, table
from compare.report.parameters import parameters_page


def identification_page(figure, data, _histories):
    plan = data["test_plan"]["plan"]
    bare, mode = plan["bare_bridge"][0], plan["coupled_bridge_mode"]
    labels, frequencies, dampings = ["bare bridge", "truck on the bridge"], [bare["frequency_Hz"], mode["frequency_Hz"]], \
        [bare["damping_ratio"], mode["damping_ratio"]]
    for name, result in plan["identified"].items():
        if result["frequency_Hz"]:
            labels.append(f"identified, {name}")
            frequencies.append(result["frequency_Hz"]["mean"])
            dampings.append(result["damping_ratio"]["mean"])
    confirmation = plan["engine_confirmation"]
    if confirmation["era"]:
        labels.append(f"{confirmation['engine']} record, ERA")
        frequencies.append(confirmation["era"][0])
        dampings.append(confirmation["era"][1])
    rows = [[label, f"{f:.4f}", f"{z:.4f}"] for label, f, z in zip(labels, frequencies, dampings)]
    top = table(figure, ["what", "f1 [Hz]", "zeta1 [-]"], rows, top=0.93, right=0.6,
                title=f"The test's identification at h = {100 * plan['test_height_m']:.1f} cm against the bridge")
    bias = next((line.strip() for line in data["verdict"]["lines"] if line.strip().startswith("Bias")), None)
    if bias:
        top = wrapped_text(figure, [bias], top, size=TEXT_PT + 1)
    for axes, (values, label) in zip(axes_grid(figure, 1, 2, top=top - 0.01)[0],
                                     ((frequencies, "f1 [Hz]"), (dampings, "zeta1 [-]"))):
        bars = axes.bar(range(len(values)), values, color=[model_style(i)["color"] for i in range(len(values))])
        axes.bar_label(bars, fmt="%.4g", fontsize=TEXT_PT)
        axes.set_xticks(range(len(values)), labels, rotation=20, ha="right", fontsize=TEXT_PT)
        axes.set(ylabel=label, title=f"{label.split(' ')[0]}: what the test measures against the bridge")


def spectrum_page(figure, data, _histories):
    plan = data["test_plan"]["plan"]
    spectrum = plan["spectrum"]
    (axes,), = axes_grid(figure, 1, 1)
    axes.semilogy(spectrum["frequency_Hz"], spectrum["psd"], lw=1, label="mid-span acceleration (noise-free record)")
    noise_psd = 2 * plan["sensor"]["noise_density"] ** 2  # one-sided PSD of the sensor's white noise
    axes.axhline(noise_psd, color="0.4", ls=":", label="sensor noise floor")
    for row in plan["bare_bridge"]:
        axes.axvline(row["frequency_Hz"], color="tab:red", ls="--", lw=1)
    for row in plan["coupled"]:
        if row["frequency_Hz"] < spectrum["frequency_Hz"][-1]:
            axes.axvline(row["frequency_Hz"], color="tab:green", ls=":", lw=1)
    axes.plot([], [], color="tab:red", ls="--", label="bare bridge f_n")
    axes.plot([], [], color="tab:green", ls=":", label="truck on the bridge (coupled model)")
    axes.set(xlabel="frequency [Hz]", ylabel="PSD [(m/s^2)^2/Hz]", title="Spectrum of the decay in the identification window")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=TEXT_PT)


def histories_page(figure, data, _histories):
    plan = data["test_plan"]["plan"]
    record = plan["record"]
    time = np.asarray(record["time_s"]) - (plan.get("record_first_landing_s") or 0.0)
    names = [k for k in record if k != "time_s"]
    strain = "midspan_bottom_fibre_strain" in record
    grid = axes_grid(figure, 2 if strain else 1, 1, height_ratios=[3, 1] if strain else None)
    axes = grid[0][0]
    sigma = plan["noise_std_m_s2"]
    for number, name in enumerate(n for n in names if n.startswith("acceleration")):
        axes.plot(time, record[name], label=sensor_label(name), **(model_style(number) | {"lw": 0.8}))
    axes.fill_between(time, -sigma, sigma, color="0.7", alpha=0.5, label="sensor noise, +- 1 sigma")
    axes.set(xlabel=TIME_LABEL, ylabel="vertical acceleration, down [m/s^2]",
             title=f"Acceleration record at h = {100 * plan['test_height_m']:.1f} cm")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=TEXT_PT, loc="upper right")
    if strain:
        lower = grid[1][0]
        lower.plot(time, 1e6 * np.asarray(record["midspan_bottom_fibre_strain"]), lw=0.8, color="k")
        lower.set(xlabel=TIME_LABEL, ylabel="strain [1e-6]", title="mid-span bottom fibre strain")
        lower.grid(alpha=0.3)
    else:
        axes.set_title(axes.get_title() + " (no bottom-fibre strain: no bridge.bottom_fibre_distance_m given)")


TIME_LABEL = "time from the first rear-tire landing [s]"


def sensor_label(name: str) -> str:
    """A sensor column in words: 'acceleration_x10.0_m_s2' -> 'acceleration at x = 10 m'."""
    if name.startswith("acceleration_x"):
        x = name.removeprefix("acceleration_x").removesuffix("_m_s2")
        return f"acceleration at x = {float(x):g} m"
    return name.replace("_", " ")


def tornado_page(figure, data, _histories):
    spread = data["test_plan"]["tornado"]
    if spread is None:
        text_block(figure, ["The tornado of h_lim needs a design moment (bridge.design_moment_Nm or --design-moment)."])
        return
    bars = [b for b in spread["bars"] if b["swing_m"] is not None]
    if spread["base_m"] is None or not bars:
        text_block(figure, ["No tornado: the corrected method's limit height is not reached (or not reached at the "
                            "ends of the ranges) for the given design moment."])
        return
    jumped_any = any(any(b.get("moved_branch", ())) for b in bars)
    top = 0.93
    if jumped_any:
        top = wrapped_text(figure, ["Hatched: the end's first crossing lies on another branch of a non-monotonic M(h) "
                                    "(the limit jumped, it did not move smoothly)."], top, size=TEXT_PT + 1)
    (axes,), = axes_grid(figure, 1, 1, top=top - 0.01)
    base = 100 * spread["base_m"]
    for row, bar in enumerate(reversed(bars)):
        for end, colour, label in ((0, "tab:blue", "low end"), (1, "tab:orange", "high end")):
            value = 100 * (bar["h_low_m"], bar["h_high_m"])[end]
            jumped = bar.get("moved_branch", [False, False])[end]
            axes.barh(row, value - base, left=base, color=colour, hatch="//" if jumped else None,
                      edgecolor="k" if jumped else colour, label=label if row == 0 else None)
    labels = [f"{b['input']} x{b['low']:g} / x{b['high']:g}" + (" (branch jump)" if any(b.get("moved_branch", ()))
                                                                 else "") for b in reversed(bars)]
    axes.set_yticks(range(len(bars)), labels, fontsize=TEXT_PT)
    axes.axvline(base, color="k", lw=1)
    axes.set(xlabel="limit bump height [cm] (corrected method; first crossing)", title="Sensitivity of h_lim (tornado)")
    axes.legend(fontsize=TEXT_PT)



PLAN_PAGES = (
    ("Verdict: test plan", verdict_page), ("Cover: where this report came from", cover), ("Parameters", parameters_page),
    ("Identified against true: frequency and damping", identification_page),
    ("Spectrum of the decay", spectrum_page), ("Acceleration and strain records", histories_page),
    ("Sensitivity of the limit height", tornado_page),
)
