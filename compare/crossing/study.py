"""--study crossing: the truck driving over the block at speed, against the stationary drop of the paper.

For each height h (test.bump_heights_m) the block has the user's shape (test.obstacle_up_ramp_m,
obstacle_top_m, obstacle_down_ramp_m; none of them is in the paper, so none is assumed) with
its drop edge at c (test.rear_axle_position_m), where the drop model puts the rear axle.
The truck starts at rest-equilibrium with its front axle START_CLEARANCE_M before the block
(on the approach slab if that is off the span) and drives at each speed of
test.crossing_speeds_m_s until its rear axle is START_CLEARANCE_M past the block, then
RING_DOWN_S more. Every crossing model (registry.CROSSING_MODELS) runs every case; the
stationary drop runs in the engines and the corrected method. The stationary idealisation is
conservative at a speed when the drop's peak moment is at least the crossing's (per model).
"""

from dataclasses import dataclass

from models import interrupts
from models.errors import ParameterError
from models.scenario import Crossing, Drop, Obstacle
from models.errors import EngineError

from compare.flags import contact_flags, disagreement_flags, failure_flags, flag_lines
from compare.registry import DECK_MODELS, ENGINE_NAMES, GUIDE_MODEL, model_entry, model_runner

START_CLEARANCE_M = 1.0
RING_DOWN_S = 2.0
OBSTACLE_KEYS = ("test.obstacle_up_ramp_m", "test.obstacle_top_m", "test.obstacle_down_ramp_m",
                 "test.crossing_speeds_m_s")


@dataclass(frozen=True)
class CrossingInputs:
    params: object
    models: tuple[str, ...]
    quick: bool = False
    design_moment_Nm: float | None = None
    design_moment_source: str = ""

    def check(self) -> "CrossingInputs":
        """Every input the study needs, or a ParameterError naming what is missing (before any computation)."""
        t = self.params.test
        missing = [key for key in OBSTACLE_KEYS if getattr(t, key.removeprefix("test.")) is None]
        if missing:
            raise ParameterError(f"--study crossing needs {', '.join(missing)} (the block's shape and the speeds "
                                 "are not in the source's case: give your own, e.g. --set "
                                 "test.obstacle_up_ramp_m=0.6 --set test.obstacle_top_m=0.3 --set "
                                 "test.obstacle_down_ramp_m=0 --set test.crossing_speeds_m_s=0.5,2.8,5.6)")
        if not t.bump_heights_m or any(h <= 0 for h in t.bump_heights_m):
            raise ParameterError(f"test.bump_heights_m = {list(t.bump_heights_m)}: expected heights > 0 m for a block")
        if len(set(t.crossing_speeds_m_s)) != len(t.crossing_speeds_m_s):
            raise ParameterError(f"test.crossing_speeds_m_s = {list(t.crossing_speeds_m_s)}: each speed once, please")
        for h in t.bump_heights_m:
            for speed in t.crossing_speeds_m_s:
                case = crossing_case(self.params, h, speed)
                case.check_start(self.params)
                check_resolvable(case)
        for name in self.models:
            entry = model_entry(name)
            entry.check_inputs(self.params, entry.settings(self.quick))
        return self


RESOLVE_STEPS = 4            # a profile feature must take at least 4 steps of the coarsest model to pass
COARSEST_STEP_S = 1e-3       # the crossing models' largest step (Exudyn's 1 ms; MuJoCo 0.25 ms, modal 0.5 ms)
MAX_SIMULATED_S = 600.0      # a crossing longer than this simulated time is refused (a slow speed, a long span)


def check_resolvable(crossing) -> None:
    """A ParameterError for a block face that the wheel passes faster than RESOLVE_STEPS steps of the coarsest
    model (a 1 mm ramp is a step the models would step over), or a crossing that simulates more than
    MAX_SIMULATED_S."""
    o, v = crossing.obstacle, crossing.speed_m_s
    for key, length in (("test.obstacle_up_ramp_m", o.up_ramp_m), ("test.obstacle_top_m", o.top_m),
                        ("test.obstacle_down_ramp_m", o.down_ramp_m)):
        if 0 < length and length / v < RESOLVE_STEPS * COARSEST_STEP_S:
            raise ParameterError(
                f"{key} = {length:g} m at {v:g} m/s ({3.6 * v:.3g} km/h) passes in {1e3 * length / v:.3g} ms: expected "
                f"at least {RESOLVE_STEPS * COARSEST_STEP_S * 1e3:g} ms ({RESOLVE_STEPS} steps of the coarsest crossing "
                f"model, {COARSEST_STEP_S * 1e3:g} ms), i.e. a face of at least {RESOLVE_STEPS * COARSEST_STEP_S * v:.3g} m "
                "at this speed (a shorter ramp is a vertical step, which a point tire cannot roll over)")
    if crossing.duration_s > MAX_SIMULATED_S:
        raise ParameterError(f"test.crossing_speeds_m_s: {v:g} m/s simulates {crossing.duration_s:.4g} s of crossing: "
                             f"expected at most {MAX_SIMULATED_S:g} s (a faster speed, e.g. >= "
                             f"{v * crossing.duration_s / MAX_SIMULATED_S:.3g} m/s)")


def obstacle_for(params, height_m: float) -> Obstacle:
    """The user's block of height h with its drop edge at c."""
    t = params.test
    start = t.rear_axle_position_m - t.obstacle_top_m - t.obstacle_up_ramp_m
    return Obstacle(height_m, start, t.obstacle_up_ramp_m, t.obstacle_top_m, t.obstacle_down_ramp_m)


def crossing_case(params, height_m: float, speed_m_s: float) -> Crossing:
    obstacle = obstacle_for(params, height_m)
    start = obstacle.start_x_m - params.vehicle.axle_spacing_m - START_CLEARANCE_M
    travel = obstacle.end_x_m + START_CLEARANCE_M - start
    return Crossing(speed_m_s, start, travel / speed_m_s + RING_DOWN_S, obstacle)


def axle_events(params, crossing: Crossing) -> dict[str, dict[str, float]]:
    """When each axle reaches the block, its edge and its end [s]."""
    o = crossing.obstacle
    events = {}
    for name, offset in crossing.axle_offsets_m(params).items():
        x0 = crossing.rear_axle_start_m + offset
        events[name] = {what: (x - x0) / crossing.speed_m_s
                        for what, x in (("reaches_block_s", o.start_x_m), ("edge_s", o.edge_x_m), ("leaves_block_s", o.end_x_m))}
    return events


def _peaks(response) -> dict:
    return {"peak_deflection_m": response.peak_midspan_deflection_m, "peak_moment_Nm": response.peak_midspan_moment_Nm,
            "contact": response.contact.summary()}


def run_crossing_study(inputs: CrossingInputs, progress) -> tuple[dict, dict]:
    """(results, histories): per h and speed the crossing models' peaks; the drops; failures recorded."""
    params = inputs.params
    failures, histories, cases = [], {}, []
    drops = _drops(inputs, progress, failures)
    for h in params.test.bump_heights_m:
        for speed in params.test.crossing_speeds_m_s:
            crossing = crossing_case(params, h, speed)
            row = {"height_m": h, "speed_m_s": speed, "speed_km_h": 3.6 * speed, "duration_s": crossing.duration_s,
                   "axle_events_s": axle_events(params, crossing), "models": {}}
            for name in inputs.models:
                progress(f"crossing h = {h} m at {3.6 * speed:.3g} km/h: {name}")
                response = _run(name, params, crossing, inputs.quick, failures, {"height_m": h, "speed_m_s": speed})
                if response is not None:
                    row["models"][name] = _peaks(response) | {"step_used_s": response.settings.get("step_used_s")}
                    histories[(h, speed, name)] = response
            cases.append(row)
    results = {"cases": cases, "drops": drops, "failures": failures, "models": list(inputs.models),
               "limits": _drop_limits(inputs, progress, failures), "obstacle": _obstacle_summary(params)}
    results["flags"] = crossing_flags(histories, failures)
    results["verdict"] = {"lines": crossing_verdict(results, params), **crossing_page_one(results)}
    return results, histories


def crossing_flags(histories: dict, failures: list) -> list[dict]:
    """The drop's flags for every crossing (lift-off, linear tire range, models that disagree, engine failed),
    each where it happened (h and speed)."""
    flags, by_speed = [], {}
    for (h, speed, name), response in histories.items():
        by_speed.setdefault(speed, {}).setdefault(name, {})[h] = response
    for speed, responses in by_speed.items():
        girders = tuple(name for name in responses if name not in DECK_MODELS)  # the deck's differ by phi
        for flag in contact_flags(responses) + disagreement_flags(responses, girders):
            flags.append(flag | {"speed_m_s": speed})
    return flags + failure_flags(failures)


def _run(name, params, scenario, quick, failures, where):
    entry = model_entry(name)
    try:
        return entry.run(params, scenario, entry.settings(quick))
    except (EngineError, RuntimeError) as error:  # a failing model is a result: shown as failed, the rest goes on
        interrupts.raise_if_requested(error)
        failures.append({"engine": name, **where, "error": f"{type(error).__name__}: {error}"})
        return None


def _drops(inputs, progress, failures) -> dict:
    """The stationary drop's peaks at each h: both engines and the corrected method (and the deck crossing models'
    own drops, the governing slab's, where the parameter set has a [deck])."""
    result = {}
    deck = tuple(name for name in inputs.models if name in DECK_MODELS)
    for h in inputs.params.test.bump_heights_m:
        result[str(h)] = {}
        for name in (*ENGINE_NAMES, "analytic[mechanics]", *deck):
            progress(f"stationary drop h = {h} m: {name}")
            response = _run(name, inputs.params, Drop(h), inputs.quick, failures, {"height_m": h, "speed_m_s": 0.0})
            if response is not None:
                result[str(h)][name] = _peaks(response)
    return result


def _drop_limits(inputs, progress, failures) -> dict:
    """The stationary drop's limit heights (Eq. 18) by the corrected method, when a design moment is given."""
    if inputs.design_moment_Nm is None:
        return {"design_moment_Nm": None, "text": "no design moment: no limit height (peak moments are shown)"}
    progress("stationary drop: the corrected method's limit height")
    found = model_runner(GUIDE_MODEL).limit_height(inputs.params, inputs.design_moment_Nm)
    return {"design_moment_Nm": inputs.design_moment_Nm, "source": inputs.design_moment_source,
            "analytic[mechanics]": found.summary()}


def _obstacle_summary(params) -> dict:
    t = params.test
    return {"up_ramp_m": t.obstacle_up_ramp_m, "top_m": t.obstacle_top_m, "down_ramp_m": t.obstacle_down_ramp_m,
            "edge_x_m": t.rear_axle_position_m, "speeds_m_s": list(t.crossing_speeds_m_s)}


def conservative_speeds(results: dict) -> dict:
    """Per h and model: the speeds [m/s] at which the drop's peak moment >= the crossing's (and those where not)."""
    verdicts = {}
    for row in results["cases"]:
        drop = results["drops"].get(str(row["height_m"]), {})
        for name, peaks in row["models"].items():
            reference = drop.get(name) or drop.get("analytic[mechanics]")
            if reference is None:
                continue
            key = f"{row['height_m']}|{name}"
            entry = verdicts.setdefault(key, {"height_m": row["height_m"], "model": name, "conservative": [],
                                              "not_conservative": [], "worst_ratio": 0.0})
            ratio = peaks["peak_moment_Nm"] / reference["peak_moment_Nm"]
            entry["conservative" if ratio <= 1.0 else "not_conservative"].append(row["speed_m_s"])
            entry["worst_ratio"] = max(entry["worst_ratio"], ratio)
    return verdicts


def crossing_page_one(results: dict) -> dict:
    """Page 1's headline, table and flags: is the stationary drop conservative for the crossing at speed?"""
    verdicts = list(conservative_speeds(results).values())
    unsafe = [v for v in verdicts if v["not_conservative"]]
    if not verdicts:
        headline = "No crossing ran: nothing to compare with the stationary drop"
    elif unsafe:
        worst = max(unsafe, key=lambda v: v["worst_ratio"])
        headline = (f"The stationary drop is NOT conservative: a crossing's peak moment is up to "
                    f"{worst['worst_ratio']:.2f} x the drop's ({worst['model']}, h = {worst['height_m']:g} m)")
    else:
        headline = "The stationary drop is conservative at every speed run (its peak moment is at least the crossing's)"
    speeds = sorted({row["speed_m_s"] for row in results["cases"]})
    rows = []
    for v in verdicts:
        ratios = {row["speed_m_s"]: row["models"][v["model"]]["peak_moment_Nm"] for row in results["cases"]
                  if row["height_m"] == v["height_m"] and v["model"] in row["models"]}
        drop = results["drops"].get(str(v["height_m"]), {})
        reference = (drop.get(v["model"]) or drop.get("analytic[mechanics]"))["peak_moment_Nm"]
        rows.append([f"{v['height_m']:g}", v["model"]] + [f"{ratios[s] / reference:.3f}" if s in ratios else "-"
                                                         for s in speeds])
    table = {"title": "Crossing peak moment / the stationary drop's (above 1: the drop is not conservative)",
             "columns": ["h [m]", "model"] + [f"{3.6 * s:.3g} km/h" for s in speeds], "rows": rows}
    return {"headline": headline, "answer": [], "table": table, "flags": flag_lines(results["flags"])}


def crossing_verdict(results: dict, params) -> list[str]:
    o = results["obstacle"]
    edge = "a vertical drop edge" if o["down_ramp_m"] == 0 else f"a ramp down of {o['down_ramp_m']:g} m"
    lines = [f"Block: ramp up {o['up_ramp_m']:g} m, top {o['top_m']:g} m, {edge} at x = {o['edge_x_m']:g} m (the drop "
             f"model's rear-axle position); speeds {', '.join(f'{3.6 * v:.3g}' for v in o['speeds_m_s'])} km/h.",
             "The stationary drop (the paper's idealisation) is conservative at a speed when its peak mid-span moment "
             "is at least the crossing's.", ""]
    for verdict in conservative_speeds(results).values():
        unsafe = verdict["not_conservative"]
        text = ("conservative at every speed run" if not unsafe else
                "NOT conservative at " + ", ".join(f"{3.6 * v:.3g}" for v in unsafe) + " km/h")
        lines.append(f"h = {verdict['height_m']:g} m, {verdict['model']}: {text} (largest crossing / drop moment "
                     f"{verdict['worst_ratio']:.3f})")
    limits = results["limits"]
    if limits["design_moment_Nm"] is None:
        lines.append(limits["text"])
    else:
        found = limits["analytic[mechanics]"]
        lines.append(f"Stationary limit height (corrected method, M_s = {limits['design_moment_Nm']:.4g} N m; the "
                     f"first height that reaches it): {found['text']}; {found['intervals_text']}"
                     + (" (NON-MONOTONIC MOMENT)." if found["non_monotonic"] else "."))
    lines.append(models_compared_line(params))
    kinds = {}
    for flag in results["flags"]:
        kinds[flag["kind"]] = kinds.get(flag["kind"], 0) + 1
    lines.append("Flags: " + ("; ".join(f"{kind.upper()} ({count})" for kind, count in kinds.items()) if kinds
                              else "none") + " (the JSON's flags name each model, height and speed).")
    for failure in results["failures"]:
        lines.append(f"FAILED: {failure['engine']} at h = {failure['height_m']} m, v = {failure['speed_m_s']} m/s: "
                     f"{failure['error'][:150]}")
    return lines


def models_compared_line(params) -> str:
    """What the girder crossing models share and what they do not (each tested on its own: tests/); where the
    parameter set has a [deck], what its 3D crossing model is."""
    pitch = max(params.test.bump_heights_m) / params.vehicle.axle_spacing_m
    line = ("Shared by the girder models (exudyn, mujoco, modal): a massless, compression-only tire whose road is "
            "deck + profile (the profile a function in every model, not geometry), the half-car, the beam damping "
            "law, phi. Not shared: the modal model's body pitch is linear (sin theta = theta), the engines' finite; "
            f"for this block's largest pitch h / a = {pitch:.3f} rad the difference is of order theta^2 / 2 = "
            f"{pitch ** 2 / 2:.1e}.")
    if params.deck is not None:
        line += (" The deck in 3D (modal_deck; exudyn_deck and mujoco_deck with --deck-model): each wheel on its wheel "
                 "line, no phi, the governing slab's moment (tested: on rigid joints a moving force is the girder's "
                 "crossing, a slow crossing of the edge is the deck's drop, and both engines' decks cross within 2 % "
                 "of modal_deck).")
    return line
