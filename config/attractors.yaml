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
#   fig02_attractors: 6 runs 56 CPU min + engine 15 CPU min = 71 CPU min
# i.e. 1.2 CPU hours, about 45 minutes on 2 cores (the six runs two at a time, 28 min, then the
# engine job, one process). The runs by solver.study.cost.estimate_runtime_minutes (9.3 CPU min
# each at 20 x 40 to t = 300). They stop early by the rule "settled" only on a steady state that
# the engine finds stable: at 20 x 40 this cell's hump is unstable (+0.0038, the antisymmetric
# oscillation at omega 2.17), so every run is costed to t = 300. The engine job by
# solver.study.cost.estimate_steady_minutes: 10 Newton starts (4 hump guesses + 6 late states)
# at newton_seconds_per_start = 15 s (measured 11-17 s for fig. 2's hump at 20 x 40), and the
# modes about 2 of the 4 expected steady states (the up-down mirror images take their
# partner's), 6.4 min each (solver.study.cost.deflected_modes_minutes: 133 applications of the
# stepper's map over 2 time units, 40 steps each at tol 1e-12 and 3 iterations a step with the
# finite-difference Jacobian at the base; measured 6.6 min for fig. 2's hump on a loaded
# machine, 21 min with the stepper's approximate Jacobian: benchmarks/deflected_cost.jsonl).
# Measured whole (CPU time, the machine loaded ~5x): the runs 67.6 CPU min, the engine job 8.7,
# 76 in all. The result, two up-down swings and no stable steady state:
# studies/fig2-two-attractors/README.md, "The census at 20 x 40".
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
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, R1: {log10: -0.5}, T0: {log10: -0.5}, stop: settled}
    ensemble:
      ics: [skewed, symmetric]
      asymmetry_seeds: [1.0e-3]
      seed_ics: [symmetric]
      perturbations: 2
    plot: {newton: true, newton_from: all}
