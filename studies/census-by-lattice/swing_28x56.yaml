# Does split_ring's up-down swing exist at 28 x 56, and does cubic_te still lack it there?
# (issue 37: the set of attractors across resolution; studies/census-by-lattice/README.md)
#
# At 20 x 40, fig. 2's cell and the two FRFR cells (nu = 0, T0 = 10^-0.25) have a periodic
# up-down swing on split_ring that cubic_te does not have (swing_transfer.py). This probe starts
# each cell at 28 x 56, on both schemes, on that swing: split_ring's 20 x 40 swinging run (the
# census's symmetric start) at its turning point in the last third of the record
# (solver.study.census.turning_time), resampled to 28 x 56, at rest on its steady wake
# (ic: state). Only that start: a probe of one attractor, not a census (no ensemble, so no basin
# fractions), to t = 150 as swing_transfer.py, with `settled` at the census's settle_tol.
# Newton's states are left to each run's settled check (the engine job at 28 x 56 costs ~15 CPU
# min a cell). The source runs are those of config/attractors.yaml and
# studies/census-by-lattice/census_split_ring.yaml, so run it with them, naming the probe's
# outcomes as targets if the censuses themselves are not to run (their stores are the inputs):
#
#   snakemake --configfile config/attractors.yaml studies/census-by-lattice/census_split_ring.yaml \
#       studies/census-by-lattice/swing_28x56.yaml --cores 2 results/outcomes/461ace860b671ea9.json \
#       results/outcomes/dc403991bb258219.json results/outcomes/54a0a5952cd95351.json \
#       results/outcomes/67f9869fea20687c.json results/outcomes/712d1855881bafb0.json \
#       results/outcomes/e5ac236c71632555.json
#
# Cost model: six runs at 28 x 56 to t = 150, ~17 CPU min each (about 1.7 CPU h); a run that falls
# onto a stable hump stops when `settled` checks it.
scenes:
  swing_28x56_fig02:
    kind: attractors
    description: "fig. 2's cell (FFFF, R1 = T0 = 10^-0.5) at 28 x 56, started on split_ring 20 x 40's swing at t = 231.5"
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, R1: {log10: -0.5}, T0: {log10: -0.5}, stop: settled, settle_tol: 0.01, t_end: 150.0, n_chord: 28, n_span: 56}
    axes: {panel_scheme: [split_ring, cubic_te]}
    ensemble: {ics: []}
    variants: [{ic: state, start_run: 88de206a3ddd0f8a, start_t: 231.5}]
    plot: {newton: false}
  swing_28x56_frfr_r1m15:
    kind: attractors
    description: "FRFR, nu = 0, R1 = 10^-1.5, T0 = 10^-0.25 (fig. 3(a)) at 28 x 56, started on split_ring 20 x 40's swing at t = 210.5"
    fixed: {bc: FRFR, nu: 0.0, chi: 1.0, R1: {log10: -1.5}, T0: {log10: -0.25}, stop: settled, settle_tol: 0.01, t_end: 150.0, n_chord: 28, n_span: 56}
    axes: {panel_scheme: [split_ring, cubic_te]}
    ensemble: {ics: []}
    variants: [{ic: state, start_run: 8e8201bf820198e7, start_t: 210.5}]
    plot: {newton: false}
  swing_28x56_frfr_r1m1:
    kind: attractors
    description: "FRFR, nu = 0, R1 = 10^-1, T0 = 10^-0.25 (fig. 9) at 28 x 56, started on split_ring 20 x 40's swing at t = 210"
    fixed: {bc: FRFR, nu: 0.0, chi: 1.0, R1: 0.1, T0: {log10: -0.25}, stop: settled, settle_tol: 0.01, t_end: 150.0, n_chord: 28, n_span: 56}
    axes: {panel_scheme: [split_ring, cubic_te]}
    ensemble: {ics: []}
    variants: [{ic: state, start_run: f2d04f45ba50696f, start_t: 210.0}]
    plot: {newton: false}
