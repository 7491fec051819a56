"""Page 1 of the report: the verdict, as lines of text built only from the results and the inputs.

The lines are stored in the JSON and printed on page 1 as they are, so every number on
that page is the JSON's. Readable in a minute: the case, the peaks, the method's error,
the source's claims (only where the input carries them), limit heights with their
conditioning, the reduction the engines imply, the recommended maximum bump height,
and every flag raised.
"""

from compare.flags import flag_lines
from compare.keys import height_key
from compare.report.frame import signed_percent
from compare.validation.span_results import span_lines


def verdict(results: dict, params, heights, engines) -> dict:
    lines = [params.name]
    if params.citation:
        lines.append(f"Source: {params.citation}")
    if params.files:
        path, digest = params.files[0]
        lines.append(f"Input: {path} (SHA-256 {digest[:16]}...)")
    lines += ["", "Peak mid-span deflection and moment (static + dynamic, the girder's self-weight excluded):"]
    lines += _peak_lines(results, heights)
    lines += ["", "The method against the engines, peak deflection, (method - engine) / engine:"]
    lines += _error_lines(results, heights) or ["  no engine ran: nothing to compare the method with"]
    lines += _claim_lines(results["claims"])
    lines += [""] + _limit_lines(results["limit"], engines)
    if "span" in results:
        lines += [""] + span_lines(results)
    lines += [""] + flag_lines(results["flags"])
    offer = deck_offer(params)
    return {"lines": lines + offer, "headline": headline(results["limit"], engines),
            "answer": answer_lines(results) + offer, "table": summary_table(results),
            "flags": flag_lines(results["flags"])}


def deck_offer(params) -> list[str]:
    """A parameter set with a [deck]: every model here is its single girder carrying phi; say where the 3D ones are."""
    if params.deck is None:
        return []
    return [f"This file describes its deck ([deck]: {params.deck.slab_count} slabs): the girder here carries phi = "
            f"{params.bridge.distribution_coefficient:g}; the deck in 3D (modal_deck, the engines' decks) runs with "
            "--study deck"]


LIMIT_PAGE = "Limit heights (Eq. 18)"  # the page that draws the limit height against M_s (its title in VALIDATION_PAGES)


def headline(limit: dict, engines) -> str:
    """Page 1's answer in one line: the recommended maximum bump height, or why there is none."""
    if limit["design_moment_Nm"] is None:
        return (f"No design moment given: no bump height is recommended; read the limit height for your M_s off "
                f"the chart on the page '{LIMIT_PAGE}'")
    recommended = limit["recommended"]
    moment = f"M_s = {limit['design_moment_Nm'] / 1e3:.1f} kN m"
    if recommended is None:
        return (f"No engine reaches {moment} up to h = {limit['searched_up_to_m']:.3g} m: no height limit from the "
                f"engines (engines: {', '.join(engines) or 'none run'})")
    return (f"Recommended maximum bump height: {100 * recommended['height_m']:.1f} cm (the first height at which "
            f"{recommended['engine']} reaches {moment})")


def answer_lines(results: dict) -> list[str]:
    """Under the headline: the recommendation's conditioning, the method's error and its main cause, the
    source's claims."""
    lines = []
    recommended = results["limit"].get("recommended")
    if recommended is not None:
        lines.append(conditioning(recommended))
    errors = _error_ranges(results)
    if errors:
        lines.append("The method against the engines, peak deflection ((method - engine) / engine): " + errors)
        cause = _main_cause(results)
        if cause:
            lines.append(cause)
    return lines + [line.strip() for line in _claim_lines(results["claims"])]


def _error_ranges(results) -> str:
    by_reading = {}
    for row in results["errors"]:
        if row["quantity"] == "peak_midspan_deflection_m":
            by_reading.setdefault(row["reading"], []).append(row["method_error"])
    return "; ".join(f"{reading} {signed_percent(min(v), 1)} .. {signed_percent(max(v), 1)}"
                     if len(v) > 1 else f"{reading} {signed_percent(v[0], 1)}" for reading, v in by_reading.items())


def _main_cause(results) -> str | None:
    """The correction that moves the method's error most (the ladder, at the largest height), with the paper
    reading's stage II energy balance (the energy audit)."""
    ladder = results.get("correction_ladder") or []
    height = max((row["height_m"] for row in ladder), default=None)
    steps = [row for row in ladder if row["height_m"] == height and row["deflection_error"]]
    if len(steps) < 2:
        return None
    mean = [sum(row["deflection_error"].values()) / len(row["deflection_error"]) for row in steps]
    moves = [abs(b) - abs(a) for a, b in zip(mean, mean[1:])]
    k = min(range(len(moves)), key=moves.__getitem__)
    line = (f"Its main cause (the corrections one at a time, h = {height:g} m): '{steps[k + 1]['step'].lstrip('+ ')}' "
            f"moves the error from {signed_percent(mean[k], 1)} to {signed_percent(mean[k + 1], 1)}")
    audit = next((row for row in results.get("energy_audit", []) if row["reading"] == "paper" and row["height_m"] == height),
                 None)
    if audit:
        landing = sum(audit["landing_kinetic_energy_J"].values())
        after = audit["after_stage_two_kinetic_energy_J"]["total"]
        line += (f"; the paper's stage II (Eq. 16) keeps {after / landing:.0%} of the landing's kinetic energy "
                 f"({landing:.0f} J -> {after:.0f} J, energy audit)")
    return line + "."


def summary_table(results) -> dict:
    """Model x height: peak deflection [mm], peak moment [kN m] and, with a design moment, M / M_s."""
    design = results["limit"]["design_moment_Nm"]
    limits = results["limit"].get("limits") or {}
    keys = list(dict.fromkeys(key for by_height in results["peaks"].values() for key in by_height))
    columns = ["model"] + (["limit height (Eq. 18)"] if limits else [])
    for key in keys:
        columns += [f"h = {key} m: deflection [mm]", "moment [kN m]"] + (["M / M_s"] if design else [])
    rows = []
    for model, by_height in results["peaks"].items():
        row = [model]
        if limits:
            found = limits.get(model)
            row.append("FAILED" if found is None else found["text"])
        for key in keys:
            peak = by_height.get(key)
            if peak is None:
                row += ["FAILED", "-"] + (["-"] if design else [])
                continue
            row += [f"{1e3 * peak['peak_midspan_deflection_m']:.2f}", f"{peak['peak_midspan_moment_Nm'] / 1e3:.1f}"]
            if design:
                row.append(f"{peak['peak_midspan_moment_Nm'] / design:.3f}")
        rows.append(row)
    return {"title": "Peak mid-span deflection and moment (static + dynamic, the girder's self-weight excluded)"
                     + ("; each model's limit height" if limits else ""), "columns": columns, "rows": rows}


def _peak_lines(results, heights) -> list[str]:
    lines = []
    for model, by_height in results["peaks"].items():
        cells = [f"h = {key} m: {1e3 * peak['peak_midspan_deflection_m']:.2f} mm, "
                 f"{peak['peak_midspan_moment_Nm'] / 1e3:.1f} kN m" for key, peak in by_height.items()]
        lines.append(f"  {model:<22} " + (";  ".join(cells) or "no result (FAILED: see the flags)"))
    return lines


def _error_lines(results, heights) -> list[str]:
    lines = []
    readings = dict.fromkeys(r["reading"] for r in results["errors"])
    for reading in readings:
        cells = []
        for h in heights:
            rows = [r for r in results["errors"] if r["reading"] == reading and r["height_m"] == h
                    and r["quantity"] == "peak_midspan_deflection_m"]
            if rows:
                cells.append(f"h = {height_key(h)} m: " + ", ".join(f"{r['method_error']:+.1%} ({r['engine']})" for r in rows))
        lines.append(f"  {reading:<12} " + ";  ".join(cells))
    return lines


def _claim_lines(claims) -> list[str]:
    """One line per claimed height: the claim, its source, each engine's measured excess and verdict."""
    lines = []
    for height in dict.fromkeys(c["height_m"] for c in claims):
        at = [c for c in claims if c["height_m"] == height]
        measured = ", ".join(f"{c['engine']} {c['measured_engine_excess']:.1%} ({c['verdict'].upper()})" for c in at)
        lines.append(f"  The source's claim at h = {height_key(height)} m, the FEM peak larger than the method's by "
                     f"{at[0]['claimed_engine_excess']:.2%} [{at[0]['source']}]: measured {measured}")
    return lines


def _limit_lines(limit: dict, engines) -> list[str]:
    if limit["design_moment_Nm"] is None:
        return [limit["missing"]]
    lines = [f"Limit bump heights (Eq. 18) for M_s = {limit['design_moment_Nm'] / 1e3:.1f} kN m "
             f"({limit['design_moment_source']}):"]
    for model, found in limit["limits"].items():
        if found is None:
            lines.append(f"  {model:<22} FAILED (see the flags)")
            continue
        extra = (f"; 1 % of M_s moves it by {100 * found['height_per_percent_m']:.2f} cm"
                 if found["status"] == "reached" and found["height_per_percent_m"] else "")
        lines.append(f"  {model:<22} {found['text']}{extra}")
        if found["non_monotonic"]:
            lines.append(f"  {'':<22} NON-MONOTONIC MOMENT: {found['intervals_text']}")
    bound = limit["search_bound"]
    lines.append(f"  Searched up to h = {bound['height_m']:.3g} m ({bound['reason']}).")
    for reading, ratios in limit["reduction_factor"].items():
        lines.append(f"  Reduction the engines imply, h_lim(engine) / h_lim({reading}): "
                     + ", ".join(f"{ratio:.3g} x ({engine})" for engine, ratio in ratios.items()))
    if limit["source_reduction"]:
        rows = limit["source_reduction"]
        judged = ", ".join(f"{r['engine']} {r['ratio']:.3g} x ({'conservative' if r['conservative'] else 'NOT conservative'})"
                           for r in rows)
        lines.append(f"  The source's reduction factor {rows[0]['source_factor']:.3g} x [{rows[0]['source']}] against "
                     f"the engines' h_lim / h_lim(method): {judged}")
    lines.append(_recommendation_line(limit["recommended"], engines))
    return lines


def _recommendation_line(recommended, engines) -> str:
    if recommended is None:
        return ("Recommended maximum bump height: none; no engine reached the design moment "
                f"(engines: {', '.join(engines) or 'none run'}).")
    return (f"Recommended maximum bump height: {100 * recommended['height_m']:.1f} cm, the lowest engine limit, "
            "the first height that reaches M_s, " + conditioning(recommended))


def conditioning(recommended) -> str:
    """What the recommended height rests on: the engines' spread, its sensitivity to M_s, the runs below it,
    a non-monotonic M(h) and the tire flags there."""
    percent = recommended["height_per_percent_m"]
    line = (f"by {recommended['engine']}; {recommended['engines']} engine(s) within "
            f"{100 * recommended['engines_spread_m']:.1f} cm of each other"
            + (f"; 1 % of M_s moves it by {100 * percent:.2f} cm" if percent else "")
            + f"; below it the engine's largest M/M_s is {recommended['largest_ratio_below']:.4f} in "
            f"{recommended['evaluations_below']} runs.")
    if recommended["non_monotonic"]:
        line += (f" NON-MONOTONIC MOMENT: {recommended['intervals_text']}; the heights between those intervals stay "
                 "below M_s in the models only, the recommendation is the first crossing.")
    if recommended["tire_flags"]:
        line += (" There the linear tire is outside its range (" + "; ".join(recommended["tire_flags"])
                 + "): the limit is beyond what the models can vouch for; test below the heights at which the "
                 "tire flags are clear.")
    return line
