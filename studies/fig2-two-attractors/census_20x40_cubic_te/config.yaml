# The census of fig. 2's cell at 20 x 40 with panel_scheme cubic_te (issue 37: the set of
# attractors across panel schemes): config/attractors.yaml with cubic_te. Its hump is stable
# there (leading mode -0.119, hump_rate_td.jsonl), so runs that reach it stop early (`settled`).
#   snakemake --configfile studies/fig2-two-attractors/census_20x40_cubic_te/config.yaml --cores 2
# Beside config/attractors.yaml, results/tables/attractor_sets.csv compares the two lattices:
#   snakemake --configfile config/attractors.yaml studies/fig2-two-attractors/census_20x40_cubic_te/config.yaml --cores 2
# The lattice and the run length are the scene's (fixed), not defaults, so that merged with other
# configs it changes none of their runs. Cost model: about the 71 CPU min of config/attractors.yaml,
# less where runs settle (measured: 16.6 CPU min, every run settled by t = 70).

defaults:
  n_chord: 20
  n_span: 40
  dt: 0.05

scenes:
  fig02_attractors_cubic_te:
    kind: attractors
    description: "fig. 2's cell with cubic_te, FFFF, R1 = T0 = 10^-0.5, nu = 0, chi = 1: attractors and basin fractions"
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, R1: {log10: -0.5}, T0: {log10: -0.5}, stop: settled, t_end: 300.0, panel_scheme: cubic_te}
    ensemble:
      ics: [skewed, symmetric]
      asymmetry_seeds: [1.0e-3]
      seed_ics: [symmetric]
      perturbations: 2
    plot: {newton: true, newton_from: all}
