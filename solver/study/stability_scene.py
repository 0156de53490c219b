"""Scenes computed by the linear stability engine (:mod:`solver.stability`): no runs, no stores.

A stability_map scene with ``method: eigen`` and a stability_boundary scene are split into
*lines* (:meth:`solver.study.scenes.Scene.lines`): the points that differ only in the scene's y
(T0 by default), in increasing y. One job per line (rule ``stability_line``,
``results/stability/<line id>.json``) evaluates the leading mode at every point of the line (the
flow operators are built once per line: along it only the membrane changes) and root-finds the
crossing between every two neighbouring points whose leading growth rates have opposite signs.

Tables (one row per point: ``point_table``; one row per crossing: ``crossing_table``) carry the
scene's coordinates first, then the case parameters and the results. A point whose eigen solve
fails (ARPACK without convergence, a singular reduced system) is a row with status and reason,
and the line goes on; no crossing is sought next to it.
"""

from __future__ import annotations

import json
import math
import time

from ..case import Case

#: case fields shown in the tables after the scene's coordinates
PARAM_COLUMNS = ("bc", "R1", "T0", "T0c", "T0s", "nu", "chi", "n_chord", "n_span", "dt")
#: result columns of a point row
POINT_COLUMNS = (
    "status",
    "reason",
    "stability",
    "instability",
    "type",
    "growth_rate",
    "frequency",
    "frequency_cycles",
    "symmetric",
    "real",
    "complete_below_frequency",
    "n_solves",
    "wall_s",
)
#: result columns of a crossing row
CROSSING_COLUMNS = (
    "status",
    "reason",
    "critical",
    "log10_critical",
    "crossing",
    "type",
    "frequency",
    "symmetric",
    "lo",
    "hi",
    "evaluations",
    "wall_s",
)


def compute_line(line: dict, progress=print) -> dict:
    """Evaluate one line (a dict of :meth:`Scene.lines`): {"id", "points": [records],
    "crossings": [records]}; a record has ``point_id`` / ``coords`` and the result columns."""
    from ..stability import crossing, point

    axis = line["axis"]
    kw = {"max_frequency": line["max_frequency"]}
    flow = None
    points = []
    for pid, coords, cdict in line["points"]:
        case = Case.from_dict(cdict)
        t0 = time.perf_counter()
        try:
            rec, flow = point(case, flow, **kw)
            rec.update(status="ok", reason="")
        except Exception as err:  # numerical failure is data: the line goes on
            rec = {"status": "failed", "reason": f"{type(err).__name__}: {err}"}
        rec.update(point_id=pid, coords=coords, value=getattr(case, axis), wall_s=time.perf_counter() - t0)
        points.append(rec)
        progress(
            f"{axis} = {rec['value']:.6g}: {rec.get('type', rec['status'])}, growth rate "
            f"{rec.get('growth_rate', math.nan):.5g} ({rec['wall_s']:.1f} s)"
        )
    crossings = []
    for a, b in zip(points[:-1], points[1:]):
        if a["status"] != "ok" or b["status"] != "ok" or a["growth_rate"] * b["growth_rate"] > 0:
            continue
        case = Case.from_dict(line["points"][points.index(a)][2])
        t0 = time.perf_counter()
        log = a["value"] > 0 and b["value"] > 0
        coords = {k: v for k, v in a["coords"].items() if k != axis}
        cache = {}
        if log:  # the two ends are known
            cache = {math.log10(a["value"]): a, math.log10(b["value"]): b}
        try:
            rec = crossing(
                case, axis, a["value"], b["value"], flow, xtol=line["xtol"], log=log, cache=cache, **kw
            )
            flow = rec.pop("flow")
            rec.update(status="ok", reason="")
        except Exception as err:
            rec = {
                "status": "failed",
                "reason": f"{type(err).__name__}: {err}",
                "lo": a["value"],
                "hi": b["value"],
            }
        crit = rec.get("critical")
        rec.update(
            coords=coords,
            wall_s=time.perf_counter() - t0,
            log10_critical=math.log10(crit) if crit and crit > 0 else None,
        )
        crossings.append(rec)
        progress(
            f"crossing in ({a['value']:.6g}, {b['value']:.6g}): {rec.get('critical')} "
            f"({rec.get('crossing', rec['status'])}, {rec['wall_s']:.1f} s)"
        )
    return {"id": line["id"], "axis": axis, "points": points, "crossings": crossings}


def _params(case_dict: dict) -> dict:
    c = Case.from_dict(case_dict)
    return {k: getattr(c, k) for k in PARAM_COLUMNS}


def point_table(spec: dict, results: dict):
    """One row per point of an eigen scene in scene order: coordinates, parameters, results.
    ``results``: line id -> the dict of :func:`compute_line`."""
    import pandas as pd

    cases = {pid: cd for line in spec["lines"] for pid, _, cd in line["points"]}
    recs = {p["point_id"]: p for line in spec["lines"] for p in results[line["id"]]["points"]}
    coords = spec["coords"]
    rows = []
    for pid, crd in spec["runs"]:
        row = {"run_id": pid, **{c: crd.get(c) for c in coords}}
        row.update({k: v for k, v in _params(cases[pid]).items() if k not in coords})
        r = recs.get(pid, {"status": "missing"})
        row.update({c: r.get(c) for c in POINT_COLUMNS})
        rows.append(row)
    return pd.DataFrame(rows)


def crossing_table(spec: dict, results: dict):
    """One row per crossing of an eigen scene (lines in scene order): the line's coordinates (all
    but the scanned y), its parameters (y omitted) and the crossing."""
    import pandas as pd

    axis = spec["plot"]["y"]
    coords = [c for c in spec["coords"] if c != axis]
    rows = []
    for line in spec["lines"]:
        first = line["points"][0]
        base = {c: first[1].get(c) for c in coords}
        params = {k: v for k, v in _params(first[2]).items() if k not in coords and k != axis}
        for r in results[line["id"]]["crossings"]:
            rows.append(
                {
                    "line_id": line["id"],
                    **base,
                    **params,
                    "axis": axis,
                    **{c: r.get(c) for c in CROSSING_COLUMNS},
                }
            )
    cols = [
        "line_id",
        *coords,
        *[k for k in PARAM_COLUMNS if k not in coords and k != axis],
        "axis",
        *CROSSING_COLUMNS,
    ]
    return pd.DataFrame(rows, columns=cols)


def load_results(paths) -> dict:
    out = {}
    for p in paths:
        with open(p) as fh:
            d = json.load(fh)
        out[d["id"]] = d
    return out
