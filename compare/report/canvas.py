"""A report page's figure: A4 landscape on a PDF canvas that measures text in the fonts the PDF is set in.

Imported when a report is written (matplotlib's PDF backend is a third of a command's start-up otherwise).
"""

import io

from matplotlib.backends.backend_pdf import FigureCanvasPdf, PdfFile, RendererPdf
from matplotlib.figure import Figure

from compare.report.frame import PAGE_SIZE_IN

PAGE_DPI = 72                 # a PDF page's own unit: a pixel of the page's layout is a point of the file


class PageCanvas(FigureCanvasPdf):
    """A report page's canvas: its renderer, for the layout (tight boxes, wrapping, table columns, the layout
    check) before the page is written, is a PDF renderer of the page's size, so text is measured in the fonts
    the PDF sets it in (with the standard fonts, their metrics: no glyph is rasterised to be measured)."""

    def __init__(self, figure):
        super().__init__(figure)
        self._renderer = None

    def get_renderer(self):
        if self._renderer is None:
            width_in, height_in = self.figure.get_size_inches()
            self._renderer = RendererPdf(PdfFile(io.BytesIO()), PAGE_DPI, height_in, width_in)
        return self._renderer


def page_figure() -> Figure:
    """An empty A4 landscape report page at PAGE_DPI on its PageCanvas (not registered with pyplot: nothing
    to close)."""
    figure = Figure(figsize=PAGE_SIZE_IN, dpi=PAGE_DPI)
    PageCanvas(figure)
    return figure
