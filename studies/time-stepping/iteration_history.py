"""Where a real run's quasi-Newton iterations go: the residual of every iteration of every step.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/time-stepping/iteration_history.py \
        [--case updown] [--n 12] [--t-end 30] [--tol 1e-6] [--every 2.0] [--out FILE]

Runs one of benchmarks/real_runs.py's cases from t = 0 (skewed start, n x 2n panels) and records,
per step, the scaled residual max_k |G_k| / (area_k tol T_ref max|z|) at the predictor and after
each iteration (the stepper's own convergence measure: the step ends when it is <= 1), split
into the z DOFs and the in-plane ones. One JSON line per step at every ``--every`` time units
(the residual sequence), then one summary line: mean iterations a step, and the geometric mean
of the predictor's scaled residual and of the reduction per iteration. Their ratio of logs is
the iteration count: log(predictor residual) / log(reduction per iteration).
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py and real_runs.py
from jsonl import emit, open_out  # noqa: E402
from real_runs import CASES  # noqa: E402


def main():
    from solver import Case, simulate
    from solver import stepper as S

    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="updown", choices=sorted(CASES))
    ap.add_argument("--n", type=int, default=12)
    ap.add_argument("--t-end", type=float, default=30.0)
    ap.add_argument("--tol", type=float, default=None, help="Case.tol (default: the Case's)")
    ap.add_argument("--every", type=float, default=2.0)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)

    steps, cur = [], []
    residual, try_step = S.Integrator.residual, S.Integrator._try_step

    def timed_residual(self, u, t, U, wa):
        g, ev = residual(self, u, t, U, wa)
        gf = g[self.free]
        scale = self.case.tol * self.t_ref_scale * max(np.max(np.abs(u[self.z_dofs])), 1e-8)
        r = np.abs(gf) / self.area[self.free] / scale
        z = np.isin(self.free, self.z_dofs)
        cur.append((float(r.max()), float(r[z].max()), float(r[~z].max())))
        return g, ev

    def logged_step(self, h):
        cur.clear()
        st = try_step(self, h)
        steps.append((self.t, st.refactored, list(cur)))
        return st

    S.Integrator.residual, S.Integrator._try_step = timed_residual, logged_step
    kw = {} if a.tol is None else {"tol": a.tol}
    c = Case(**CASES[a.case], ic="skewed", n_chord=a.n, n_span=2 * a.n, t_end=a.t_end, output_every=10, **kw)
    simulate(c)
    S.Integrator.residual, S.Integrator._try_step = residual, try_step
    k = max(1, int(round(a.every / c.dt)))
    for i, (t, refac, seq) in enumerate(steps):
        if (i + 1) % k == 0:
            emit(
                {
                    "what": "step",
                    "t": round(t, 4),
                    "refactored": refac,
                    "iterations": len(seq) - 1,
                    "scaled_residual": [round(x[0], 4) for x in seq],
                    "z": [round(x[1], 4) for x in seq],
                    "in_plane": [round(x[2], 4) for x in seq],
                },
                out,
            )
    late = [seq for t, _, seq in steps if t > 5.0 and len(seq) > 2]
    first = [math.log10(seq[0][0]) for seq in late]
    rates = [(math.log10(seq[0][0]) - math.log10(seq[-1][0])) / (len(seq) - 1) for seq in late]
    emit(
        {
            "what": "summary",
            "case": a.case,
            "n": f"{a.n} x {2 * a.n}",
            "tol": c.tol,
            "t_end": a.t_end,
            "mean_iterations": round(float(np.mean([len(s) - 1 for _, _, s in steps])), 3),
            "late_steps": len(late),
            "log10_predictor_residual": round(float(np.mean(first)), 2),
            "log10_reduction_per_iteration": round(float(np.mean(rates)), 2),
        },
        out,
    )


if __name__ == "__main__":
    main()
