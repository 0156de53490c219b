"""A sweep read as one labelled dataset: the runs of a scene on its axes, or every run along ``run``.

:func:`open_scene` stacks the run stores of one scene (lazily: every store is opened with
``xarray.open_zarr``, so the arrays stay dask arrays until computed) into one
:class:`xarray.Dataset` whose dimensions are the scene's coordinates plus the stores' own:

* each sweep **axis** is a dimension (``R1``, ``T0``, ``ic``, ... with their values);
* **variants** give a ``variant`` dimension (their labels, ``"base"`` for ``{}``);
* explicit **points** give a ``point`` dimension with the point fields as coordinates along it
  (or, when the points set a single field to distinct values, a dimension named by that field);
* the store dimensions ``t``, ``i``, ``j``, ``xyz`` (and ``step`` for per-step diagnostics).

Alignment: every store's output times are rounded to 1e-9 and the runs are joined on the union of
their times (an outer join), so a run stopped early (a stop rule, a failure) or stored at another
cadence is NaN where it has no sample. Per-step variables (``iterations``, ``residual``, ...)
are indexed by the step number and joined the same way. Node variables (dims ``i``/``j``) are
kept only when every run has the same node counts (a panel-refinement scene has not: its node
variables are dropped, listed in ``attrs["dropped"]``, and its time series remain).

The outcome columns of ``results/tables/<scene>.csv`` become data variables on the scene's
dimensions (``status``, ``stability``, ``long_time``, ``growth_rate``, ``frequency``, ...). A run
with no store yet (not computed, or its job failed) is NaN everywhere with ``status`` from its
outcome row, or ``"missing"`` when it has none.

:func:`open_sweep` gives every run of a results folder along one ``run`` dimension, with the
parameters of ``results/tables/runs.csv`` as coordinates, for ad-hoc queries
(``ds.where(ds.bc == "FRFR", drop=True)``).
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .outcomes import COLUMNS
from .scenes import Sweep, load_config

__all__ = ["open_scene", "open_sweep", "scene_dims", "summary", "DEFAULT_CONFIG"]

#: the config used when none is given (relative to the working directory, as for snakemake)
DEFAULT_CONFIG = "config/config.yaml"
#: per-run variables dropped from the stacked view (their dimension has no meaning across runs)
_DROP_DIMS = ("rejection",)
_T_DECIMALS = 9


def _open_store(path) -> xr.Dataset:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:  # the solver writes consolidated metadata: 2-3x faster to open (8 vs 18 ms)
            ds = xr.open_zarr(str(path), consolidated=True, decode_cf=False)
        except (KeyError, ValueError, OSError):
            ds = xr.open_zarr(str(path), consolidated=None)
    drop = [v for v in ds.variables if any(d in _DROP_DIMS for d in ds[v].dims)]
    ds = ds.drop_vars(drop)
    if "t" in ds.dims:
        ds = ds.assign_coords(t=np.round(ds["t"].values, _T_DECIMALS))
    if "step" in ds.dims:
        ds = ds.assign_coords(step=np.arange(ds.sizes["step"]))
    return ds


def _stack(datasets: list[xr.Dataset], dim: str) -> tuple[xr.Dataset, list[str]]:
    """Concatenate run datasets along ``dim`` (outer join on t and step); node variables only
    when every run has the same node counts. Returns the dataset and the dropped variables."""
    sizes = {(d.sizes.get("i"), d.sizes.get("j")) for d in datasets}
    dropped: list[str] = []
    if len(sizes) > 1:
        node_vars = sorted({v for d in datasets for v in d.variables if {"i", "j"} & set(d[v].dims)})
        dropped = [v for v in node_vars if v not in ("alpha1", "alpha2")] + ["alpha1", "alpha2"]
        datasets = [d.drop_vars([v for v in node_vars if v in d.variables]) for d in datasets]
    out = _stack_same_grid(datasets, dim)
    if out is None:
        out = xr.concat(
            datasets,
            dim=dim,
            join="outer",
            coords="minimal",
            compat="override",
            combine_attrs="drop",
            fill_value=np.nan,
        )
    return out, dropped


def _stack_same_grid(datasets: list[xr.Dataset], dim: str) -> xr.Dataset | None:
    """The common case, fast: every run has the same variables, sizes and index values (one
    cadence, no early stop), so each variable is one ``dask.array.stack`` of the runs' arrays
    (xarray's concat aligns and expands run by run: ~15 ms a run). None if not applicable."""
    import dask.array as da

    first = datasets[0]
    names = list(first.data_vars)
    for d in datasets[1:]:
        if list(d.data_vars) != names or dict(d.sizes) != dict(first.sizes):
            return None
        for k in first.indexes:
            if k not in d.indexes or not first.indexes[k].equals(d.indexes[k]):
                return None
    data = {}
    for v in names:
        arrs = [d[v].data for d in datasets]
        if not all(isinstance(a, da.Array) for a in arrs):
            arrs = [da.asarray(a) for a in arrs]
        data[v] = ((dim,) + first[v].dims, da.stack(arrs, axis=0))
    coords = {k: c for k, c in first.coords.items() if dim not in c.dims}
    return xr.Dataset(data, coords=coords)


def _placeholder(template: xr.Dataset) -> xr.Dataset:
    """An all-NaN run shaped like ``template`` (a run without a store), lazily."""
    import dask.array as da

    out = {}
    for name, v in template.data_vars.items():
        out[name] = (v.dims, da.full(v.shape, np.nan, dtype=float, chunks=v.shape or None))
    coords = {k: c for k, c in template.coords.items()}
    return xr.Dataset(out, coords=coords)


def scene_dims(scene) -> tuple[list[str], list[dict]]:
    """(dimension names, per-run coordinate values) of a :class:`~.scenes.Scene`: the point
    dimension (``point``, or the single point field), ``variant``, then the axes."""
    point_keys = [k for k in scene.point_keys if k != "variant"]
    dims: list[str] = []
    point_dim = None
    if point_keys:
        pts = []
        for r in scene.runs:
            p = tuple((k, json.dumps(r.coords.get(k), default=str)) for k in point_keys)
            if p not in pts:
                pts.append(p)
        single = len(point_keys) == 1 and len({p[0][1] for p in pts}) == len(pts)
        point_dim = point_keys[0] if single else "point"
        dims.append(point_dim)
    if scene.variants:
        dims.append("variant")
    dims += [a for a in scene.axes if a not in dims]
    values = []
    seen_pts: list = []
    for r in scene.runs:
        v = {}
        if point_dim == "point":
            p = tuple((k, json.dumps(r.coords.get(k), default=str)) for k in point_keys)
            if p not in seen_pts:
                seen_pts.append(p)
            v["point"] = seen_pts.index(p)
        elif point_dim is not None:
            v[point_dim] = r.coords[point_dim]
        if scene.variants:
            v["variant"] = r.coords["variant"]
        for a in scene.axes:
            v[a] = r.coords[a]
        values.append(v)
    return dims, values


def _outcome_vars(table: pd.DataFrame | None, ids: list[str]) -> dict[str, np.ndarray]:
    """Outcome columns for the runs ``ids`` (NaN, status "missing" where a run has no row):
    numeric columns as float, text columns as object arrays."""
    if table is None:
        return {"status": np.array(["missing"] * len(ids), dtype=object)}
    t = table.drop_duplicates("run_id").set_index("run_id").reindex(ids)
    out = {}
    for c in COLUMNS:
        if c not in t.columns:
            continue
        col = t[c]
        out[c] = (
            col.to_numpy(dtype=float)
            if col.dtype.kind in "fiub"
            else col.astype(object).where(col.notna(), np.nan).to_numpy()
        )
    out["status"] = (
        t["status"].fillna("missing").astype(object).to_numpy()
        if "status" in t
        else np.array(["missing"] * len(ids), dtype=object)
    )
    return out


def _with_store_status(outcome: dict, ids: list[str], present: dict) -> dict:
    """Status of a run not yet classified: its store's own ``status`` attribute."""
    st = outcome["status"]
    for k, i in enumerate(ids):
        if st[k] == "missing" and i in present:
            st[k] = present[i].attrs.get("status", "missing")
    return outcome


def _read_table(path: Path) -> pd.DataFrame | None:
    return pd.read_csv(path, dtype={"run_id": str}) if path.exists() else None


def open_scene(name: str, results="results", config=None) -> xr.Dataset:
    """The runs of scene ``name`` as one lazily loaded dataset on the scene's dimensions.

    ``results`` is the results folder of the workflow; ``config`` the config the workflow ran (a
    path or a mapping; default ``config/config.yaml``). See the module docstring for the layout.
    """
    results = Path(results)
    cfg = load_config(config or DEFAULT_CONFIG) if not isinstance(config, dict) else config
    sweep = Sweep(cfg)
    if name not in sweep.scenes:
        raise KeyError(f"no scene {name!r} in the config; scenes are: {', '.join(sweep.scenes)}")
    scene = sweep.scenes[name]
    dims, values = scene_dims(scene)
    ids = [r.run_id for r in scene.runs]
    stores = {i: results / "runs" / f"{i}.zarr" for i in ids}
    present = {i: _open_store(p) for i, p in stores.items() if p.exists()}
    table = _read_table(results / "tables" / f"{name}.csv")
    outcome = _with_store_status(_outcome_vars(table, ids), ids, present)
    if present:
        template = next(iter(present.values()))
        runs = [present.get(i) if i in present else _placeholder(template) for i in ids]
        ds, dropped = _stack(runs, "run")
    else:
        ds, dropped = xr.Dataset(coords={"run": np.arange(len(ids))}), []
    ds["run_id"] = ("run", np.asarray(ids, dtype=object))
    for k, v in outcome.items():
        ds[k] = ("run", v)
    for d in dims:
        ds = ds.assign_coords({d: ("run", [v[d] for v in values])})
    if len(dims) == 1:
        ds = ds.swap_dims(run=dims[0])
    elif dims:
        ds = ds.set_index(run=dims).unstack("run")
        ds["status"] = ds["status"].fillna("missing")
    ds = ds.transpose(*dims, ...)
    if "point" in dims:  # the point fields as coordinates along ``point``
        for k in [k for k in scene.point_keys if k != "variant"]:
            by_point = {v["point"]: getattr(r.case, k) for v, r in zip(values, scene.runs)}
            ds = ds.assign_coords({k: ("point", [by_point[p] for p in ds["point"].values])})
    ds.attrs.update(
        scene=name,
        kind=scene.kind,
        description=scene.description,
        dims=json.dumps(dims),
        dropped=json.dumps(dropped),
        n_runs=len(ids),
        n_stores=len(present),
    )
    return ds


def open_sweep(results="results", variables=None) -> xr.Dataset:
    """Every run store of ``results/runs`` along a ``run`` dimension (run ids as its index), the
    parameters of ``results/tables/runs.csv`` as coordinates on it, the outcome columns of
    ``results/tables/outcomes.csv`` as variables. ``variables`` keeps only those store
    variables (default: all that stack)."""
    results = Path(results)
    runs_tab = _read_table(results / "tables" / "runs.csv")
    paths = sorted((results / "runs").glob("*.zarr"))
    ids = [p.name[:-5] for p in paths]
    if runs_tab is not None:
        known = set(runs_tab["run_id"])
        ids = [i for i in ids if i in known]
    if not ids:
        raise FileNotFoundError(f"no run stores under {results / 'runs'}")
    from tqdm.auto import tqdm

    present = {
        i: _open_store(results / "runs" / f"{i}.zarr")
        for i in tqdm(ids, desc="opening run stores", unit="run", disable=len(ids) < 500)
    }
    outcome = _with_store_status(
        _outcome_vars(_read_table(results / "tables" / "outcomes.csv"), ids), ids, present
    )
    dsets = [
        d if variables is None else d[[v for v in variables if v in d.variables]] for d in present.values()
    ]
    ds, dropped = _stack(dsets, "run")
    ds = ds.assign_coords(run=ids)
    if runs_tab is not None:
        params = runs_tab.set_index("run_id").loc[ids]
        for c in params.columns:
            ds = ds.assign_coords({c: ("run", params[c].to_numpy())})
    for k, v in outcome.items():
        if k in ds.coords:
            continue
        ds[k] = ("run", v)
    ds.attrs.update(dropped=json.dumps(dropped), n_runs=len(ids))
    return ds


def summary(ds: xr.Dataset) -> str:
    """A few lines on a scene dataset: its dimensions, statuses and variables."""
    dims = json.loads(ds.attrs.get("dims", "[]"))
    lines = [
        f"scene {ds.attrs.get('scene')!r} ({ds.attrs.get('kind')}): {ds.attrs.get('description', '')}".rstrip(),
        f"  {ds.attrs.get('n_runs')} runs, {ds.attrs.get('n_stores')} stores present",
    ]
    for d in dims:
        vals = ", ".join(str(v) for v in ds[d].values[:8]) + (" ..." if ds.sizes[d] > 8 else "")
        lines.append(f"  {d} ({ds.sizes[d]}): {vals}")
    if "status" in ds:
        st = pd.Series(np.asarray(ds["status"].values).ravel()).value_counts()
        lines.append("  status: " + ", ".join(f"{k} {v}" for k, v in st.items()))
    for c in ("stability", "long_time"):
        if c in ds:
            st = pd.Series(np.asarray(ds[c].values).ravel()).dropna().value_counts()
            if len(st):
                lines.append(f"  {c}: " + ", ".join(f"{k} {v}" for k, v in st.items()))
    store_dims = [d for d in ds.dims if d not in dims]
    lines.append("  store dims: " + ", ".join(f"{d}={ds.sizes[d]}" for d in store_dims))
    lines.append("  variables: " + ", ".join(sorted(ds.data_vars)))
    dropped = json.loads(ds.attrs.get("dropped", "[]"))
    if dropped:
        lines.append("  dropped (node counts differ between runs): " + ", ".join(dropped))
    return "\n".join(lines)
