"""Population sweeps: the spec, a real LocalCluster against the cases run here, the cache, failures."""

import dataclasses
import json
import textwrap
import time

import pytest

from compare.sweep.command import main as sweep_main
from compare.sweep.command import run_sweep
from compare.sweep.cases import Cache, run_case
from compare.sweep.spec import case_specs, load_spec, sample
from compare.sweep.summary import error_rows, summary
from models.errors import ParameterError

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

READINGS = '["analytic[paper]", "analytic[mechanics]"]'


def write_spec(folder, sweep="", sampling="", vary="", name="spec.toml"):
    path = folder / name
    path.write_text(textwrap.dedent(f"""\
        [sweep]
        parameters = "tan2017_section41"
        models = {READINGS}
        reference = ["analytic[mechanics]"]
        heights_m = "limit"
        design_moment_over_static = 2.0
        {sweep}
        [sampling]
        {sampling}
        [vary]
        {vary}
        """))
    return path


LHS = 'plan = "latin_hypercube"\ncases = 6\nseed = 4'
SPAN_AND_BODY = ('"bridge.span_m" = { uniform = [15.0, 30.0] }\n'
                 'vehicle.body_mass_kg = { log_uniform = [8000.0, 40000.0] }\n'
                 '"test.rear_axle_position_m" = { fraction_of = "bridge.span_m", value = 0.5 }')


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as connected:
        yield connected


def test_samples_lie_in_their_ranges_and_follow_the_seed(tmp_path):
    spec = load_spec(write_spec(tmp_path, sampling=LHS, vary=SPAN_AND_BODY))
    cases = sample(spec)
    assert len(cases) == 6 and cases == sample(spec)
    spans = sorted(case["bridge.span_m"] for case in cases)
    assert all(15.0 <= s <= 30.0 for s in spans)
    # a Latin hypercube: one sample in each sixth of the range
    assert [int((s - 15.0) / 2.5) for s in spans] == list(range(6))
    assert all(8000.0 <= case["vehicle.body_mass_kg"] <= 40000.0 for case in cases)
    assert all(case["test.rear_axle_position_m"] == 0.5 * case["bridge.span_m"] for case in cases)
    other = load_spec(write_spec(tmp_path, sampling=LHS.replace("seed = 4", "seed = 5"), vary=SPAN_AND_BODY))
    assert sample(other) != cases


def test_grid_crosses_every_value(tmp_path):
    vary = '"bridge.span_m" = { uniform = [15.0, 25.0] }\n"vehicle.body_mass_kg" = { choice = [1e4, 2e4] }'
    spec = load_spec(write_spec(tmp_path, sampling='plan = "grid"\npoints = 3', vary=vary))
    cases = sample(spec)
    assert sorted((c["bridge.span_m"], c["vehicle.body_mass_kg"]) for c in cases) == \
        sorted((s, m) for s in (15.0, 20.0, 25.0) for m in (1e4, 2e4))
    assert len(case_specs(spec)) == 2 * len(cases)  # two readings on every case


@pytest.mark.parametrize("sweep, vary, message", [
    ("", '"bridge.span_x" = { uniform = [1.0, 2.0] }', "vary.bridge.span_x"),
    ("", '"bridge.span_m" = { uniform = [30.0, 20.0] }', r"low < high"),
    ("", '"bridge.damping_ratio" = { log_uniform = [0.0, 0.1] }', r"low > 0"),
    ("", '"bridge.span_m" = { normal = [20.0, 1.0] }', "expected one of uniform"),
    ('engines = ["ansys"]', "", "ansys"),
    ('quick = "yes"', "", "sweep.quick"),
])
def test_a_bad_spec_names_its_key_and_value(tmp_path, sweep, vary, message):
    with pytest.raises(ParameterError, match=message):
        load_spec(write_spec(tmp_path, sweep=sweep, vary=vary))


def test_a_limit_sweep_without_a_design_moment_is_refused(tmp_path):
    path = write_spec(tmp_path, vary=SPAN_AND_BODY)
    path.write_text(path.read_text().replace("design_moment_over_static = 2.0", ""))
    with pytest.raises(ParameterError, match="needs a design moment"):
        load_spec(path)


def test_the_cluster_gives_the_numbers_of_the_cases_run_here(tmp_path, client):
    spec = load_spec(write_spec(tmp_path, sampling=LHS, vary=SPAN_AND_BODY))
    result = run_sweep(spec, tmp_path / "cache", client=client, progress=None)
    assert result["computed"] == 12 and result["cached"] == 0
    here = [run_case(case) for case in case_specs(spec)]
    for remote, local in zip(result["records"], here):
        assert remote["status"] == local["status"] == "ok"
        assert (remote["case"], remote["model"]) == (local["case"], local["model"])
        assert remote["limit_height_m"] == local["limit_height_m"]  # the same code on the same input: bit-equal
        assert remote["design_moment_Nm"] == local["design_moment_Nm"]


def test_the_cache_computes_only_new_cases(tmp_path, client):
    vary = '"bridge.span_m" = { choice = [16.0, 20.0, 24.0] }\n' \
           '"test.rear_axle_position_m" = { fraction_of = "bridge.span_m", value = 0.5 }'
    spec = load_spec(write_spec(tmp_path, sampling='plan = "grid"', vary=vary))
    first = run_sweep(spec, tmp_path / "cache", client=client, progress=None)
    stamps = {path.name: path.stat().st_mtime_ns for path in (tmp_path / "cache").iterdir()}
    again = run_sweep(spec, tmp_path / "cache", client=client, progress=None)
    assert (first["computed"], again["computed"], again["cached"]) == (6, 0, 6)
    assert {path.name: path.stat().st_mtime_ns for path in (tmp_path / "cache").iterdir()} == stamps
    assert again["records"] == first["records"]
    changed = load_spec(write_spec(tmp_path, sampling='plan = "grid"', vary=vary.replace("24.0", "28.0")))
    third = run_sweep(changed, tmp_path / "cache", client=client, progress=None)
    assert (third["computed"], third["cached"]) == (2, 4)  # the 28 m span, for both readings


def test_a_signal_while_a_record_is_cached_keeps_it_whole(tmp_path, monkeypatch):
    """A SIGTERM between writing a record and renaming it into place (sent from inside the write) is raised after
    the rename: the record is in the cache, no '.part' file beside it."""
    from pathlib import Path

    from conftest import signal_after
    from models import interrupts

    spec = load_spec(write_spec(tmp_path, sampling='plan = "grid"', vary='"bridge.span_m" = { choice = [16.0] }'))
    case = case_specs(spec)[0]
    cache = Cache(tmp_path / "cache")
    monkeypatch.setattr(Path, "write_text", signal_after(Path.write_text))
    end = interrupts.install()
    try:
        with pytest.raises(KeyboardInterrupt):
            cache.put({"key": case.key(), "case": 0})
    finally:
        end()
    monkeypatch.undo()
    assert cache.get(case) == {"key": case.key(), "case": 0}
    assert [path.suffix for path in (tmp_path / "cache").iterdir()] == [".json"]


def test_a_failing_case_is_recorded_and_the_others_complete(tmp_path, client):
    vary = '"test.rear_axle_position_m" = { choice = [10.0, 17.0] }'  # 17 + 4.27 m: the front axle is off the span
    spec = load_spec(write_spec(tmp_path, sampling='plan = "grid"', vary=vary))
    records = run_sweep(spec, tmp_path / "cache", client=client, progress=None)["records"]
    failed = [r for r in records if r["status"] == "failed"]
    assert {r["test.rear_axle_position_m"] for r in failed} == {17.0} and len(failed) == 2
    assert all("ParameterError" in r["error"] and "rear_axle_position_m" in r["error"] for r in failed)
    assert all(r["limit_height_m"] > 0 for r in records if r["status"] == "ok")
    rows = error_rows(spec, records)
    assert [(row["case"], row["reading"]) for row in rows] == [(0, "analytic[paper]")]
    assert len(summary(spec, records, rows)["failures"]) == 2


def test_error_rows_judge_the_reduction_rule(tmp_path):
    spec = load_spec(write_spec(tmp_path, sampling=LHS, vary=SPAN_AND_BODY))
    records = []
    for case, (mine, verified) in enumerate([(0.30, 0.25), (0.20, 0.25), (0.26, 0.25)]):
        base = {"case": case, "status": "ok", "limit_status": "reached", "bridge.span_m": 20.0,
                "vehicle.body_mass_kg": 1e4, "test.rear_axle_position_m": 10.0, "mass_ratio": 0.1,
                "frequency_ratio": 0.5, "phi": 1.0, "static_deflection_m": 0.01}
        records += [base | {"model": "analytic[paper]", "limit_height_m": mine},
                    base | {"model": "analytic[mechanics]", "limit_height_m": verified,
                            "height_over_static_deflection": verified / 0.01}]
    rows = error_rows(spec, records)
    assert [row["limit_height_error"] for row in rows] == pytest.approx([0.2, -0.2, 0.04])
    # 0.9 x method limit > verified limit: 0.27 > 0.25 unconservative; 0.18, 0.234 not
    assert [row["rule_unconservative"] for row in rows] == [True, False, False]
    assert [row["within_10_percent"] for row in rows] == [False, False, True]
    result = summary(spec, records, rows)["readings"]["analytic[paper]"]
    assert result["rule_unconservative_fraction"] == pytest.approx(1 / 3)
    assert result["within_10_percent_fraction"] == pytest.approx(1 / 3)


def test_the_command_writes_the_table_and_the_report(tmp_path, monkeypatch, checked_layout, capsys, client):
    """The table, the JSON and the PDF (every page through the layout check); stdout the verdict's headline, the
    lines under it and the flags, as the JSON holds them. On a running cluster (--scheduler): the command's cases
    on its workers, and the cluster left running for its other users."""
    vary = '"bridge.span_m" = { choice = [16.0, 20.0] }\n' \
           '"test.rear_axle_position_m" = { fraction_of = "bridge.span_m", value = 0.5 }'
    spec = write_spec(tmp_path, sampling='plan = "grid"', vary=vary)
    address = client.scheduler.address
    assert sweep_main(["--spec", str(spec), "--scheduler", address, "--out", str(tmp_path / "out")]) == 0
    assert client.submit(sum, [1, 2]).result(timeout=30) == 3  # the scheduler and its workers still serve
    verdict = json.loads((tmp_path / "out" / "bump_audit_sweep" / "sweep.json").read_text())["verdict"]
    printed = capsys.readouterr().out.rstrip("\n").split("\n")
    assert printed == [verdict["headline"], *verdict["answer"], *verdict["flags"]]
    assert verdict["headline"].startswith("Over 2 cases")
    folder = tmp_path / "out" / "bump_audit_sweep"
    header = (folder / "sweep_cases.csv").read_text().splitlines()[0].split(",")
    assert {"bridge.span_m", "limit_height_m", "design_moment_Nm", "status"} <= set(header)
    data = json.loads((folder / "sweep.json").read_text())
    assert data["cases"] == 2 and data["computed"] == 4
    assert (folder / "sweep.pdf").read_bytes().startswith(b"%PDF")


@pytest.mark.parametrize("budget, holds", [(1.3, True), (3.0, False)])
def test_each_limit_says_whether_the_linear_tire_holds_there(tmp_path, budget, holds):
    """A design moment 1.3 x the static vehicle moment is reached by a low drop, within the linear tire (the
    rear tire's peak force stays below 3 x its static load); 3 x needs a drop (about 25 cm) that takes the tire
    past it."""
    spec = load_spec(write_spec(tmp_path, sampling='plan = "grid"'))
    spec = dataclasses.replace(spec, models=("analytic[mechanics]",), design_moment_over_static=budget)
    record = run_case(case_specs(spec)[0])
    assert record["limit_status"] == "reached" and record["linear_tire_holds_at_limit"] is holds
    assert (record["tire_range_flags_at_limit"] == "") is holds


def test_a_changed_parent_of_the_base_file_recomputes_and_a_damaged_record_is_recomputed(tmp_path, client, capsys):
    """The key hashes the resolved parameters: editing the file the spec's base is based on changes every key;
    a truncated record and a record under another case's name are recomputed with a warning naming the file."""
    parent = tmp_path / "parent.toml"
    parent.write_text('[case]\nbased_on = "tan2017_section41"\n')
    base = tmp_path / "base.toml"
    base.write_text('[case]\nbased_on = "parent.toml"\n')
    spec_path = write_spec(tmp_path, sampling='plan = "grid"', vary='"bridge.span_m" = { choice = [16.0, 20.0] }')
    spec_path.write_text(spec_path.read_text().replace('parameters = "tan2017_section41"', f'parameters = "{base}"'))
    spec = load_spec(spec_path)
    first = run_sweep(spec, tmp_path / "cache", client=client, progress=None)
    parent.write_text('[case]\nbased_on = "tan2017_section41"\n[bridge]\ndamping_ratio = { value = 0.05, source = "t" }\n')
    again = run_sweep(load_spec(spec_path), tmp_path / "cache", client=client, progress=None)
    assert (first["computed"], again["computed"], again["cached"]) == (4, 4, 0)
    records = [Cache(tmp_path / "cache").path(case) for case in case_specs(load_spec(spec_path))]
    records[0].write_text(records[0].read_text()[:20])                # truncated
    records[1].write_text(records[2].read_text())                     # another case's record under this name
    third = run_sweep(load_spec(spec_path), tmp_path / "cache", client=client, progress=None)
    timeless = lambda records: [{k: v for k, v in r.items() if k != "run_time_s"} for r in records]
    assert third["computed"] == 2 and timeless(third["records"]) == timeless(again["records"])
    warnings = capsys.readouterr().err
    assert str(records[0]) in warnings and str(records[1]) in warnings and "recomputing" in warnings


def test_a_cluster_without_workers_ends_the_sweep_with_an_error_and_keeps_the_cache(tmp_path):
    """No worker for the stated time (here 0.3 s): a SweepError naming it, not a silent wait for ever."""
    from distributed import Client, LocalCluster

    from compare.sweep.command import SweepError

    spec = load_spec(write_spec(tmp_path, sampling='plan = "grid"', vary='"bridge.span_m" = { choice = [16.0, 20.0] }'))
    with LocalCluster(n_workers=0, processes=False, dashboard_address=":0") as cluster, Client(cluster) as empty:
        start = time.perf_counter()
        with pytest.raises(SweepError, match="no worker for 0.3 s"):
            run_sweep(spec, tmp_path / "cache", client=empty, progress=None, workers_lost_s=0.3)
        assert time.perf_counter() - start < 15
