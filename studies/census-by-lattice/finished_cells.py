"""The attractor rows of the finished cells of a census that is still running.

Rule ``attractor_table`` writes results/tables/attractors.csv once every run of every attractors
scene of the config is done. While a long census runs, this script gives the rows of the cells
that are done (every start's outcome and the cell's engine job, results/attractors/<cell_id>.json),
by the same function (solver.study.attractors.cell_rows), from results/outcomes/<run_id>.json.

    python studies/census-by-lattice/finished_cells.py studies/census-by-lattice/census_frfr_steady.yaml \
        [more configs] [--results results] [--out attractors.csv]

Prints each finished cell's attractors and says which cells are not done (and how many of their
runs are). With each finished cell its measured cost: the CPU minutes of all its runs (the
start that the paper check makes too included) and of its engine job, from rule simulate's and
rule steady_cell's benchmark files (results/benchmarks/simulate/<run_id>.tsv,
results/benchmarks/attractors/<cell_id>.tsv); a run whose benchmark file is missing (made by
another workflow) is counted as such.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def cpu_minutes(path: Path) -> float | None:
    """The CPU minutes in a Snakemake benchmark file (its last row's cpu_time), or None."""
    if not path.exists():
        return None
    lines = path.read_text().splitlines()
    head, last = lines[0].split("\t"), lines[-1].split("\t")
    return float(last[head.index("cpu_time")]) / 60.0


def main(argv=None):
    import pandas as pd

    from solver.study.attractors import cell_rows
    from solver.study.outcomes import DEFAULTS
    from solver.study.scenes import Sweep, load_config

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("config", nargs="+", help="config files, merged as snakemake merges --configfile")
    ap.add_argument("--results", default="results")
    ap.add_argument("--out", default=None, help="CSV of the finished cells' rows")
    a = ap.parse_args(argv)
    res = Path(a.results)
    from snakemake.utils import update_config

    cfg = {}
    for path in a.config:
        update_config(cfg, load_config(path))
    sw = Sweep(cfg)
    rows = []
    for sc in sw.scenes.values():
        if sc.kind != "attractors":
            continue
        spec = sc.spec()
        for cell in spec["cells"]:
            recs = {}
            for rid, _ in cell["runs"]:
                p = res / "outcomes" / f"{rid}.json"
                if p.exists():
                    recs[rid] = json.loads(p.read_text())
            engine = res / "attractors" / f"{cell['id']}.json"
            if len(recs) < len(cell["runs"]) or not engine.exists():
                print(
                    f"{sc.name} {cell['label']}: not done ({len(recs)} of {len(cell['runs'])} runs, engine {'done' if engine.exists() else 'not run'})"
                )
                continue
            out = cell_rows(spec, cell, recs, json.loads(engine.read_text()), params=DEFAULTS)
            rows += out
            runs = [cpu_minutes(res / "benchmarks" / "simulate" / f"{rid}.tsv") for rid, _ in cell["runs"]]
            eng = cpu_minutes(res / "benchmarks" / "attractors" / f"{cell['id']}.tsv")
            cost = f"runs {sum(m for m in runs if m is not None):.1f} CPU min"
            if None in runs:
                cost += f" ({runs.count(None)} without a benchmark file)"
            cost += f", engine {eng:.1f}" if eng is not None else ", engine without a benchmark file"
            print(f"{sc.name} {cell['label']} (cell {cell['id']}): {cost}")
            for r in out:
                zc = r["z_center_mean"]
                print(
                    f"  {r['attractor']}: {r['long_time']} {r['sidedness'] or ''} {r['symmetry'] or ''}"
                    + (f", z_center {zc:+.3f}" if zc is not None else "")
                    + f", basin {r['basin_fraction'] if r['basin_fraction'] is not None else float('nan'):.2f}"
                    + (
                        f", {r['stability']} {r['leading_growth_rate']:+.4f}"
                        if r.get("leading_growth_rate") is not None
                        else ""
                    )
                    + f" ({r['found_by']})"
                )
    if a.out and rows:
        pd.DataFrame(rows).to_csv(a.out, index=False)
        print(f"wrote {a.out}: {len(rows)} rows")


if __name__ == "__main__":
    main()
