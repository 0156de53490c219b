"""The adaptive step against the fixed one: whole runs of real cells, side by side.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 \
        python benchmarks/adaptive_step.py --cells f5 --t-end 200 [--rtol 3e-4] [--reference 3]

For each cell (default: ten cells of the fig. 5 mosaic, FFFF, chi = 1, nu = 0, skewed start, 20 x
40 panels) the fixed step (dt = 0.05, the Case default) and ``dt: adaptive`` run at the same time
in two processes (so that both see the same load), from t = 0 to ``--t-end``. Per run it records
the wall time, the steps (accepted, rejected, and why), the iterations, the CPU seconds per unit
of simulated time in three phases (start-up t <= 10, growth 10 < t <= 50, late t > 50), the
classifier's outcome (solver.study.outcomes.classify) and, for the adaptive run, the difference
of z_center(t) from the fixed run's at the output times.

``--reference N`` also runs, for the first N cells, the dt -> 0 reference of the same start: the
paper's prescribed start at dt = 0.05, then steps of 0.0125 (fixed), so that both runs' errors
can be measured against it (z_center(t) at the output times, and the outcome columns). A fixed
run at dt = 0.0125 from t = 0 starts from another state (the prescribed start lasts 3 dt).

One JSON line per run (with its z_center trace at the output times) is appended to ``--out``
(benchmarks/adaptive_step.jsonl) as soon as the run ends; ``--table`` compares the runs and
prints the Markdown table of studies/adaptive-step/README.md.
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

#: the fig. 5 cells (FFFF, chi = 1, nu = 0, skewed start): (log10 R1, log10 T0)
FIG5 = [(-2, -0.5), (-1.5, -0.3), (-1, -0.75), (-0.5, -0.5), (0, -0.3), (0.5, -0.5), (0.5, -0.3),
        (1, -0.75), (1.5, -0.5), (2, -0.3)]  # fmt: skip
PHASES = ((0.0, 10.0, "startup"), (10.0, 50.0, "growth"), (50.0, np.inf, "late"))
#: outcome columns compared between runs
OUTCOME = ("stability", "instability", "long_time", "symmetry", "sidedness", "waves")


def cell_case(lr1, lt0, t_end, n_chord, n_span, **kw):
    from solver import Case

    return Case(
        bc="FFFF", chi=1.0, nu=0.0, ic="skewed", R1=10.0**lr1, T0=10.0**lt0, n_chord=n_chord,
        n_span=n_span, t_end=t_end, **kw,
    )  # fmt: skip


def fine_after_start(case, h):
    """The dt -> 0 reference of case's start: the prescribed start at case.dt, then steps h;
    snapshots at case's output times, recorded as solver.simulation records them (a Dataset
    the classifier reads), and the wall time."""
    from solver.simulation import _Run

    R = _Run(case, None)
    I = R.integ
    I.start(on_state=lambda: R.record() if I.n == 0 else None)
    every = case.output_every * case.dt
    t0 = time.perf_counter()
    while I.t < case.t_end - 1e-9:
        ts = time.perf_counter()
        I.dt_cur, I.good_steps = min(h, case.t_end - I.t), -(10**9)
        st = I.step()
        for key, v in zip(("t_step", "iterations", "residual", "dt", "wall"),
                          (I.t, st.iterations, st.residual, st.dt, time.perf_counter() - ts)):  # fmt: skip
            R.steps[key].append(v)
        R.steps["error"].append(float("nan"))
        k = round(I.t / every)
        if abs(I.t - k * every) < 1e-9:
            R.record()
    wall = time.perf_counter() - t0
    return R.dataset(wall), wall


def one(job):
    """Run one job; returns its record (and the z_center trace for comparisons)."""
    import os

    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from solver import simulate
    from solver.study.outcomes import classify

    kind, lr1, lt0, a = job
    base = dict(t_end=a["t_end"], n_chord=a["n_chord"], n_span=a["n_span"])
    if kind == "reference":
        ds, wall = fine_after_start(cell_case(lr1, lt0, **base), a["h_ref"])
        row = classify(ds)
        return {
            "kind": kind, "log10_R1": lr1, "log10_T0": lt0, "h": a["h_ref"], "wall": wall, "status": "ok",
            "outcome": {k: row.get(k) for k in OUTCOME}, "z_center_mean_late": row.get("z_center_mean"),
            "amplitude": row.get("amplitude"), "frequency": row.get("frequency"),
            "trace": {"t": ds.t.values.tolist(), "z_center": ds.z_center.values.tolist()},
        }  # fmt: skip
    kw = {} if kind == "fixed" else {"step_control": "adaptive", "rtol": a["rtol"]}
    case = cell_case(lr1, lt0, **base, **kw)
    t0 = time.perf_counter()
    ds = simulate(case)
    wall = time.perf_counter() - t0
    ts, ws = ds.t_step.values, ds.wall_step.values
    phases = {}
    for lo, hi, name in PHASES:
        m = (ts > lo) & (ts <= hi)
        span = min(hi, float(ts[-1])) - lo if ts.size else 0.0
        if span > 0 and m.any():
            phases[name] = {
                "cpu_per_time": float(ws[m].sum() / span),
                "steps_per_time": float(m.sum() / span),
                "iterations_per_step": float(ds.iterations.values[m].mean()),
            }
    row = classify(ds)
    rec = {
        "kind": kind,
        "log10_R1": lr1,
        "log10_T0": lt0,
        "rtol": a["rtol"] if kind == "adaptive" else None,
        "wall": wall,
        "status": ds.attrs["status"],
        "t_reached": ds.attrs["t_reached"],
        "steps": int(ds.attrs["n_steps"]),
        "rejected": int(ds.attrs["n_rejected"]),
        "rejection_reasons": json.loads(ds.attrs["rejection_reasons"]),
        "iterations": int(ds.attrs["n_iterations"]),
        "dt_median": float(np.median(ds.dt_step.values)),
        "dt_max": float(ds.dt_step.values.max()),
        "cpu_per_time": float(ws.sum() / max(ds.attrs["t_reached"], 1e-9)),
        "phases": phases,
        "outcome": {k: row.get(k) for k in OUTCOME},
        "z_center_mean_late": row.get("z_center_mean"),
        "amplitude": row.get("amplitude"),
        "frequency": row.get("frequency"),
    }
    rec["trace"] = {"t": ds.t.values.tolist(), "z_center": ds.z_center.values.tolist()}
    return rec


def compare(rec, other) -> float:
    """max |z_center - z_center_other| over the common output times."""
    a, b = rec["trace"], other["trace"]
    tb = np.asarray(b["t"])
    out = []
    for t, z in zip(a["t"], a["z_center"]):
        k = int(np.argmin(np.abs(tb - t)))
        if abs(tb[k] - t) < 1e-9:
            out.append(abs(z - b["z_center"][k]))
    return float(max(out)) if out else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", default="f5", help="'f5' or a JSON list of [log10 R1, log10 T0]")
    ap.add_argument("--t-end", type=float, default=200.0)
    ap.add_argument("--n-chord", type=int, default=20)
    ap.add_argument("--n-span", type=int, default=40)
    ap.add_argument("--rtol", type=float, default=None, help="the adaptive run's rtol (Case default)")
    ap.add_argument("--reference", type=int, default=0, help="references for the first N cells")
    ap.add_argument("--h-ref", type=float, default=0.0125)
    ap.add_argument("--only-reference", action="store_true", help="the references alone")
    ap.add_argument("--label", default="current")
    ap.add_argument("--out", default=str(Path(__file__).with_name("adaptive_step.jsonl")))
    ap.add_argument("--table", nargs="*", default=None, help="print the table for these labels")
    ap.add_argument(
        "--fit", nargs="*", default=None, help="the cost model's adaptive constants from these labels"
    )
    a = ap.parse_args()
    if a.table is not None:
        return table(a.out, a.table)
    if a.fit is not None:
        return fit(a.out, a.fit)
    from solver import Case, __version__

    rtol = a.rtol if a.rtol is not None else Case.__dataclass_fields__["rtol"].default
    cells = FIG5 if a.cells == "f5" else [tuple(c) for c in json.loads(a.cells)]
    args = {"t_end": a.t_end, "n_chord": a.n_chord, "n_span": a.n_span, "rtol": rtol, "h_ref": a.h_ref}
    jobs = []
    for k, (lr1, lt0) in enumerate(cells):
        if not a.only_reference:
            jobs += [("fixed", lr1, lt0, args), ("adaptive", lr1, lt0, args)]
        if k < a.reference:
            jobs.append(("reference", lr1, lt0, args))
    # the fixed and adaptive runs of a cell side by side (two processes), the references after;
    # each record is written as soon as its run ends (with its z_center trace: --table compares)
    jobs.sort(key=lambda j: j[0] == "reference")
    meta = dict(label=a.label, solver_version=__version__, n_chord=a.n_chord, n_span=a.n_span, t_end=a.t_end)
    with ProcessPoolExecutor(2) as pool, open(a.out, "a") as fh:
        for r in pool.map(one, jobs):
            r.update(meta)
            fh.write(json.dumps(r) + "\n")
            fh.flush()
            print(json.dumps({k: v for k, v in r.items() if k not in ("phases", "trace")}), flush=True)


def table(path, labels):
    recs = [json.loads(x) for x in Path(path).read_text().splitlines() if x.strip()]
    recs = [r for r in recs if not labels or r["label"] in labels]
    by = {(r["label"], r["kind"], r["log10_R1"], r["log10_T0"]): r for r in recs}
    for r in recs:
        key = (r["label"], r["log10_R1"], r["log10_T0"])
        if r["kind"] == "adaptive" and (key[0], "fixed", *key[1:]) in by:
            r["z_center_diff_fixed"] = compare(r, by[(key[0], "fixed", *key[1:])])
        ref = by.get((key[0], "reference", *key[1:]))
        if ref is not None and r["kind"] != "reference":
            r["z_center_err_ref"] = compare(r, ref)
    fixed = {(r["label"], r["log10_R1"], r["log10_T0"]): r for r in recs if r["kind"] == "fixed"}
    print("| cell (log R1, log T0) | fixed CPU/time | adaptive CPU/time | ratio | late ratio | t = 1000 ratio | "
          "steps F/A | rejected | same outcome | Δz_center vs fixed | err vs ref F / A |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    ratios, late_ratios, long_ratios = [], [], []
    for r in recs:
        if r["kind"] != "adaptive":
            continue
        f = fixed.get((r["label"], r["log10_R1"], r["log10_T0"]))
        if f is None:
            continue
        ratio = f["cpu_per_time"] / r["cpu_per_time"]
        if f["status"] == r["status"] == "ok":  # a failed run's cost per time says how it failed
            ratios.append(ratio)
        late = long = float("nan")
        if "late" in f["phases"] and "late" in r["phases"] and f["status"] == r["status"] == "ok":
            late = f["phases"]["late"]["cpu_per_time"] / r["phases"]["late"]["cpu_per_time"]
            late_ratios.append(late)
            long = extrapolated(f, 1000.0) / extrapolated(r, 1000.0)
            long_ratios.append(long)
        same = all(f["outcome"][k] == r["outcome"][k] for k in OUTCOME)
        if f["status"] != "ok" or r["status"] != "ok":
            ratio_note = f" ({f['status']} t = {f['t_reached']:.3g} / {r['status']} t = {r['t_reached']:.3g})"
        else:
            ratio_note = ""
        diff = [k for k in OUTCOME if f["outcome"][k] != r["outcome"][k]]
        err = f"{f['z_center_err_ref']:.2g} / {r['z_center_err_ref']:.2g}" if "z_center_err_ref" in r else "–"
        ref = by.get((r["label"], "reference", r["log10_R1"], r["log10_T0"]))
        if ref is not None and "outcome" in ref:
            off = [[k for k in OUTCOME if x["outcome"][k] != ref["outcome"][k]] for x in (f, r)]
            err += " (outcome off the reference's: " + " / ".join(", ".join(o) or "none" for o in off) + ")"
        print(
            f"| ({r['log10_R1']:g}, {r['log10_T0']:g}) | {f['cpu_per_time']:.3g} s | {r['cpu_per_time']:.3g} s | "
            f"{ratio:.2f}{ratio_note} | {late:.2f} | {long:.2f} | {f['steps']} / {r['steps']} | {r['rejected']} | "
            f"{'yes' if same else 'no: ' + ', '.join(diff)} | {r.get('z_center_diff_fixed', float('nan')):.2g} | {err} |"
        )
    if ratios:
        print(
            f"\nmean CPU-per-time ratio fixed / adaptive: {np.mean(ratios):.2f} over the {len(ratios)} cells "
            "where both runs ended ok"
        )
    if late_ratios:
        print(
            f"late phase (t > 50): mean {np.mean(late_ratios):.2f}; extrapolated to t = 1000 (the late phase's "
            f"cost per unit time held): mean {np.mean(long_ratios):.2f} over {len(long_ratios)} cells that ended ok"
        )


def fit(path, labels):
    """solver.study.cost.COST's adaptive_steps_per_time (mean accepted steps per unit time of the
    adaptive runs by phase) and adaptive_step_cost (mean CPU per adaptive step over CPU per fixed
    step, phase by phase, cell by cell), over the cells where both runs ended ok."""
    recs = [json.loads(x) for x in Path(path).read_text().splitlines() if x.strip()]
    recs = [r for r in recs if not labels or r["label"] in labels]
    fixed = {(r["label"], r["log10_R1"], r["log10_T0"]): r for r in recs if r["kind"] == "fixed"}
    rates = {name: [] for *_, name in PHASES}
    per_step = []
    for r in recs:
        if r["kind"] != "adaptive":
            continue
        f = fixed.get((r["label"], r["log10_R1"], r["log10_T0"]))
        if f is None or f["status"] != "ok" or r["status"] != "ok":
            continue  # a failed run's last steps (retries, finite-difference Jacobians) are no rate
        for name, p in r["phases"].items():
            rates[name].append(p["steps_per_time"])
            q = f["phases"].get(name) if f else None
            if q:
                per_step.append(
                    (p["cpu_per_time"] / p["steps_per_time"]) / (q["cpu_per_time"] / q["steps_per_time"])
                )
    for name, v in rates.items():
        print(
            f"{name}: {np.mean(v):.1f} steps per unit time (range {min(v):.1f}-{max(v):.1f}, {len(v)} runs)"
        )
    print(f"adaptive_step_cost: {np.mean(per_step):.2f} (range {min(per_step):.2f}-{max(per_step):.2f})")


def extrapolated(rec, t_end) -> float:
    """CPU seconds of a run to t_end from its phases: start-up and growth as measured, the late
    phase's CPU per unit time held to t_end (an extrapolation: a late state that changes after
    the measured span changes it)."""
    p = rec["phases"]
    return (
        10.0 * p["startup"]["cpu_per_time"]
        + 40.0 * p["growth"]["cpu_per_time"]
        + (t_end - 50.0) * p["late"]["cpu_per_time"]
    )


if __name__ == "__main__":
    main()
