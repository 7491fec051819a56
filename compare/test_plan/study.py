"""The test-plan study end to end: the limit height, the window, what the test identifies, the tornado."""

from compare.flags import flag_lines
from compare.registry import model_runner, method_guide
from compare.test_plan.planning import run_test_plan
from compare.test_plan.tornado import tornado


def verified_limit(inputs, progress) -> dict:
    """h_lim by the corrected method and by the confirmation engine; the engine's when it reaches M_s."""
    design = inputs.design_moment_Nm
    if design is None:
        return {"height_m": None, "by": None, "text": "no design moment: the window has no upper end"}
    guide = method_guide(inputs.params, design)
    method = guide.scan
    progress(f"test plan: {inputs.engine} limit-height search (guided by the corrected method)")
    engine = model_runner(inputs.engine, inputs.quick).limit_height(inputs.params, design, guide=guide)
    chosen = engine if engine.reached else method
    return {"height_m": chosen.height_m, "by": inputs.engine if engine.reached else "analytic[mechanics]",
            "mechanics": method.summary(), "engine": engine.summary(), "text": chosen.text()}


def run_plan_study(inputs, progress) -> dict:
    limit = verified_limit(inputs, progress)
    plan = run_test_plan(inputs, limit["height_m"], progress)
    spread = None
    if inputs.design_moment_Nm is not None:
        progress("test plan: tornado of h_lim (corrected method; the widest bar by the engine)")
        spread = tornado(inputs.params, inputs.design_moment_Nm, inputs.engine, inputs.quick)
    ssi = plan["identified"]["ssi_cov"]
    data = {
        "identified_frequency_Hz": ssi["frequency_Hz"]["mean"] if ssi["frequency_Hz"] else None,
        "identified_damping_ratio": ssi["damping_ratio"]["mean"] if ssi["damping_ratio"] else None,
        "coupled_frequencies_Hz": [m["frequency_Hz"] for m in plan["coupled"]],
        "bare_bridge_frequencies_Hz": [m["frequency_Hz"] for m in plan["bare_bridge"]],
        "bump_height_window_m": plan["bump_height_window_m"],
        "identified_second_frequency_Hz": _mean(plan["identified_second"], "frequency_Hz"),
        "identified_second_damping_ratio": _mean(plan["identified_second"], "damping_ratio"),
        "limit": limit, "plan": plan, "tornado": spread,
    }
    data["verdict"] = {"lines": plan_verdict(data, inputs), **plan_page_one(data)}
    return data


def plan_page_one(data: dict) -> dict:
    """Page 1's headline (the bump-height window, or why there is none), the identification table, the flags."""
    plan, window = data["plan"], data["bump_height_window_m"]
    h_min, h_lim = plan["h_min_m"], plan["limit_height_m"]
    if window:
        headline = f"Bump-height window: {100 * window[0]:.1f} to {100 * window[1]:.1f} cm"
    elif h_lim is None:
        headline = ("No bump-height window: no design moment limits the height (h_lim undefined)"
                    + (f"; the lowest usable bump is {100 * h_min:.1f} cm" if h_min is not None else ""))
    else:
        headline = ("No bump-height window: the lowest usable bump "
                    + (f"{100 * h_min:.1f} cm" if h_min is not None else "(not found)")
                    + f" is not below h_lim x margin = {100 * h_lim * plan['margin']:.1f} cm")
    rows = []
    for name, result in plan["identified"].items():
        if result["frequency_Hz"]:
            rows.append([name, f"{result['frequency_Hz']['mean']:.3f} +- {result['frequency_Hz']['std']:.3f}",
                         f"{result['damping_ratio']['mean']:.4f} +- {result['damping_ratio']['std']:.4f}",
                         f"{result['identified']}/{result['realisations']}"])
        else:
            rows.append([name, "not identified", "-", f"0/{result['realisations']}"])
    bare, mode = plan["bare_bridge"][0], plan["coupled_bridge_mode"]
    rows.append(["truck on the bridge (linear model)", f"{mode['frequency_Hz']:.3f}", f"{mode['damping_ratio']:.4f}", "-"])
    rows.append(["the bare bridge (input)", f"{bare['frequency_Hz']:.3f}", f"{bare['damping_ratio']:.4f}", "-"])
    table = {"title": f"What the test measures at h = {100 * plan['test_height_m']:.1f} cm",
             "columns": ["identification", "f1 [Hz]", "zeta1 [-]", "realisations"], "rows": rows}
    answer = [f"h_min (the lowest usable bump): {'not found' if h_min is None else f'{100 * h_min:.1f} cm'}; "
              f"h_lim (Eq. 18, the first height that reaches M_s): {data['limit']['text']}."]
    return {"headline": headline, "answer": answer, "table": table,
            "flags": flag_lines(plan["engine_confirmation"]["flags"])}


def plan_verdict(data: dict, inputs) -> list[str]:
    plan, limit = data["plan"], data["limit"]
    bare, mode = plan["bare_bridge"][0], plan["coupled_bridge_mode"]
    sensor = plan["sensor"]
    lines = [f"Sensor: noise density {sensor['noise_density']:.3g} (m/s^2)/sqrt(Hz), {sensor['sampling_rate_Hz']:g} Hz, "
             f"{sensor['record_length_s']:g} s record (noise {plan['noise_std_m_s2']:.3g} m/s^2 RMS); usable: f1 within "
             f"{100 * plan['criterion']['frequency_tolerance']:g} % and zeta1 within "
             f"{100 * plan['criterion']['damping_tolerance']:g} % in {100 * plan['criterion']['share']:g} % of "
             f"{plan['criterion']['realisations']} noise realisations.", ""]
    window = data["bump_height_window_m"]
    h_min = plan["h_min_m"]
    lines.append("h_min (lowest usable bump): " + ("not found up to the window's top" if h_min is None
                                                    else f"{100 * h_min:.1f} cm"))
    lines.append(f"h_lim (Eq. 18, the first height that reaches M_s): {limit['text']}"
                 + (f" by {limit['by']}" if limit["by"] else "") + f"; margin {plan['margin']:g}")
    chosen = limit.get("engine") if limit["by"] == inputs.engine else limit.get("mechanics")
    if chosen:
        lines.append(f"  {chosen['intervals_text']}" + ("; NON-MONOTONIC MOMENT: the window ends at the first crossing"
                                                        if chosen["non_monotonic"] else ""))
    lines.append("Bump-height window: " + (f"{100 * window[0]:.1f} to {100 * window[1]:.1f} cm" if window
                                          else "EMPTY or undefined (see h_min and h_lim)"))
    lines += ["", f"What the test measures (at h = {100 * plan['test_height_m']:.1f} cm, the window's top or h_min):"]
    for name, result in plan["identified"].items():
        if result["frequency_Hz"]:
            lines.append(f"  {name}: f1 = {result['frequency_Hz']['mean']:.3f} +- {result['frequency_Hz']['std']:.3f} Hz, "
                         f"zeta1 = {result['damping_ratio']['mean']:.4f} +- {result['damping_ratio']['std']:.4f} "
                         f"({result['identified']}/{result['realisations']} realisations)")
        else:
            lines.append(f"  {name}: the bridge mode is not identified in the record")
    confirmation = plan["engine_confirmation"]
    if confirmation["era"]:
        lines.append(f"  {confirmation['engine']} record (noise-free, ERA): f1 = {confirmation['era'][0]:.3f} Hz, "
                     f"zeta1 = {confirmation['era'][1]:.4f}")
    second = plan["identified_second"]
    if second and second["ssi_cov"]["frequency_Hz"]:
        found, model = second["ssi_cov"], plan["coupled_second_mode"]
        lines.append(f"  second girder mode (SSI-cov): f2 = {found['frequency_Hz']['mean']:.3f} Hz, zeta2 = "
                     f"{found['damping_ratio']['mean']:.4f}; truck on the bridge: {model['frequency_Hz']:.3f} Hz, "
                     f"{model['damping_ratio']:.4f}")
    elif plan["coupled_second_mode"]:
        lines.append("  second girder mode: not identified in the record (too weak at the sensors)")
    lines.append(f"  the truck standing on the bridge (linear model): f = {mode['frequency_Hz']:.3f} Hz, "
                 f"zeta = {mode['damping_ratio']:.4f} (girder share {mode['girder_share']:.0%})")
    lines.append(f"  the bare bridge: f1 = {bare['frequency_Hz']:.3f} Hz, zeta1 = {bare['damping_ratio']:.4f} (input)")
    if data["identified_frequency_Hz"]:
        bias_f = data["identified_frequency_Hz"] / bare["frequency_Hz"] - 1
        bias_z = data["identified_damping_ratio"] / bare["damping_ratio"] - 1 if bare["damping_ratio"] else float("nan")
        lines.append(f"  Bias of the parked truck: frequency {bias_f:+.1%}, damping {bias_z:+.0%} against the bare bridge: "
                     "the identified damping includes the suspension dampers' and is not the bridge's.")
    if plan["wheel_lift_off_in_record"]:
        lines.append(f"  FLAG: the {', '.join(plan['wheel_lift_off_in_record'])} wheel leaves the deck after the landing; "
                     "the window starts after the last contact change.")
    if data["tornado"]:
        top = data["tornado"]["bars"][0]
        lines += ["", f"h_lim is most sensitive to {top['input']} ({top['low']:g}x-{top['high']:g}x): "
                      f"{_cm(top['h_low_m'])} to {_cm(top['h_high_m'])} (corrected method)"]
        jumped = [bar["input"] for bar in data["tornado"]["bars"] if any(bar.get("moved_branch", ()))]
        if jumped:
            lines.append("  NON-MONOTONIC MOMENT: the limit jumps to another branch of M(h) at an end of "
                         + ", ".join(jumped) + " (hatched bars)")
        confirmation = data["tornado"]["confirmation"]
        if confirmation:
            lines.append(f"  {confirmation['engine']} at the same ends: {_cm(confirmation['h_low_m'])} to "
                         f"{_cm(confirmation['h_high_m'])}")
    return lines


def _mean(identified, key):
    found = (identified or {}).get("ssi_cov", {}).get(key)
    return found["mean"] if found else None


def _cm(height):
    return "not reached" if height is None else f"{100 * height:.1f} cm"
