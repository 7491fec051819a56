"""The one page layout of every report, and its check.

A page is A4 landscape: the title in the top TITLE_BAND, the footer in the bottom FOOTER_BAND (figure
fractions); a page's axes come from axes_grid, which places a grid between a top the page chooses (below
its text) and the footer band, and fit_axes (called by the frame after the page is drawn) moves the grid's
cells so that tick labels, axis labels and titles neither overlap nor leave that area. layout_problems
lists what a drawn page does wrong: two axes whose tight boxes overlap, text outside the page or (other
than the footer's) in the footer band, axes in the footer band, a table cell's text wider than its cell, a
legend covering more than LEGEND_SHARE of its axes or any of their data (a curve, a marker, a bar), two texts
of the page over each other, an axis's tick labels over each other, any text set below MIN_TEXT_PT.
"""

import warnings

LAYOUT_CHECK_VARIABLE = "BUMP_AUDIT_CHECK_LAYOUT"
TITLE_BAND = 0.05
FOOTER_BAND = 0.04
LEGEND_SHARE = 0.4       # a legend inside its axes may cover at most this share of them
TOLERANCE_PX = 1.0       # touching boxes (a shared edge) are not an overlap
MIN_TEXT_PT = 8          # no text on a page below this (the frame's TEXT_PT)


def axes_grid(figure, rows: int = 1, columns: int = 1, top: float = 1.0 - TITLE_BAND - 0.02, left: float = 0.0,
              right: float = 1.0, sharey_rows: bool = False, **gridspec):
    """A rows x columns grid of axes between `top` (a figure fraction: below the page's own text) and the
    footer band, from `left` to `right`; fitted after drawing (fit_axes). Returns axes[row][column]."""
    grid = figure.add_gridspec(rows, columns, **gridspec)
    figure._bump_fit_rect = (left + 0.005, FOOTER_BAND, right - 0.005, top)
    axes = [[None] * columns for _ in range(rows)]
    for r in range(rows):
        for c in range(columns):
            axes[r][c] = figure.add_subplot(grid[r, c], sharey=axes[r][0] if (c and sharey_rows) else None)
    return axes


def fit_axes(figure) -> None:
    """Fit the axes_grid of the page into its area (matplotlib's tight layout within that rectangle)."""
    rect = getattr(figure, "_bump_fit_rect", None)
    if rect is not None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            figure.tight_layout(rect=rect, pad=0.6, h_pad=1.2, w_pad=1.2)


def uncover_data(figure) -> bool:
    """Move each legend that covers data (data_under) to matplotlib's best place inside its axes or, where that
    covers data too and the page's axes are fitted (axes_grid), just outside the axes' right edge; True if a moved
    legend reaches out of its axes (the page is then fitted again: a legend inside its axes is inside their tight
    box, so a move within them changes no fit). A page that places its own axes gives a shared legend its own room."""
    renderer = figure.canvas.get_renderer()
    fitted = getattr(figure, "_bump_fit_rect", None) is not None  # axes_grid's: room beside an axes is made by fitting

    def covering(axes):
        legend = axes.get_legend()
        visible = legend is not None and legend.get_visible()
        return legend if visible and data_under(axes, legend.get_window_extent(renderer), renderer) else None

    refit = False
    for axes in figure.axes:
        legend = covering(axes)
        if legend is None:
            continue
        legend.set_loc("best")
        if covering(axes) is not None and fitted:
            legend.set_loc("upper left")
            legend.set_bbox_to_anchor((1.01, 1.0), transform=axes.transAxes)
        refit = refit or not _inside(legend.get_window_extent(renderer), axes.bbox)
    return refit


def layout_problems(figure) -> list[str]:
    """What is wrong with the drawn page (empty if nothing)."""
    renderer = figure.canvas.get_renderer()
    page = figure.bbox
    footer_top = page.y0 + FOOTER_BAND * page.height
    problems = []
    axes = [a for a in figure.axes if a.get_visible()]
    boxes = [a.get_tightbbox(renderer) for a in axes]
    for i, (first, one) in enumerate(zip(axes, boxes)):
        label = _name(first)
        if one.y0 < footer_top - TOLERANCE_PX:
            problems.append(f"axes '{label}' enter the footer band")
        if not _inside(one, page):
            problems.append(f"axes '{label}' leave the page")
        for second, other in zip(axes[i + 1:], boxes[i + 1:]):
            if _overlap(one, other) > TOLERANCE_PX ** 2:
                problems.append(f"axes '{label}' and '{_name(second)}' overlap")
        for text, cell_width in table_cells(first):
            if text.get_window_extent(renderer).width > cell_width * first.bbox.width + TOLERANCE_PX:
                problems.append(f"text '{text.get_text()[:30]}' overflows its table cell")
                break
        for axis, labels in _crowded_tick_labels(first, renderer):
            problems.append(f"the {axis} tick labels of '{label}' overlap ('{labels[0]}', '{labels[1]}')")
        legend = first.get_legend()
        if legend is not None and legend.get_visible():
            box = legend.get_window_extent(renderer)
            share = _overlap(box, first.bbox) / max(first.bbox.width * first.bbox.height, 1)
            if share > LEGEND_SHARE:
                problems.append(f"the legend of '{label}' covers {share:.0%} of its axes")
            covered = data_under(first, box, renderer)
            if covered:
                problems.append(f"the legend of '{label}' covers data ({covered})")
    problems += [f"text '{text.get_text().strip()[:30]}' is set in {text.get_fontsize():g} pt (below {MIN_TEXT_PT} pt)"
                 for text in _small_texts(figure)]
    texts = list(figure.texts) + [figure._suptitle] * (figure._suptitle not in figure.texts)  # each once
    texts = [text for text in texts if _shown(text)]
    placed = []
    for text in texts:
        box = text.get_window_extent(renderer)
        for other, other_box in placed:
            if _overlap(box, other_box) > TOLERANCE_PX ** 2:
                problems.append(f"text '{text.get_text().strip()[:30]}' overlaps text "
                                f"'{other.get_text().strip()[:30]}'")
        placed.append((text, box))
        words = text.get_text().strip().splitlines()[0][:40]
        if not _inside(box, page):
            problems.append(f"text '{words}' leaves the page")
        if box.y0 < footer_top - TOLERANCE_PX and not getattr(text, "_bump_footer", False):
            problems.append(f"text '{words}' enters the footer band")
        for a, one in zip(axes, boxes):
            if getattr(text, "_bump_footer", False):
                continue
            if _overlap(box, one) > TOLERANCE_PX ** 2:
                problems.append(f"text '{words}' overlaps axes '{_name(a)}'")
    return problems


def _crowded_tick_labels(axes, renderer) -> list:
    """[(axis name, (first text, second text))] for each axis of `axes` on which two shown tick labels (major and
    minor) overlap."""
    crowded = []
    for name, axis in (("x", axes.xaxis), ("y", axes.yaxis)):
        shown = [t for t in axis.get_ticklabels(which="both") if _shown(t)]
        boxes = [t.get_window_extent(renderer) for t in shown]
        pairs = ((i, j) for i in range(len(shown)) for j in range(i + 1, len(shown)))
        hit = next(((i, j) for i, j in pairs if _overlap(boxes[i], boxes[j]) > TOLERANCE_PX ** 2), None)
        if hit is not None:
            crowded.append((name, (shown[hit[0]].get_text(), shown[hit[1]].get_text())))
    return crowded


def _small_texts(figure) -> list:
    """The visible, non-empty texts of the page (its own, the axes', ticks', labels' and legends') set below
    MIN_TEXT_PT."""
    from matplotlib.text import Text

    return [text for text in figure.findobj(Text) if _shown(text) and text.get_fontsize() < MIN_TEXT_PT - 1e-9]


def _shown(text) -> bool:
    """A text that is drawn: visible and not blank."""
    return text is not None and text.get_visible() and bool(text.get_text().strip())


def data_under(axes, legend_box, renderer) -> str:
    """What of the axes' data lies under its legend (inside the axes): a data line's path or marker ('the line
    <label>'), a bar ('a bar'), a scatter point; '' if nothing. Reference lines across the axes (axhline, axvline:
    not in data coordinates), grids and shaded bands are not data here."""
    from matplotlib.patches import Rectangle
    from matplotlib.transforms import Bbox

    x0, y0 = max(legend_box.x0, axes.bbox.x0), max(legend_box.y0, axes.bbox.y0)
    x1, y1 = min(legend_box.x1, axes.bbox.x1), min(legend_box.y1, axes.bbox.y1)
    if x1 - x0 <= TOLERANCE_PX or y1 - y0 <= TOLERANCE_PX:
        return ""  # the legend is outside its axes
    under = Bbox.from_extents(x0, y0, x1, y1)
    for line in axes.get_lines():
        if line.get_visible() and line.get_transform() == axes.transData:
            joined = line.get_linestyle() not in ("None", "none", "", " ")  # markers alone: their points only
            if _path_meets(line.get_transform().transform(line.get_xydata()), under, joined):
                return f"the line '{line.get_label()}'"
    for patch in axes.patches:
        if isinstance(patch, Rectangle) and patch.get_visible() and patch.get_data_transform() == axes.transData:
            if _overlap(patch.get_window_extent(renderer), under) > TOLERANCE_PX ** 2:
                return "a bar"
    for collection in axes.collections:
        offsets = collection.get_offsets()
        if collection.get_visible() and len(offsets) and collection.get_offset_transform() == axes.transData:
            if _path_meets(axes.transData.transform(offsets), under, joined=False):
                return "a scatter point"
    return ""


def _path_meets(points, box, joined: bool = True) -> bool:
    """True if a display point, or (joined) a segment between consecutive finite points, lies in `box`."""
    import numpy as np
    from matplotlib.path import Path

    points = np.asarray(points, float)
    finite = np.all(np.isfinite(points), axis=1)
    x, y = points[:, 0], points[:, 1]
    inside = finite & (x >= box.x0) & (x <= box.x1) & (y >= box.y0) & (y <= box.y1)
    if inside.any():
        return True
    if not joined:
        return False
    for run in np.split(points, np.flatnonzero(~finite)):
        run = run[np.all(np.isfinite(run), axis=1)]
        if len(run) > 1 and Path(run).intersects_bbox(box, filled=False):
            return True
    return False


def _name(axes) -> str:
    return axes.get_title() or axes.get_ylabel() or axes.get_label() or "untitled"


def _inside(box, page) -> bool:
    """box within page (or any frame: an axes' box; display units), up to TOLERANCE_PX."""
    return (box.x0 >= page.x0 - TOLERANCE_PX and box.y0 >= page.y0 - TOLERANCE_PX
            and box.x1 <= page.x1 + TOLERANCE_PX and box.y1 <= page.y1 + TOLERANCE_PX)


def _overlap(one, other) -> float:
    width = min(one.x1, other.x1) - max(one.x0, other.x0)
    height = min(one.y1, other.y1) - max(one.y0, other.y0)
    return max(width, 0.0) * max(height, 0.0)


ROW_HEIGHT = 0.024       # a table row at TABLE_PT, as a figure fraction of the A4 landscape page
TABLE_PT = 8


def table(figure, columns, rows, top: float, left: float = 0.02, right: float = 0.98, blocks: int = 1,
          title: str | None = None, align=None, cuttable=None) -> float:
    """A table drawn as a grid (headers in words and units, one row per item) from `top` down, in `blocks`
    side-by-side column blocks when it is long; returns the figure fraction below it. `align`: per column
    'left' or 'right' (default: the first left, the others right). Each column is as wide as its widest text
    as rendered; when they do not fit, the widest columns (or those of `cuttable`, column numbers: the others
    are never cut) share what is left and their longer texts end in '...' (fitted_columns), so no text leaves
    its cell."""
    align = align or ["left"] + ["right"] * (len(columns) - 1)
    if title:
        figure.text(left, top, title, fontsize=TABLE_PT + 1, va="top", weight="bold")
        top -= 0.03
    per_block = -(-len(rows) // blocks) if rows else 0
    gap = 0.015
    width = (right - left - gap * (blocks - 1)) / blocks
    bottom = top
    for block in range(blocks):
        chunk = rows[block * per_block:(block + 1) * per_block] or ([] if block else [[""] * len(columns)])
        if not chunk:
            continue
        height = ROW_HEIGHT * (len(chunk) + 1)
        axes = figure.add_axes([left + block * (width + gap), top - height, width, height])
        axes.set_axis_off()
        axes.set_label("table")
        header, cells, widths = fitted_columns(figure, list(columns), [[str(c) for c in row] for row in chunk], width,
                                               cuttable)
        grid_table(axes, header, cells, [w / width for w in widths], align)
        bottom = min(bottom, top - height)
    return bottom - 0.015


CELL_PAD = 0.02  # a cell's text inset, as a fraction of the cell's width
LINE_WIDTH_PT = 0.3


def grid_table(axes, header, cells, column_widths, align) -> None:
    """A table filling `axes`: the header row (bold, centred, on grey) over one row per item, hairlines around
    every cell; column_widths as fractions of the axes' width, align per column 'left' or 'right'. Each cell is
    one text and the grid one line collection (no patch per cell); the cells are kept for the layout check
    (table_cells)."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Rectangle

    rows = [list(header)] + [list(row) for row in cells]
    row_height = 1.0 / len(rows)
    edges = [0.0]
    for width in column_widths:
        edges.append(edges[-1] + width)
    axes.add_patch(Rectangle((0, 1 - row_height), 1, row_height, transform=axes.transAxes, facecolor="0.92",
                             edgecolor="none"))
    lines = [[(0, k * row_height), (1, k * row_height)] for k in range(len(rows) + 1)]
    lines += [[(edge, 0), (edge, 1)] for edge in edges]
    axes.add_collection(LineCollection(lines, transform=axes.transAxes, colors="black", linewidths=LINE_WIDTH_PT))
    kept = []
    for r, row in enumerate(rows):
        middle = 1 - (r + 0.5) * row_height
        for j, content in enumerate(row):
            left, width = edges[j], column_widths[j]
            ha = align[j] if r else "center"
            x = {"left": left + CELL_PAD * width, "right": left + (1 - CELL_PAD) * width, "center": left + width / 2}[ha]
            text = axes.text(x, middle, content, transform=axes.transAxes, ha=ha, va="center", fontsize=TABLE_PT,
                             weight="bold" if r == 0 else "normal", clip_on=False)
            kept.append((text, width))
    axes._bump_table_cells = kept


def table_cells(axes) -> list:
    """[(text, its cell's width as a fraction of the axes' width)] of a grid_table drawn in `axes`."""
    return getattr(axes, "_bump_table_cells", [])


def fitted_columns(figure, header, cells, width: float, cuttable=None):
    """(header, cells, column widths [figure fraction]) for a table `width` wide: each column its widest
    text plus the pads; if the sum is wider, a common cap on the widest of the `cuttable` columns (default
    all; water-filling) and their texts cut to the cap with '...'; any room left is shared in proportion."""
    from matplotlib.font_manager import FontProperties

    renderer = figure.canvas.get_renderer()
    fonts = {False: FontProperties(size=TABLE_PT), True: FontProperties(size=TABLE_PT, weight="bold")}

    def text_width(text, bold=False):
        return renderer.get_text_width_height_descent(text, fonts[bold], ismath=False)[0] / figure.bbox.width

    def room(column_width):  # the text's room in a cell of that width (both pads, and a pixel of margin)
        return column_width * (1 - 2 * CELL_PAD) - 1.0 / figure.bbox.width

    need = [max([text_width(header[j], True)] + [text_width(row[j]) for row in cells]) / (1 - 2 * CELL_PAD)
            + 2.0 / figure.bbox.width for j in range(len(header))]
    widths = list(need)
    cuttable = range(len(need)) if cuttable is None else cuttable
    if sum(need) > width and len(cuttable):
        fixed = sum(n for j, n in enumerate(need) if j not in cuttable)
        free = [need[j] for j in cuttable]
        cap = (width - fixed) / len(free)
        for _ in range(60):  # the cap at which the capped columns and the others fill the width
            cap = (width - fixed - sum(n for n in free if n < cap)) / max(1, sum(1 for n in free if n >= cap))
        widths = [min(n, cap) if j in cuttable else n for j, n in enumerate(need)]

        def cut(text, column, bold=False):
            if text_width(text, bold) <= room(widths[column]):
                return text
            while text and text_width(text + "...", bold) > room(widths[column]):
                text = text[:-1]
            return text + "..."

        header = [cut(text, j, True) for j, text in enumerate(header)]
        cells = [[cut(text, j) for j, text in enumerate(row)] for row in cells]
    scale = width / sum(widths)
    return header, cells, [w * scale for w in widths]
