"""Figures of a scene, drawn from run stores and outcome rows (matplotlib, Agg backend).

One function per figure kind (see :data:`solver.study.scenes.KINDS`), all called through
:func:`draw_scene`. Runs whose status is not ``ok`` are left blank and marked with their status.

Conventions shared with the paper (its captions): midspan snapshots (z against x along alpha2 = 0)
in shades of gray ending in red, midchord snapshots (z against y along alpha1 = 0) ending in blue
with small orange lines at z = 0 beside the side edges, the 3-D surface with those two lines in red
and blue; log10|z_asymm| as a pair of plots per cell, black for the skewed (asymmetric) and purple
for the symmetric initial condition, with green and orange hash marks at -7 and 0; 3-D snapshots
titled with t and Delta z = z_max - z_min. Axes carry symbols (R_1, T_0, ...) and units: lengths
in half-chords L, time in L/U; each figure states what is drawn in a key at its bottom.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.gridspec import GridSpecFromSubplotSpec  # noqa: E402

from .figure_layout import layout_with_title, legend_below, log_axis  # noqa: E402
from .outcomes import open_run  # noqa: E402
from .scenes import KINDS  # noqa: E402

__all__ = ["draw_scene", "snapshot_window", "format_value"]

IC_COLORS = {"skewed": "black", "symmetric": "purple", "flat": "tab:brown"}
DPI = 110


# ----- helpers ---------------------------------------------------------------------------------


def _pow10(name: str, v):
    """The exponent of a power of ten as a string ('-0.5'), or None."""
    if isinstance(v, float) and v > 0 and name not in ("nu", "t_end", "dt"):
        k = math.log10(v)
        if abs(k * 1000 - round(k * 1000)) < 1e-6:
            ks = f"{round(k, 3):g}"
            return "0" if ks == "-0" else ks
    return None


def format_value(name: str, v) -> str:
    """'R1=10^-0.5' for powers of ten (up to 3 decimals in the exponent), else 'R1=0.3'."""
    ks = _pow10(name, v)
    if ks is not None:
        return f"{name}=1" if ks == "0" else f"{name}=10^{ks}"
    if isinstance(v, float) and v > 0:
        return f"{name}={v:.3g}"
    return f"{name}={v}"


#: mathtext symbols of the Case fields a figure labels (others are written as their names)
SYMBOLS = {
    "R1": "R_1",
    "R3": "R_3",
    "T0": "T_0",
    "T0c": "T_{0c}",
    "T0s": "T_{0s}",
    "nu": r"\nu",
    "chi": r"\chi",
    "sigma": r"\sigma",
    "eta": r"\eta",
    "dt": r"\Delta t",
}
#: axis labels of the quantities drawn (lengths in units of the half-chord L, time in L/U)
T_LABEL = r"$t$ ($L/U$)"
LOG_ZASYMM = r"$\log_{10}|z_\mathrm{asymm}|$"
LOG_ZCENTER = r"$\log_{10}|z_\mathrm{center}|$"
ZCENTER = r"$z_\mathrm{center}$"
ZC_MEAN = r"$\langle z\rangle_c$"


def symbol(name: str) -> str:
    """'$R_1$' for a Case field with a symbol, else the name."""
    return f"${SYMBOLS[name]}$" if name in SYMBOLS else name


def math_value(name: str, v) -> str:
    """'$R_1 = 10^{-0.5}$' (mathtext) for a field with a symbol, else format_value's text
    ('ic=skewed')."""
    if name not in SYMBOLS:
        return format_value(name, v)
    ks = _pow10(name, v)
    sym = SYMBOLS[name]
    if ks is not None:
        return f"${sym} = 1$" if ks == "0" else f"${sym} = 10^{{{ks}}}$"
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return f"${sym} = {v:.3g}$"
    return f"${sym}$ = {v}"


def _label(coords: dict, skip=()) -> str:
    return ", ".join(math_value(k, v) for k, v in coords.items() if k not in skip)


def _blank(ax, text: str) -> None:
    ax.set_axis_off()
    ax.text(0.5, 0.5, text, ha="center", va="center", fontsize=7, color="crimson", transform=ax.transAxes)


def _status_text(row: dict) -> str:
    st = row.get("status") or "missing"
    tr = row.get("t_reached")
    if isinstance(tr, (int, float)) and math.isfinite(tr):
        return f"{st}\nt = {tr:.4g}"
    return st


def _ok(row) -> bool:
    return (row or {}).get("status") == "ok"


def _bare(ax) -> None:
    ax.set_xticks([])
    ax.set_yticks([])
    for s in ax.spines.values():
        s.set_linewidth(0.4)


def _grays(n: int):
    return [str(g) for g in np.linspace(0.85, 0.3, max(n - 1, 1))]


def snapshot_window(t, z_center, spec="auto") -> tuple[float, float]:
    """Time window of a snapshot sequence.

    ``"auto"``: between the last two successive maxima (or minima) of z_center in the second half
    of the record, i.e. one late period; a steady or monotone record gives its last tenth.
    ``[t0, t1]`` is used as given (clipped to the record), ``{last: T}`` is the last T time units.
    """
    t = np.asarray(t, float)
    if len(t) == 0:
        return 0.0, 0.0
    t_end = t[-1]
    if isinstance(spec, dict):
        return max(t[0], t_end - float(spec["last"])), t_end
    if isinstance(spec, (list, tuple)):
        return max(t[0], float(spec[0])), min(t_end, float(spec[1]))
    zc = np.asarray(z_center, float)
    half = t >= t[0] + 0.5 * (t_end - t[0])
    fallback = (t_end - 0.1 * (t_end - t[0]), t_end)
    if half.sum() < 5 or not np.all(np.isfinite(zc[half])):
        return fallback
    zh, th = zc[half], t[half]
    span = zh.max() - zh.min()
    if span <= 1e-9 * max(1.0, np.abs(zh).max()):
        return fallback
    for sgn in (1, -1):
        y = sgn * zh
        k = np.nonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]) & (y[1:-1] > y.min() + 0.5 * span))[0] + 1
        if len(k) >= 2:
            return float(th[k[-2]]), float(th[k[-1]])
    return fallback


class _Runs:
    """Rows of a scene with lazy access to their stores."""

    def __init__(self, spec: dict, table, store_of):
        self.spec = spec
        by_id = {}
        if table is not None and len(table):
            for rec in table.to_dict("records"):
                by_id[rec["run_id"]] = {k: (None if _isnan(v) else v) for k, v in rec.items()}
        sel = spec["plot"].get("select") or {}
        self.rows = []
        for rid, coords in spec["runs"]:
            row = dict(by_id.get(rid, {"run_id": rid, "status": "missing"}))
            row["coords"] = coords
            if sel and not all(_match(_value(row, coords, k), v) for k, v in sel.items()):
                continue
            self.rows.append(row)
        self.store_of = store_of
        self._open = {}
        self.lines = None  # eigen scenes: line id -> solver.study.stability_scene.compute_line result

    def ds(self, row):
        rid = row["run_id"]
        if rid not in self._open:
            path = self.store_of(rid)
            self._open[rid] = open_run(path) if path and os.path.exists(path) else None
        return self._open[rid]


def _field(row, key, ds=None):
    """A Case field of a run: its coordinate in the scene, its outcome row, or (for a value fixed
    by the scene) the case recorded in its store."""
    v = _value(row, row["coords"], key)
    if v is None and ds is not None:
        import json

        try:
            v = json.loads(ds.attrs.get("case", "{}")).get(key)
        except (TypeError, ValueError):
            v = None
    return v


def _isnan(v) -> bool:
    return isinstance(v, float) and math.isnan(v)


def _value(row, coords, key):
    if key in coords:
        return coords[key]
    return row.get(key)


def _match(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-15)
    return a == b


def _key(v):
    return round(v, 12) if isinstance(v, float) else v


def _grid(runs: _Runs, x: str, y: str, skip=()):
    """Cells of a mosaic: columns = values of x, rows = distinct combinations of the other coords
    (sorted by y descending when y is one of them). Returns (xs, row_keys, cell dict, row labels)."""
    xs, rows_, cells = [], [], {}
    other = [
        c
        for c in runs.spec["coords"]
        if c not in (x, *skip) and c not in (runs.spec["plot"].get("select") or {})
    ]
    for r in runs.rows:
        co = r["coords"]
        xv = co.get(x)
        rk = tuple(_key(co.get(c)) for c in other)
        if _key(xv) not in [_key(v) for v in xs]:
            xs.append(xv)
        if rk not in rows_:
            rows_.append(rk)
        cells.setdefault((rk, _key(xv)), []).append(r)
    xs = sorted(xs, key=lambda v: (v is None, v))
    if y in other:
        iy = other.index(y)
        rows_ = sorted(rows_, key=lambda rk: -rk[iy] if isinstance(rk[iy], (int, float)) else 0)
    labels = ["\n".join(math_value(c, v) for c, v in zip(other, rk)) for rk in rows_]
    return xs, rows_, cells, labels


TITLE_FONTSIZE = 9


def _title_lines(spec, width_in) -> list[str]:
    """The scene's title (and description) wrapped to a figure ``width_in`` inches wide."""
    import textwrap

    title = spec["plot"].get("title") or spec["name"]
    if spec.get("description"):
        title += f" -- {spec['description']}"
    return textwrap.wrap(title, max(30, int(width_in * 11)))


def _title_depth(spec, width_in, y_in=0.12) -> float:
    """How far (inches) the wrapped title of :func:`_suptitle` reaches below the figure's top."""
    return y_in + len(_title_lines(spec, width_in)) * 1.25 * TITLE_FONTSIZE / 72


def _suptitle(fig, spec, y_in=0.12) -> float:
    """The scene's title (and description), wrapped to the figure's width, ``y_in`` inches below
    its top edge. Returns the depth (inches) it reaches below the top."""
    fig.suptitle(
        "\n".join(_title_lines(spec, fig.get_figwidth())),
        fontsize=TITLE_FONTSIZE,
        va="top",
        y=1 - y_in / fig.get_figheight(),
    )
    return _title_depth(spec, fig.get_figwidth(), y_in)


def _wrap(text, width_in, fontsize=6.5):
    """``text`` wrapped to about ``width_in`` inches at ``fontsize`` points, and its height in inches."""
    import textwrap

    width = max(40, int(0.92 * width_in * 72 / (0.52 * fontsize)))  # characters a line
    lines = textwrap.wrap(text, width)
    return "\n".join(lines), len(lines) * 1.25 * fontsize / 72


def _footer(fig, text, y_in=0.08, fontsize=6.5):
    """A wrapped explanatory line (the figure's key) ``y_in`` inches above its bottom edge."""
    fig.text(
        0.5,
        y_in / fig.get_figheight(),
        _wrap(text, fig.get_figwidth(), fontsize)[0],
        ha="center",
        va="bottom",
        fontsize=fontsize,
        color="0.25",
    )


def _mid(n: int) -> int:
    return n // 2


def _surface(ax, x, y, z, zlim=None, zoom=1.3, lines=True):
    """The 3-D surface z(x, y) coloured by z; ``lines``: its midspan line in red and its midchord
    line in blue on top (the paper's mosaics)."""
    ax.computed_zorder = False  # the highlighted lines stay on top of the surface
    ax.plot_surface(x, y, z, cmap="viridis", linewidth=0, antialiased=False, rstride=1, cstride=1, zorder=1)
    if lines:
        jm, im = _mid(z.shape[1]), _mid(z.shape[0])
        ax.plot(x[:, jm], y[:, jm], z[:, jm], color="red", lw=1.2, zorder=3, gid="midspan")
        ax.plot(x[im, :], y[im, :], z[im, :], color="blue", lw=1.2, zorder=3, gid="midchord")
    ax.set_axis_off()
    if zlim is not None:
        ax.set_zlim(*zlim)
    try:
        ax.set_box_aspect((np.ptp(x), np.ptp(y), max(np.ptp(z), 0.3 * np.ptp(x))), zoom=zoom)
    except TypeError:  # pragma: no cover - older matplotlib
        pass
    ax.view_init(elev=25, azim=-60)


def _enlarge(ax, fx=1.3, fy=1.5):
    """Grow an axes about its centre (3-D axes leave wide empty margins around the box)."""
    b = ax.get_position()
    cx, cy = 0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1)
    ax.set_position((cx - 0.5 * fx * b.width, cy - 0.5 * fy * b.height, fx * b.width, fy * b.height))


def _snapshots(ds, spec_window, n):
    """(times, x, y, z, window) at n times over the snapshot window of a run."""
    t = ds["t"].values.astype(float)
    w0, w1 = snapshot_window(t, ds["z_center"].values, spec_window)
    k = np.nonzero((t >= w0 - 1e-9) & (t <= w1 + 1e-9))[0]
    if len(k) == 0:
        k = np.array([len(t) - 1])
    idx = np.unique(k[np.linspace(0, len(k) - 1, min(n, len(k))).round().astype(int)])
    r = ds["r"].isel(t=idx).values.astype(float)
    return t[idx], r[..., 0], r[..., 1], r[..., 2], (w0, w1)


def _midspan(ax, x, z, color_last="red"):
    """Midspan snapshots z(x, y = 0), gray to ``color_last`` (the last time). The z = 0 plane is
    marked by the (fixed) leading and trailing edges."""
    jm = _mid(z.shape[2])
    cols = _grays(len(z))
    for k in range(len(z)):
        last = k == len(z) - 1
        ax.plot(x[k, :, jm], z[k, :, jm], color=color_last if last else cols[k], lw=1.0 if last else 0.6)


def _zero_marks(ax, y0, y1):
    """Small orange lines at z = 0 just outside the side edges y0, y1 (midchord snapshots)."""
    d = 0.08 * (y1 - y0)
    ax.plot([y0 - d, y0], [0, 0], color="orange", lw=0.9, solid_capstyle="butt")
    ax.plot([y1, y1 + d], [0, 0], color="orange", lw=0.9, solid_capstyle="butt")


def _midchord(ax, y, z, color_last="blue"):
    """Midchord snapshots z(x = 0, y), gray to ``color_last``, with the z = 0 plane marked by small
    orange lines beside the side edges (the paper's fig. 4)."""
    im = _mid(z.shape[1])
    cols = _grays(len(z))
    for k in range(len(z)):
        last = k == len(z) - 1
        ax.plot(y[k, im, :], z[k, im, :], color=color_last if last else cols[k], lw=1.0 if last else 0.6)
    _zero_marks(ax, y[-1, im, 0], y[-1, im, -1])


# ----- kinds -----------------------------------------------------------------------------------


def _mosaic_frame(
    runs,
    x,
    y,
    skip=(),
    cell_w=1.6,
    cell_h=1.5,
    left=1.0,
    bottom=0.5,
    top=0.6,
    wspace=0.12,
    hspace=0.25,
    key="",
    legend_rows=0,
):
    """Figure and grid of a mosaic; margins in inches (row labels at the left, column labels, a legend
    of ``legend_rows`` rows and the ``key`` at the bottom, the title at the top). Returns the figure,
    the grid, the columns' x values, the rows' keys, the cells, the row labels and the height (inches)
    under the legend."""
    xs, rks, cells, labels = _grid(runs, x, y, skip)
    nc, nr = max(len(xs), 1), max(len(rks), 1)
    W = left + cell_w * nc + 0.15
    top = max(top, _title_depth(runs.spec, W) + 0.3)  # a title wrapped to several lines
    key_h = (_wrap(key, W)[1] + 0.12) if key else 0.05
    bottom += key_h + 0.2 * legend_rows
    H = top + cell_h * nr + bottom
    fig = plt.figure(figsize=(W, H), dpi=DPI)
    gs = fig.add_gridspec(
        nr,
        nc,
        left=left / W,
        right=1 - 0.15 / W,
        bottom=bottom / H,
        top=1 - top / H,
        wspace=wspace,
        hspace=hspace,
    )
    if key:
        _footer(fig, key, y_in=0.06)
    return fig, gs, xs, rks, cells, labels, key_h


def _label_frame(fig, gs, xs, labels, x, rks, left_in=0.1, below_in=0.08):
    """Column labels (the values of x) under the bottom row, ``below_in`` inches below it, and row
    labels (the other coordinates) ``left_in`` inches left of the first column."""
    W, H = fig.get_figwidth(), fig.get_figheight()
    for c, xv in enumerate(xs):
        b = gs[len(rks) - 1, c].get_position(fig)
        fig.text(
            0.5 * (b.x0 + b.x1), b.y0 - below_in / H, math_value(x, xv), ha="center", va="top", fontsize=8
        )
    for r, lab in enumerate(labels):
        b = gs[r, 0].get_position(fig)
        fig.text(b.x0 - left_in / W, 0.5 * (b.y0 + b.y1), lab, ha="right", va="center", fontsize=8)


def draw_phase_mosaic(runs: _Runs):
    """Per (x, y) cell, from top to bottom: midspan snapshots (gray to red), midchord snapshots (gray
    to blue, small orange lines at z = 0) over a late window, and the 3-D surface at the last of
    them with its midspan and midchord lines in red and blue (the paper's figs. 5, 7, 9, 11)."""
    p = runs.spec["plot"]
    x, y = p["x"], p["y"]
    nsub = 3 if p["surface"] else 2
    ratios = [1.0, 1.0, 1.1][:nsub]
    n = p["n_snapshots"]
    key = (
        f"Each cell, top to bottom: {n} midspan snapshots z(x, y = 0), gray to red at the last "
        f"time; midchord snapshots z(x = 0, y), gray to blue, small orange lines: z = 0"
        + ("; the 3-D surface at the last time, midspan line red, midchord line blue" if p["surface"] else "")
        + ". Snapshots equally spaced over the window t in [t0, t1] of its title "
        f"(window: {p['window']}; auto = between the last two successive extrema of z_center). "
        "Each cell on its own scale (|z|max in its title); lengths in L, t in L/U."
    )
    fig, gs, xs, rks, cells, labels, _ = _mosaic_frame(
        runs,
        x,
        y,
        cell_w=1.7,
        cell_h=0.78 * sum(ratios),
        left=1.7,
        bottom=0.45,
        top=0.55,
        hspace=0.2,
        key=key,
    )
    names = ["midspan\n$z(x)$", "midchord\n$z(y)$", "3-D"][:nsub]
    for r, rk in enumerate(rks):
        sub = GridSpecFromSubplotSpec(nsub, 1, gs[r, 0], hspace=0.1, height_ratios=ratios)
        for k, name in enumerate(names):  # which line of the cell is which, left of the first column
            b = sub[k, 0].get_position(fig)
            fig.text(
                b.x0 - 0.06 / fig.get_figwidth(),
                0.5 * (b.y0 + b.y1),
                name,
                ha="right",
                va="center",
                fontsize=6,
                color="0.3",
            )
        for c, xv in enumerate(xs):
            rows = cells.get((rk, _key(xv)))
            sub = GridSpecFromSubplotSpec(nsub, 1, gs[r, c], hspace=0.1, height_ratios=ratios)
            if not rows:
                continue
            row = rows[0]
            ds = runs.ds(row)
            if not _ok(row) or ds is None:
                _blank(fig.add_subplot(sub[:, 0]), _status_text(row))
                continue
            tt, X, Y, Z, (w0, w1) = _snapshots(ds, p["window"], p["n_snapshots"])
            a1 = fig.add_subplot(sub[0, 0])
            _midspan(a1, X, Z)
            _bare(a1)
            a1.set_title(
                rf"$t\in[{w0:.4g}, {w1:.4g}]$, $|z|_{{\max}}$ = {np.nanmax(np.abs(Z)):.2g}", fontsize=6, pad=2
            )
            a2 = fig.add_subplot(sub[1, 0])
            _midchord(a2, Y, Z)
            _bare(a2)
            for a in (a1, a2):
                a.margins(x=0.03, y=0.1)
            if p["surface"]:
                a3 = fig.add_subplot(sub[2, 0], projection="3d")
                _surface(a3, X[-1], Y[-1], Z[-1], zoom=1.75)
                _enlarge(a3, 1.15, 1.35)
    _label_frame(fig, gs, xs, labels, x, rks, left_in=0.58, below_in=0.14 if p["surface"] else 0.06)
    _suptitle(fig, runs.spec)
    return fig


def _ic_order(v):
    order = list(IC_COLORS)
    return (order.index(v) if v in order else len(order), str(v))


def _series_mosaic(
    runs: _Runs, var: str, curve_by: str | None, normalize: bool, hashes=None, ylabel="", key=""
):
    """Grid of log10|var|(t), one small plot per value of ``curve_by`` in each cell (the paper's
    pairs: skewed in black, symmetric in purple), all on one scale unless ``normalize``."""
    p = runs.spec["plot"]
    x, y = p["x"], p["y"]
    groups = [None]
    if curve_by:
        vals = {_value(r, r["coords"], curve_by) for r in runs.rows}
        if len(vals) > 1:
            groups = sorted(vals, key=_ic_order)
    skip = (curve_by,) if groups != [None] else ()
    ng = len(groups)
    cell_w = 1.5 if ng == 1 else 0.1 + 0.85 * ng
    legend = bool(curve_by) or bool(hashes)
    narrow = 1.7 + cell_w * max(len({_key(r["coords"].get(x)) for r in runs.rows}), 1) < 10.0
    fig, gs, xs, rks, cells, labels, key_h = _mosaic_frame(
        runs,
        x,
        y,
        skip=skip,
        cell_w=cell_w,
        cell_h=1.15,
        left=1.55,
        bottom=0.62,
        top=0.55,
        wspace=0.18,
        hspace=0.22,
        key=key,
        legend_rows=(2 if narrow else 1) if legend else 0,
    )
    t_max = 0.0
    drawn_axes, lo, hi, seen = [], np.inf, -np.inf, []
    for r, rk in enumerate(rks):
        for c, xv in enumerate(xs):
            rows = cells.get((rk, _key(xv)))
            if not rows:
                continue
            sub = GridSpecFromSubplotSpec(1, ng, gs[r, c], wspace=0.06)
            cell_axes, cell_lo, cell_hi = [], np.inf, -np.inf
            for g, gv in enumerate(groups):
                mine = [row for row in rows if gv is None or _match(_value(row, row["coords"], curve_by), gv)]
                ax = fig.add_subplot(sub[0, g])
                _bare(ax)
                failed = []
                drawn = 0
                for k, row in enumerate(mine):
                    ds = runs.ds(row)
                    if not _ok(row) or ds is None or var not in ds:
                        failed.append(_status_text(row))
                        continue
                    t = ds["t"].values.astype(float)
                    v = np.abs(ds[var].values.astype(float))
                    with np.errstate(divide="ignore"):
                        lv = np.log10(v)
                    lv[~np.isfinite(lv)] = np.nan
                    cv = _field(row, curve_by, ds) if curve_by else None
                    if curve_by and cv not in seen:
                        seen.append(cv)
                    color = IC_COLORS.get(cv, f"C{k}") if curve_by else "black"
                    ax.plot(t, lv, color=color, lw=0.7, gid=f"{var}:{cv}" if curve_by else var)
                    if len(t):
                        t_max = max(t_max, float(t[-1]))
                    if np.isfinite(lv).any():
                        cell_lo, cell_hi = min(cell_lo, np.nanmin(lv)), max(cell_hi, np.nanmax(lv))
                    drawn += 1
                if failed:
                    ax.text(
                        0.5,
                        0.5,
                        "\n".join(failed),
                        ha="center",
                        va="center",
                        fontsize=6,
                        color="crimson",
                        transform=ax.transAxes,
                    )
                if hashes and g == 0:  # the pair's hash marks, across the left edge of its first plot
                    w_in = ax.get_position().width * fig.get_figwidth()
                    for level, col in hashes:
                        ax.plot(
                            [-0.06 / w_in, 0.06 / w_in],
                            [level, level],
                            color=col,
                            lw=1.4,
                            clip_on=False,
                            transform=ax.get_yaxis_transform(),
                            solid_capstyle="butt",
                            gid=f"hash:{level:g}",
                        )
                if r == len(rks) - 1:
                    ax.set_xlabel(T_LABEL, fontsize=6, labelpad=1)
                cell_axes.append((ax, r, c, g, drawn))
            if normalize and np.isfinite(cell_lo):
                pad = 0.05 * max(cell_hi - cell_lo, 1e-3)
                for ax, *_ in cell_axes:
                    ax.set_ylim(cell_lo - pad, cell_hi + pad)
            lo, hi = min(lo, cell_lo), max(hi, cell_hi)
            drawn_axes += cell_axes
    if not normalize and np.isfinite(lo):
        levels = [lv for lv, _ in hashes or []]
        lo, hi = min([lo, *[lv - 1 for lv in levels]]), max([hi, *[lv + 0.3 for lv in levels]])
        for ax, *_ in drawn_axes:
            ax.set_ylim(lo - 0.04 * (hi - lo), hi + 0.04 * (hi - lo))
    for ax, r, c, g, _drawn in drawn_axes:
        if t_max > 0:
            ax.set_xlim(0.0, t_max)
        if r == len(rks) - 1:  # time axis under the bottom row
            ticks = matplotlib.ticker.MaxNLocator(3, integer=True).tick_values(0.0, t_max or 1.0)
            if ng > 1:  # side by side plots: no label at the shared edge
                ticks = [v for v in ticks if v <= 0.8 * (t_max or 1.0)]
            ax.set_xticks(ticks)
            ax.tick_params(axis="x", labelsize=5.5, length=2, pad=1)
        if c == 0 and g == 0 and not normalize:  # the scale at the left of the first column
            if hashes:
                ax.set_yticks([lv for lv, _ in hashes])
                for lab, (_, col) in zip(ax.get_yticklabels(), hashes):
                    lab.set_color(col)
            else:
                ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
            ax.tick_params(axis="y", labelsize=5.5, length=0, pad=8)
        if c == 0 and g == 0:
            ax.set_ylabel(ylabel, fontsize=6, labelpad=1)
    _label_frame(fig, gs, xs, labels, x, rks, left_in=0.45, below_in=0.32)
    if legend:
        from matplotlib.lines import Line2D

        shown = sorted(seen, key=_ic_order)
        handles = [Line2D([], [], color=IC_COLORS.get(gv, "C0"), lw=1.2) for gv in shown]
        names = [f"{gv} initial condition" + (" (asymmetric)" if gv == "skewed" else "") for gv in shown]
        for level, col in hashes or []:
            handles.append(Line2D([], [], color=col, lw=1.6))
            names.append(f"hash mark: {ylabel} = {level:g}")
        fig.legend(
            handles,
            names,
            loc="lower center",
            ncol=2 if narrow else len(names),
            fontsize=7,
            frameon=False,
            bbox_to_anchor=(0.5, key_h / fig.get_figheight()),
            borderaxespad=0.1,
        )
    _suptitle(fig, runs.spec)
    return fig


def draw_zasymm_mosaic(runs: _Runs):
    """log10|z_asymm(t)| per (x, y) cell, a pair of plots for the skewed (asymmetric; black) and the
    symmetric (purple) initial condition, green and orange hash marks at -7 and 0 (bottom of the
    paper's figs. 5, 7, 9, 11)."""
    return _series_mosaic(
        runs,
        "z_asymm",
        "ic",
        normalize=False,
        hashes=[(-7, "green"), (0, "orange")],
        ylabel=LOG_ZASYMM,
        key="z_asymm = int |z - z_refl| / int |z| over the membrane, z_refl: z reflected "
        "in the midspan plane (0 for a spanwise-symmetric shape). All plots on one scale.",
    )


def draw_zcenter_mosaic(runs: _Runs):
    """log10|z_center(t)| per (x, y) cell, each on its own vertical range when ``normalize`` (the
    paper's fig. 20)."""
    norm = runs.spec["plot"]["normalize"]
    return _series_mosaic(
        runs,
        "z_center",
        None,
        normalize=norm,
        ylabel=LOG_ZCENTER,
        key="Each cell scaled to its own range of log10|z_center| over the time shown."
        if norm
        else "All plots on one scale.",
    )


MARKERS = {
    "divergence": dict(marker="o", color="gray", ms=5, ls="none"),
    "flutter_divergence": dict(marker="^", color="purple", ms=6, ls="none"),
    "flutter": dict(marker="v", color="darkorange", ms=6, ls="none"),
    "oscillatory_irregular": dict(marker="^", mfc="none", mec="purple", ms=6, ls="none"),
    "stable": dict(marker="o", mfc="none", mec="0.75", ms=3, ls="none"),
    "neutral": dict(marker="s", mfc="none", mec="0.4", ms=4, ls="none"),
    "undetermined": dict(marker="s", mfc="none", mec="0.4", ms=4, ls="none"),
}
LINE_STYLES = [
    dict(marker="*", color="tab:blue", ms=7),
    dict(marker="D", color="tab:orange", ms=4),
    dict(marker="v", color="tab:green", ms=5),
    dict(marker="P", color="tab:red", ms=5),
]


def stability_bracket(points):
    """[(x, y_unstable, y_stable)]: per x, the largest unstable y below the smallest stable y
    above it (stable at large y, e.g. pretension) -- the boundary lies between the two, and the
    grid says no more than that. x values without such a pair are left out."""
    out = []
    for xv in sorted({p[0] for p in points}):
        col = sorted((p[1], p[2]) for p in points if p[0] == xv and p[2] in ("stable", "unstable"))
        st = [yv for yv, s in col if s == "stable"]
        un = [yv for yv, s in col if s == "unstable"]
        if not st or not un:
            continue
        above = [yv for yv in st if yv > max(un)]
        if not above:
            continue
        ymin_st = min(above)
        below = max(yv for yv in un if yv < ymin_st)
        out.append((xv, below, ymin_st))
    return out


def stability_boundary(points):
    """[(x, y_boundary)]: per x, the geometric mean of the bracket of :func:`stability_bracket`
    (a point estimate; the maps draw the bracket itself)."""
    return [
        (xv, math.sqrt(lo * hi) if lo > 0 and hi > 0 else 0.5 * (lo + hi))
        for xv, lo, hi in stability_bracket(points)
    ]


def _crossing_rows(lines):
    """(coords, crossing) of every successful crossing of the eigen lines (dict id -> result)."""
    out = []
    for res in (lines or {}).values():
        for c in res["crossings"]:
            if c.get("status") == "ok":
                out.append((c["coords"], c))
    return out


def _root_boundary(lines, panel_coords, pk, cb, group, x):
    """[(x, y_critical)] of an eigen stability map panel and colour group: per line the largest
    crossing (stable above it), sorted by x."""
    best = {}
    for coords, c in _crossing_rows(lines):
        if tuple(_key(coords.get(k)) for k in panel_coords) != pk:
            continue
        if cb and coords.get(cb) != group:
            continue
        xv = coords.get(x)
        if xv is not None and c["critical"] > best.get(xv, -math.inf):
            best[xv] = c["critical"]
    return sorted(best.items())


def _grid_values(runs: _Runs, key: str) -> list:
    vals = []
    for r in runs.rows:
        v = r["coords"].get(key)
        if isinstance(v, (int, float)) and v > 0 and _key(v) not in [_key(u) for u in vals]:
            vals.append(v)
    return sorted(vals)


def _pad_log(ax, axis: str, values, frac=0.5):
    """Limits of a log axis: the values, padded by ``frac`` of their smallest step (0.15 decades
    for a single value)."""
    v = np.log10(np.asarray(sorted(values), float))
    if not len(v):
        return
    step = np.min(np.diff(v)) if len(v) > 1 else 0.3
    lo, hi = 10 ** (v[0] - frac * step), 10 ** (v[-1] + frac * step)
    (ax.set_xlim if axis == "x" else ax.set_ylim)(lo, hi)


def _map_figure(runs: _Runs, n_panels: int, legend_rows_guess: int = 2):
    """Figure and axes of a stability map / boundary: panels of 3.6 x 3.0 inches (at least 4.8
    inches wide in all), the wrapped title on top. Returns (fig, axes, ncol, title depth)."""
    ncol = min(max(n_panels, 1), 3)
    nrow = math.ceil(max(n_panels, 1) / ncol)
    W = max(3.6 * ncol, 4.8)
    depth = _title_depth(runs.spec, W)
    H = depth + 3.0 * nrow + 0.25 * legend_rows_guess + 0.3
    fig, axes = plt.subplots(nrow, ncol, figsize=(W, H), dpi=DPI, squeeze=False)
    return fig, axes, ncol, depth


def _finish_map(fig, runs, handles, labels, depth, max_ncol, legend_guess_in=0.5):
    """Legend under the panels (as many columns as fit), the title on top, the panels between;
    the figure's height follows the legend's (``legend_guess_in``: what :func:`_map_figure`
    reserved for it)."""
    leg, leg_h = legend_below(fig, handles, labels, fontsize=7, max_ncol=max_ncol)
    if leg is not None:
        leg.remove()
        fig.set_figheight(fig.get_figheight() - legend_guess_in + leg_h)
        leg, leg_h = legend_below(fig, handles, labels, fontsize=7, max_ncol=max_ncol)
    layout_with_title(fig, depth, leg_h + 0.1)  # before the title: tight_layout would count it twice
    _suptitle(fig, runs.spec)


def draw_stability_boundary(runs: _Runs):
    """Critical y (T0) against x (R1) from the eigen lines, one curve per color_by group and one
    panel per other coordinate; marker by the crossing's kind (divergence: dot, flutter:
    triangle), every crossing of a line drawn (the largest joined, broken where a line has
    none). Ticks at the scanned x values; y in plain numbers when it spans less than two
    decades."""
    from matplotlib.lines import Line2D

    p = runs.spec["plot"]
    x, y, cb = p["x"], p["y"], p["color_by"]
    crossings = _crossing_rows(runs.lines)
    panel_coords = [c for c in runs.spec["coords"] if c not in (x, y, cb)]
    panels = []
    for coords, _ in crossings:
        pk = tuple(_key(coords.get(c)) for c in panel_coords)
        if pk not in panels:
            panels.append(pk)
    groups = list(dict.fromkeys(coords.get(cb) if cb else None for coords, _ in crossings))
    fig, axes, ncol, depth = _map_figure(runs, len(panels))
    xs_all = _grid_values(runs, x)
    kinds = set()
    for ip, pk in enumerate(panels or [()]):
        ax = axes[ip // ncol][ip % ncol]
        for ig, g in enumerate(groups):
            style = LINE_STYLES[ig % len(LINE_STYLES)]
            curve = dict(_root_boundary(runs.lines, panel_coords, pk, cb, g, x))
            if curve:
                bx = xs_all or sorted(curve)
                by = [curve.get(_key(v), curve.get(v, np.nan)) for v in bx]
                ax.plot(
                    bx, by, lw=1.2, color=style["color"], label=f"critical {y}, {g}" if g else f"critical {y}"
                )
            for coords, c in crossings:
                if tuple(_key(coords.get(k)) for k in panel_coords) != pk or (cb and coords.get(cb) != g):
                    continue
                kinds.add(c["crossing"])
                ax.plot(
                    coords.get(x),
                    c["critical"],
                    ls="none",
                    color=style["color"],
                    marker="o" if c["crossing"] == "divergence" else "^",
                    ms=4,
                )
        if not crossings:
            _blank(ax, "no crossing in the scanned range")
            continue
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(symbol(x), fontsize=9)
        ax.set_ylabel(f"critical {symbol(y)}", fontsize=9)
        if xs_all:
            _pad_log(ax, "x", xs_all, 0.3)
            log_axis(ax.xaxis, xs_all)
        ax.margins(y=0.12)
        ax.autoscale_view(scalex=False)
        log_axis(ax.yaxis)
        ax.set_title(", ".join(math_value(c, v) for c, v in zip(panel_coords, pk)), fontsize=8)
    for k in range(len(panels or [()]), axes.size):
        axes.flat[k].set_axis_off()
    handles, labels = [], []
    for ax in axes.ravel():
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    for kind, marker in (("divergence", "o"), ("flutter", "^")):
        if kind in kinds:
            handles.append(Line2D([], [], ls="none", marker=marker, color="0.3", ms=4))
            labels.append(f"{kind} crossing")
    _finish_map(fig, runs, handles, labels, depth, max_ncol=2 * ncol)
    return fig


def draw_stability_map(runs: _Runs):
    """Stable / unstable points on x (R1) and y (T0), the marker by the type of instability, one
    colour group per ``color_by`` value (side by side), one panel per other coordinate, and the
    boundary where the data resolve it: with the eigen engine the root-found critical y of each
    line (joined, broken where a line has none); from time-domain runs only the bracket between
    the last unstable and the first stable grid value, as a bar (the grid says no more)."""
    p = runs.spec["plot"]
    x, y, cb = p["x"], p["y"], p["color_by"]
    panel_coords = [
        c for c in runs.spec["coords"] if c not in (x, y, cb) and c not in (p.get("select") or {})
    ]
    panels, groups = [], []
    for r in runs.rows:
        pk = tuple(_key(r["coords"].get(c)) for c in panel_coords)
        if pk not in panels:
            panels.append(pk)
        g = r["coords"].get(cb, r.get(cb)) if cb else None
        if g not in groups:
            groups.append(g)
    fig, axes, ncol, depth = _map_figure(runs, len(panels))
    xs_all, ys_all = _grid_values(runs, x), _grid_values(runs, y)
    used_labels = set()
    for ip, pk in enumerate(panels):
        ax = axes[ip // ncol][ip % ncol]
        sel = [r for r in runs.rows if tuple(_key(r["coords"].get(c)) for c in panel_coords) == pk]
        for ig, g in enumerate(groups):
            rows = [r for r in sel if (r["coords"].get(cb, r.get(cb)) if cb else None) == g]
            shift = 10 ** (0.06 * (ig - (len(groups) - 1) / 2)) if len(groups) > 1 else 1.0
            pts = []
            for r in rows:
                xv, yv = r["coords"].get(x), r["coords"].get(y)
                stab = r.get("stability") or "undetermined"
                kind = r.get("instability") if stab == "unstable" else stab
                kind = kind if kind in MARKERS else "undetermined"
                lab = kind.replace("_", " ")
                ax.plot(xv * shift, yv, label=None if lab in used_labels else lab, **MARKERS[kind])
                used_labels.add(lab)
                st = r.get("status")
                if st != "ok":
                    lab2 = f"failed: {st}"
                    ax.plot(
                        xv * shift,
                        yv,
                        marker="x",
                        color="crimson",
                        ms=6,
                        ls="none",
                        label=None if lab2 in used_labels else lab2,
                    )
                    used_labels.add(lab2)
                pts.append((xv, yv, stab))
            style = LINE_STYLES[ig % len(LINE_STYLES)]
            name = f" {g}" if g is not None else ""
            if runs.lines is not None:
                bnd = dict(_root_boundary(runs.lines, panel_coords, pk, cb, g, x))
                if bnd:
                    bx = xs_all or sorted(bnd)
                    by = [bnd.get(_key(v), bnd.get(v, np.nan)) for v in bx]
                    ax.plot(bx, by, lw=1.2, label=f"boundary{name} (root-found)", **style)
            else:
                lab3 = f"boundary{name} lies in this bracket"
                for xv, lo, hi in stability_bracket(pts):
                    ax.plot(
                        [xv * shift, xv * shift],
                        [lo, hi],
                        color=style["color"],
                        lw=5,
                        alpha=0.35,
                        solid_capstyle="butt",
                        label=None if lab3 in used_labels else lab3,
                        gid="bracket",
                    )
                    used_labels.add(lab3)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(symbol(x), fontsize=9)
        ax.set_ylabel(symbol(y), fontsize=9)
        if xs_all:
            _pad_log(ax, "x", xs_all)
            log_axis(ax.xaxis, xs_all)
        if ys_all:
            _pad_log(ax, "y", ys_all)
            log_axis(ax.yaxis, ys_all)
        ax.set_title(", ".join(math_value(c, v) for c, v in zip(panel_coords, pk)), fontsize=8)
    for k in range(len(panels), axes.size):
        axes.flat[k].set_axis_off()
    handles, labels = [], []
    for ax in axes.ravel():
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    _finish_map(fig, runs, handles, labels, depth, max_ncol=3 * ncol)
    return fig


def _colour_windows(spec, t_end):
    if isinstance(spec, int):
        edges = np.linspace(0.0, t_end, spec + 1)
        return [(float(a), float(b)) for a, b in zip(edges[:-1], edges[1:])]
    return [(float(a), float(b)) for a, b in spec]


def draw_detail(runs: _Runs):
    """One column per run (the paper's figs. 4, 6, 8, 10, 12-16): midspan (left) and midchord (right)
    snapshots overlaid at the top and arrayed below with increasing time, gray darkening to red and
    blue at the last time (small orange lines: z = 0 beside the midchord snapshots); z_center(t) with
    the snapshot window between green lines; colour plots of <z>_c(alpha2, t) over time windows."""
    p = runs.spec["plot"]
    rows = runs.rows
    n = max(len(rows), 1)
    ns = p["n_snapshots"]
    cw = p["colour_windows"]
    nwin = cw if isinstance(cw, int) else len(cw)
    heights = [1.6] + [0.45] * ns + [1.1, 1.2]
    H = sum(heights) + 2.0
    W = max(3.6 * n, 4.8)
    top_in = max(0.75, _title_depth(runs.spec, W) + 0.45)
    fig = plt.figure(figsize=(W, H - 0.75 + top_in), dpi=DPI)
    H = fig.get_figheight()
    outer = fig.add_gridspec(  # the right margin holds the last colour bar's label
        1, n, left=0.06 if n > 1 else 0.12, right=1 - 0.5 / W, top=1 - top_in / H, bottom=0.85 / H, wspace=0.3
    )
    for c, row in enumerate(rows):
        col = GridSpecFromSubplotSpec(len(heights), 1, outer[0, c], height_ratios=heights, hspace=0.45)
        head = fig.add_subplot(col[0, 0])
        head.set_title(_label(row["coords"]), fontsize=7, pad=12)
        ds = runs.ds(row)
        if not _ok(row) or ds is None:
            _blank(head, _status_text(row))
            continue
        head.set_axis_off()
        top = GridSpecFromSubplotSpec(1, 2, col[0, 0], wspace=0.3)
        tt, X, Y, Z, (w0, w1) = _snapshots(ds, p["window"], p["n_overlay"])
        a = fig.add_subplot(top[0, 0])
        _midspan(a, X, Z)
        b = fig.add_subplot(top[0, 1])
        _midchord(b, Y, Z)
        for ax, name, xl in ((a, "midspan", "$x$"), (b, "midchord", "$y$")):
            ax.margins(x=0.03, y=0.08)
            ax.set_title(name, fontsize=6.5, pad=2)
            ax.set_xlabel(xl, fontsize=6, labelpad=0)
            ax.set_ylabel("$z$", fontsize=6, labelpad=0)
            ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
            ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
            ax.tick_params(labelsize=5, length=2, pad=1)
        lim_a, lim_b = a.get_ylim(), b.get_ylim()  # the arrayed snapshots share the overlays' scales
        xlim_a, xlim_b = a.get_xlim(), b.get_xlim()
        t_all = ds["t"].values.astype(float)
        ka = np.nonzero((t_all >= w0 - 1e-9) & (t_all <= w1 + 1e-9))[0]
        ka = (
            np.unique(ka[np.linspace(0, len(ka) - 1, min(ns, len(ka))).round().astype(int)])
            if len(ka)
            else ka
        )
        r_arr = ds["r"].isel(t=ka).values.astype(float) if len(ka) else None
        for k in range(ns):
            sub = GridSpecFromSubplotSpec(1, 2, col[1 + k, 0], wspace=0.3)
            a = fig.add_subplot(sub[0, 0])
            b = fig.add_subplot(sub[0, 1])
            _bare(a)
            _bare(b)
            if r_arr is None or k >= len(r_arr):
                a.set_axis_off()
                b.set_axis_off()
                continue
            last = k == len(r_arr) - 1
            shade = _grays(len(r_arr) + 1)[min(k, len(r_arr) - 1)]
            jm, im = _mid(r_arr.shape[2]), _mid(r_arr.shape[1])
            a.plot(r_arr[k, :, jm, 0], r_arr[k, :, jm, 2], color="red" if last else shade, lw=0.9)
            b.plot(r_arr[k, im, :, 1], r_arr[k, im, :, 2], color="blue" if last else shade, lw=0.9)
            _zero_marks(b, r_arr[k, im, 0, 1], r_arr[k, im, -1, 1])
            a.set_ylim(*lim_a)
            b.set_ylim(*lim_b)
            a.set_xlim(*xlim_a)
            b.set_xlim(*xlim_b)
            a.set_ylabel(
                f"$t$ = {t_all[ka[k]]:.4g}", rotation=0, fontsize=5, ha="right", va="center", labelpad=2
            )
        az = fig.add_subplot(col[1 + ns, 0])
        az.plot(t_all, ds["z_center"].values, color="black", lw=0.6)
        az.axvline(w0, color="green", lw=0.8)
        az.axvline(w1, color="green", lw=0.8)
        az.set_xlim(t_all[0], t_all[-1])
        az.set_ylabel(ZCENTER, fontsize=6.5, labelpad=1)
        az.set_xlabel(T_LABEL, fontsize=6.5, labelpad=1)
        az.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
        az.tick_params(labelsize=5.5, length=2, pad=1)
        wins = _colour_windows(cw, float(t_all[-1]))
        sub = GridSpecFromSubplotSpec(1, nwin, col[2 + ns, 0], wspace=0.15)
        zc = ds["zc_mean"].values.astype(float)
        a2 = ds["alpha2"].values if "alpha2" in ds.coords else np.linspace(-1, 1, zc.shape[1])
        finite = zc[np.isfinite(zc)]
        vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
        axes, im_ = [], None
        for k, (u0, u1) in enumerate(wins):
            ax = fig.add_subplot(sub[0, k])
            axes.append(ax)
            m = (t_all >= u0 - 1e-9) & (t_all <= u1 + 1e-9)
            if m.sum() >= 2:
                im_ = ax.pcolormesh(
                    t_all[m], a2, zc[m].T, shading="nearest", cmap="viridis", vmin=vmin, vmax=vmax
                )
            ax.set_xlabel(rf"$t\in[{u0:.4g}, {u1:.4g}]$", fontsize=5.5, labelpad=1)
            ax.set_xticks([])
            ax.tick_params(labelsize=5, length=2, pad=1)
            if k:
                ax.set_yticks([])
            else:
                ax.set_ylabel(r"$\alpha_2$", fontsize=6.5, labelpad=1)
        if im_ is not None:
            cb = fig.colorbar(im_, ax=axes, fraction=0.05, pad=0.02)
            cb.ax.tick_params(labelsize=5)
            cb.set_label(ZC_MEAN, fontsize=6.5, labelpad=2)
    _footer(
        fig,
        f"Snapshots: {p['n_overlay']} overlaid, {ns} arrayed with increasing time downwards, "
        "equally spaced between the green lines of z_center(t) (window: "
        f"{p['window']}; auto = between the last two successive extrema of z_center); "
        "midspan z(x, y = 0), midchord z(x = 0, y), gray darkening to red and blue at the last "
        "time, small orange lines: z = 0. <z>_c: the chordwise average of z. Lengths in L, "
        "t in L/U.",
        y_in=0.08,
    )
    _suptitle(fig, runs.spec)
    return fig


def draw_ic_comparison(runs: _Runs):
    """One row per run: 3-D snapshots from left to right with increasing time, t and
    Delta z = z_max - z_min at the top of each (the paper's figs. 2, 3; the poster of a movie)."""
    p = runs.spec["plot"]
    rows = runs.rows
    times = p["times"]
    nt = times if isinstance(times, int) else len(times)
    nr = max(len(rows), 1)
    W = 1.6 * nt + 1.5
    top_in = max(0.55, _title_depth(runs.spec, W) + 0.32)  # the snapshots' t, dz above the first row
    H = 1.7 * nr + 0.45 + top_in
    fig = plt.figure(figsize=(W, H), dpi=DPI)
    gs = fig.add_gridspec(
        nr,
        nt + 1,
        width_ratios=[1.0] + [1.6] * nt,
        left=0.01,
        right=0.99,
        top=1 - top_in / H,
        bottom=0.4 / H,
        wspace=0.02,
        hspace=0.35,
    )
    for r, row in enumerate(rows):
        lab = fig.add_subplot(gs[r, 0])
        lab.set_axis_off()
        lab.text(
            0.95,
            0.5,
            _label(row["coords"]).replace(", ", "\n"),
            ha="right",
            va="center",
            fontsize=7.5,
            transform=lab.transAxes,
        )
        ds = runs.ds(row)
        if not _ok(row) or ds is None:
            _blank(fig.add_subplot(gs[r, 1:]), _status_text(row))
            continue
        t = ds["t"].values.astype(float)
        want = np.linspace(t[0], t[-1], nt) if isinstance(times, int) else np.asarray(times, float)
        idx = [int(np.argmin(np.abs(t - w))) for w in want]
        R = ds["r"].isel(t=idx).values.astype(float)
        for k in range(len(idx)):
            ax = fig.add_subplot(gs[r, 1 + k], projection="3d")
            z = R[k, ..., 2]
            _surface(ax, R[k, ..., 0], R[k, ..., 1], z, lines=False)
            ax.set_title(f"$t$ = {t[idx[k]]:.4g}\n$\\Delta z$ = {np.ptp(z):.3g}", fontsize=7, pad=-2)
    _footer(
        fig,
        "Delta z = z_max - z_min of each snapshot; colour: z, each snapshot on its own scale; "
        "t in L/U, lengths in L.",
        y_in=0.08,
    )
    _suptitle(fig, runs.spec)
    return fig


def _clusters(xs, ys, lx, ly, near=(0.06, 0.07)):
    """Groups of point indices within ``near`` (fractions of the axes' log ranges ``lx``, ``ly``)
    of the group's first point, in order of x."""
    order = np.argsort(xs)
    groups: list[list[int]] = []
    for k in order:
        for g in groups:
            dx = abs(math.log10(xs[k] / xs[g[0]])) / max(lx, 1e-12)
            dy = abs(math.log10(ys[k] / ys[g[0]])) / max(ly, 1e-12)
            if dx < near[0] and dy < near[1]:
                g.append(int(k))
                break
        else:
            groups.append([int(k)])
    return groups


def draw_accuracy(runs: _Runs):
    """Error against wall time per point (rows) and measure (columns), log-log; every variant
    numbered (the key under the figure gives each number's variant; runs that land on the same
    spot share one label), the Pareto front joined, the reference's wall time dashed
    (solver.study.accuracy)."""
    import pandas as pd
    from matplotlib.lines import Line2D

    from .accuracy import MEASURES, error_table

    table = pd.DataFrame([{k: v for k, v in r.items() if k != "coords"} for r in runs.rows])
    df = error_table(runs.spec, table, lambda rid: runs.store_of(rid))
    points = list(dict.fromkeys(df["point"]))
    coords_of = {}  # the point's label in error_table -> its coordinates (for a mathtext title)
    for _, coords in runs.spec["runs"]:
        c = {k: v for k, v in coords.items() if k != "variant"}
        lab = (
            ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in c.items()) or "case"
        )
        coords_of.setdefault(lab, c)
    variants = list(dict.fromkeys(df["variant"]))
    number = {v: k + 1 for k, v in enumerate(variants)}
    measures = [m for m in MEASURES if np.isfinite(df[f"err_{m}"]).any()] or list(MEASURES[:1])
    W = max(3.3 * len(measures), 4.8)
    key = (
        "Variants: "
        + "; ".join(f"{number[v]} {v}" for v in variants)
        + ". Errors relative to the reference run of the point; wall time of one run."
    )
    key_text, key_h = _wrap(key, W, 6.5)
    depth = _title_depth(runs.spec, W)
    H = depth + 3.0 * len(points) + key_h + 0.5
    fig, axes = plt.subplots(len(points), len(measures), squeeze=False, figsize=(W, H), dpi=DPI)
    for i, point in enumerate(points):
        sub = df[df["point"] == point]
        ref = sub[sub["reference"]]
        for j, m in enumerate(measures):
            ax = axes[i, j]
            e, w = sub[f"err_{m}"].to_numpy(float), sub["wall_time"].to_numpy(float)
            ok = np.isfinite(e) & np.isfinite(w)
            if not ok.any():
                _blank(ax, f"{m}: not applicable")
                continue
            e = np.maximum(e, 1e-16)
            ax.loglog(w[ok], e[ok], "o", color="tab:blue", ms=4)
            front = sub[f"pareto_{m}"].to_numpy(bool) & ok
            order = np.argsort(w[front])
            ax.loglog(w[front][order], e[front][order], "-", color="tab:red", lw=1)
            if len(ref) and np.isfinite(ref["wall_time"].iloc[0]):
                ax.axvline(ref["wall_time"].iloc[0], color="gray", ls="--", lw=0.8)
            ax.margins(x=0.12, y=0.15)
            ax.autoscale_view()
            x0, x1 = ax.get_xlim()
            y0, y1 = ax.get_ylim()
            # decades spanned (at least a tiny one: equal wall times give a zero-width axis)
            lx, ly = max(math.log10(x1 / x0), 1e-9), max(math.log10(y1 / y0), 1e-9)
            ww, ee, labs = w[ok], e[ok], sub["variant"].to_numpy()[ok]
            for g in _clusters(ww, ee, lx, ly):
                k = g[0]
                text = ",".join(str(number[labs[q]]) for q in sorted(g, key=lambda q: number[labs[q]]))
                right = math.log10(ww[k] / x0) / lx > 0.7  # near the right edge: the label to the left
                ax.annotate(
                    text,
                    (ww[k], ee[k]),
                    fontsize=6,
                    xytext=(-3, 3) if right else (3, 3),
                    textcoords="offset points",
                    ha="right" if right else "left",
                    gid="variant-label",
                )
            log_axis(ax.xaxis, labelsize=7)
            log_axis(ax.yaxis, labelsize=7)
            ax.set_xlabel("wall time (s)", fontsize=7)
            ax.set_ylabel(f"relative error: {m}", fontsize=7)
            ax.set_title(_label(coords_of.get(point, {})) or point, fontsize=7.5)
    handles = [Line2D([], [], color="tab:red", lw=1), Line2D([], [], color="gray", ls="--", lw=0.8)]
    fig.text(0.5, 0.06 / H, key_text, ha="center", va="bottom", fontsize=6.5, color="0.25")
    leg, leg_h = legend_below(fig, handles, ["Pareto front", "wall time of the reference"], y_in=key_h + 0.1)
    layout_with_title(fig, depth, key_h + leg_h + 0.15)
    _suptitle(fig, runs.spec)
    return fig


VERDICT_COLORS = {
    "agree": "#b7e4b0",
    "agree: coexisting attractor": "#dcf0c8",
    "disagree": "#f4b6b6",
    "disagree: no such attractor": "#e08a8a",
    "not computed": "#dddddd",
}


def draw_paper_check(runs: _Runs, checks=None):
    """The verdict table of a paper_check scene: one line per checked expectation (claim,
    quantity, expected, measured, verdict coloured green / red / gray; the attractor verdicts
    pale green and dark red, with the attractor's id), the counts in the title.
    ``checks``: its rows of results/tables/paper_check.csv (computed from the runs when None)."""
    import pandas as pd

    from .paper_check import check_scene, verdict_counts

    if checks is None:
        table = pd.DataFrame([{k: v for k, v in r.items() if k != "coords"} for r in runs.rows])
        checks = pd.DataFrame(check_scene(runs.spec, table, runs.store_of))
    checks = checks[checks["scene"] == runs.spec["name"]] if len(checks) else checks
    n = max(len(checks), 1)
    height = 0.8 + 0.2 * (n + 1)
    fig = plt.figure(figsize=(12.0, height))
    ax = fig.add_axes((0.01, 0.1 / height, 0.98, (height - 0.8) / height))
    ax.set_axis_off()
    if not len(checks):
        _blank(ax, "no claims")
        _suptitle(fig, runs.spec)
        return fig

    def short(s, w):
        s = "" if s is None or (isinstance(s, float) and math.isnan(s)) else str(s)
        return s if len(s) <= w else s[: w - 1] + "\u2026"

    cols = ["claim", "fig.", "quantity", "expected", "measured", "verdict", "resolution"]
    cells, colours = [], []
    for r in checks.to_dict("records"):
        verdict = r["verdict"] if r["status"] == "ok" else f"not computed ({r['status']})"
        att = r.get("attractor")
        if isinstance(att, str) and att:
            verdict = f"{verdict} {att}"
        cells.append(
            [
                short(r["claim_id"], 28),
                short(r["figure"], 4),
                short(r["quantity"], 14),
                short(r["expected"], 52),
                short(r["measured"], 44),
                verdict,
                short(r["resolution"], 20),
            ]
        )
        colours.append(["white"] * 5 + [VERDICT_COLORS.get(r["verdict"], "white"), "white"])
    tab = ax.table(
        cellText=cells,
        colLabels=cols,
        cellColours=colours,
        bbox=(0, 0, 1, 1),
        cellLoc="left",
        colWidths=[0.15, 0.035, 0.085, 0.26, 0.22, 0.15, 0.1],
    )
    tab.auto_set_font_size(False)
    tab.set_fontsize(6.5)
    counts = verdict_counts(checks)
    title = runs.spec["plot"].get("title") or runs.spec["name"]
    desc = f" -- {runs.spec['description']}" if runs.spec.get("description") else ""
    # the attractor verdicts are counted where the table has any (a census: solver.study.paper_check)
    shown = [v for v, n in counts.items() if n or v in ("agree", "disagree", "not computed")]
    fig.suptitle(f"{title}{desc}\n" + ", ".join(f"{v} {counts[v]}" for v in shown), fontsize=9)
    return fig


def draw_attractors(runs):
    """An attractors scene: drawn by solver.study.attractor_figures from ``runs.attractors``
    (results/tables/attractors.csv and the cells' engine results; draw_scene's ``attractors``)."""
    from .attractor_figures import draw_attractor_scene

    return draw_attractor_scene(runs.spec, runs.store_of, runs.attractors)


DRAW = {
    "accuracy": draw_accuracy,
    "attractors": draw_attractors,
    "paper_check": draw_paper_check,
    "phase_mosaic": draw_phase_mosaic,
    "zasymm_mosaic": draw_zasymm_mosaic,
    "stability_map": draw_stability_map,
    "stability_boundary": draw_stability_boundary,
    "zcenter_mosaic": draw_zcenter_mosaic,
    "detail": draw_detail,
    "ic_comparison": draw_ic_comparison,
    "movie": draw_ic_comparison,  # the poster of a movie scene
}
assert set(DRAW) == set(KINDS)


def draw_scene(spec: dict, table, store_of, out=None, checks=None, lines=None, attractors=None):
    """Draw the figure of a scene.

    spec: :meth:`solver.study.scenes.Scene.spec` (name, kind, description, plot, coords, runs);
    table: pandas DataFrame of outcome rows (``run_id`` + outcome columns), e.g. the scene table;
    store_of: run_id -> path of its store; out: PNG path (written) -- the figure is returned;
    checks: for a paper_check scene, the rows of results/tables/paper_check.csv (DataFrame;
    computed from the runs when None); lines: for an eigen scene, line id -> the result of
    solver.study.stability_scene.compute_line (the root-found boundary); attractors: for an
    attractors scene, solver.study.attractor_figures.load_inputs of its table and cells.
    """
    # a stability_boundary table has one row per crossing, not per point: drawn from the lines
    runs = _Runs(spec, None if spec["kind"] == "stability_boundary" else table, store_of)
    runs.lines = lines if "lines" in spec else None
    runs.attractors = attractors
    if spec["kind"] == "paper_check":
        fig = draw_paper_check(runs, checks)
    else:
        fig = DRAW[spec["kind"]](runs)
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=DPI)
        plt.close(fig)
    return fig
