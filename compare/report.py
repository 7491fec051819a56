"""The audit report as a multi-page PDF, drawn only from the study's data (JSON) and histories (CSV).

Shared by every study: the page frame (title, footer, quick-run and failure marks), the
verdict page (page 1), the cover with the provenance, text blocks of at least 8 pt,
and one colour and line style per model.
"""

import textwrap

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

PAGE_SIZE_IN = (11.69, 8.27)  # A4 landscape
TEXT_PT = 8                   # no text below 8 pt
LINE_CHARS = 165              # monospace characters across the page at TEXT_PT
MODEL_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:gray")
MODEL_LINES = ("-", "--", ":", "-.")


def write_report(path, data: dict, histories: dict, pages) -> None:
    """One page per (title, draw) in pages; path is inside the report set being written.

    An interrupt while a page is written leaves a broken file in the staging folder (discarded by the
    report set); closing it then may fail too, and that failure must not replace the interrupt.
    """
    pdf = PdfPages(path)
    try:
        for number, (title, draw) in enumerate(pages, start=1):
            figure = plt.figure(figsize=PAGE_SIZE_IN)
            figure.suptitle(title, fontsize=14, x=0.02, y=0.985, ha="left", va="top")
            draw(figure, data, histories)
            _footer(figure, data, number, len(pages))
            pdf.savefig(figure)
            plt.close(figure)
    except BaseException:
        plt.close("all")
        try:
            pdf.close()
        except Exception:  # a half-written page: the staging folder is thrown away anyway
            pass
        raise
    pdf.close()


def _footer(figure, data, number, count):
    meta = data["meta"]
    text = f"{meta['case'][:90]}  |  commit {meta['git_commit'][:12]}  |  {meta['date']}  |  page {number}/{count}"
    figure.text(0.02, 0.012, text, fontsize=TEXT_PT, color="0.4")
    if meta["quick"]:
        figure.text(0.98, 0.985, "QUICK RUN: coarse engine settings, not for decisions", fontsize=11,
                    color="red", ha="right", va="top", weight="bold")
    if data.get("failures"):
        figure.text(0.98, 0.012, f"{len(data['failures'])} engine failure(s): see page 1", fontsize=TEXT_PT,
                    color="red", ha="right")


def text_block(figure, lines, x=0.02, y=0.93, size=TEXT_PT, width=LINE_CHARS, **kwargs):
    """Monospace lines from (x, y) down, each wrapped at `width` characters (continuations indented)."""
    wrapped = []
    for line in lines:
        pieces = textwrap.wrap(line, width=width, subsequent_indent="    ", break_on_hyphens=False) or [""]
        wrapped += pieces
    figure.text(x, y, "\n".join(wrapped), fontsize=size, va="top", family="monospace", **kwargs)
    return len(wrapped)


def model_style(index: int) -> dict:
    """A distinct colour and line style per model, so that no curve hides another."""
    return {"color": MODEL_COLOURS[index % len(MODEL_COLOURS)], "ls": MODEL_LINES[index % len(MODEL_LINES)]}


def figure_note(data, key: str) -> str:
    """" (source: Figs. 4-5)" when the input's [reference] names the source's figure, else ""."""
    figure = data.get("reference", {}).get("figures", {}).get(key, "")
    return f" (source: {figure})" if figure else ""


def verdict_page(figure, data, _histories):
    text_block(figure, data["verdict"]["lines"], y=0.94)


def cover(figure, data, _histories):
    meta = data["meta"]
    lines = [meta["case"], f"Citation: {meta['citation'] or 'none given in the parameter file'}", "",
             f"tool: bump-audit {meta['tool_version']}   git commit: {meta['git_commit']}   date: {meta['date']}",
             f"command: {meta['command']}", f"run time: {meta['run_time_s']:.1f} s   engines: {', '.join(meta['engines'])}",
             f"readings: {', '.join(meta['readings'])}"]
    lines += [f"input: {f['path']}  SHA-256 {f['sha256']}" for f in meta["input_files"]]
    lines += ["software: " + ", ".join(f"{k} {v}" for k, v in meta["versions"].items()), f"time origin: {meta['time_origin']}"]
    text_block(figure, lines, y=0.94)
