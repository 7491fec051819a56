"""Every flag a report raises: wheel lift-off, tensile tire force, linear tire range, unconverged (modes or
integrator), engine failed, non-monotonic moment, models disagree."""


CONVERGED = 1e-3  # a reading's peak moment is "converged" if it moves less than 0.1 % from n = 20 to 40


def contact_flags(responses: dict) -> list[dict]:
    """Per model and height, from {model: {height: Response}}."""
    flags = []
    for model, by_height in responses.items():
        for h, response in by_height.items():
            contact = response.contact
            if contact.first_landing_s is None and response.settings.get("scenario") != "crossing":
                flags.append({"model": model, "height_m": h, "kind": "no landing",
                              "text": f"the rear wheel never lands within the {response.time_s[-1]:.3g} s simulated: "
                                      "its peaks are not the drop's (a longer duration, or a lower h)"})
            for tire in contact.tires:
                if tire.leaves_deck:
                    flags.append({"model": model, "height_m": h, "kind": "wheel lift-off",
                                  "text": f"the {tire.tire} wheel leaves the deck at "
                                          f"{', '.join(f'{t:.3f}' for t in tire.liftoffs_s)} s "
                                          f"(airborne {tire.airborne_s:.3f} s in all)"})
                if tire.tensile_intervals_s:
                    flags.append({"model": model, "height_m": h, "kind": "tensile tire force",
                                  "text": f"the {tire.tire} tire force would be tensile over "
                                          + ", ".join(f"{a:.3f}-{b:.3f} s" for a, b in tire.tensile_intervals_s)
                                          + ": this linear model cannot separate, a real wheel would leave the deck"})
            flags += [{"model": model, "height_m": h, "kind": "outside the linear tire's range", "text": text}
                      for text in contact.outside_linear_range()]
    return flags


def convergence_flags(convergence: dict) -> list[dict]:
    """A reading whose peak moment moves by more than CONVERGED from n = 20 to 40."""
    flags = []
    for reading, by_height in convergence["readings"].items():
        for height, values in by_height.items():
            change = values["moment_change_20_to_40"]
            if abs(change) > CONVERGED:
                flags.append({"model": f"analytic[{reading}]", "height_m": float(height), "kind": "unconverged",
                              "text": f"the peak moment changes by {change:+.2%} from n = 20 to 40 modes"})
    return flags


INTEGRATOR_CONVERGED = 5e-3  # Exudyn's default peak moment against its accurate setting (README: the method, corrected)


def integrator_flags(rows: list[dict]) -> list[dict]:
    """Exudyn's default peak moment more than INTEGRATOR_CONVERGED from its accurate setting's (the report's
    integrator check): the default step does not hold the phases of the high modes that carry the peak."""
    return [{"model": row["engine"], "height_m": row["height_m"], "kind": "integrator unconverged",
             "text": f"the peak moment at the default step is {-row['moment_change'] / (1 + row['moment_change']):+.2%} "
                     f"from the accurate setting's ({row['variant']}): quote the accurate one"}
            for row in rows if row.get("is_accurate_setting") and abs(row["moment_change"]) > INTEGRATOR_CONVERGED]


def failure_flags(failures: list[dict]) -> list[dict]:
    return [{"model": f["engine"], "height_m": f.get("height_m"), "kind": "engine failed",
             "text": f"{f.get('purpose', '')}: {f['error']}"} for f in failures]


def limit_flags(limits: dict | None) -> list[dict]:
    """A model whose M(h) falls back below M_s inside the search bound: its limit height is the first of several
    crossings, and a height above it may be safe or not (every interval where M_s is exceeded is named)."""
    return [{"model": model, "height_m": None, "kind": "non-monotonic moment", "text": found["intervals_text"]}
            for model, found in (limits or {}).items() if found and found.get("non_monotonic")]


PEAKS_AGREE = 0.02        # the models' stated agreement on a peak deflection or moment (tests: 0.2-1 %)
TIRE_FORCES_AGREE = 0.10  # ... and on a peak tire force (a contact law outside its range shows first here)


AGREEMENT = {"peak deflection": (lambda r: r.peak_midspan_deflection_m, PEAKS_AGREE),
             "peak moment": (lambda r: r.peak_midspan_moment_Nm, PEAKS_AGREE),
             "front tire peak force": (lambda r: r.contact.front.peak_force_N, TIRE_FORCES_AGREE),
             "rear tire peak force": (lambda r: r.contact.rear.peak_force_N, TIRE_FORCES_AGREE)}


def disagreement_flags(responses: dict, models) -> list[dict]:
    """Where two of `models` (each {h: Response} in `responses`) differ by more than their stated agreement
    at the same height: peak deflection and moment within PEAKS_AGREE, peak tire forces within TIRE_FORCES_AGREE."""
    flags = []
    present = [m for m in models if m in responses]
    heights = sorted({h for m in present for h in responses[m]})
    for h in heights:
        runs = {m: responses[m][h] for m in present if h in responses[m]}
        if len(runs) < 2:
            continue
        for name, (value, tolerance) in AGREEMENT.items():
            values = {m: value(r) for m, r in runs.items()}
            low, high = min(values.values()), max(values.values())
            if low > 0 and high > (1 + tolerance) * low:
                flags.append({"model": ", ".join(values), "height_m": h, "kind": "models disagree",
                              "text": f"{name}: " + ", ".join(f"{m} {v:.4g}" for m, v in values.items())
                                      + f" (more than {tolerance:.0%} apart)"})
    return flags


def flag_lines(flags) -> list[str]:
    """The flags grouped by kind, each run once, with counts that match what is listed."""
    if not flags:
        return ["Flags: none."]
    kinds = {}
    for flag in flags:
        where = f"{flag['model']}" + (f" h = {flag['height_m']:.4g} m" if flag["height_m"] is not None else "")
        kinds.setdefault(flag["kind"], {})[where] = None  # a run flagged twice for one kind is listed once
    count = sum(len(where) for where in kinds.values())
    lines = [f"Flags ({count} runs flagged in {len(kinds)} kinds; details on the tire contact and convergence pages):"]
    for kind, where in kinds.items():
        lines.append(f"  {kind.upper()} ({len(where)}): " + ", ".join(where))
    return lines
