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
#   fig02_attractors: 6 runs 56 CPU min + engine 23 CPU min = 79 CPU min
# i.e. 1.3 CPU hours, about 50 minutes on 2 cores (the six runs two at a time, then the engine
# job). The runs by solver.study.cost.estimate_runtime_minutes (9.3 CPU min each at 20 x 40 to
# t = 300; runs that settle need fewer iterations late and cost less); the engine job is an
# upper bound by solver.study.cost.estimate_steady_minutes: 10 Newton starts (4 hump guesses +
# 6 late states) at newton_seconds_per_start = 120 s (issue 37's target for Newton at 20 x 40 on
# one core, not yet measured) and modes about as many states at eigen_seconds_per_point = 20 s.
# Without the stop rule "settled" (issue 37, item 6) every run goes to t = 300.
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
