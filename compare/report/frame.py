"""The audit report as a multi-page PDF, drawn only from the study's data (JSON) and histories (CSV).

Shared by every study: the page frame (title, footer, quick-run and failure marks), the
verdict page (page 1), the cover with the provenance, text blocks of at least 8 pt,
and one colour and line style per model.
"""

import contextlib
import logging
import os
import textwrap

from compare.report.layout import LAYOUT_CHECK_VARIABLE, fit_axes, layout_problems, table, uncover_data

PAGE_SIZE_IN = (11.69, 8.27)  # A4 landscape (the pages' figures: compare/report/canvas.py)
TEXT_PT = 8                   # no text below 8 pt
MODEL_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:gray",
                 "tab:olive", "tab:cyan", "tab:pink")
MODEL_LINES = ("-", "--", "-", "--", ":", "-.")
# Drawn in this order (readings, then engines), a wider line under a narrower one: where the corrected method
# and both engines coincide, all three stay visible.
MODEL_WIDTHS = (1.2, 1.2, 3.2, 2.0, 1.0, 1.4)
FIXED_MODELS = ("analytic[paper]", "analytic[consistent]", "analytic[mechanics]", "exudyn", "mujoco", "modal")


def write_report(path, data: dict, histories: dict, pages) -> None:
    """One page per (title, draw) in pages; path is inside the report set being written.

    An interrupt while a page is written leaves a broken file in the staging folder (discarded by the
    report set); closing it then may fail too, and that failure must not replace the interrupt.
    """
    from matplotlib.backends.backend_pdf import PdfPages

    pdf = PdfPages(path)
    try:
        with set_in(standard_fonts=_ascii_only(data)):
            for figure in rendered_pages(data, histories, pages):
                pdf.savefig(figure)
    except BaseException:
        try:
            pdf.close()
        except Exception:  # a half-written page: the staging folder is thrown away anyway
            pass
        raise
    pdf.close()


@contextlib.contextmanager
def set_in(standard_fonts: bool):
    """Pages drawn and written inside are set in the PDF's standard fonts (Helvetica, Courier) or, if not, in
    embedded DejaVu; the pages' layout measures text in those same fonts (compare/report/canvas.py)."""
    import matplotlib

    fonts = logging.getLogger("matplotlib.font_manager")
    level = fonts.level
    fonts.setLevel(logging.ERROR)  # the standard fonts' weight is 'Medium', which findfont warns about
    try:
        # the standard fonts' encoding (cp1252) has no U+2212: a tick label's minus would be written as '?'
        with matplotlib.rc_context({"pdf.use14corefonts": standard_fonts, "axes.unicode_minus": not standard_fonts}):
            yield
    finally:
        fonts.setLevel(level)


def rendered_pages(data: dict, histories: dict, pages):
    """Each page as a drawn figure (the caller closes it): the one page frame of every study.

    The frame: A4 landscape, the title in TITLE_BAND, the footer in FOOTER_BAND; the axes a page makes with
    axes_grid are fitted between its text and the footer (fit_axes), a legend that covers data moved off it
    (uncover_data) and the page fitted again where the legend went out of its axes. With BUMP_AUDIT_CHECK_LAYOUT=1 (the
    tests) every page is checked (compare/report/layout.py) and a page with overlapping axes, text off the
    page, in the footer band, over other text or below 8 pt, or a legend over most of its axes or over data is
    an error."""
    from compare.report.canvas import page_figure

    check = os.environ.get(LAYOUT_CHECK_VARIABLE) == "1"
    for number, (title, draw) in enumerate(pages, start=1):
        figure = page_figure()
        figure.suptitle(title, fontsize=14, x=0.02, y=0.985, ha="left", va="top")
        draw(figure, data, histories)
        fit_axes(figure)
        if uncover_data(figure):  # a legend over a curve, a marker or a bar moved off it, out of its axes
            fit_axes(figure)
        _footer(figure, data, number, len(pages))
        if check:
            problems = layout_problems(figure)
            if problems:
                raise AssertionError(f"page {number} ({title}): " + "; ".join(problems))
        yield figure


def _ascii_only(value) -> bool:
    """True if every string in the study's data is ASCII. A page draws only the data and the suite's own
    text (ASCII, tests/test_report_io.py), so the report can then be set in the PDF's standard fonts
    (Helvetica, Courier: nothing embedded, half the time to write); otherwise it is set in embedded DejaVu,
    which has the glyphs of any name a parameter file may hold."""
    if isinstance(value, str):
        return value.isascii()
    if isinstance(value, dict):
        return all(_ascii_only(key) and _ascii_only(item) for key, item in value.items())
    if isinstance(value, (list, tuple)):
        return all(_ascii_only(item) for item in value if not isinstance(item, (int, float)))
    return True


def _footer(figure, data, number, count):
    meta = data["meta"]
    case = textwrap.shorten(meta["case"], 90, placeholder=" ...")  # cut at a word
    text = f"{case}  |  commit {meta['git_commit'][:12]}  |  {meta['date']}  |  page {number}/{count}"
    marks = [figure.text(0.02, 0.012, text, fontsize=TEXT_PT, color="0.4")]
    if meta["quick"]:
        mark = figure.text(0.98, 0.985, "QUICK RUN: coarse engine settings, not for decisions", fontsize=11,
                           color="red", ha="right", va="top", weight="bold")
        _title_left_of(figure, mark)
    if data.get("failures"):
        marks.append(figure.text(0.98, 0.012, f"{len(data['failures'])} engine failure(s): see page 1",
                                 fontsize=TEXT_PT, color="red", ha="right"))
    for mark in marks:
        mark._bump_footer = True  # the frame's own, in the footer band (compare/report/layout.py)


TITLE_MIN_PT = 10  # a page title is set smaller, down to this, where it would run into the quick-run mark


def _title_left_of(figure, mark) -> None:
    """The page title (suptitle) set in a smaller size, half a point at a time down to TITLE_MIN_PT, until it ends
    left of `mark` (the quick-run mark at the title's height)."""
    title = figure._suptitle
    if title is None:
        return
    renderer = figure.canvas.get_renderer()
    left_of = mark.get_window_extent(renderer).x0 - 6.0  # 6 pt apart
    while title.get_window_extent(renderer).x1 > left_of and title.get_fontsize() > TITLE_MIN_PT:
        title.set_fontsize(title.get_fontsize() - 0.5)


MONOSPACE_EM = 0.63  # a monospace character's advance over its font size, as rendered (DejaVu Sans Mono, Courier)


def text_block(figure, lines, x=0.02, y=0.93, size=TEXT_PT, width=None, right=0.98, **kwargs) -> float:
    """Monospace lines from (x, y) down, each wrapped at `width` characters (default: what fits between x and
    `right`; continuations indented); returns the y below the block."""
    fits = int((right - x) * PAGE_SIZE_IN[0] * 72 / (MONOSPACE_EM * size))
    width = min(width or fits, fits)
    wrapped = []
    for line in lines:
        pieces = textwrap.wrap(line, width=width, subsequent_indent="    ", break_on_hyphens=False) or [""]
        wrapped += pieces
    text = figure.text(x, y, "\n".join(wrapped), fontsize=size, va="top", family="monospace", **kwargs)
    return _below(figure, text)


def _below(figure, text) -> float:
    """The figure fraction just below a placed text."""
    box = text.get_window_extent(figure.canvas.get_renderer())
    return (box.y0 - figure.bbox.y0) / figure.bbox.height


def model_style(model) -> dict:
    """A model's colour, line style and width, the same on every page: by name (the suite's models fixed,
    another reading after them in a stable order), or by a series number where no model is drawn."""
    if isinstance(model, str):
        index = FIXED_MODELS.index(model) if model in FIXED_MODELS else len(FIXED_MODELS) + _stable_number(model)
    else:
        index = model
    return {"color": MODEL_COLOURS[index % len(MODEL_COLOURS)], "ls": MODEL_LINES[index % len(MODEL_LINES)],
            "lw": MODEL_WIDTHS[index % len(MODEL_WIDTHS)]}


def _stable_number(name: str) -> int:
    return sum(ord(c) * (k + 1) for k, c in enumerate(name)) % (len(MODEL_COLOURS) - len(FIXED_MODELS))


def figure_note(data, key: str) -> str:
    """" (source: Figs. 4-5)" when the input's [reference] names the source's figure, else ""."""
    figure = data.get("reference", {}).get("figures", {}).get(key, "")
    return f" (source: {figure})" if figure else ""


HEADLINE_PT = 15
ANSWER_PT = 10


def verdict_page(figure, data, _histories):
    """Page 1, typeset from the JSON's verdict: the headline (the answer) in large type, the lines that
    condition it, the summary table, the flags; a study whose verdict has no headline gets its lines."""
    verdict = data["verdict"]
    if "headline" not in verdict:
        text_block(figure, verdict["lines"], y=0.94)
        return
    meta = data["meta"]
    y = wrapped_text(figure, [meta["case"] + (f" ({meta['citation']})" if meta.get("citation") else "")], 0.935,
                     size=TEXT_PT, color="0.3")
    y = wrapped_text(figure, [verdict["headline"]], y - 0.01, size=HEADLINE_PT, weight="bold")
    for line in verdict.get("answer", []):
        y = wrapped_text(figure, [line], y - 0.008, size=ANSWER_PT)
    summary = verdict.get("table")
    if summary and summary["rows"]:
        y = table(figure, summary["columns"], summary["rows"], top=y - 0.01, title=summary.get("title"))
    text_block(figure, verdict.get("flags", []), y=y - 0.005)


def wrapped_text(figure, lines, y: float, size: float, x: float = 0.02, right: float = 0.98, **kwargs) -> float:
    """Proportional text from y down, each line wrapped to the width between x and `right` as rendered (a
    line's measured characters per width sets the wrap; a piece that still overflows is wrapped shorter);
    returns the y below it."""
    from matplotlib.font_manager import FontProperties

    renderer = figure.canvas.get_renderer()
    font = FontProperties(size=size, weight=kwargs.get("weight", "normal"))
    room = (right - x) * figure.bbox.width

    def width(text):
        return renderer.get_text_width_height_descent(text, font, ismath=False)[0]

    wrapped = []
    for line in lines:
        if not line:
            wrapped.append("")
            continue
        chars = max(10, int(len(line) * room / max(width(line), 1.0)))
        pieces = textwrap.wrap(line, width=chars, break_on_hyphens=False)
        while chars > 10 and any(width(piece) > room for piece in pieces):
            chars = int(chars * 0.95)
            pieces = textwrap.wrap(line, width=chars, break_on_hyphens=False)
        wrapped += pieces
    if not wrapped:
        return y
    return _below(figure, figure.text(x, y, "\n".join(wrapped), fontsize=size, va="top", **kwargs))


def cover(figure, data, _histories):
    meta = data["meta"]
    lines = [meta["case"], f"Citation: {meta['citation'] or 'none given in the parameter file'}", "",
             f"tool: bump-audit {meta['tool_version']}   git commit: {meta['git_commit']}   date: {meta['date']}",
             f"command: {meta['command']}", f"run time: {meta['run_time_s']:.1f} s   engines: {', '.join(meta['engines'])}",
             f"readings: {', '.join(meta['readings'])}"]
    lines += [f"input: {f['path']}  SHA-256 {f['sha256']}" for f in meta["input_files"]]
    lines += ["software: " + ", ".join(f"{k} {v}" for k, v in meta["versions"].items()), f"time origin: {meta['time_origin']}"]
    text_block(figure, lines, y=0.94)


def signed_percent(fraction: float, digits: int = 2) -> str:
    """A relative change as '+1.23 %' (a value that rounds to zero is '+0.00 %', never '-0.00 %')."""
    value = round(100.0 * fraction, digits)
    return f"{value + 0.0:+.{digits}f} %"
