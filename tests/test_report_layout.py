"""The page layout check (compare/report/layout.py) that every page of each study's report goes through in its
report test (tests/conftest.py layout_checked: the validation report on the shipped and the user's case, the
slab bridge, the test plan, the crossing, the sweep): it finds what it is meant to find, and a page made the
frame's way passes it."""

import os

import matplotlib.pyplot as plt
import numpy as np
import pytest

from compare.report.frame import PAGE_SIZE_IN, rendered_pages, text_block
from compare.report.layout import FOOTER_BAND, axes_grid, grid_table, layout_problems, table, table_cells

META = {"meta": {"case": "a case", "git_commit": "0" * 12, "date": "today", "quick": False}}


def _page(draw):
    return next(rendered_pages(META, {}, [("a page", draw)]))


def test_the_check_is_on_inside_layout_checked():
    from conftest import layout_checked

    with layout_checked():
        assert os.environ.get("BUMP_AUDIT_CHECK_LAYOUT") == "1"


def test_a_page_made_with_the_frame_helpers_passes():
    def draw(figure, _data, _histories):
        top = text_block(figure, ["a caption " * 20], y=0.93)
        top = table(figure, ["model", "value [m]"], [["a", "1.0"], ["b", "2.0"]], top=top - 0.01, right=0.5)
        for axes in axes_grid(figure, 2, 2, top=top, sharey_rows=True)[1]:
            axes.plot(np.arange(10), np.arange(10) ** 2, label="a curve")
            axes.set(xlabel="x [m]", ylabel="y [m]", title="a panel")
            axes.legend(loc="upper left")
    figure = _page(draw)
    assert layout_problems(figure) == []
    plt.close(figure)


@pytest.mark.parametrize("fault, expected", [
    ("overlap", "overlap"), ("footer", "enter the footer band"), ("text", "leaves the page"),
    ("legend", "covers"), ("text in footer", "text 'low text' enters the footer band"),
    ("squeezed table", "overflows its table cell"), ("legend over a curve", "covers data (the line 'a curve')"),
    ("legend over a bar", "covers data (a bar)"), ("small text", "'tiny' is set in 7 pt (below 8 pt)"),
    ("text over text", "text 'second words' overlaps text 'first words'"),
    ("crowded ticks", "the x tick labels of 'crowded' overlap"),
])
def test_each_fault_is_found(fault, expected):
    figure = plt.figure(figsize=PAGE_SIZE_IN)
    if fault == "overlap":
        figure.add_axes([0.1, 0.3, 0.5, 0.5]).set_title("one")
        figure.add_axes([0.4, 0.4, 0.5, 0.5]).set_title("two")
    elif fault == "footer":
        figure.add_axes([0.1, FOOTER_BAND / 2, 0.5, 0.5])
    elif fault == "text":
        figure.text(0.9, 0.5, "a long line that runs off the right edge of the page " * 3)
    elif fault == "legend":
        axes = figure.add_axes([0.1, 0.3, 0.2, 0.2])
        for k in range(12):
            axes.plot([0, 1], [k, k], label=f"series number {k}")
        axes.legend(loc="center")
    elif fault == "legend over a curve":
        axes = figure.add_axes([0.1, 0.3, 0.5, 0.5])
        axes.plot([0, 1], [0.5, 0.5], label="a curve")  # through the centre, where the legend is put
        axes.legend(loc="center")
    elif fault == "legend over a bar":
        axes = figure.add_axes([0.1, 0.3, 0.5, 0.5])
        axes.bar([1, 2, 3], [3, 3, 3], label="bars")
        axes.set_ylim(0, 3.2)
        axes.legend(loc="center")
    elif fault == "crowded ticks":
        axes = figure.add_axes([0.1, 0.3, 0.2, 0.5])
        axes.set_xticks(np.arange(20), [f"label {k}" for k in range(20)])
        axes.set_title("crowded")
    elif fault == "text over text":
        figure.text(0.3, 0.5, "first words", fontsize=12)
        figure.text(0.32, 0.5, "second words", fontsize=12)
    elif fault == "small text":
        figure.add_axes([0.1, 0.3, 0.5, 0.5]).text(0.5, 0.5, "tiny", fontsize=7)
    elif fault == "squeezed table":
        axes = figure.add_axes([0.1, 0.5, 0.1, 0.1])
        axes.set_axis_off()
        grid_table(axes, ["header"], [["a text far too long for the cell it is in"]], [1.0], ["left"])
    else:
        figure.text(0.5, FOOTER_BAND / 3, "low text")
    problems = layout_problems(figure)
    plt.close(figure)
    assert any(expected in problem for problem in problems), problems


def test_a_long_title_on_a_quick_page_ends_left_of_the_quick_run_mark():
    """The quick-run mark sits at the title's height on the right: a title that would run into it is set smaller
    (not below TITLE_MIN_PT) until it ends left of it, and the page passes the check (texts must not overlap)."""
    from compare.report.frame import TITLE_MIN_PT

    quick = {"meta": dict(META["meta"], quick=True)}
    title = "Moment envelopes over the span; the critical section where a design envelope is given"
    figure = next(rendered_pages(quick, {}, [(title, lambda figure, data, histories: None)]))
    renderer = figure.canvas.get_renderer()
    mark = next(text for text in figure.texts if text.get_text().startswith("QUICK RUN"))
    assert TITLE_MIN_PT <= figure._suptitle.get_fontsize() < 14
    assert figure._suptitle.get_window_extent(renderer).x1 < mark.get_window_extent(renderer).x0
    assert layout_problems(figure) == []
    plt.close(figure)


def test_the_frame_moves_a_legend_off_the_data_it_covers():
    """A legend put over a page's curve, and one over its bars wherever it goes inside the axes: the frame moves
    each off the data (matplotlib's best place inside, else beside the axes) and the page then passes."""
    from compare.report.layout import data_under

    def draw(figure, _data, _histories):
        left, right = axes_grid(figure, 1, 2)[0]
        left.plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50), label="a rising curve")
        left.legend(loc="center")
        right.bar(np.arange(1, 6), np.full(5, 3.0), label="bars up to the top", width=1.0)
        right.set_ylim(0, 3.0)
        right.legend(loc="center")
    figure = _page(draw)
    renderer = figure.canvas.get_renderer()
    for axes in figure.axes:
        assert data_under(axes, axes.get_legend().get_window_extent(renderer), renderer) == ""
    bars = figure.axes[1]
    assert bars.get_legend().get_window_extent(renderer).x0 >= bars.bbox.x1  # nowhere inside is free: beside it
    assert layout_problems(figure) == []
    plt.close(figure)


def test_a_legend_on_a_page_that_places_its_own_axes_stays_inside_them():
    """Without axes_grid nothing makes room beside an axes (fit_axes fits axes_grid's only): a legend over data
    goes to matplotlib's best place inside its axes, never over the neighbouring panel."""
    def draw(figure, _data, _histories):
        axes = figure.add_axes([0.07, 0.2, 0.4, 0.6])
        axes.bar(np.arange(1, 6), np.full(5, 3.0), label="bars up to the top", width=1.0)
        axes.set_ylim(0, 3.0)
        axes.legend(loc="center")
        figure.add_axes([0.54, 0.2, 0.4, 0.6])
    figure = _page(draw)
    renderer = figure.canvas.get_renderer()
    axes = figure.axes[0]
    box = axes.get_legend().get_window_extent(renderer)
    assert axes.bbox.x0 <= box.x0 and box.x1 <= axes.bbox.x1
    plt.close(figure)


def test_a_table_too_wide_cuts_only_the_columns_it_may_with_dots():
    """Columns as wide as their texts; when they do not fit, the cuttable column's long text ends in '...' and
    every other column keeps its text whole; no text leaves its cell."""
    long_source = "a source text that is far longer than the room a third of the page can give it, " * 3

    def draw(figure, _data, _histories):
        table(figure, ["parameter", "value", "source"], [["vehicle.front_suspension_stiffness_N_m", "2.47e+06", long_source]],
              top=0.9, right=0.4, cuttable=[2])

    figure = _page(draw)
    assert layout_problems(figure) == []
    texts = [text.get_text() for axes in figure.axes for text, _width in table_cells(axes)]
    plt.close(figure)
    assert "vehicle.front_suspension_stiffness_N_m" in texts and "2.47e+06" in texts
    cut = [t for t in texts if t.startswith("a source text")]
    assert len(cut) == 1 and cut[0].endswith("...") and len(cut[0]) < len(long_source)


def test_every_parameter_key_has_the_unit_of_the_parameter_format():
    """The parameters page's unit column (from each key's suffix) is models/README.md's unit of every key (the
    deck's were '-' and 'm' for N m^2 and kg/m before this test)."""
    import re
    from pathlib import Path

    from compare.report.parameters import unit_of
    from models.schema import KEYS

    table = Path(__file__).parents[1] / "models" / "README.md"
    documented = {}
    for line in table.read_text().splitlines():
        cells = [c.strip() for c in line.split("|")]
        if len(cells) > 3 and cells[1].startswith("`"):
            keys, units = re.findall(r"`([a-z_0-9]+\.[A-Za-z_0-9]+)`", cells[1]), [u.strip() for u in cells[2].split(",")]
            for key, unit in zip(keys, units * len(keys) if len(units) == 1 else units):
                documented[key] = unit
    assert {key.path for key in KEYS} <= set(documented)
    assert {key.path: unit_of(key.path) for key in KEYS} == {key.path: documented[key.path] for key in KEYS}


def test_a_page_measures_text_in_the_font_the_pdf_sets_it_in():
    """An ASCII report is set in the PDF's standard Helvetica (compare/report/frame.py write_report): a page
    measures text by Helvetica's metrics, the AFM widths matplotlib ships (kerning aside: within 1 %), not by the
    DejaVu glyphs a screen backend rasterises (11 % wider on this line: the pages' lines were wrapped early)."""
    import re
    from pathlib import Path

    import matplotlib
    from matplotlib.font_manager import FontProperties

    from compare.report.canvas import page_figure
    from compare.report.frame import set_in

    text, size_pt = "The method against the engines, peak deflection (method - engine) / engine", 10
    afm = (Path(matplotlib.get_data_path()) / "fonts" / "pdfcorefonts" / "Helvetica.afm").read_text(encoding="latin-1")
    advance = {int(code): int(width) for code, width in re.findall(r"^C (\d+) ; WX (\d+) ;", afm, re.M)}
    helvetica_pt = sum(advance[ord(c)] for c in text) / 1000 * size_pt
    with set_in(standard_fonts=True):
        renderer = page_figure().canvas.get_renderer()
        measured_pt = renderer.get_text_width_height_descent(text, FontProperties(size=size_pt), ismath=False)[0]
    assert measured_pt == pytest.approx(helvetica_pt, rel=1e-2)


@pytest.mark.parametrize("ascii_report", [True, False])
def test_negative_tick_labels_print_their_minus(tmp_path, ascii_report):
    """A page's negative tick labels read '-10' in the written PDF, in the standard fonts (whose encoding has no
    Unicode minus: it was written as '?10') as in embedded DejaVu (a non-ASCII name in the data)."""
    import pypdf

    from compare.report.frame import write_report

    def draw(figure, _data, _histories):
        axes = axes_grid(figure)[0][0]
        axes.plot([0, 1], [-20, 20])
        axes.set_yticks([-20, -10, 0, 10, 20])
    data = {"meta": dict(META["meta"], case="a case" if ascii_report else "a case on the Dřevnice")}
    path = tmp_path / "page.pdf"
    write_report(path, data, {}, [("a page", draw)])
    text = pypdf.PdfReader(path).pages[0].extract_text()
    assert "?1" not in text and "?2" not in text
    assert all(label in text.replace("\u2212", "-") for label in ("-20", "-10")), text
