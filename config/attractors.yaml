# Attractor census of fig. 2's cell (issue 37): FFFF, R1 = 10^-0.5, T0 = 10^-0.5, nu = 0, chi = 1,
# at the paper's 20 x 40 panels (dt = 0.05), six starts to t = 300, and Newton's steady states
# from the hump guesses and from the six runs' late states with the leading modes about each
# (solver.study.attractors; docs/user-guide/attractors.md).
#
#   snakemake --configfile config/attractors.yaml --cores 2
#   -> results/tables/attractors.csv (one row per attractor), results/tables/fig02_attractors.csv
#      (the six runs' outcomes), results/figures/fig02_attractors.png (snapshots, z_center traces
#      and basin fractions), results/attractors/<cell>.json (the steady states)
#
# Estimated cost (solver.study.attractors.scene_cost; checked by tests/test_attractors.py):
#   fig02_attractors: 6 runs 56 CPU min + engine 33 CPU min = 89 CPU min
# i.e. 1.5 CPU hours, about 1 hour on 2 cores (the six runs two at a time, 28 min, then the
# engine job, one process). The runs by solver.study.cost.estimate_runtime_minutes (9.3 CPU min
# each at 20 x 40 to t = 300; runs that settle need fewer iterations late and cost less). The
# engine job by solver.study.cost.estimate_steady_minutes: 10 Newton starts (4 hump guesses + 6
# late states) at newton_seconds_per_start = 15 s (measured 11 s for fig. 2's hump at 20 x 40),
# and the modes about the 4 expected steady states, ~8 min each (solver.study.cost.
# deflected_modes_minutes: 85 applications of the stepper's map over 2 time units, 40 steps
# each at tol 1e-12, costed as a run's steps; measured 0.7-2.3 min at 8 x 8 on a loaded machine
# against the model's 0.5). Without the stop rule "settled" every run goes to t = 300.
#
# The starts (ensemble): the paper's two ICs (skewed, symmetric), the symmetric start seeded with
# asymmetry_seed = +-1e-3 (breaks its spanwise mirror symmetry, either side in z), and two small
# random perturbations of the flat state (ic flat, perturbation_seed 1 and 2, max |z| = 1e-3).

defaults:
  n_chord: 20
  n_span: 40
  dt: 0.05
  t_end: 300.0

scenes:
  fig02_attractors:
    kind: attractors
    description: "fig. 2's cell, FFFF, R1 = T0 = 10^-0.5, nu = 0, chi = 1: attractors and basin fractions"
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, R1: {log10: -0.5}, T0: {log10: -0.5}}
    ensemble:
      ics: [skewed, symmetric]
      asymmetry_seeds: [1.0e-3]
      seed_ics: [symmetric]
      perturbations: 2
    plot: {newton: true, newton_from: all}
