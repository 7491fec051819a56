"""The report is about the user's bridge; its inputs are checked first; its outputs cannot lie."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pypdf
import pytest
from conftest import layout_checked, run_in_process

pytestmark = pytest.mark.xdist_group(__name__)  # its module fixture made once: one test worker runs it

USER = "models/data/cases/user_girder_25m.toml"
PAPER_MARKERS = (r"(?<![\d.])9\.02 ?%", r"(?<![\d.])9\.12 ?%", r"\b0\.0902\b", r"\b0\.0912\b", r"90 %", r"Sec\. 4\.1", r"Section 4\.1", r"\bTan\b", r"Figs?\. \d", r"kept as printed",
                 r"A = 1 m\^2", r"2500 kg/m", r"4\.08 Hz", r"Mulcahy", r"Vibroengineering", r"0\.2 against")
RUN = [sys.executable, "-m", "compare.run"]
UMASK = 0o027


def run(*args):
    """compare.run as its own process."""
    return subprocess.run([*RUN, *args], capture_output=True, text=True, timeout=600)


def pdf_pages(path) -> list[str]:
    return [" ".join((page.extract_text() or "").split()) for page in pypdf.PdfReader(path).pages]


def squeeze(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def user_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("user")
    from compare.run import main

    with layout_checked():
        # one engine at one height: the report's words, not the engines, on trial (two heights: test_compare.py)
        done = run_in_process(main, "--quick", "--params", USER, "--model", "exudyn", "--heights", "0.1",
                              "--design-moment", "0.95e6", "--out", str(out), umask=UMASK)
    return out / "bump_audit", done


def test_a_report_on_the_users_bridge_holds_nothing_of_the_paper(user_report):
    folder, done = user_report
    assert done.returncode == 0, done.stderr
    text = (folder / "bump_audit.json").read_text() + " ".join(pdf_pages(folder / "bump_audit.pdf"))
    for marker in PAPER_MARKERS:
        assert not re.search(marker, text), marker
    data = json.loads((folder / "bump_audit.json").read_text())
    assert data["claims"] == [] and data["reference"]["reduction_factor"] is None
    assert data["meta"]["input_files"][0]["path"].endswith("user_girder_25m.toml")


def test_page_one_is_the_verdict_of_the_json(user_report):
    """Page 1 is typeset from the JSON's verdict: its headline, the lines under it and the flags as written, and
    the summary table's cells (each model's peaks and limit height) are the JSON's numbers."""
    folder, _ = user_report
    data = json.loads((folder / "bump_audit.json").read_text())
    verdict = data["verdict"]
    page = squeeze(pdf_pages(folder / "bump_audit.pdf")[0])
    for line in [verdict["headline"], *verdict["answer"], *verdict["flags"]]:
        assert all(word in page for word in squeeze(line).split()), line  # wrapped across lines on the page
    for model, by_height in data["peaks"].items():
        row = next(r for r in verdict["table"]["rows"] if r[0] == model)
        assert f"{1e3 * next(iter(by_height.values()))['peak_midspan_deflection_m']:.2f}" in row
        assert squeeze(" ".join(row)) in page, model
    for model, found in data["limit"]["limits"].items():
        assert found["text"] in next(r for r in verdict["table"]["rows"] if r[0] == model)
    recommended = data["limit"]["recommended"]
    assert f"Recommended maximum bump height: {100 * recommended['height_m']:.1f} cm" in page


def test_file_modes_follow_the_umask(user_report):
    folder, _ = user_report
    assert folder.stat().st_mode & 0o777 == 0o777 & ~UMASK
    for path in folder.iterdir():
        assert path.stat().st_mode & 0o777 == 0o666 & ~UMASK, path


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def based(tmp_path, extra):
    return write(tmp_path, "case.toml", f'[case]\nbased_on = "tan2017_section41"\n{extra}')


INPUT_ERRORS = {
    "out is a file": (lambda t: ["--out", write(t, "taken", "x")], "is a file; expected a folder"),
    "out under a file": (lambda t: ["--out", write(t, "taken", "x") + "/sub"], "is a file; expected a folder path"),
    "out not writable": (lambda t: ["--out", "/proc/bump_audit"], "not writable"),
    "params a directory": (lambda t: ["--params", str(t)], "is a directory"),
    "params not UTF-8": (lambda t: ["--params", _binary(t)], "not UTF-8"),
    "params unreadable": (lambda t: ["--params", "/proc/self/mem"], "cannot read"),
    "based_on not text": (lambda t: ["--params", write(t, "c.toml", "[case]\nbased_on = 5\n")], "case.based_on = 5"),
    "based_on a directory": (lambda t: ["--params", write(t, "c.toml", '[case]\nbased_on = "."\n')], "is a directory"),
    "case not a table": (lambda t: ["--params", write(t, "c.toml", 'case = "text"\n')], "case = 'text'"),
    "heights with slab-bridge": (lambda t: ["--study", "slab-bridge", "--heights", "0.2"], "--heights does not apply"),
    "slabs with validation": (lambda t: ["--slabs", "models/data/papers/tan2017_section5_slabs.toml"], "--slabs does not apply"),
    "no engines": (lambda t: ["--engines", ""], "expected engine names"),
    "engine twice": (lambda t: ["--engines", "exudyn,exudyn"], "given twice"),
    "height twice": (lambda t: ["--heights", "0.2,0.2"], "given twice"),
    "height at the axle spacing": (lambda t: ["--heights", "4.27"], "vehicle.axle_spacing_m"),
    "bad reading": (lambda t: ["--reading", "paper,eq16_impact=bouncy"], "eq16_impact = 'bouncy'"),
    "bad model reading": (lambda t: ["--model", "analytic[paper,eq16_impact=bouncy]"], "eq16_impact = 'bouncy'"),
    "no such model": (lambda t: ["--model", "ansys"], "--model 'ansys': expected a model name"),
    "model twice": (lambda t: ["--model", "exudyn", "--model", "exudyn"], "names a model twice"),
    "model both ways": (lambda t: ["--model", "exudyn", "--engines", "mujoco"], "give the models one way"),
    "modal in a drop": (lambda t: ["--model", "modal"], "runs crossings only"),
    "reading in a test plan": (lambda t: ["--study", "test-plan", "--model", "analytic[paper]"], "chooses its own readings"),
    "negative design moment": (lambda t: ["--design-moment", "-1"], "--design-moment -1.0"),
    "slab width text": (lambda t: ["--study", "slab-bridge", "--slabs", _slabs(t, 'width_m = { value = 1.25', 'width_m = { value = "wide"')],
                        "slabs.width_m = 'wide' is not a number"),
    "slab parameters missing": (lambda t: ["--study", "slab-bridge", "--slabs", _slabs(t, 'parameters = "tan2017_section5.toml"', "")],
                                "case.parameters = None"),
}


def _binary(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes("[case]\nname = 'Br\u00fccke'\n".encode("latin-1"))
    return str(path)


def _slabs(tmp_path, old, new):
    text = Path("models/data/papers/tan2017_section5_slabs.toml").read_text()
    assert old in text
    text = text.replace(old, new).replace('parameters = "tan2017_section5.toml"',
                                          'parameters = "tan2017_section5"') if new else text.replace(old, new)
    return write(tmp_path, "slabs.toml", text)


def _refused(tmp_path, case, call) -> None:
    """The command given the case's arguments exits 2 naming the input, and writes nothing."""
    make_args, message = INPUT_ERRORS[case]
    args = make_args(tmp_path)
    out = ["--out", str(tmp_path / "out")] if "--out" not in args else []
    before = sorted(p.name for p in tmp_path.iterdir())
    code, stderr = call([*args, *out, "--quick"])
    assert code == 2, (case, code, stderr[-500:])
    assert message in stderr, (case, stderr[-500:])
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written, no output folder made


@pytest.mark.parametrize("case", INPUT_ERRORS, ids=list(INPUT_ERRORS))
def test_input_error_is_exit_2_with_a_named_message_and_nothing_written(tmp_path, case, capsys):
    """compare.run's main, in this process (the command's own process is the next test's)."""
    from compare.run import main

    def call(argv):
        with pytest.raises(SystemExit) as ended:
            main(argv)
        return ended.value.code, capsys.readouterr().err

    _refused(tmp_path, case, call)


@pytest.mark.parametrize("case", ["bad reading", "out not writable"])
def test_the_command_itself_refuses_with_exit_2(tmp_path, case):
    def call(argv):
        done = run(*argv)
        return done.returncode, done.stderr

    _refused(tmp_path, case, call)


def test_benchmark_refuses_zero_repeats():
    done = subprocess.run([sys.executable, "-m", "compare.benchmark", "--repeats", "0"], capture_output=True, text=True)
    assert done.returncode == 2 and "--repeats 0" in done.stderr


def test_a_shipped_set_can_be_a_base_by_name(tmp_path):
    from models import load_parameters

    params = load_parameters(based(tmp_path, "[bridge]\ndamping_ratio = 0.03\n"))
    assert params.bridge.damping_ratio == 0.03 and params.bridge.span_m == 20.0
    assert params.reference.peak_deflection_engine_excess == ()  # the base's claims are not inherited


def test_the_suites_own_text_is_ascii():
    """compare/report/frame.py sets an all-ASCII study in the PDF's standard fonts: it may, because a page draws only
    the study's data and the suite's own text, which is ASCII."""
    for source in Path("compare").rglob("*.py"):
        assert source.read_text(encoding="utf-8").isascii(), source


@pytest.mark.parametrize("name, embedded", [("Riverside overpass", False), ("Br\u00fccke \u00fcber die Ruhr \u2013 Feld 3", True)])
def test_a_name_outside_ascii_is_printed_as_given(tmp_path, name, embedded):
    """An ASCII-only study is set in the standard fonts (nothing embedded); any other glyph in embedded DejaVu."""
    from compare.report.frame import write_report

    data = {"meta": {"case": name, "git_commit": "0" * 12, "date": "today", "quick": False}}
    draw = lambda figure, data, _: figure.text(0.1, 0.5, f"Case: {data['meta']['case']}")
    write_report(tmp_path / "r.pdf", data, {}, [("Verdict", draw)])
    assert f"Case: {name}" in pdf_pages(tmp_path / "r.pdf")[0]
    assert (b"DejaVu" in (tmp_path / "r.pdf").read_bytes()) == embedded
