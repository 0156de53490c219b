"""Whole runs of real cases from t = 0: what the paper's figures actually cost per step.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 \
        python benchmarks/real_runs.py --label after [--cases hump updown] [--t-end 200]

Four cases from the paper's figures at its resolution (20 x 40 panels, dt = 0.05, skewed start,
Case defaults otherwise), each run from t = 0 to ``--t-end``:

- ``hump``: FFFF, chi = 2, R1 = 1, T0 = 10^-0.3 -- a steady single hump (the aspect-ratio
  section: "the aspect-ratio-two and four membranes have steady, single-hump shapes");
- ``updown``: FFFF, chi = 1, R1 = 10^0.5, T0 = 10^-0.3 -- the up-down oscillation with upstream
  travelling waves of fig. 5 (T0 = 10^-0.3 row);
- ``heavy``: FFFF, chi = 1, R1 = 10, T0 = 10^-0.5 -- a large-R1 case, nonperiodic and spanwise
  asymmetric in fig. 5;
- ``frfr``: FRFR, chi = 1, R1 = 1, T0 = 10^-0.375 -- the spanwise travelling waves of the FRFR
  detail figure (panel (e)).

``--cases f5 --t-end 1000`` runs six cells of the fig. 5 mosaic (:data:`FIG5`) to the paper's
t = 1000 instead, the measured side of the cost model's fig. 5 estimate.

Per run it records wall time, ms/step (mean and max of each time window), iterations and
Jacobian refactorizations per step, and the split of the time by part, measured by wrapping the
stepper's and the fluid's methods with timers (a few microseconds per call; the wrapped names
exist in every version compared). One JSON line per run is appended to ``--out``
(benchmarks/real_runs.jsonl); ``--table`` prints the Markdown tables of benchmarks/README.md
and studies/time-stepping/README.md from it.
The cost model's prediction (solver.study.cost) is stored beside each measurement.
"""

from __future__ import annotations

import argparse
import json
import resource
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

CASES = {
    "hump": dict(bc="FFFF", chi=2.0, R1=1.0, T0=10**-0.3),
    "updown": dict(bc="FFFF", chi=1.0, R1=10**0.5, T0=10**-0.3),
    "heavy": dict(bc="FFFF", chi=1.0, R1=10.0, T0=10**-0.5),
    "frfr": dict(bc="FRFR", chi=1.0, R1=1.0, T0=10**-0.375),
}
#: six cells of the paper's fig. 5 mosaic (FFFF, chi = 1, nu = 0, skewed IC; config/paper.yaml
#: scene fig05_mosaic), for whole runs to the paper's t = 1000 (``--cases f5 --t-end 1000``):
#: "f5_T<log10 T0>_R<log10 R1>"
FIG5 = {
    f"f5_T{t:g}_R{r:g}": dict(bc="FFFF", chi=1.0, nu=0.0, R1=10.0**r, T0=10.0**t)
    for t, r in ((-0.3, -1.0), (-0.3, 1.0), (-0.5, -1.5), (-0.5, 0.5), (-0.75, -1.0), (-0.75, 0.5))
}
CASES.update(FIG5)
WINDOWS = (0.0, 2.0, 5.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0)

# (module, class, method, part): what is timed; the time of a part includes what it calls, the
# split below subtracts the nested parts
TIMED = [
    ("solver.stepper", "Integrator", "_factorize", "jacobian+LU"),
    ("solver.stepper", "Integrator", "residual", "residual"),
    ("solver.fluid.lattice", "VortexLattice", "evaluate", "fluid evaluate"),
    ("solver.fluid.lattice", "VortexLattice", "commit", "fluid commit"),
    ("solver.stepper", "Factor", "solve", "quasi-Newton solves"),
    ("solver.stepper", "Factor", "H", "quasi-Newton solves"),
    ("solver.stepper", "Factor", "HT", "quasi-Newton solves"),
]


class Timers:
    """Exclusive seconds and call counts per part, plus the per-step refactorization count. A
    part's time excludes the timed parts it calls (an FD Jacobian's residual evaluations count as
    residual and fluid evaluate, not as jacobian+LU); nested calls of the same part (H calls
    solve) are counted once."""

    def __init__(self):
        self.seconds = defaultdict(float)
        self.calls = defaultdict(int)
        self.stack: list[str] = []
        self.mark = 0.0
        self.factorizations_in_step = 0
        self._restore: list[tuple] = []

    def _switch(self, push: str | None) -> None:
        now = time.perf_counter()
        if self.stack:
            self.seconds[self.stack[-1]] += now - self.mark
        if push is None:
            part = self.stack.pop()
            if part not in self.stack:
                self.calls[part] += 1
        else:
            self.stack.append(push)
        self.mark = now

    def wrap(self, obj, name, part):
        import functools

        fn = getattr(obj, name)

        @functools.wraps(fn)
        def timed(*a, **k):
            self._switch(part)
            try:
                return fn(*a, **k)
            finally:
                self._switch(None)
                if name == "_factorize":
                    self.factorizations_in_step += 1

        self._restore.append((obj, name, fn))
        setattr(obj, name, timed)

    def uninstall(self) -> None:
        """Put the original methods back (a later run installs its own timers)."""
        for obj, name, fn in reversed(self._restore):
            setattr(obj, name, fn)
        self._restore.clear()


def install_timers() -> Timers:
    import importlib

    T = Timers()
    for mod, cls, meth, part in TIMED:
        klass = getattr(importlib.import_module(mod), cls)
        if hasattr(klass, meth):
            T.wrap(klass, meth, part)
    return T


def run_case(name: str, t_end: float, n_chord: int, n_span: int, extra: dict) -> dict:
    from solver import Case, simulate
    from solver.stepper import Integrator
    from solver.study.cost import estimate_runtime_minutes

    timers = install_timers()
    refac = []
    orig_step = Integrator.step

    def step(self):
        timers.factorizations_in_step = 0
        st = orig_step(self)
        refac.append(timers.factorizations_in_step)
        return st

    Integrator.step = step
    case = Case(ic="skewed", n_chord=n_chord, n_span=n_span, t_end=t_end, **CASES[name], **extra)
    t0 = time.perf_counter()
    try:
        ds = simulate(case, progress=False)
    finally:
        wall = time.perf_counter() - t0
        Integrator.step = orig_step
        timers.uninstall()
    t, w, it = ds.t_step.values, ds.wall_step.values, ds.iterations.values
    refac = np.asarray(refac[: t.size])
    windows = []
    for a, b in zip(WINDOWS[:-1], WINDOWS[1:]):
        m = (t > a + 1e-9) & (t <= b + 1e-9)
        if m.any():
            windows.append(
                {
                    "t": [a, b],
                    "mean_ms": 1e3 * float(w[m].mean()),
                    "max_ms": 1e3 * float(w[m].max()),
                    "iterations": float(it[m].mean()),
                    "refactor": float(refac[m].mean()),
                }
            )
    s = dict(timers.seconds)
    # exclusive times (Timers): the residual's own part is the membrane and the assembly
    split = {
        "jacobian+LU": s.get("jacobian+LU", 0.0),
        "fluid evaluate": s.get("fluid evaluate", 0.0),
        "membrane + residual assembly": s.get("residual", 0.0),
        "quasi-Newton solves": s.get("quasi-Newton solves", 0.0),
        "fluid commit": s.get("fluid commit", 0.0),
    }
    split["other"] = float(w.sum()) - sum(split.values())
    zc = ds.z_center.values
    return {
        "case": name,
        "params": CASES[name],
        "extra": extra,
        "n_chord": n_chord,
        "n_span": n_span,
        "t_end": t_end,
        "status": ds.attrs["status"],
        "t_reached": float(t[-1]) if t.size else 0.0,
        "wall_s": wall,
        "steps": int(t.size),
        "mean_ms": 1e3 * float(w.mean()),
        "iterations": float(it.mean()),
        "refactor_per_step": float(refac.mean()),
        "windows": windows,
        "split_s": split,
        "predicted_s": 60.0 * estimate_runtime_minutes(case),
        "z_center_end": float(zc[-1]),
        "z_center_rms_last": float(np.sqrt(np.mean(zc[-200:] ** 2))),
        # the process's peak resident memory so far (Linux: ru_maxrss in kB)
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }


def predicted_seconds(r: dict) -> float:
    """The current cost model's wall time for the run of row r (whole run to its t_end)."""
    from solver import Case
    from solver.study.cost import estimate_runtime_minutes

    case = Case(
        ic="skewed", n_chord=r["n_chord"], n_span=r["n_span"], t_end=r["t_end"], **r["params"], **r["extra"]
    )
    return 60.0 * estimate_runtime_minutes(case)


def table(path: Path, labels: list[str]) -> str:
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    rows = [r for r in rows if not labels or r["label"] in labels]
    for r in rows:  # the cost model as it is now (the stored predicted_s: as it was then)
        r["predicted_s"] = predicted_seconds(r)
    out = [
        "| case | label | commit | status, t reached | wall (min) | mean ms/step | max window "
        "mean / run mean | iterations / step | refactor / step | predicted / measured | peak RSS (MB) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        worst = max(wd["mean_ms"] for wd in r["windows"]) / r["mean_ms"]
        ratio = f"{r['predicted_s'] / r['wall_s']:.2f}" if r["status"] == "ok" else "-"
        out.append(
            f"| {r['case']} | {r['label']} | {r['commit']} | {r['status']}, {r['t_reached']:.0f} "
            f"| {r['wall_s'] / 60:.1f} | {r['mean_ms']:.1f} | {worst:.2f} | "
            f"{r['iterations']:.2f} | {r['refactor_per_step']:.3f} | {ratio} | "
            + (f"{r['peak_rss_mb']:.0f} |" if "peak_rss_mb" in r else "- |")
        )
    out += [
        "",
        "| case | label | " + " | ".join(f"({a:g}, {b:g}]" for a, b in zip(WINDOWS[:-1], WINDOWS[1:])) + " |",
        "|---|---|" + "---|" * (len(WINDOWS) - 1),
    ]
    for r in rows:
        cells = {tuple(wd["t"]): wd for wd in r["windows"]}
        out.append(
            f"| {r['case']} | {r['label']} | "
            + " | ".join(
                (
                    f"{cells[(a, b)]['mean_ms']:.0f} ({cells[(a, b)]['iterations']:.1f} it, "
                    f"{cells[(a, b)]['refactor']:.2f} LU)"
                )
                if (a, b) in cells
                else ""
                for a, b in zip(WINDOWS[:-1], WINDOWS[1:])
            )
            + " |"
        )
    out += [
        "",
        "| case | label | " + " | ".join(rows[0]["split_s"]) + " |",
        "|---|---|" + "---|" * len(rows[0]["split_s"]),
    ]
    for r in rows:
        tot = sum(r["split_s"].values())
        out.append(
            f"| {r['case']} | {r['label']} | "
            + " | ".join(f"{100 * v / tot:.0f} %" for v in r["split_s"].values())
            + " |"
        )
    return "\n".join(out)


def fit(path: Path, labels: list[str]) -> str:
    """Least-squares fit of the window means of the runs of ``labels`` (windows after t = 2):
    ms/step = fixed + per_iteration x iterations + per_refactorization x refactorizations, and
    the cost-model constants (solver.study.cost.COST) it implies at these runs' panel counts."""
    from solver import Case
    from solver.study.cost import COST, work_estimate

    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    rows = [r for r in rows if r["label"] in labels]
    X, y = [], []
    for r in rows:
        for wd in r["windows"]:
            if wd["t"][0] >= 2.0:
                X.append([1.0, wd["iterations"], wd["refactor"]])
                y.append(wd["mean_ms"] * 1e-3)
    (fixed, per_it, per_lu), *_ = np.linalg.lstsq(np.array(X), np.array(y), rcond=None)
    r0 = rows[0]
    case = Case(ic="skewed", n_chord=r0["n_chord"], n_span=r0["n_span"], t_end=r0["t_end"], **r0["params"])
    w = work_estimate(case)
    rel = np.array(X) @ [fixed, per_it, per_lu] / np.array(y) - 1
    pts = w["points"]
    return "\n".join(
        [
            f"{len(y)} windows of {len(rows)} runs; fit residuals {100 * rel.min():+.0f} % .. "
            f"{100 * rel.max():+.0f} %",
            f"fixed {1e3 * fixed:.1f} ms/step, per iteration {1e3 * per_it:.2f} ms, per "
            f"refactorization {1e3 * per_lu:.0f} ms",
            f"-> seconds_per_interaction {fixed / (pts * (w['body_segments'] + w['wake_segments'])):.3g}, "
            f"seconds_per_point2 {(per_it - COST['seconds_per_iteration']) / pts**2:.3g}, "
            f"seconds_per_point3 {per_lu / pts**3:.3g}",
            f"mean iterations/step {np.mean([r['iterations'] for r in rows]):.2f}, refactorizations "
            f"per run {np.mean([r['refactor_per_step'] * r['steps'] for r in rows]):.0f}",
        ]
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--cases",
        nargs="*",
        default=["hump", "updown", "heavy", "frfr"],
        help=f"cases to run; 'f5' = the six fig. 5 cells; all: {', '.join(CASES)}",
    )
    ap.add_argument("--t-end", type=float, default=200.0)
    ap.add_argument("--n-chord", type=int, default=20)
    ap.add_argument("--n-span", type=int, default=40)
    ap.add_argument("--label", default="current")
    ap.add_argument("--case-kw", default="{}", help="extra Case fields as JSON")
    ap.add_argument(
        "--stepper-kw",
        default="{}",
        help='solver.stepper module constants to set, as JSON (e.g. {"REFACTOR_ITERS": 4})',
    )
    ap.add_argument("--out", default=str(Path(__file__).with_name("real_runs.jsonl")))
    ap.add_argument("--table", nargs="*", default=None, help="print the tables for these labels")
    ap.add_argument(
        "--fit",
        nargs="*",
        default=None,
        help="fit the cost model's per-step constants to the runs of these labels",
    )
    a = ap.parse_args()
    if a.table is not None:
        print(table(Path(a.out), a.table))
        return
    if a.fit is not None:
        print(fit(Path(a.out), a.fit))
        return
    from jsonl import commit as checkout
    from threadpoolctl import threadpool_limits

    commit = checkout()
    from solver import stepper

    for k, v in json.loads(a.stepper_kw).items():
        if not hasattr(stepper, k):
            raise SystemExit(f"solver.stepper has no constant {k!r}")
        setattr(stepper, k, v)
    cases = [c for name in a.cases for c in (FIG5 if name == "f5" else [name])]
    unknown = sorted(set(cases) - set(CASES))
    if unknown:
        raise SystemExit(f"unknown cases {unknown}; known: {', '.join(CASES)}")
    with threadpool_limits(1):
        from solver.warmup import warm_up

        warm_up()  # JIT outside the timings
        for name in cases:
            r = run_case(name, a.t_end, a.n_chord, a.n_span, json.loads(a.case_kw))
            r.update(
                label=a.label,
                commit=commit,
                date=time.strftime("%Y-%m-%d %H:%M"),
                stepper_kw=json.loads(a.stepper_kw),
            )
            print(
                json.dumps(
                    {
                        k: r[k]
                        for k in (
                            "case",
                            "label",
                            "status",
                            "t_reached",
                            "wall_s",
                            "mean_ms",
                            "iterations",
                            "refactor_per_step",
                        )
                    }
                ),
                flush=True,
            )
            with open(a.out, "a") as f:
                f.write(json.dumps(r) + "\n")


if __name__ == "__main__":
    main()
