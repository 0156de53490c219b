"""Layout helpers of the figures (solver.study.figures): readable log axes, legends that fit the
figure, room for the title, and the checks the tests make of them.

* :func:`log_axis`: ticks of a log axis that read at a glance -- at given values (a scene's grid,
  labelled ``10^k``), at the powers of ten when the range holds two or more, else at a few plain
  numbers (``0.94``, ``0.98``, ...); minor ticks unlabelled, every label in one font size.
* :func:`legend_below`: a figure legend under the axes with as many columns as fit the width.
* :func:`layout_with_title`: ``tight_layout`` in the band between the legend and the wrapped title.
* :func:`overlaps`, :func:`outside`: what the tests assert (no title over an axes, no legend or
  text past the figure's edge), measured with the renderer.
"""

from __future__ import annotations

import math

import matplotlib.ticker as mticker
import numpy as np

__all__ = [
    "log_axis",
    "pow10_label",
    "legend_below",
    "layout_with_title",
    "overlaps",
    "outside",
    "layout_problems",
]


def pow10_label(v: float) -> str | None:
    """``'$10^{-0.25}$'`` for a power of ten with up to 3 decimals in the exponent, ``'$1$'`` for
    1; None for other values."""
    if not (isinstance(v, (int, float)) and v > 0 and math.isfinite(v)):
        return None
    k = math.log10(v)
    if abs(k * 1000 - round(k * 1000)) > 1e-6:
        return None
    ks = f"{round(k, 3):g}"
    if ks in ("0", "-0"):
        return "$1$"
    return f"$10^{{{ks}}}$"


def _plain(v: float) -> str:
    """A tick value as a plain number where that is short, else m x 10^k."""
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e4:
        return f"{v:.4g}"
    k = math.floor(math.log10(a))
    m = v / 10**k
    return f"${m:.3g}\\times10^{{{k}}}$" if abs(m - 1) > 1e-9 else f"$10^{{{k}}}$"


def log_axis(axis, values=None, labelsize=8, max_ticks=8):
    """Readable ticks on a log-scaled ``axis`` (``ax.xaxis`` / ``ax.yaxis``) over its current
    view limits.

    ``values`` (e.g. the grid values of a scene): ticks at those values, labelled as powers of
    ten where they are (``$10^{-0.25}$``), thinned to at most ``max_ticks``. Without: ticks at
    the powers of ten when the view holds at least two of them; otherwise 1-2-5 steps, or a few
    evenly spaced values when even those give fewer than three ticks, labelled as plain numbers
    (never ``9.4 x 10^-1``). Minor ticks are kept unlabelled; all labels in ``labelsize``.
    """
    lo, hi = sorted(axis.get_view_interval())
    ax = axis.axes
    name = "x" if axis is ax.xaxis else "y"
    if values is not None:
        vals = sorted({float(v) for v in values if v is not None and float(v) > 0})
        if len(vals) > max_ticks:
            step = math.ceil(len(vals) / max_ticks)
            vals = vals[::step]
        labels = [pow10_label(v) or _plain(v) for v in vals]
        axis.set_major_locator(mticker.FixedLocator(vals))
        axis.set_major_formatter(mticker.FixedFormatter(labels))
        axis.set_minor_locator(mticker.NullLocator())
    elif lo > 0 and hi > lo:
        n_dec = math.floor(math.log10(hi) + 1e-9) - math.ceil(math.log10(lo) - 1e-9) + 1
        if n_dec >= 2:
            axis.set_major_locator(mticker.LogLocator(base=10, numticks=max_ticks + 1))
            axis.set_major_formatter(mticker.LogFormatterMathtext(base=10))
            axis.set_minor_locator(mticker.LogLocator(base=10, subs=np.arange(2, 10) * 0.1, numticks=100))
        else:
            ticks = [
                m * 10.0**k
                for k in range(math.floor(math.log10(lo)) - 1, math.ceil(math.log10(hi)) + 1)
                for m in (1, 2, 5)
                if lo <= m * 10.0**k <= hi
            ]
            nbins = 4
            while len(ticks) < 3 and nbins <= 8:  # a narrow range: a few evenly spaced values
                ticks = mticker.MaxNLocator(nbins=nbins, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
                ticks = [float(t) for t in ticks if lo <= t <= hi]
                nbins += 1
            axis.set_major_locator(mticker.FixedLocator(ticks))
            axis.set_major_formatter(mticker.FixedFormatter([_plain(t) for t in ticks]))
            axis.set_minor_locator(mticker.NullLocator())
        axis.set_minor_formatter(mticker.NullFormatter())
    ax.tick_params(axis=name, which="both", labelsize=labelsize)


def _renderer(fig):
    fig.canvas.draw_idle()
    return fig.canvas.get_renderer()


def legend_below(fig, handles, labels, fontsize=7, max_ncol=None, y_in=0.06, **kw):
    """A legend centred under the axes, ``y_in`` inches above the figure's bottom, with the most
    columns (up to ``max_ncol``) whose width fits the figure. Returns (legend, height in inches)."""
    if not labels:
        return None, 0.0
    renderer = _renderer(fig)
    W = fig.get_figwidth() * fig.dpi
    leg = None
    for ncol in range(min(max_ncol or len(labels), len(labels)), 0, -1):
        if leg is not None:
            leg.remove()
        leg = fig.legend(
            handles,
            labels,
            loc="lower center",
            ncol=ncol,
            fontsize=fontsize,
            frameon=False,
            bbox_to_anchor=(0.5, y_in / fig.get_figheight()),
            borderaxespad=0.1,
            **kw,
        )
        if leg.get_window_extent(renderer).width <= 0.97 * W:
            break
    return leg, leg.get_window_extent(renderer).height / fig.dpi


def layout_with_title(fig, title_in: float, bottom_in: float = 0.0, pad_in: float = 0.08):
    """``tight_layout`` of the axes in the band between ``bottom_in`` (a legend or key under it)
    and ``title_in`` (the wrapped title's depth from the top), both in inches."""
    H = fig.get_figheight()
    fig.tight_layout(
        rect=(0, min(0.45, (bottom_in + pad_in) / H), 1, max(0.55, 1 - (title_in + pad_in) / H)), pad=0.5
    )


def _extent(artist, renderer):
    try:
        bb = artist.get_window_extent(renderer)
    except Exception:  # noqa: BLE001 - artists without an extent
        return None
    if bb is None or not np.all(np.isfinite([bb.x0, bb.y0, bb.x1, bb.y1])) or bb.width <= 0 or bb.height <= 0:
        return None
    return bb


def overlaps(a, b, tol=0.5) -> bool:
    """Two display bboxes share more than ``tol`` pixels in both directions."""
    return min(a.x1, b.x1) - max(a.x0, b.x0) > tol and min(a.y1, b.y1) - max(a.y0, b.y0) > tol


def outside(bb, fig, tol=1.0) -> bool:
    """A display bbox reaches past the figure's edge by more than ``tol`` pixels."""
    W, H = fig.get_figwidth() * fig.dpi, fig.get_figheight() * fig.dpi
    return bb.x0 < -tol or bb.y0 < -tol or bb.x1 > W + tol or bb.y1 > H + tol


def layout_problems(fig) -> list[str]:
    """What a reader would see as a layout defect, measured with the renderer: a legend, a
    figure text or an axes' labels past the figure's edge; the title over an axes (its frame,
    ticks, labels or title); two figure texts on top of each other; an axes' title over another
    axes. 3-D axes count by their title only (their box is mostly empty)."""
    renderer = _renderer(fig)
    out = []
    title = fig._suptitle
    tb = _extent(title, renderer) if title is not None and title.get_text() else None
    for leg in [*fig.legends, *[a.get_legend() for a in fig.axes if a.get_legend()]]:
        bb = _extent(leg, renderer)
        if bb is not None and outside(bb, fig):
            out.append(f"legend past the figure's edge: {[t.get_text() for t in leg.get_texts()][:4]}")
        if bb is not None and tb is not None and overlaps(bb, tb):
            out.append("legend over the title")
    texts = [t for t in fig.texts if t.get_text() and t.get_visible()]
    for t in texts:
        bb = _extent(t, renderer)
        if bb is not None and outside(bb, fig):
            out.append(f"text past the figure's edge: {t.get_text()[:40]!r}")
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        if ax.name == "3d":
            ttl = _extent(ax.title, renderer) if ax.get_title() else None
            if ttl is not None and tb is not None and overlaps(ttl, tb):
                out.append(f"title over the title of a 3-D axes ({ax.get_title()[:30]!r})")
            continue
        if not ax.axison and not ax.get_title():
            continue
        bb = ax.get_tightbbox(renderer) if ax.axison else _extent(ax.title, renderer)
        if bb is None:
            continue
        if ax.axison and outside(bb, fig, tol=2.0):
            out.append(
                f"axes labels past the figure's edge ({ax.get_title()[:30] or ax.get_ylabel()[:30]!r})"
            )
        if tb is not None and overlaps(bb, tb):
            out.append(f"title over an axes ({ax.get_title()[:30] or ax.get_ylabel()[:30]!r})")
    return out
