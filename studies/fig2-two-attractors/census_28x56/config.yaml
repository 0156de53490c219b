# The census of fig. 2's cell at 28 x 56 on the default lattice (issue 37: the set of attractors
# across resolutions): config/attractors.yaml refined. Its hump is still unstable there (leading
# mode +0.0029, hump_rate_td.jsonl), so `settled` is not expected to shorten the runs.
#   snakemake --configfile studies/fig2-two-attractors/census_28x56/config.yaml --cores 2
# Beside config/attractors.yaml and the cubic_te census, results/tables/attractor_sets.csv
# compares the three lattices:
#   snakemake --configfile config/attractors.yaml studies/fig2-two-attractors/census_20x40_cubic_te/config.yaml \
#       studies/fig2-two-attractors/census_28x56/config.yaml --cores 2
# The lattice and the run length are the scene's (fixed), not defaults, so that merged with other
# configs it changes none of their runs. Cost model (scene_cost): 6 runs 203 CPU min + engine 57 CPU min
# = 260 CPU min (4.3 CPU h, about 130 min on 2 cores).

defaults:
  n_chord: 20
  n_span: 40
  dt: 0.05

scenes:
  fig02_attractors_28x56:
    kind: attractors
    description: "fig. 2's cell at 28 x 56, FFFF, R1 = T0 = 10^-0.5, nu = 0, chi = 1: attractors and basin fractions"
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, R1: {log10: -0.5}, T0: {log10: -0.5}, stop: settled, t_end: 300.0, n_chord: 28, n_span: 56}
    ensemble:
      ics: [skewed, symmetric]
      asymmetry_seeds: [1.0e-3]
      seed_ics: [symmetric]
      perturbations: 2
    plot: {newton: true, newton_from: all}
