"""An interactive explorer of a sweep: a scene's grid in the browser, one click to see a run.

``python -m solver explore RESULTS [--scene NAME]`` writes static pages under
``RESULTS/explorer/`` (or ``--out``) and opens them in the browser; they work offline, from
``file://`` or from a local HTTP server (``--serve``):

* ``<scene>.html``: the scene's grid (two of its coordinates as the axes, by default the plot's
  ``x`` and ``y``; every other coordinate a selector) drawn as cells coloured by an outcome
  class (``long_time``, ``type``, ``stability``, ...; a selector) with the status on top (failed
  runs hatched with a crimson outline, missing ones blank). Selectors for ``bc``, ``ic``, ``nu``
  and ``chi`` are always shown (a single value where the scene fixes them). Clicking a cell shows
  that run: z_center(t) and log10 z_asymm(t), the midspan and midchord snapshot sequence over a
  late window, the 3-D shape at the time of a slider, its movie where ``results/movies/`` has
  one, its outcome row, its status and reason, and a copyable ``python -m solver run ...`` line
  that reproduces the run's Case (the same run id).
* ``index.html``: every scene with its counts (the page ``explore`` opens without ``--scene``).
* ``runs/<run_id>.js``: the decimated data of one run (series with min/max decimation to at
  most :data:`MAX_SERIES` points, :data:`N_SNAPSHOTS` snapshot sections, :data:`N_FRAMES` 3-D
  frames on at most :data:`MAX_NODES` nodes a direction, int16-quantized), loaded by the page only
  when its cell is selected (a ``<script>`` tag, so that ``file://`` works). Files are reused
  while their store and outcome row are unchanged (``runs/manifest.json``).

The page embeds only the grid (ids, coordinates, statuses and classes of the scene's runs), so
a sweep of thousands of runs opens in seconds. Plots are Bokeh (standalone, inline resources;
BSD, NumFOCUS): canvas rendering needs no WebGL (headless browsers and remote desktops), and
the 3-D shape is an orthographic projection drawn as depth-sorted patches. The data are read
through :func:`solver.study.sweep.open_scene` and the scene tables (``results/tables``).
"""

from __future__ import annotations

import base64
import hashlib
import html
import json
import math
import os
import time
from pathlib import Path

import numpy as np
import pandas as pd

from .scenes import Sweep, load_config
from .sweep import DEFAULT_CONFIG, _open_store, open_scene, scene_dims

__all__ = [
    "build_explorer",
    "build_scene",
    "case_line",
    "decimate",
    "run_payload",
    "serve",
    "FILTERS",
]

#: format of the per-run files (a change rebuilds them)
FORMAT = 1
#: points of z_center(t), z_asymm(t) kept per run (min/max decimation above)
MAX_SERIES = 2000
#: snapshot sections over the late window of a run
N_SNAPSHOTS = 8
#: 3-D frames of a run (evenly spaced over its record, the last included)
N_FRAMES = 40
#: at most this many nodes a direction in the 3-D frames (every k-th node, the edges kept)
MAX_NODES = 21
#: Case fields always offered as filters (a single value where the scene fixes them)
FILTERS = ("bc", "ic", "nu", "chi")
#: outcome columns the cells can be coloured by (``type``: instability, or stability, or the
#: eigen table's type)
COLOUR_BY = ("long_time", "type", "stability", "symmetry", "sidedness", "waves", "status")
#: bytes of ``r`` (all stored times) read together when the stores are read: runs go in
#: batches of at most this much, and at least 8 runs
BATCH_BYTES = 256e6

_STATIC = Path(__file__).with_name("explore.js")


# ----- small helpers ---------------------------------------------------------------------------


def _clean(v):
    """A JSON-able scalar: NaN/None -> None, numpy scalars -> Python."""
    if v is None:
        return None
    if isinstance(v, (np.generic,)):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _label(name: str, v) -> str:
    """'10^-0.5' for a power of ten, else a short text of the value."""
    from .figures import _pow10

    ks = _pow10(name, v) if isinstance(v, float) else None
    if ks is not None:
        return "1" if ks == "0" else f"10^{ks}"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _num(text: str, v) -> str:
    """A value as the CLI parses it, exact to the run id's 12 significant digits."""
    if isinstance(v, bool):
        return str(v)
    if v is None:
        return "none"
    if isinstance(v, (list, tuple)):
        return ",".join(str(int(x)) for x in v)
    if isinstance(v, float):
        if v > 0:
            k = math.log10(v)
            kr = round(k, 3)
            if abs(k - kr) < 1e-9 and float(f"{10.0**kr:.12g}") == float(f"{v:.12g}"):
                return f"10^{kr:g}" if kr != 0 else "1"
        return repr(v)
    return str(v)


def case_line(case: dict, out: str | None = None) -> str:
    """``python -m solver run key=value ...`` for a Case (its fields that differ from the
    defaults), as :func:`solver.cli.case_from_args` parses it back to the same run id."""
    from ..case import Case

    diff = Case.from_dict(case).to_dict(drop_defaults=True)
    parts = ["python -m solver run"] + [f"{k}={_num(k, v)}" for k, v in diff.items()]
    if out:
        parts.append(f"--out {out}")
    return " ".join(parts)


def decimate(t, y, max_points: int = MAX_SERIES) -> np.ndarray:
    """Indices of at most ~``max_points`` samples of y(t) that keep its envelope: per bucket the
    first, the minimum and the maximum (sorted), the last sample always; NaN samples dropped."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    ok = np.nonzero(np.isfinite(t) & np.isfinite(y))[0]
    if len(ok) <= max_points:
        return ok
    nb = max(1, max_points // 3)
    edges = np.linspace(0, len(ok), nb + 1).round().astype(int)
    keep = []
    for a, b in zip(edges[:-1], edges[1:]):
        if b <= a:
            continue
        seg = ok[a:b]
        ys = y[seg]
        keep += [seg[0], seg[int(np.argmin(ys))], seg[int(np.argmax(ys))]]
    keep.append(ok[-1])
    return np.unique(np.asarray(keep))


def _b64f32(a) -> str:
    return base64.b64encode(np.asarray(a, dtype="<f4").tobytes()).decode("ascii")


def _quantize(a: np.ndarray) -> tuple[str, float, float]:
    """int16 of ``a`` over its finite range (NaN -> -32768): (base64, offset, scale)."""
    a = np.asarray(a, float)
    fin = np.isfinite(a)
    lo = float(a[fin].min()) if fin.any() else 0.0
    hi = float(a[fin].max()) if fin.any() else 0.0
    scale = (hi - lo) / 65000.0 if hi > lo else 1.0
    q = np.full(a.shape, -32768, dtype="<i2")
    q[fin] = np.round((a[fin] - lo) / scale - 32500.0).astype("<i2")
    return base64.b64encode(q.tobytes()).decode("ascii"), lo + 32500.0 * scale, scale


def _stride(n: int, m: int = MAX_NODES) -> np.ndarray:
    """At most ``m`` of ``n`` node indices, evenly spread, both ends and the middle kept."""
    if n <= m:
        return np.arange(n)
    idx = set(np.linspace(0, n - 1, m).round().astype(int).tolist())
    idx.add(n // 2)
    return np.array(sorted(idx))


# ----- one run ---------------------------------------------------------------------------------


def run_payload(t, z_center, z_asymm, r_frames, frame_idx, r_span, r_chord, snap_idx, window) -> dict:
    """The decimated data of one run.

    ``t``, ``z_center``, ``z_asymm``: its full series (NaN where it has no sample); ``r_frames``:
    r at the times ``t[frame_idx]`` on the strided nodes, (frames, i, j, xyz); ``r_span`` /
    ``r_chord``: r along midspan (j = middle) and midchord (i = middle) at ``t[snap_idx]``,
    (snaps, i or j, xyz); ``window``: the snapshot window (t0, t1).
    """
    t = np.asarray(t, float)
    k = decimate(t, z_center)
    za = np.asarray(z_asymm, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        lza = np.log10(np.abs(za))
    lza[~np.isfinite(lza)] = np.nan
    out = {
        "series": {
            "n": int(len(k)),
            "n_full": int(np.isfinite(np.asarray(z_center, float)).sum()),
            "t": _b64f32(t[k]),
            "z_center": _b64f32(np.asarray(z_center, float)[k]),
            "log_z_asymm": _b64f32(lza[k]),
        }
    }
    if r_frames is not None and len(frame_idx):
        rf = np.asarray(r_frames, float)
        comp = {}
        for c, name in enumerate("xyz"):
            data, off, scale = _quantize(rf[..., c])
            comp[name] = {"data": data, "offset": off, "scale": scale}
        zf = rf[..., 2]
        fin = zf[np.isfinite(zf)]
        out["frames"] = {
            "t": [round(float(t[i]), 6) for i in frame_idx],
            "ni": int(rf.shape[1]),
            "nj": int(rf.shape[2]),
            "zmin": float(fin.min()) if fin.size else 0.0,
            "zmax": float(fin.max()) if fin.size else 0.0,
            **comp,
        }
    if r_span is not None and len(snap_idx):

        def rnd(a):  # 6 significant digits, NaN as null
            return [
                [float(f"{v:.6g}") if math.isfinite(v) else None for v in row] for row in np.asarray(a, float)
            ]

        out["snapshots"] = {
            "t": [round(float(t[i]), 6) for i in snap_idx],
            "window": [float(window[0]), float(window[1])],
            "x": rnd(r_span[..., 0]),
            "z_span": rnd(r_span[..., 2]),
            "y": rnd(r_chord[..., 1]),
            "z_chord": rnd(r_chord[..., 2]),
        }
    return out


def _times(t, zc, window="auto"):
    """(frame indices, snapshot indices, window) of a run from its series (NaN: no sample)."""
    from .figures import snapshot_window

    t = np.asarray(t, float)
    zc = np.asarray(zc, float)
    valid = np.nonzero(np.isfinite(zc))[0]
    if not len(valid):
        return np.array([], int), np.array([], int), (0.0, 0.0)
    tv = t[valid]
    frames = valid[np.unique(np.linspace(0, len(valid) - 1, min(N_FRAMES, len(valid))).round().astype(int))]
    w0, w1 = snapshot_window(tv, zc[valid], window)
    k = valid[(tv >= w0 - 1e-9) & (tv <= w1 + 1e-9)]
    if not len(k):
        k = valid[-1:]
    snaps = k[np.unique(np.linspace(0, len(k) - 1, min(N_SNAPSHOTS, len(k))).round().astype(int))]
    return frames, snaps, (float(w0), float(w1))


def _payloads_of_batch(sub) -> list[dict | None]:
    """Payloads of the runs of ``sub`` (a dataset with a leading ``run`` dimension), computed
    with one read per variable."""
    n = sub.sizes["run"]
    if "z_center" not in sub or "t" not in sub.dims:
        return [None] * n
    t = sub["t"].values.astype(float)
    zc = np.asarray(sub["z_center"].values, float).reshape(n, -1)
    za = (
        np.asarray(sub["z_asymm"].values, float).reshape(n, -1)
        if "z_asymm" in sub
        else np.full_like(zc, np.nan)
    )
    times = [_times(t, zc[k]) for k in range(n)]
    out: list[dict | None] = []
    if "r" not in sub:
        return [
            run_payload(t, zc[k], za[k], None, [], None, None, [], times[k][2])
            if np.isfinite(zc[k]).any()
            else None
            for k in range(n)
        ]
    ni, nj = sub.sizes["i"], sub.sizes["j"]
    si, sj = _stride(ni), _stride(nj)
    fu = np.unique(np.concatenate([f for f, _, _ in times] + [np.array([], int)])).astype(int)
    su = np.unique(np.concatenate([s for _, s, _ in times] + [np.array([], int)])).astype(int)
    r = sub["r"]
    rf = np.asarray(r.isel(t=fu, i=si, j=sj).values, float) if len(fu) else None
    rs = np.asarray(r.isel(t=su, j=nj // 2).values, float) if len(su) else None
    rc = np.asarray(r.isel(t=su, i=ni // 2).values, float) if len(su) else None
    for k in range(n):
        f, s, w = times[k]
        if not len(f):
            out.append(None)
            continue
        fpos = np.searchsorted(fu, f)
        spos = np.searchsorted(su, s)
        out.append(run_payload(t, zc[k], za[k], rf[k][fpos], f, rs[k][spos], rc[k][spos], s, w))
    return out


# ----- a scene ---------------------------------------------------------------------------------


def _grid_axes(scene, dims: list[str]) -> tuple[str | None, str | None]:
    """The grid's x and y among the scene's dimensions: the plot's x and y where both are
    dimensions, else the dimensions with the most values (numeric first)."""
    px, py = scene.plot.get("x"), scene.plot.get("y")
    if px in dims and py in dims and px != py:
        return px, py
    sizes = {d: len({json.dumps(v, default=str) for v in _values_of(scene, d)}) for d in dims}
    order = sorted(dims, key=lambda d: -sizes[d])
    if not order:
        return None, None
    if len(order) == 1:
        return order[0], None
    return order[0], order[1]


def _values_of(scene, d):
    _, values = scene_dims(scene)
    return [v[d] for v in values]


def _sort_key(v):
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return (0, float(v), "")
    return (1, 0.0, str(v))


def _dim_label(scene, d, v, point_labels) -> str:
    if d == "point":
        return point_labels.get(v, str(v))
    return _label(d, v)


def _point_labels(scene) -> dict:
    keys = [k for k in scene.point_keys if k != "variant"]
    out = {}
    seen = []
    for r in scene.runs:
        p = tuple((k, json.dumps(r.coords.get(k), default=str)) for k in keys)
        if p not in seen:
            seen.append(p)
            # a point that leaves a field out has the case's value (the default)
            out[len(seen) - 1] = ", ".join(f"{k}={_label(k, getattr(r.case, k))}" for k in keys)
    return out


def _type_of(row: dict) -> str | None:
    if row.get("type"):
        return row["type"]
    if row.get("stability") == "unstable" and row.get("instability"):
        return row["instability"]
    return row.get("stability")


def _store_signature(path: Path) -> str:
    try:
        st = max(
            (p.stat().st_mtime_ns for p in (path / ".zattrs", path / "zarr.json", path) if p.exists()),
            default=0,
        )
    except OSError:
        st = 0
    return str(st)


def _movies(results: Path) -> dict:
    """run id -> movie file under results/movies (mp4 preferred)."""
    out = {}
    for p in sorted((results / "movies").glob("*/*")):
        if p.suffix in (".mp4", ".gif", ".webm") and (p.stem not in out or p.suffix == ".mp4"):
            out[p.stem] = p
    return out


def build_scene(
    name: str,
    results="results",
    config=None,
    out=None,
    sweep: Sweep | None = None,
    progress=print,
    movies: dict | None = None,
) -> Path:
    """Write the explorer page of scene ``name`` (``out``/``<name>.html``) and the per-run files
    it needs (``out``/``runs/``); returns the page's path."""
    t_start = time.perf_counter()
    results = Path(results)
    out = Path(out) if out is not None else results / "explorer"
    cfg = config if isinstance(config, dict) else load_config(config or DEFAULT_CONFIG)
    sweep = sweep or Sweep(cfg)
    if name not in sweep.scenes:
        raise KeyError(f"no scene {name!r} in the config; scenes are: {', '.join(sweep.scenes)}")
    scene = sweep.scenes[name]
    runs_dir = out / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    movies = _movies(results) if movies is None else movies

    dims, values = scene_dims(scene)
    ids = [r.run_id for r in scene.runs]
    # outcome rows: results/tables/outcomes.csv (one row a run, the same in every scene); an eigen
    # stability map's points have theirs in the scene table only
    table_path = results / "tables" / ("outcomes.csv" if not scene.eigen else f"{name}.csv")
    table = pd.read_csv(table_path, dtype={"run_id": str}) if table_path.exists() else None
    if scene.kind == "stability_boundary":  # one row per crossing, not per point
        table = None
    rows = {}
    if table is not None:
        wanted = set(ids)
        for rec in table[table["run_id"].isin(wanted)].drop_duplicates("run_id").to_dict("records"):
            rec.pop("scenes", None)
            rows[rec["run_id"]] = {k: _clean(v) for k, v in rec.items()}
    for rid in ids:
        rows.setdefault(rid, {"run_id": rid, "status": "missing"})

    # ---- per-run files (only those whose store or row changed) ----
    manifest_path = runs_dir / "manifest.json"
    manifest = json.loads(manifest_path.read_text()) if manifest_path.exists() else {}
    todo, sig = [], {}
    for r in scene.runs:
        rid = r.run_id
        store = results / "runs" / f"{rid}.zarr"
        row_hash = hashlib.sha1(json.dumps(rows[rid], sort_keys=True, default=str).encode()).hexdigest()[:12]
        sig[rid] = f"{FORMAT}:{_store_signature(store) if store.exists() else 'none'}:{row_hash}"
        if manifest.get(rid) != sig[rid] or not (runs_dir / f"{rid}.js").exists():
            todo.append(r)
    has_data = {}
    if todo and not scene.eigen:
        payloads = _scene_payloads(name, results, cfg, scene, [r.run_id for r in todo], progress)
    else:
        payloads = {}
    for r in todo:
        rid = r.run_id
        row = rows[rid]
        store = results / "runs" / f"{rid}.zarr"
        body = {
            "id": rid,
            "row": {k: v for k, v in row.items() if v is not None},
            "case_line": case_line(r.case.to_dict(), out=f"{rid}.zarr"),
            "store": store.exists(),
            "eigen": scene.eigen,
        }
        body.update(payloads.get(rid) or {})
        text = "MFX.receive(" + json.dumps(rid) + "," + json.dumps(body, separators=(",", ":")) + ");\n"
        (runs_dir / f"{rid}.js").write_text(text)
        manifest[rid] = sig[rid]
    manifest_path.write_text(json.dumps(manifest, indent=0, sort_keys=True))
    for rid in ids:
        has_data[rid] = (results / "runs" / f"{rid}.zarr").exists()

    # ---- the grid, embedded in the page ----
    x, y = _grid_axes(scene, dims)
    point_labels = _point_labels(scene)
    selectors = [d for d in dims if d not in (x, y)]
    fixed = {}
    for f in FILTERS:
        if f not in dims:
            vals = sorted({json.dumps(getattr(r.case, f), default=str) for r in scene.runs})
            fixed[f] = [json.loads(v) for v in vals]
            if len(vals) > 1:  # varies without being a coordinate (points of a detail scene)
                selectors.append(f)
    dim_values = {}
    coord_of = {d: [] for d in [*dims, *[f for f in FILTERS if f not in dims]]}
    for r, v in zip(scene.runs, values):
        full = dict(v)
        for f in FILTERS:
            if f not in dims:
                full[f] = getattr(r.case, f)
        for d in coord_of:
            coord_of[d].append(full[d])
    for d, vs in coord_of.items():
        uniq = []
        for v in vs:
            if not any(_same(v, u) for u in uniq):
                uniq.append(v)
        dim_values[d] = sorted(uniq, key=_sort_key)
    index_of = {
        d: [next(k for k, u in enumerate(dim_values[d]) if _same(v, u)) for v in coord_of[d]]
        for d in coord_of
    }
    colour_cols = {}
    for c in COLOUR_BY:
        col = [(_type_of(rows[rid]) if c == "type" else rows[rid].get(c)) for rid in ids]
        if any(v is not None for v in col):
            colour_cols[c] = col
    default_colour = "type" if scene.kind == "stability_map" else "long_time"
    if default_colour not in colour_cols:
        default_colour = next(iter(colour_cols), "status")
    rel = os.path.relpath
    movie_of = {rid: rel(movies[rid], out).replace(os.sep, "/") for rid in ids if rid in movies}
    grid = {
        "scene": name,
        "kind": scene.kind,
        "description": scene.description,
        "eigen": scene.eigen,
        "x": x,
        "y": y,
        "dims": dims,
        "selectors": selectors,
        "filters": list(FILTERS),
        "fixed": {f: [_clean(v) for v in vs] for f, vs in fixed.items()},
        "values": {d: [_clean(v) for v in vs] for d, vs in dim_values.items()},
        "labels": {d: [_dim_label(scene, d, v, point_labels) for v in vs] for d, vs in dim_values.items()},
        "runs": {
            "id": ids,
            "coord": index_of,
            "status": [rows[rid].get("status") or "missing" for rid in ids],
            "reason": [(rows[rid].get("reason") or "")[:160] for rid in ids],
            "store": [has_data[rid] for rid in ids],
            **{f"c_{c}": v for c, v in colour_cols.items()},
        },
        "colour_by": list(colour_cols),
        "default_colour": default_colour,
        "movies": movie_of,
        "runs_dir": "runs",
        "built": time.strftime("%Y-%m-%d %H:%M:%S"),
        "results": str(results.resolve()),
    }
    page = out / f"{name}.html"
    page.write_text(_page(grid, title=f"{name} - membrane-flutter explorer"))
    progress(
        f"explorer of scene {name!r}: {len(ids)} runs ({len(todo)} run files written) -> {page} "
        f"in {time.perf_counter() - t_start:.1f} s"
    )
    return page


def _same(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-15)
    return a == b


def _scene_payloads(name, results, cfg, scene, want: list[str], progress) -> dict:
    """run id -> payload of the runs ``want`` of a scene, read through :func:`open_scene` in
    batches of :data:`BATCH_BYTES`; runs whose node variables open_scene dropped (node counts differ
    between the scene's runs) are read from their own store."""
    import warnings

    ds = open_scene(name, results=results, config=cfg)
    dims = json.loads(ds.attrs.get("dims", "[]"))
    if not ds.attrs.get("n_stores"):
        return {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if len(dims) > 1:
            flat = ds.stack(run=dims)
        elif len(dims) == 1:
            flat = ds.rename({dims[0]: "run"}) if dims[0] != "run" else ds
        else:
            flat = ds.expand_dims("run")
        flat = flat.transpose("run", ...)
    rid_of = [str(v) if isinstance(v, str) else None for v in flat["run_id"].values]
    wanted = set(want)
    pos = [k for k, rid in enumerate(rid_of) if rid in wanted and (results / "runs" / f"{rid}.zarr").exists()]
    out = {}
    dropped = json.loads(ds.attrs.get("dropped", "[]"))
    per_run = 8 * 3 * np.prod([flat.sizes.get(d, 1) for d in ("t", "i", "j")])
    batch = int(max(8, BATCH_BYTES // max(per_run, 1)))
    for b in range(0, len(pos), batch):
        chunk = pos[b : b + batch]
        if "r" in dropped or "r" not in flat:
            for k in chunk:
                one = _open_store(results / "runs" / f"{rid_of[k]}.zarr").expand_dims("run")
                out[rid_of[k]] = _payloads_of_batch(one)[0]
            continue
        sub = flat.isel(run=chunk)
        for k, p in zip(chunk, _payloads_of_batch(sub)):
            out[rid_of[k]] = p
        if len(pos) > batch:
            progress(f"  {name}: {min(b + batch, len(pos))}/{len(pos)} runs read")
    return out


# ----- the pages -------------------------------------------------------------------------------


def _unique(labels: list[str]) -> list[str]:
    """Factors of a categorical axis: the labels, made unique as explore.js does."""
    seen: dict = {}
    out = []
    for lab in labels:
        seen[lab] = seen.get(lab, 0) + 1
        out.append(lab if seen[lab] == 1 else f"{lab} ({seen[lab]})")
    return out


def _bokeh_parts(grid_data: dict):
    """(script, {name: div}) of the Bokeh document of a scene page: the grid (its axes set here,
    so that the layout does not move when explore.js fills it), the two series, the two
    snapshot plots and the 3-D view (their data filled in by explore.js)."""
    from bokeh.embed import components
    from bokeh.events import DocumentReady
    from bokeh.models import (
        ColorBar,
        ColumnDataSource,
        CustomJS,
        FactorRange,
        HoverTool,
        LinearColorMapper,
        Range1d,
        Span,
        TapTool,
    )
    from bokeh.palettes import Viridis256
    from bokeh.plotting import figure

    def fig(name, title, w, h, **kw):
        kw.setdefault("x_range", Range1d(0, 1))
        kw.setdefault("y_range", Range1d(0, 1))
        if w is not None:
            kw.update(width=w, height=h)
        f = figure(
            name=name,
            title=title,
            toolbar_location="right",
            tools="pan,wheel_zoom,box_zoom,reset,save",
            **kw,
        )
        f.title.text_font_size = "11px"
        f.toolbar.logo = None
        return f

    gx, gy = grid_data["x"], grid_data["y"]
    xf = _unique(grid_data["labels"][gx]) if gx else ["-"]
    yf = _unique(grid_data["labels"][gy]) if gy else ["-"]
    grid_src = ColumnDataSource(
        {
            k: []
            for k in (
                "x",
                "y",
                "fill",
                "line",
                "hatch",
                "width",
                "dash",
                "text",
                "id",
                "tip",
                "cls",
                "status",
            )
        },
        name="grid_src",
    )
    grid = figure(
        name="grid",
        width=560,
        height=520,
        x_range=FactorRange(factors=xf, name="grid_x"),
        y_range=FactorRange(factors=yf, name="grid_y"),
        x_axis_label=gx or "",
        y_axis_label=gy or "",
        tools="pan,wheel_zoom,reset",
        toolbar_location="right",
    )
    grid.toolbar.logo = None
    grid.xaxis.major_label_orientation = 0.8
    grid.grid.visible = False
    # fill only: vectorized hatch patterns or dashes would cost a canvas per cell (Bokeh 3.9), so
    # the failed and the missing cells are drawn on top by renderers of their own, with scalars
    cells = grid.rect(
        "x",
        "y",
        0.94,
        0.94,
        source=grid_src,
        fill_color="fill",
        line_color="#ffffff",
        selection_fill_alpha=1.0,
        nonselection_fill_alpha=1.0,
        selection_line_color="#ffffff",
        nonselection_line_color="#ffffff",
        name="cells",
    )
    bad_src = ColumnDataSource({"x": [], "y": []}, name="bad_src")
    grid.rect(
        "x", "y", 0.94, 0.94, source=bad_src, fill_alpha=0, line_color="crimson", line_width=2,
        hatch_pattern="x", hatch_color="crimson", hatch_alpha=0.7, hatch_scale=8,
    )  # fmt: skip
    miss_src = ColumnDataSource({"x": [], "y": []}, name="miss_src")
    grid.rect(
        "x", "y", 0.94, 0.94, source=miss_src, fill_alpha=0, line_color="#999999", line_dash=[4, 3],
    )  # fmt: skip
    grid.text(
        "x",
        "y",
        text="text",
        source=grid_src,
        text_align="center",
        text_baseline="middle",
        text_font_size="9px",
        text_color="#222222",
        name="cell_text",
    )
    sel_src = ColumnDataSource({"x": [], "y": []}, name="sel_src")
    grid.rect("x", "y", 1.0, 1.0, source=sel_src, fill_alpha=0, line_color="black", line_width=3)
    grid.add_tools(HoverTool(renderers=[cells], tooltips="@tip{safe}"))
    tap = TapTool(renderers=[cells])
    grid.add_tools(tap)
    grid.toolbar.active_tap = tap
    grid_src.selected.js_on_change("indices", CustomJS(code="window.MFX && MFX.onTap(cb_obj.indices)"))

    zc_src = ColumnDataSource({"t": [], "v": []}, name="zc_src")
    za_src = ColumnDataSource({"t": [], "v": []}, name="za_src")
    zc = fig("zc_plot", "z_center(t)", 420, 210, x_axis_label="t (L/U)", y_axis_label="z_center (L)")
    zc.line("t", "v", source=zc_src, color="black", line_width=1)
    za = fig(
        "za_plot", "log10 |z_asymm|(t)", 420, 210, x_axis_label="t (L/U)", y_axis_label="log10 |z_asymm|"
    )
    za.line("t", "v", source=za_src, color="purple", line_width=1)
    for level, colour in ((-7, "green"), (0, "orange")):
        za.add_layout(
            Span(location=level, dimension="width", line_color=colour, line_width=1.5, line_dash="dotted")
        )
    for f, nm in ((zc, "zc"), (za, "za")):
        f.add_layout(
            Span(location=0, dimension="height", line_color="#1f77b4", line_width=1, name=f"{nm}_now")
        )
        for side in ("w0", "w1"):
            f.add_layout(
                Span(
                    location=0,
                    dimension="height",
                    line_color="green",
                    line_width=1,
                    visible=False,
                    name=f"{nm}_{side}",
                )
            )

    ms_src = ColumnDataSource({"xs": [], "ys": [], "c": [], "w": []}, name="ms_src")
    mc_src = ColumnDataSource({"xs": [], "ys": [], "c": [], "w": []}, name="mc_src")
    zero_src = ColumnDataSource({"xs": [], "ys": []}, name="zero_src")
    ms = fig("ms_plot", "midspan z(x, y = 0)", 420, 210, x_axis_label="x (L)", y_axis_label="z (L)")
    ms.multi_line("xs", "ys", source=ms_src, line_color="c", line_width="w")
    mc = fig("mc_plot", "midchord z(x = 0, y)", 420, 210, x_axis_label="y (L)", y_axis_label="z (L)")
    mc.multi_line("xs", "ys", source=mc_src, line_color="c", line_width="w")
    mc.multi_line("xs", "ys", source=zero_src, line_color="orange", line_width=2)

    mapper = LinearColorMapper(palette=Viridis256, low=-1, high=1, name="surf_mapper")
    surf_src = ColumnDataSource({"xs": [], "ys": [], "z": []}, name="surf_src")
    span_src = ColumnDataSource({"x": [], "y": []}, name="span_line_src")
    chord_src = ColumnDataSource({"x": [], "y": []}, name="chord_line_src")
    sf = fig("surf_plot", "3-D shape", None, None, frame_width=320, frame_height=320)
    sf.patches(
        "xs",
        "ys",
        source=surf_src,
        fill_color={"field": "z", "transform": mapper},
        line_color="#444444",
        line_width=0.2,
        line_alpha=0.5,
    )
    sf.line("x", "y", source=span_src, color="red", line_width=2)
    sf.line("x", "y", source=chord_src, color="blue", line_width=2)
    sf.axis.visible = False
    sf.grid.visible = False
    sf.add_layout(ColorBar(color_mapper=mapper, width=8, title="z (L)", title_text_font_size="9px"), "right")

    # two documents: the grid first (interactive as soon as it is drawn), the run's plots embedded
    # after it (explore.js runs their script once the grid is ready)
    from bokeh.document import Document

    grid_doc, plots_doc = Document(), Document()
    grid_doc.add_root(grid)
    grid_doc.js_on_event(DocumentReady, CustomJS(code="window.MFX && MFX.init()"))
    plots = {"zc": zc, "za": za, "ms": ms, "mc": mc, "surf": sf}
    for p in plots.values():
        plots_doc.add_root(p)
    plots_doc.js_on_event(DocumentReady, CustomJS(code="window.MFX && MFX.plotsReady()"))
    grid_script, grid_div = components(grid)
    plots_script, divs = components(plots)
    divs["grid"] = grid_div
    inner = plots_script.strip()
    if inner.startswith("<script"):
        inner = inner[inner.index(">") + 1 : inner.rindex("</script>")]
    deferred = '<script type="text/plain" id="mfx-plots-script">' + inner.replace("</", "<\\/") + "</script>"
    return grid_script + "\n" + deferred, divs


def _bokeh_js() -> str:
    from bokeh.resources import Resources

    return Resources(mode="inline", components=["bokeh"]).render_js()


_CSS = """
body { font-family: system-ui, sans-serif; font-size: 13px; margin: 10px 14px; color: #222; }
h1 { font-size: 17px; margin: 2px 0 2px; } .desc { color: #555; margin-bottom: 6px; }
#mfx-main { display: flex; gap: 18px; align-items: flex-start; flex-wrap: wrap; }
#mfx-left { width: 600px; } #mfx-right { min-width: 860px; flex: 1; }
.ctl { display: inline-block; margin: 2px 10px 4px 0; } .ctl label { color: #555; margin-right: 3px; }
select { font-size: 12px; } .plots { display: flex; flex-wrap: wrap; gap: 6px; }
#mfx-legend span.sw { display: inline-block; width: 11px; height: 11px; margin: 0 3px 0 8px;
  border: 1px solid #888; vertical-align: -1px; }
#mfx-run-head { padding: 6px 8px; background: #f4f4f4; border-radius: 4px; margin-bottom: 6px; }
#mfx-run-head .st-ok { color: #1a7f37; font-weight: 600; } #mfx-run-head .st-bad { color: crimson; font-weight: 600; }
#mfx-case { width: 100%; font-family: monospace; font-size: 12px; padding: 3px; box-sizing: border-box; }
#mfx-outcome table { border-collapse: collapse; font-size: 12px; }
#mfx-outcome td { padding: 1px 8px 1px 0; vertical-align: top; } #mfx-outcome td.k { color: #555; }
#mfx-outcome { columns: 2; max-width: 860px; } .muted { color: #777; }
#mfx-slider-row { margin: 4px 0; } #mfx-slider { width: 300px; vertical-align: middle; }
"""

_BODY = """
<h1>Scene <code>{scene}</code> <span class="muted">({kind}, {n} runs)</span></h1>
<div class="desc">{desc} &middot; <a href="index.html">all scenes</a></div>
<div id="mfx-main">
 <div id="mfx-left">
  <div id="mfx-controls"></div>
  <div id="mfx-legend"></div>
  {grid}
  <div class="muted" id="mfx-gridnote">Click a cell to show its run; hover for its class and status.
   Hatched with a crimson edge: the run did not finish (its status); blank with a dashed edge: no
   result yet.</div>
 </div>
 <div id="mfx-right">
  <div id="mfx-run-head">No run selected.</div>
  <div class="plots">{zc}{za}</div>
  <div class="plots">{ms}{mc}</div>
  <div class="plots"><div>{surf}
   <div id="mfx-slider-row">t <input id="mfx-slider" type="range" min="0" max="0" value="0" step="1">
    <span id="mfx-slider-t"></span> &nbsp; view <input id="mfx-azim" type="range" min="-180" max="180"
    value="-60" step="5" style="width:110px;vertical-align:middle"></div></div>
   <div id="mfx-movie"></div></div>
  <h3 style="font-size:14px;margin:8px 0 2px">Outcome row</h3>
  <div id="mfx-outcome" class="muted">-</div>
 </div>
</div>
"""


def _page(grid: dict, title: str) -> str:
    script, divs = _bokeh_parts(grid)
    data = json.dumps(grid, separators=(",", ":"), default=str).replace("</", "<\\/")
    body = _BODY.format(
        scene=html.escape(grid["scene"]),
        kind=html.escape(grid["kind"]),
        n=len(grid["runs"]["id"]),
        desc=html.escape(grid["description"] or ""),
        **divs,
    )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">\n'
        f'<title>{html.escape(title)}</title>\n<link rel="icon" href="data:,">\n'
        f"<style>{_CSS}</style>\n"
        f"<script>performance.mark('mfx-head');</script>\n{_bokeh_js()}\n"
        f"<script>window.MFX_DATA = {data};</script>\n"
        f"<script>\n{_STATIC.read_text()}\n</script>\n"
        f"</head><body>\n{body}\n{script}\n</body></html>\n"
    )


def _index_page(entries: list[dict], results: Path) -> str:
    rows = []
    for e in entries:
        link = (
            f'<a href="{html.escape(e["page"])}">{html.escape(e["name"])}</a>'
            if e.get("page")
            else html.escape(e["name"])
        )
        rows.append(
            f"<tr><td>{link}</td><td>{html.escape(e['kind'])}</td><td>{e['n']}</td>"
            f"<td>{html.escape(e['status'])}</td><td>{html.escape(e['description'] or '')}</td></tr>"
        )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>membrane-flutter explorer</title>'
        '<link rel="icon" href="data:,">'
        f"<style>{_CSS} table {{ border-collapse: collapse; }} td, th {{ padding: 3px 10px 3px 0; "
        "text-align: left; vertical-align: top; }</style></head><body>"
        f"<h1>Scenes of {html.escape(str(results))}</h1><table><tr><th>scene</th><th>kind</th>"
        "<th>runs</th><th>status</th><th>description</th></tr>" + "".join(rows) + "</table>"
        '<p class="muted">stability_boundary scenes have no runs (one row per crossing): see their figure '
        "and table.</p></body></html>\n"
    )


def build_explorer(results="results", scene=None, config=None, out=None, progress=print) -> Path:
    """Write the explorer of ``results`` (every scene and an index, or the one ``scene``) under
    ``out`` (default ``results/explorer``); returns the page to open."""
    results = Path(results)
    if not (results / "tables").exists() and not (results / "runs").exists():
        raise FileNotFoundError(f"{results} has no tables/ or runs/: not a results folder of the workflow")
    out = Path(out) if out is not None else results / "explorer"
    cfg = config if isinstance(config, dict) else load_config(config or DEFAULT_CONFIG)
    sweep = Sweep(cfg)
    movies = _movies(results)
    names = [scene] if scene else list(sweep.scenes)
    if scene and scene not in sweep.scenes:
        raise KeyError(f"no scene {scene!r} in the config; scenes are: {', '.join(sweep.scenes)}")
    pages = {}
    for name in names:
        if sweep.scenes[name].kind == "stability_boundary":
            continue
        pages[name] = build_scene(name, results, cfg, out, sweep=sweep, progress=progress, movies=movies)
    entries = []
    for name, sc in sweep.scenes.items():
        tab = results / "tables" / f"{name}.csv"
        status = ""
        if tab.exists() and sc.kind != "stability_boundary":
            st = pd.read_csv(tab, usecols=lambda c: c == "status")
            if "status" in st:
                status = ", ".join(
                    f"{k} {v}" for k, v in st["status"].fillna("missing").value_counts().items()
                )
        page = out / f"{name}.html"
        entries.append(
            {
                "name": name,
                "kind": sc.kind,
                "n": len(sc.runs),
                "status": status or ("no table yet" if sc.kind != "stability_boundary" else "-"),
                "description": sc.description,
                "page": page.name if page.exists() and sc.kind != "stability_boundary" else None,
            }
        )
    index = out / "index.html"
    index.write_text(_index_page(entries, results))
    return pages[scene] if scene else index


def serve(directory, port: int = 0, open_page: str | None = None):
    """Serve ``directory`` on http://127.0.0.1:port (0: a free port) until interrupted; opens
    ``open_page`` (a file name in it) in the browser. Returns nothing (blocks)."""
    import functools
    import http.server
    import webbrowser

    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(directory))
    with http.server.ThreadingHTTPServer(("127.0.0.1", port), handler) as httpd:
        url = f"http://127.0.0.1:{httpd.server_address[1]}/{open_page or ''}"
        print(f"serving {directory} at {url} (Ctrl-C to stop)")
        if open_page is not None:
            webbrowser.open(url)
        try:
            httpd.serve_forever()
        except KeyboardInterrupt:
            pass
