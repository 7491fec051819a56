"""compare/: the one comparison path, the CI guard on the method-vs-engine error, the report end to end."""

import dataclasses
import json
import re

import numpy as np
import pytest
from conftest import layout_checked, run_in_process

from compare import run as run_module
from compare.validation import study as study_module
from compare.validation.baseline import BASELINE_PATH, live_errors
from compare.validation.errors import CLAIM_TOLERANCE, claim_verdict, compare_peaks
from compare.keys import height_key
from compare.validation.pages import VALIDATION_PAGES
from models import builtin_parameter_file, load_parameters
from models.contact import contact_events
from models.response import Response
from models.errors import EngineError

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

BASELINE_TOLERANCE = 1e-3  # 0.1 percentage point: any real model change moves the error by more
PARAMS = load_parameters(builtin_parameter_file("tan2017_section41"))


def response(height, deflection, moment):
    """A two-sample Response with the given peaks (tires at rest)."""
    t = np.array([0.0, 1.0])
    forces = dict(zip(("front", "rear"), (np.full(2, w) for w in PARAMS.static_axle_loads_N())))
    compressions = dict(zip(("front", "rear"), (np.full(2, c) for c in PARAMS.static_tire_compressions_m())))
    return Response("m", height, t, np.array([0.0, deflection]), np.array([0.0, moment]), forces["front"],
                    forces["rear"], compressions["front"], compressions["rear"],
                    contact_events(PARAMS, t, forces, compressions), deflection, moment)


def test_errors_have_stated_bases():
    deflection, moment = compare_peaks(response(0.2, 0.9, 90.0), response(0.2, 1.0, 120.0))
    assert deflection.method_error == pytest.approx(-0.1)        # (0.9 - 1.0) / 1.0
    assert deflection.engine_excess == pytest.approx(1 / 9)      # (1.0 - 0.9) / 0.9
    assert moment.method_error == pytest.approx(-0.25)
    with pytest.raises(ValueError, match="heights differ"):
        compare_peaks(response(0.2, 1, 1), response(0.25, 1, 1))


def test_claim_verdict_follows_the_numbers():
    assert claim_verdict(0.0902 + 0.9 * CLAIM_TOLERANCE, 0.0902) == "reproduced"
    assert claim_verdict(0.0902 + 1.1 * CLAIM_TOLERANCE, 0.0902) == "not reproduced"
    assert claim_verdict(0.39, 0.0902) == "not reproduced"


def test_close_heights_have_their_own_keys():
    assert height_key(0.2) != height_key(0.2004) and height_key(0.2) == "0.2"


@pytest.fixture(scope="module")
def live():
    return live_errors()


def test_method_error_matches_the_recorded_baseline(live):
    """Live errors (the report's own function) against tests/baselines/section41_errors.json.

    A change that moves them fails here until `python -m compare.validation.baseline --write` records it.
    """
    recorded = json.loads(BASELINE_PATH.read_text())["method_error"]
    assert set(live) == set(recorded)
    for engine, by_height in recorded.items():
        assert set(by_height) == set(live[engine])
        for height, error in by_height.items():
            assert live[engine][height] == pytest.approx(error, abs=BASELINE_TOLERANCE), (engine, height)


def test_engines_agree_in_the_report_case(live):
    """The two engines' errors differ by under 0.5 % of the engine peak (the MuJoCo issue's bound)."""
    for height in live["exudyn"]:
        method_over_exudyn = 1 + live["exudyn"][height]
        method_over_mujoco = 1 + live["mujoco"][height]
        assert method_over_exudyn / method_over_mujoco == pytest.approx(1.0, abs=5e-3)


def pdf_page_count(path) -> int:
    return len(re.findall(rb"/Type\s*/Page[^s]", path.read_bytes()))


def pdf_text_pages(path) -> list[str]:
    import pypdf

    return [" ".join((page.extract_text() or "").split()) for page in pypdf.PdfReader(path).pages]


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    from compare.run import main

    with layout_checked():
        return out / "bump_audit", run_in_process(main, "--quick", "--out", str(out))


def test_the_verdict_is_printed_and_is_the_jsons(quick_report):
    """The answer in the terminal: stdout is the JSON's verdict (its headline, the lines under it, the flags:
    page 1's words), nothing else."""
    folder, done = quick_report
    verdict = json.loads((folder / "bump_audit.json").read_text())["verdict"]
    printed = done.stdout.rstrip("\n").split("\n")
    assert printed == [verdict["headline"], *verdict["answer"], *verdict["flags"]]
    assert printed[0].startswith("No design moment given") and any("method against the engines" in line for line in printed)


def test_quick_report_end_to_end(quick_report):
    folder, done = quick_report
    assert done.returncode == 0, done.stderr
    assert "mujoco: drop at h = 0.25 m" in done.stderr  # progress on stderr
    pdf = folder / "bump_audit.pdf"
    assert pdf.read_bytes().startswith(b"%PDF")
    assert pdf_page_count(pdf) == len(VALIDATION_PAGES)
    assert not list(folder.parent.glob(".*"))  # no staging or stale folders beside the set
    data = json.loads((folder / "bump_audit.json").read_text())
    assert data["meta"]["quick"] is True and data["failures"] == []
    for key in ("peaks", "errors", "claims", "limit", "modal_convergence", "energy_audit", "correction_ladder",
                "damping", "damping_law", "contact", "flags", "audit", "parameters", "verdict"):
        assert data[key], key
    assert "MuJoCo mass scaling" in [row["what"] for row in data["assumptions"]]  # the engine's numerical choice
    manifest = json.loads((folder / "manifest.json").read_text())["files"]
    assert set(manifest) == {p.name for p in folder.iterdir()} - {"manifest.json"}


def test_json_tables_agree_with_the_csv_histories(quick_report):
    """The error table's engine peaks are the maxima of the engine histories written beside it."""
    folder, _ = quick_report
    data = json.loads((folder / "bump_audit.json").read_text())
    for row in data["errors"]:
        if row["quantity"] != "peak_midspan_deflection_m" or row["reading"] != "paper":
            continue
        csv = folder / f"bump_audit_h{height_key(row['height_m'])}_{row['engine']}.csv"
        columns = np.genfromtxt(csv, delimiter=",", names=True)
        assert row["engine_value"] == pytest.approx(columns["midspan_deflection_m"].max(), rel=1e-12)
        landing = data["contact"][row["engine"]][height_key(row["height_m"])]["first_landing_s"]
        assert columns["time_from_first_rear_landing_s"] == pytest.approx(columns["model_time_s"] - landing)
        verdicts = [c for c in data["claims"] if c["engine"] == row["engine"] and c["height_m"] == row["height_m"]]
        expected = claim_verdict(row["engine_excess"], verdicts[0]["claimed_engine_excess"])
        assert [c["verdict"] for c in verdicts] == [expected]


def test_correction_ladder_ends_on_the_corrected_method(quick_report):
    """The report's corrections one at a time start at `consistent` and end on `mechanics` itself."""
    folder, _ = quick_report
    data = json.loads((folder / "bump_audit.json").read_text())
    ladder = data["correction_ladder"]
    method = {(r["reading"], r["height_m"]): r["method"] for r in data["errors"]
              if r["quantity"] == "peak_midspan_deflection_m"}
    for height in data["meta"]["heights_m"]:
        steps = [row for row in ladder if row["height_m"] == height]
        assert steps[0]["reading"] == "consistent"
        assert steps[0]["peak_deflection_m"] == pytest.approx(method["consistent", height], rel=1e-12)
        assert steps[-1]["peak_deflection_m"] == pytest.approx(method["mechanics", height], rel=1e-9)


def test_no_design_moment_means_no_limit_height(quick_report):
    """The paper gives none for Sec. 4.1: the report says limit heights need one and invents none."""
    folder, _ = quick_report
    data = json.loads((folder / "bump_audit.json").read_text())
    assert data["limit"]["design_moment_Nm"] is None and "limits" not in data["limit"]
    assert any("Limit heights need a design moment" in line for line in data["verdict"]["lines"])
    assert data["limit"]["moment_curves"]["exudyn"]


def test_failing_engine_is_reported_and_the_rest_comes_out(tmp_path, monkeypatch):
    """MuJoCo fails at every run; Exudyn's results still come out, its limit search among them: with a design
    moment no engine reaches below --max-height, 'not reached up to h' is a result too (said on page 1, no
    recommendation). A reached limit beside a failed engine: tests/test_report_io.py (one engine given)."""
    real = study_module.model_runner

    def broken(params, height_m, settings):
        raise EngineError("mujoco", 0.123, "forced failure for the test")

    def failing(name, quick=False, **overrides):
        runner = real(name, quick, **overrides)
        if name == "mujoco":  # the registry's runner, its entry's drop failing
            return dataclasses.replace(runner, entry=dataclasses.replace(runner.entry, simulate=broken))
        return runner

    monkeypatch.setattr(study_module, "model_runner", failing)
    code = run_module.main(["--quick", "--heights", "0.1", "--design-moment", "1e12", "--max-height", "0.3",
                            "--out", str(tmp_path)])
    assert code == 1
    data = json.loads((tmp_path / "bump_audit" / "bump_audit.json").read_text())
    assert any(f["engine"] == "mujoco" and "t = 0.123 s" in f["error"] for f in data["failures"])
    assert any(row["engine"] == "exudyn" for row in data["errors"])
    assert any(flag["kind"] == "engine failed" and flag["model"] == "mujoco" for flag in data["flags"])
    limits = data["limit"]["limits"]
    assert limits["mujoco"] is None
    assert limits["exudyn"]["status"] == "not reached" and limits["exudyn"]["searched_up_to_m"] == pytest.approx(0.3)
    assert data["limit"]["recommended"] is None
    pages = pdf_text_pages(tmp_path / "bump_audit" / "bump_audit.pdf")
    assert len(pages) == len(VALIDATION_PAGES)
    assert "No engine reaches M_s = 1000000000.0 kN m up to h = 0.3 m" in pages[0]
    assert "exudyn not reached up to h = 0.3 m" in pages[0]


def test_bad_options_exit_with_a_message():
    from compare.run import main

    done = run_in_process(main, "--engines", "ansys")
    assert done.returncode == 2 and "unknown engine 'ansys'" in done.stderr
    done = run_in_process(main, "--set", "bridge.span_m=-1")
    assert done.returncode == 2 and "bridge.span_m" in done.stderr


def test_the_convergence_page_shows_exudyns_moment_against_its_integrator(quick_report):
    """Exudyn without numerical dissipation, then at a quarter of its step and at its accurate setting, beside
    the corrected method: the deflection is insensitive (within 0.5 %), the moment is shown as it moves."""
    from multibody.exudyn.model import ACCURATE_SPECTRAL_RADIUS, ACCURATE_STEP_DIVISOR

    folder, _ = quick_report
    data = json.loads((folder / "bump_audit.json").read_text())
    rows = data["integrator_convergence"]
    assert [row["variant"] for row in rows][:3] == ["default", "spectral radius 1", "step / 4, spectral radius 1"]
    accurate = [row for row in rows if row.get("is_accurate_setting")]
    assert len(accurate) == 1 and accurate[0]["spectral_radius"] == ACCURATE_SPECTRAL_RADIUS
    assert accurate[0]["step_used_s"] <= rows[0]["step_used_s"] / ACCURATE_STEP_DIVISOR * (1 + 1e-9)
    assert rows[-1]["variant"] == "the corrected method"
    assert all(abs(row["deflection_change"]) < 5e-3 and abs(row["moment_change"]) < 5e-2 for row in rows)
    key = height_key(rows[0]["height_m"])
    peaks = {model: data["peaks"][model][key]["peak_midspan_moment_Nm"] for model in ("exudyn", "analytic[mechanics]")}
    assert rows[0]["moment_against_method"] == pytest.approx(peaks["exudyn"] / peaks["analytic[mechanics]"] - 1, abs=1e-12)


def test_the_flag_count_on_page_one_is_the_count_of_what_it_lists():
    """A run flagged twice for one kind (two lift-offs of one drop) is one entry; the header counts entries."""
    from compare.flags import flag_lines

    flags = [{"kind": "wheel lift-off", "model": "exudyn", "height_m": 0.2}] * 2 + [
        {"kind": "wheel lift-off", "model": "mujoco", "height_m": 0.2},
        {"kind": "unconverged", "model": "analytic[paper]", "height_m": 0.25}]
    lines = flag_lines(flags)
    assert lines[0].startswith("Flags (3 runs flagged in 2 kinds")
    assert lines[1:] == ["  WHEEL LIFT-OFF (2): exudyn h = 0.2 m, mujoco h = 0.2 m", "  UNCONVERGED (1): analytic[paper] h = 0.25 m"]


def test_an_unconverged_integrator_is_flagged_against_the_accurate_setting():
    """INTEGRATOR UNCONVERGED when the default peak moment is more than 0.5 % from the accurate setting's; the
    flag gives the default's deviation from the accurate one (default / accurate - 1)."""
    from compare.flags import INTEGRATOR_CONVERGED, integrator_flags

    def row(change, accurate=True):
        return {"engine": "exudyn", "height_m": 0.12, "variant": "accurate", "is_accurate_setting": accurate,
                "moment_change": change}

    assert integrator_flags([row(0.9 * INTEGRATOR_CONVERGED), row(0.02, accurate=False)]) == []
    flags = integrator_flags([row(0.0142)])
    assert [f["kind"] for f in flags] == ["integrator unconverged"]
    assert f"{-0.0142 / 1.0142:+.2%}" in flags[0]["text"]


def test_the_limit_chart_inverts_each_readings_moment(quick_report, section41):
    """The limit height against M_s (drawn when no design moment is given) is each reading's first crossing:
    at three M_s values read off it, the reading's own limit search gives the same height within 2 mm (the
    chart interpolates a scan of M(h) every 1 cm up to 0.5 m, where the three are read)."""
    from compare.registry import model_runner

    folder, _ = quick_report
    chart = json.loads((folder / "bump_audit.json").read_text())["limit"]["limit_chart"]
    for model, heights in chart["limit_heights_m"].items():
        reached = [i for i, h in enumerate(heights) if h is not None and 0 < h <= chart["scan_fine_to_m"]]
        assert len(reached) >= 3, model
        for index in (reached[0], reached[len(reached) // 2], reached[-1]):
            found = model_runner(model).limit_height(section41, chart["design_moments_Nm"][index])
            assert found.height_m == pytest.approx(heights[index], abs=2e-3), (model, index)


def test_the_sources_claim_is_judged_under_each_reading_of_its_fem_description(quick_report):
    """Every named reading of the source's FEM description at each claimed height; the engines as they are give
    the errors table's own excess (the same runs); a reading of its own changes the engine's peak; verdicts are
    within CLAIM_TOLERANCE of the claim or not, nothing tuned."""
    from compare.validation.errors import CLAIM_TOLERANCE

    folder, _ = quick_report
    data = json.loads((folder / "bump_audit.json").read_text())
    rows = data["claim_readings"]
    assert {r["reading"] for r in rows} == {"engines_as_they_are", "stiffness_damping", "front_two_sided",
                                            "rear_stiff_contact", "area_low", "area_high"}
    for row in rows:
        assert row["total_verdict"] == ("reproduced" if abs(row["total_excess"] - row["claimed"]) <= CLAIM_TOLERANCE
                                        else "not reproduced")
        if row["reading"] == "engines_as_they_are":
            table = next(e for e in data["errors"] if e["reading"] == "paper" and e["engine"] == row["engine"]
                         and e["height_m"] == row["height_m"] and e["quantity"] == "peak_midspan_deflection_m")
            assert row["total_excess"] == pytest.approx(table["engine_excess"], rel=1e-9)
    base = {r["height_m"]: r["total_excess"] for r in rows if r["reading"] == "engines_as_they_are"}
    for name in ("front_two_sided", "area_low", "area_high"):
        assert all(abs(r["total_excess"] - base[r["height_m"]]) > 0.01 for r in rows if r["reading"] == name), name


def test_captions_name_only_what_the_page_draws(quick_report):
    """No design moment in the quick report: the envelope page says so and names no design envelope, no
    triangles of a critical section and no star of M_s; page 1 and the span lines do not claim a mid-span
    design moment is given."""
    folder, _ = quick_report
    data = json.loads((folder / "bump_audit.json").read_text())
    pages = dict(zip([title for title, _ in VALIDATION_PAGES], pdf_text_pages(folder / "bump_audit.pdf")))
    envelope = next(text for title, text in pages.items() if title.startswith("Moment envelopes"))
    assert data["limit"]["design_moment_Nm"] is None and data["span"]["design_moment_Nm"] is None
    assert "No design moment is given" in envelope
    for phrase in ("Triangles", "design envelope (", "Star:", "only a mid-span design moment is given"):
        assert phrase not in envelope, phrase
        assert phrase not in pages["Verdict"], phrase
