"""Accuracy against cost: errors of numerical variants relative to a reference run.

Scene kind ``accuracy`` (:data:`solver.study.scenes.KINDS`): the scene's ``points`` are physical cases,
its ``variants`` numerical settings (resolution, dt, wake, tolerance, strain law, ...), and
``plot.reference`` the index of the variant taken as the exact answer (the finest run). For every
point, each variant's run is compared with the reference run of the same point:

``z_center``    |z_c - z_c,ref| / |z_c,ref|, z_c = z at the membrane centre at the final time
                (only where the reference ends steady: a steady deflection);
``shape``       max |z - z_ref| / max |z_ref| over the final surface, the reference surface
                interpolated bilinearly in (alpha1, alpha2) onto the run's nodes (steady only);
``frequency``   |f - f_ref| / f_ref, f the dominant frequency of the late window
                (:func:`solver.study.outcomes.long_time`; only where the reference oscillates);
``amplitude``   |A - A_ref| / A_ref, A = late-time max |z| (only where the reference oscillates);
``growth_rate`` |s - s_ref| / |s_ref|, s the growth rate of the linear phase
                (:func:`solver.study.outcomes.growth_phase`).

A measure is NaN where it does not apply or where either run did not end ``ok``. ``wall_time`` is
the run's stepping time in seconds (store attribute), ``cpu_per_time`` that per unit of simulated
time (the cost measure of the step size: ``dt: adaptive`` takes as many steps as its tolerance
needs). A run is on the Pareto front of a measure
when no other run of its point is both faster and more accurate in it.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .outcomes import open_run

MEASURES = ("z_center", "shape", "frequency", "amplitude", "growth_rate")
OSCILLATING = ("periodic", "nonperiodic")


def _num(v) -> float:
    try:
        v = float(v)
    except (TypeError, ValueError):
        return math.nan
    return v


def _rel(a, b) -> float:
    a, b = _num(a), _num(b)
    if not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return math.nan
    return abs(a - b) / abs(b)


def _final_surface(ds):
    z = ds["r"].isel(t=-1).sel(xyz="z").values.astype(float)
    return ds["alpha1"].values.astype(float), ds["alpha2"].values.astype(float), z


def shape_error(ds, ds_ref) -> float:
    """max |z - z_ref| / max |z_ref| over the final surface of ds (reference interpolated)."""
    from scipy.interpolate import RegularGridInterpolator

    a1, a2, z = _final_surface(ds)
    b1, b2, zr = _final_surface(ds_ref)
    scale = np.abs(zr).max()
    if not scale > 0:
        return math.nan
    interp = RegularGridInterpolator((b1, b2), zr, method="linear")
    A1, A2 = np.meshgrid(a1, a2, indexing="ij")
    zi = interp(np.stack([A1.ravel(), A2.ravel()], -1)).reshape(z.shape)
    return float(np.abs(z - zi).max() / scale)


def pareto(wall, err) -> np.ndarray:
    """Boolean mask of the points (wall, err) not dominated by another point (both smaller or
    equal, one strictly); NaN errors are never on the front."""
    wall, err = np.asarray(wall, float), np.asarray(err, float)
    ok = np.isfinite(wall) & np.isfinite(err)
    front = np.zeros(wall.shape, bool)
    for k in np.flatnonzero(ok):
        dom = ok & (wall <= wall[k]) & (err <= err[k]) & ((wall < wall[k]) | (err < err[k]))
        front[k] = not dom.any()
    return front


def error_table(spec: dict, table: pd.DataFrame, store_of) -> pd.DataFrame:
    """One row per run of an accuracy scene: point, variant, status, cost and the error of each
    measure against the point's reference run, with ``pareto_<measure>`` flags.

    spec: :meth:`solver.study.scenes.Scene.spec`; table: the scene's outcome rows; store_of: run id ->
    store path (or an opened Dataset, or None)."""
    ref_label = spec["variants"][spec["plot"].get("reference", 0)]
    rows_by_id = {r["run_id"]: r for r in table.to_dict("records")} if len(table) else {}
    groups: dict[str, list] = {}
    for rid, coords in spec["runs"]:
        point = (
            ", ".join(
                f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                for k, v in coords.items()
                if k != "variant"
            )
            or "case"
        )
        groups.setdefault(point, []).append((rid, coords["variant"]))
    opened: dict = {}

    def ds_of(rid):
        if rid not in opened:
            path = store_of(rid)
            try:
                if path is None or hasattr(path, "data_vars"):  # None or already a Dataset
                    opened[rid] = path
                else:
                    opened[rid] = open_run(path)
            except Exception:  # unreadable store: its errors are NaN
                opened[rid] = None
        return opened[rid]

    out = []
    for point, members in groups.items():
        ref_id = next((rid for rid, v in members if v == ref_label), None)
        ref = rows_by_id.get(ref_id, {})
        ref_ok = ref.get("status") == "ok"
        steady = ref_ok and ref.get("long_time") == "steady"
        osc = ref_ok and ref.get("long_time") in OSCILLATING
        for rid, variant in members:
            row = rows_by_id.get(rid, {"status": "missing"})
            ok = row.get("status") == "ok" and ref_ok
            n_steps = _num(row.get("n_steps"))
            wall = _num(row.get("wall_time"))
            t_reached = _num(row.get("t_reached"))
            rec = {
                "point": point,
                "variant": variant,
                "reference": rid == ref_id,
                "run_id": rid,
                "status": row.get("status"),
                "wall_time": wall,
                "n_steps": n_steps,
                "ms_per_step": 1e3 * wall / n_steps if n_steps and n_steps > 0 else math.nan,
                # CPU seconds per unit of simulated time: the measure that compares step sizes
                "cpu_per_time": wall / t_reached if t_reached > 0 else math.nan,
                "iterations_per_step": _num(row.get("iterations_per_step")),
                "long_time": row.get("long_time"),
            }
            err = dict.fromkeys(MEASURES, math.nan)
            if ok and rid != ref_id:
                err["growth_rate"] = _rel(row.get("growth_rate"), ref.get("growth_rate"))
                if osc:
                    err["frequency"] = _rel(row.get("frequency"), ref.get("frequency"))
                    err["amplitude"] = _rel(row.get("amplitude"), ref.get("amplitude"))
                if steady:
                    ds, dr = ds_of(rid), ds_of(ref_id)
                    if ds is not None and dr is not None:
                        err["z_center"] = _rel(ds["z_center"].values[-1], dr["z_center"].values[-1])
                        err["shape"] = shape_error(ds, dr)
            rec.update({f"err_{m}": v for m, v in err.items()})
            out.append(rec)
    df = pd.DataFrame(out)
    for m in MEASURES:
        df[f"pareto_{m}"] = False
        for _, idx in df.groupby("point").groups.items():
            sub = df.loc[idx]
            df.loc[idx, f"pareto_{m}"] = pareto(sub["wall_time"], sub[f"err_{m}"])
    return df
