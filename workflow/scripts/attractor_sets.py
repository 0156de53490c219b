"""Rule attractor_sets: results/tables/attractor_sets.csv, each cell's set of attractor kinds on
each lattice, and whether the cell's other lattices give the same set
(solver.study.attractor_sets.attractor_sets)."""

import contextlib

from solver.study.attractor_sets import attractor_sets

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    df = attractor_sets(sm.input[0])
    df.to_csv(sm.output[0], index=False)
    print(df.to_string())
