"""Do the coarse quick look's outcome classes hold at the paper's resolution? (issue 10)

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/panel-schemes/coarse_vs_paper.py \
        --results results --scene phase_mosaic [--n-chord 20 --n-span 40] [--jobs 2]

Reruns every run of a scene of the default config (config/config.yaml, which runs at 10 x 10 with
``panel_scheme: cubic``) at the given panel counts with the Case default panel scheme, and prints,
per run, the classifier's columns of the coarse run (read from ``<results>/tables/outcomes.csv``
of a finished default workflow) beside those of the fine run. Nothing is written unless
``--out`` names a CSV file.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd

COLUMNS = [
    "status",
    "stability",
    "instability",
    "long_time",
    "symmetry",
    "sidedness",
    "waves",
    "amplitude",
    "z_center_mean",
]


def run_fine(args):
    case, overrides = args
    from solver import simulate
    from solver.study.outcomes import classify

    fine = case.replace(**overrides)
    row = classify(simulate(fine))
    return {k: row.get(k) for k in COLUMNS}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(Path(__file__).resolve().parents[2] / "config" / "config.yaml"))
    ap.add_argument("--scene", default="phase_mosaic")
    ap.add_argument("--results", default="results", help="results/ of a finished default workflow")
    ap.add_argument("--n-chord", type=int, default=20)
    ap.add_argument("--n-span", type=int, default=40)
    ap.add_argument("--panel-scheme", default=None, help="default: the Case default")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    from solver.case import Case
    from solver.study.scenes import Sweep, load_config

    sw = Sweep(load_config(a.config))
    scene = sw.scenes[a.scene]
    runs = sorted({r.run_id for r in scene.runs})
    coarse = pd.read_csv(Path(a.results) / "tables" / "outcomes.csv", dtype={"run_id": str})
    coarse = coarse.set_index("run_id")
    overrides = {
        "n_chord": a.n_chord,
        "n_span": a.n_span,
        "panel_scheme": a.panel_scheme or Case.__dataclass_fields__["panel_scheme"].default,
    }
    cases = [sw.runs[r] for r in runs]
    with ProcessPoolExecutor(a.jobs) as pool:
        fine = list(pool.map(run_fine, [(c, overrides) for c in cases]))
    rows = []
    for rid, c, f in zip(runs, cases, fine):
        row = {"run_id": rid, "bc": c.bc, "R1": c.R1, "T0": c.T0, "ic": c.ic}
        for k in COLUMNS:
            row[f"{k}_coarse"] = coarse.loc[rid, k] if rid in coarse.index else None
            row[f"{k}_fine"] = f[k]
        rows.append(row)
    df = pd.DataFrame(rows)
    cls = ["stability", "long_time", "symmetry", "sidedness"]
    df["classes_agree"] = [
        all(str(r[f"{k}_coarse"]) == str(r[f"{k}_fine"]) for k in cls) for _, r in df.iterrows()
    ]
    pd.set_option("display.width", 250)
    print(
        df[
            ["R1", "T0", "ic"]
            + [f"{k}_{s}" for k in cls + ["amplitude"] for s in ("coarse", "fine")]
            + ["classes_agree"]
        ].to_string(index=False)
    )
    print(f"classes agree in {int(df.classes_agree.sum())} of {len(df)} runs")
    if a.out:
        df.to_csv(a.out, index=False)


if __name__ == "__main__":
    main()
