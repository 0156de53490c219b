# Attractor census of fig. 4(a)'s cell (FRFR, nu = 0.5, R1 = 10^-1.5, T0 = 10^-0.5; cell
# ed81c543192bbaed), cut by hand from census_frfr_steady.yaml (same generator command, see there):
# the same starts, but to t = 300, not to the claim's t = 600. At dt = 0.05 this cell's hump has a
# growing free-edge mode (studies/large-amplitude-cells, edge_mode.py), so `settled` cannot stop
# its starts; on the two runs that went to t = 600 (the paper check's skewed one and a
# perturbed-flat start at settle_tol 1e-3) z_center over [250, 300] is within 5e-4 of its value
# over [550, 600]. The skewed start is the paper check's own run, to t = 600.
#
#   snakemake --configfile config/paper_check.yaml <the configs of docs/paper.md> \
#       studies/census-by-lattice/census_frfr_fig4a.yaml --cores 2
#
# Cost model: 5 starts to t = 300, ~18 CPU min each, and the engine job (~15 CPU min).
defaults:
  R3: 1.0
  n_chord: 20
  n_span: 40
  dt: 0.05
  output_every: 10
scenes:
  census_frfr_steady_fig4a:
    kind: attractors
    description: attractor census of fig. 4(a)'s cell (solver.study.census), its starts to
      t = 300; the start from skewed is the paper check's own run, to t = 600
    fixed:
      stop: settled
      settle_tol: 0.01
      t_end: 300.0
    points:
    - R1: 0.03162277660168379
      T0: 0.31622776601683794
      bc: FRFR
      nu: 0.5
    ensemble:
      ics:
      - symmetric
      asymmetry_seeds:
      - 0.001
      seed_ics:
      - symmetric
      perturbations: 2
    variants:
    - ic: skewed
      stop: t_end
      t_end: 600.0
    plot:
      newton: true
      newton_from: all
