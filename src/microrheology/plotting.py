"""Figure style shared by the notebooks: revtex column width, vector PDF, Type-42 fonts."""
from __future__ import annotations

from pathlib import Path

import matplotlib

COLUMN_WIDTH_IN = 3.4  # revtex4-1 two-column \columnwidth, inches
from microrheology.paths import FIGURE_DIR, GENERATED_DIR

STYLE = {
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "font.size": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 6.5,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.0,
    "lines.markersize": 3,
    "axes.linewidth": 0.6,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.02,
    "mathtext.fontset": "cm",
}


#: the logger of fontTools' font-header reader, which matplotlib's Type-42 embedding calls for each
#: font of a PDF: matplotlib's Computer Modern fonts (``mathtext.fontset = "cm"``) carry 'created' and
#: 'modified' stamps it reads as Unix times, warning twice per font at every save; muting it (errors
#: still show) changes no byte of the PDF
FONT_HEADER_LOGGER = "fontTools.ttLib.tables._h_e_a_d"


def use_style() -> None:
    import logging

    matplotlib.rcParams.update(STYLE)
    logging.getLogger(FONT_HEADER_LOGGER).setLevel(logging.ERROR)


def figure(height_in: float = 2.6, width_in: float = COLUMN_WIDTH_IN, **kwargs):
    """A new figure of revtex column width (inches) with the project style applied."""
    import matplotlib.pyplot as plt

    use_style()
    return plt.figure(figsize=(width_in, height_in), **kwargs)


def save_figure(fig, name: str) -> Path:
    """Save ``fig`` as vector PDF ``paper/figures/<name>.pdf`` atomically and return the path."""
    import io

    from microrheology.provenance import atomic_write_bytes

    buf = io.BytesIO()
    # fixed metadata so the PDF bytes do not change between identical runs
    fig.savefig(buf, format="pdf", metadata={"CreationDate": None, "Creator": "microrheology"})
    return atomic_write_bytes(FIGURE_DIR / f"{name}.pdf", buf.getvalue())


def write_generated(name: str, text: str) -> Path:
    """Write a generated LaTeX snippet ``paper/generated/<name>`` (numbers the report quotes)."""
    from microrheology.provenance import atomic_write_text

    return atomic_write_text(GENERATED_DIR / name, text)


def placeholder_figure(name: str, label: str, issue: str) -> Path:
    """A clearly labelled placeholder, for a figure whose computation has not landed yet.

    Each one is also recorded as a line ``name<TAB>label<TAB>issue`` in ``paths.placeholder_log()``:
    the notebook runner fails ``make paper`` on them (unless PLACEHOLDERS=ok, a draft build)."""
    from microrheology.paths import placeholder_log

    log = placeholder_log()
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "a") as fh:
        fh.write("\t".join(" ".join(str(x).split()) for x in (name, label, issue)) + "\n")
    fig = figure(2.0)
    ax = fig.add_subplot(111)
    ax.set_axis_off()
    ax.text(0.5, 0.5, f"PLACEHOLDER\n{label}\nnot yet generated ({issue})",
            ha="center", va="center", fontsize=9, color="0.3",
            bbox=dict(boxstyle="round", fc="0.95", ec="0.5", ls="--"))
    return save_figure(fig, name)


def colour_range(*fields) -> tuple[float, float]:
    """(lowest, highest) finite value over ``fields``: one colour scale for maps drawn side by side
    that saturates none of them (a fixed range clips the hottest cells next to the intruder)."""
    import numpy as np

    values = np.concatenate([np.asarray(f, dtype=float).ravel() for f in fields]) if fields else np.empty(0)
    values = values[np.isfinite(values)]
    if values.size == 0:
        raise ValueError("colour_range: the fields have no finite value")
    return float(values.min()), float(values.max())
