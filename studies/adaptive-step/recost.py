"""config/paper.yaml and fig. 5 re-costed with the adaptive step, by the cost model.

    python studies/adaptive-step/recost.py

The cost model (solver.study.cost.estimate_runtime_minutes) with its adaptive-step constants,
measured on whole fig. 5 runs side by side with the fixed step (benchmarks/adaptive_step.py),
over every run of config/paper.yaml: the fixed step (the default), every dynamic run with
``dt: adaptive``, and what the stop rule ``settled`` would save on a run that reaches a stable
steady state (``settle_time``: when it is reached; the test of the state by solver.deflected
costs solver.study.cost.deflected_modes_minutes).
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from solver.study.cost import deflected_modes_minutes, estimate_runtime_minutes  # noqa: E402
from solver.study.scenes import Sweep, load_config  # noqa: E402


def main(settle_time: float = 150.0):
    sw = Sweep(load_config(ROOT / "config" / "paper.yaml"))
    fixed = adaptive = 0.0
    fig5 = {"fixed": 0.0, "adaptive": 0.0, "runs": 0}
    long_runs = 0
    for case in sw.runs.values():
        f = estimate_runtime_minutes(case, sw.cost)
        dynamic = case.membrane == "dynamic" and case.fluid != "none"
        a = estimate_runtime_minutes(case.replace(step_control="adaptive"), sw.cost) if dynamic else f
        fixed += f
        adaptive += a
        if case.t_end >= 1000:
            long_runs += 1
    fig5_ids = {r.run_id for name in ("fig05_mosaic", "fig05_zasymm") for r in sw.scenes[name].runs}
    for rid in fig5_ids:
        case = sw.runs[rid]
        fig5["fixed"] += estimate_runtime_minutes(case, sw.cost)
        fig5["adaptive"] += estimate_runtime_minutes(case.replace(step_control="adaptive"), sw.cost)
        fig5["runs"] += 1
    print(f"config/paper.yaml: {len(sw.runs)} runs; fixed step {fixed / 60:.0f} CPU h, "
          f"dt: adaptive {adaptive / 60:.0f} CPU h (ratio {fixed / adaptive:.2f})")  # fmt: skip
    print(f"  fig. 5 (fig05_mosaic and fig05_zasymm): {fig5['runs']} runs, {fig5['fixed'] / 60:.1f} -> "
          f"{fig5['adaptive'] / 60:.1f} CPU h, {fig5['fixed'] / 120:.1f} -> {fig5['adaptive'] / 120:.1f} h on "
          "2 cores")  # fmt: skip
    # one run to t = 1000 at 20 x 40 that settles at settle_time
    one = next(c for c in sw.runs.values() if c.t_end >= 1000 and c.n_chord == 20)
    full = estimate_runtime_minutes(one, sw.cost)
    test = deflected_modes_minutes(one, sw.cost)
    for label, c in (("fixed", one), ("adaptive", one.replace(step_control="adaptive"))):
        whole = estimate_runtime_minutes(c, sw.cost)
        settled = estimate_runtime_minutes(c.replace(t_end=settle_time), sw.cost) + test
        print(f"  a run to t = 1000 ({label}): {whole:.1f} CPU min; settled at t = {settle_time:g} "
              f"(+ the stability test, {test:.1f} min): {settled:.1f} CPU min")  # fmt: skip
    print(f"  ({long_runs} runs go to t = 1000; full cost of one on the fixed step {full:.1f} CPU min)")


if __name__ == "__main__":
    main()
