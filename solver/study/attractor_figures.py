"""Figures of an attractors scene (matplotlib, Agg backend; :mod:`solver.study.attractors`).

* :func:`draw_cell` (rule ``attractor_figure``, ``results/figures/<scene>/<cell_id>.png``; the
  scene figure of a one-cell scene): one column per attractor (the ``max_attractors`` with the
  largest basins) with a snapshot (z over the membrane at the last stored time of its first run,
  or Newton's state where no run reached it) and the z_center(t) traces of its runs (Newton's
  z_center dashed), and below them the basin fractions as bars (Newton-only states marked at 0:
  filled stable, open unstable).
* :func:`draw_line` (the scene figure along a line in one parameter): each attractor's
  z_center_mean against the line's parameter, coloured by its type (late class, sidedness,
  symmetry), the marker's area the basin fraction, bars of +-z_center_amp for oscillations;
  the steady states from Newton drawn over them (black: stable filled, unstable open, untested
  grey); with the scene's branch (plot.continuation: results/attractors/<scene>_branch.csv), its
  z_center beneath them, solid where stable, dashed where unstable, dotted where untested (a
  segment between points of different stability changes style half way), its up-down mirror
  image faint, folds (squares), stability changes (diamonds: H where the mode that changes is
  oscillatory, a Hopf point; R where it is real) and the pitchfork where it reached the flat
  state (triangle) marked; below, the basin fractions per cell as stacked bars.
* :func:`draw_cells` (the scene figure of a list of cells not on a line): the basin fractions per
  cell as stacked bars.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .attractors import line_parameter, load_results  # noqa: E402
from .outcomes import open_run  # noqa: E402

__all__ = [
    "draw_cell",
    "draw_line",
    "draw_branch",
    "draw_cells",
    "draw_attractor_scene",
    "load_inputs",
    "type_label",
]

DPI = 110
_SIDE = {"up_down": "up-down", "one_sided_up": "up", "one_sided_down": "down"}
_SYM = {"symmetric": "sym", "asymmetric": "asym"}
UNRESOLVED_COLOR = "0.7"
#: an oscillating attractor's snapshot: at the largest |z_center| of this last fraction of its run
LATE = 0.3


def _text(v):
    if v is None or (isinstance(v, float) and math.isnan(v)) or v == "":
        return None
    return str(v)


def _num(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def type_label(row) -> str:
    """'steady up sym', 'periodic up-down asym', 'flat', 'unresolved', ...: an attractor's type
    (the colour of its attractors across the cells of a line)."""
    if row.get("attractor") == "unresolved":
        return "unresolved"
    lt = _text(row.get("long_time")) or "?"
    if lt == "flat":
        return "flat"
    side = _SIDE.get(_text(row.get("sidedness")), _text(row.get("sidedness")) or "")
    sym = _SYM.get(_text(row.get("symmetry")), _text(row.get("symmetry")) or "")
    return " ".join(x for x in (lt, side, sym) if x)


def _colors(types) -> dict:
    cmap = plt.get_cmap("tab10")
    out, k = {}, 0
    for t in types:
        if t in out:
            continue
        if t == "unresolved":
            out[t] = UNRESOLVED_COLOR
        else:
            out[t] = cmap(k % 10)
            k += 1
    return out


def _rows(df) -> list[dict]:
    return df.to_dict("records") if hasattr(df, "to_dict") else list(df)


def load_inputs(paths) -> dict:
    """The rule's attractors inputs: results/tables/attractors.csv, the cells' JSON files and the
    scene's branch (results/attractors/<scene>_branch.csv; None without)."""
    import pandas as pd

    paths = [str(p) for p in paths]
    branches = [p for p in paths if p.endswith("_branch.csv")]
    table = next(p for p in paths if p.endswith(".csv") and p not in branches)
    return {
        "table": pd.read_csv(table, dtype={"cell_id": str}),
        "results": load_results([p for p in paths if p.endswith(".json")]),
        "branch": pd.read_csv(branches[0]) if branches else None,
    }


def _state(result, label):
    for st in (result or {}).get("states", []):
        if st.get("label") == label:
            return st
    return None


def _snapshot(ax, row, result, store_of):
    """z over (alpha1, alpha2) at the last stored time of the attractor's first run, or
    Newton's state; returns what was drawn."""
    runs = [r for r in (_text(row.get("runs")) or "").split(";") if r]
    z = a1 = a2 = None
    what = ""
    for rid in runs:
        path = store_of(rid) if store_of else None
        if path is None:
            continue
        ds = open_run(path)
        if "r" in ds and ds.sizes.get("t", 0):
            k = ds.sizes["t"] - 1
            if _text(row.get("long_time")) in ("periodic", "nonperiodic") and "z_center" in ds:
                # an oscillation: at its largest |z_center| over the late window
                zc = np.abs(ds["z_center"].values)
                k0 = int(len(zc) * (1 - LATE))
                k = k0 + int(np.nanargmax(zc[k0:]))
            z = ds["r"].sel(xyz="z").isel(t=k).values
            a1, a2 = ds["alpha1"].values, ds["alpha2"].values
            what = f"run {rid[:8]}, t = {float(ds['t'].values[k]):.4g}"
            break
    if z is None:
        labels = [x for x in (_text(row.get("newton")) or "").split(";") if x]
        st = _state(result, labels[0]) if labels else None
        if st is not None and result.get("alpha1") is not None:
            z, a1, a2 = np.asarray(st["z"]), np.asarray(result["alpha1"]), np.asarray(result["alpha2"])
            what = f"Newton ({labels[0]})"
    if z is None:
        ax.text(0.5, 0.5, "no snapshot", ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        return ""
    lim = float(np.abs(z).max()) or 1.0
    pc = ax.pcolormesh(a1, a2, z.T, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="gouraud")
    ax.set_aspect("equal")
    ax.set_xlabel(r"$\alpha_1$ (L)", fontsize=7)
    ax.set_ylabel(r"$\alpha_2$ (L)", fontsize=7)
    ax.tick_params(labelsize=6)
    cb = plt.colorbar(pc, ax=ax, fraction=0.046, pad=0.03)
    cb.ax.tick_params(labelsize=6)
    cb.set_label("z (L)", fontsize=6)
    ax.set_title(what, fontsize=6)
    return what


def _trace(ax, row, store_of, color):
    runs = [r for r in (_text(row.get("runs")) or "").split(";") if r]
    drew = False
    for rid in runs:
        path = store_of(rid) if store_of else None
        if path is None:
            continue
        ds = open_run(path)
        if "z_center" not in ds or ds.sizes.get("t", 0) == 0:
            continue
        ax.plot(ds["t"].values, ds["z_center"].values, lw=0.7, color=color, alpha=0.8)
        drew = True
    zn = _num(row.get("newton_z_center"))
    if zn is not None:
        ax.axhline(zn, color="k", ls="--", lw=0.8, label="Newton")
    if not drew:
        ax.text(0.5, 0.85, "no run reached it", ha="center", va="center", fontsize=7, transform=ax.transAxes)
    ax.set_xlabel("t (L/U)", fontsize=7)
    ax.set_ylabel(r"$z_{center}$ (L)", fontsize=7)
    ax.tick_params(labelsize=6)


def _column_title(row) -> str:
    parts = [f"{row['attractor']}: {type_label(row)}"]
    zc = _num(row.get("z_center_mean"))
    f = _num(row.get("frequency"))
    line = []
    if zc is not None:
        line.append(f"z_c {zc:+.3f}")
    if _text(row.get("long_time")) in ("periodic", "nonperiodic") and f is not None:
        line.append(f"f {f:.3g}")
    stab = _text(row.get("stability"))
    if stab:
        g = _num(row.get("leading_growth_rate"))
        line.append(stab + (f" ({g:+.2g})" if g is not None else ""))
    parts.append(", ".join(line))
    parts.append(f"basin {(_num(row.get('basin_fraction')) or 0.0):.2f} ({row.get('n_runs', 0)} runs)")
    if _text(row.get("mirror")):
        parts.append(f"mirror of {row['mirror']}")
    return "\n".join(parts)


def _bars(ax, rows, colors):
    names, heights, cols = [], [], []
    for r in rows:
        names.append(str(r["attractor"]))
        heights.append(_num(r.get("basin_fraction")) or 0.0)
        cols.append(colors[type_label(r)])
    x = np.arange(len(rows))
    ax.bar(x, heights, color=cols, edgecolor="k", lw=0.5)
    for xi, r in zip(x, rows):
        frac = _num(r.get("basin_fraction")) or 0.0
        if frac == 0.0 and _text(r.get("stability")):
            filled = r.get("stability") == "stable"
            ax.plot(xi, 0.04, "o", ms=6, mec="k", mfc="k" if filled else "none", clip_on=False)
            frac = 0.08
        ax.text(xi, frac + 0.02, str(int(_num(r.get("n_runs")) or 0)), ha="center", fontsize=7)
    ax.set_xticks(x)
    ax.set_xticklabels([f"{n}\n{type_label(r)}" for n, r in zip(names, rows)], fontsize=6)
    ax.set_ylim(0, 1.1)
    ax.set_ylabel("basin fraction", fontsize=7)
    ax.tick_params(axis="y", labelsize=6)


def draw_cell(cell, rows, result=None, store_of=None, max_attractors: int = 6, title=None):
    """The figure of one cell (module doc). cell: a cell of the scene's spec (id, label, runs);
    rows: its attractor rows (results/tables/attractors.csv, dicts or a DataFrame); result: its
    engine record (:func:`solver.study.attractors.compute_cell`); store_of: run_id -> store."""
    rows = _rows(rows)
    att = [r for r in rows if r["attractor"] != "unresolved"]
    shown = sorted(att, key=lambda r: -(_num(r.get("basin_fraction")) or 0.0))[:max_attractors]
    shown = sorted(shown, key=lambda r: att.index(r))
    colors = _colors(type_label(r) for r in rows)
    n = max(1, len(shown))
    fig = plt.figure(figsize=(max(6.5, 3.0 * n), 8.4))
    gs = fig.add_gridspec(
        3,
        n,
        height_ratios=[1.1, 1.0, 0.9],
        hspace=0.8,
        wspace=0.6,
        top=0.8,
        bottom=0.12,
        left=0.08,
        right=0.95,
    )
    for k, r in enumerate(shown):
        ax = fig.add_subplot(gs[0, k])
        _snapshot(ax, r, result, store_of)
        ax.text(0.5, 1.2, _column_title(r), ha="center", va="bottom", fontsize=7, transform=ax.transAxes)
        _trace(fig.add_subplot(gs[1, k]), r, store_of, colors[type_label(r)])
    if not shown:
        ax = fig.add_subplot(gs[0:2, 0])
        ax.text(0.5, 0.5, "no attractor: no run settled", ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
    _bars(fig.add_subplot(gs[2, :]), rows, colors)
    n_starts = next((r.get("n_starts") for r in rows if r.get("n_starts") is not None), 0)
    status = (result or {}).get("status")
    eng = "" if status in (None, "ok") else f"; Newton {status}"
    fig.suptitle(
        f"{title + ': ' if title else ''}{cell['label']} ({n_starts} starts{eng})", fontsize=9, y=0.995
    )
    fig.text(
        0.5,
        0.005,
        "snapshot: z at the last stored time of the attractor's first run (an oscillation: at its "
        "largest |z_center| late; Newton's state if no run reached it); "
        "traces: z_center(t) of its runs, Newton's z_center dashed; bars: fraction of starts reaching "
        "each attractor (numbers: runs), Newton states no run reached at 0 (filled stable, open unstable)",
        ha="center",
        va="bottom",
        fontsize=6,
        wrap=True,
    )
    return fig


def _line_axis(spec, df=None) -> str | None:
    """The line's parameter: plot.along, else the one cell coordinate that varies
    (:func:`solver.study.attractors.line_parameter`, the rule the branch job follows too)."""
    return line_parameter(spec["cells"], spec["plot"].get("along"))


#: the branch's line styles by stability: stable, unstable, untested (the stability failed)
BRANCH_STYLES = {
    True: dict(color="k", ls="-", lw=1.4),
    False: dict(color="k", ls="--", lw=1.1),
    None: dict(color="0.5", ls=":", lw=1.0),
}


def _flag(v) -> bool:
    """A boolean column's value as read from the CSV (True, 'True', 1; NaN / empty: False)."""
    if isinstance(v, str):
        return v.strip().lower() == "true"
    return bool(v) if v is not None and not (isinstance(v, float) and math.isnan(v)) else False


def _stable(v):
    """A point's ``stable`` as True, False or None (untested)."""
    if v is None or (isinstance(v, float) and math.isnan(v)) or v == "":
        return None
    return _flag(v)


def draw_branch(ax, branch, X, mirror: bool = True) -> int:
    """The steady branch (a results/attractors/<scene>_branch.csv frame) on ``ax``: z_center
    against X(value), styled by stability (:data:`BRANCH_STYLES`), with its up-down mirror image
    faint, folds, stability changes and the pitchfork marked; returns the points drawn."""
    rows = _rows(branch)
    if not rows:
        return 0
    x = [X(r["value"]) for r in rows]
    z = [float(r["z_center"]) for r in rows]
    st = [_stable(r.get("stable")) for r in rows]
    for sign, faint in ((1.0, False), (-1.0, True)) if mirror else ((1.0, False),):

        def style(k, faint=faint):
            return {**BRANCH_STYLES[st[k]], **({"color": "0.75"} if faint else {})}

        for i in range(1, len(rows)):
            xm, zm = 0.5 * (x[i - 1] + x[i]), 0.5 * (z[i - 1] + z[i])
            ax.plot([x[i - 1], xm], [sign * z[i - 1], sign * zm], zorder=1, **style(i - 1))
            ax.plot([xm, x[i]], [sign * zm, sign * z[i]], zorder=1, **style(i))
        if len(rows) == 1:
            ax.plot(x, [sign * z[0]], "o", ms=2, color=style(0)["color"])
    for i, r in enumerate(rows):
        if _flag(r.get("fold")):
            ax.plot(x[i], z[i], "s", ms=6, mfc="none", mec="C3", mew=1.2, zorder=5)
        if i and _flag(r.get("stability_change")):
            lead = rows[i] if st[i] is False else rows[i - 1]  # the point where the mode grows
            f = _num(lead.get("frequency")) or 0.0
            xm, zm = 0.5 * (x[i - 1] + x[i]), 0.5 * (z[i - 1] + z[i])
            ax.plot(xm, zm, "D", ms=6, mfc="C1", mec="k", mew=0.6, zorder=5)
            ax.annotate(
                "H" if f > 0 else "R", (xm, zm), textcoords="offset points", xytext=(4, 4), fontsize=7
            )
    pf = _num(rows[0].get("pitchfork"))
    if pf is not None:
        ax.plot(X(pf), 0.0, "v", ms=7, mfc="C2", mec="k", mew=0.6, zorder=5)
    for lab, style in (("branch: stable", BRANCH_STYLES[True]), ("branch: unstable", BRANCH_STYLES[False])):
        ax.plot([], [], label=lab, **style)
    if None in st:
        ax.plot([], [], label="branch: untested", **BRANCH_STYLES[None])
    if mirror:
        ax.plot([], [], label="branch's mirror image (z -> -z)", **{**BRANCH_STYLES[True], "color": "0.75"})
    if any(_flag(r.get("fold")) for r in rows):
        ax.plot([], [], "s", ms=6, mfc="none", mec="C3", label="fold")
    if any(_flag(r.get("stability_change")) for r in rows[1:]):
        ax.plot([], [], "D", ms=6, mfc="C1", mec="k", label="stability change (H Hopf, R real)")
    if pf is not None:
        ax.plot([], [], "v", ms=7, mfc="C2", mec="k", label="pitchfork (the flat state)")
    return len(rows)


def draw_line(spec, df, results, along: str, branch=None):
    """The scene figure along a line in ``along`` (module doc); x is log10 of the parameter when
    its values are positive and span more than a factor 3. ``branch``: the scene's branch
    (results/attractors/<scene>_branch.csv as a DataFrame; None: not drawn; no rows: noted)."""
    rows = _rows(df)
    colors = _colors(type_label(r) for r in rows)
    fig, (ax, axb) = plt.subplots(2, 1, figsize=(7.5, 7.5), height_ratios=[1.6, 1.0], sharex=True)
    xs = sorted({float(r[along]) for r in rows})
    logx = all(x > 0 for x in xs) and len(xs) > 1 and max(xs) / min(xs) > 3

    def X(x):
        return math.log10(float(x)) if logx else float(x)

    if branch is not None:
        drawn = draw_branch(ax, branch, X)
        if not drawn:
            ax.text(
                0.02,
                0.02,
                "continuation: no branch (see the job's log)",
                fontsize=7,
                color="0.4",
                transform=ax.transAxes,
            )

    seen = set()
    for r in rows:
        if r["attractor"] == "unresolved" or not (_num(r.get("n_runs")) or 0):
            continue
        t = type_label(r)
        y, amp = _num(r.get("z_center_mean")), _num(r.get("z_center_amp"))
        if y is None:
            continue
        frac = _num(r.get("basin_fraction")) or 0.0
        if amp and _text(r.get("long_time")) in ("periodic", "nonperiodic"):
            ax.errorbar(X(r[along]), y, yerr=amp, color=colors[t], lw=0.8, capsize=2, zorder=2)
        ax.scatter(
            X(r[along]),
            y,
            s=30 + 220 * frac,
            color=colors[t],
            alpha=0.75,
            label=None if t in seen else t,
            zorder=3,
        )
        seen.add(t)
    # the steady states from Newton, per cell
    for cell in spec["cells"]:
        res = results.get(cell["id"]) or {}
        x = cell["coords"].get(along)
        if x is None:
            continue
        for st in res.get("states", []):
            style = {"stable": dict(mfc="k", mec="k"), "unstable": dict(mfc="none", mec="k")}.get(
                st.get("stability"), dict(mfc="none", mec="0.5")
            )
            ax.plot(X(x), st["z_center"], "o", ms=5, zorder=4, **style)
    for lab, style in (
        ("Newton: stable", dict(mfc="k", mec="k")),
        ("Newton: unstable", dict(mfc="none", mec="k")),
    ):
        ax.plot([], [], "o", ms=5, label=lab, **style)
    ax.axhline(0.0, color="0.85", lw=0.6, zorder=0)
    ax.set_ylabel(r"mean $z_{center}$ (L)  (bars: $\pm$ half peak-to-peak)", fontsize=8)
    ax.legend(fontsize=6, loc="best")
    # basin fractions per cell, stacked by type
    width = 0.6 * min(np.diff([X(x) for x in xs])) if len(xs) > 1 else 0.5
    bottoms = dict.fromkeys(xs, 0.0)
    for r in rows:
        frac = _num(r.get("basin_fraction")) or 0.0
        if frac == 0:
            continue
        x = float(r[along])
        axb.bar(
            X(x), frac, bottom=bottoms[x], width=width, color=colors[type_label(r)], edgecolor="k", lw=0.4
        )
        bottoms[x] += frac
    axb.set_ylim(0, 1.05)
    axb.set_ylabel("basin fraction", fontsize=8)
    axb.set_xlabel(f"log10 {along}" if logx else along, fontsize=8)
    axb.set_xticks([X(x) for x in xs])
    axb.set_xticklabels([f"{X(x):.3g}" for x in xs], fontsize=7)
    title = f"{spec['plot'].get('title') or spec['name']}: attractors along {along}"
    if branch is not None and len(branch):
        start = _text(_rows(branch)[0].get("start"))
        title += f"\nsteady branch by continuation from the first cell's state{' ' + start if start else ''}"
    fig.suptitle(title, fontsize=9)
    return fig


def draw_cells(spec, df):
    """The scene figure of a list of cells: basin fractions per cell, stacked by type."""
    rows = _rows(df)
    colors = _colors(type_label(r) for r in rows)
    cells = spec["cells"]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(cells) + 2), 4.5))
    seen = set()
    for k, cell in enumerate(cells):
        bottom = 0.0
        for r in rows:
            if r["cell_id"] != cell["id"] or not (_num(r.get("basin_fraction")) or 0.0):
                continue
            t = type_label(r)
            ax.bar(
                k,
                r["basin_fraction"],
                bottom=bottom,
                color=colors[t],
                edgecolor="k",
                lw=0.4,
                label=None if t in seen else t,
            )
            seen.add(t)
            bottom += r["basin_fraction"]
    ax.set_xticks(range(len(cells)))
    ax.set_xticklabels([c["label"].replace(", ", "\n") for c in cells], fontsize=6)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("basin fraction", fontsize=8)
    ax.legend(fontsize=6)
    fig.suptitle(f"{spec['plot'].get('title') or spec['name']}: attractors per cell", fontsize=9)
    return fig


def draw_attractor_scene(spec, store_of, attractors, out=None):
    """The figure of an attractors scene (rule figure): one cell -> :func:`draw_cell`, a line ->
    :func:`draw_line`, other lists -> :func:`draw_cells`. attractors: :func:`load_inputs`."""
    df = attractors["table"]
    df = df[df["scene"] == spec["name"]]
    results = attractors["results"]
    cells = spec["cells"]
    p = spec["plot"]
    if len(cells) == 1:
        c = cells[0]
        fig = draw_cell(
            c,
            df[df["cell_id"] == c["id"]],
            results.get(c["id"]),
            store_of,
            max_attractors=p["max_attractors"],
            title=p.get("title") or spec["name"],
        )
    else:
        along = _line_axis(spec, df)
        branch = attractors.get("branch")
        fig = draw_line(spec, df, results, along, branch=branch) if along else draw_cells(spec, df)
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=DPI)
        plt.close(fig)
    return fig


def draw_cell_file(spec, cell_id, store_of, attractors, out):
    """results/figures/<scene>/<cell_id>.png (rule attractor_figure)."""
    df = attractors["table"]
    df = df[(df["scene"] == spec["name"]) & (df["cell_id"] == cell_id)]
    cell = next(c for c in spec["cells"] if c["id"] == cell_id)
    fig = draw_cell(
        cell,
        df,
        attractors["results"].get(cell_id),
        store_of,
        max_attractors=spec["plot"]["max_attractors"],
        title=spec["plot"].get("title") or spec["name"],
    )
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=DPI)
    plt.close(fig)
