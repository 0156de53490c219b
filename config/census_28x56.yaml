# Attractor census of the paper check's disagreeing cells (issue 37), written by
#   python -m solver census results/tables/paper_check.csv --config config/paper_check.yaml --cell 3420d860616cc8a8 --cell b30662d4a93d6182 --cell c8d43463786bf2bc --n 28 56 --name census_28x56
# The cells on another lattice (n_chord = 28, n_span = 56): the paper check does not judge its claims on them;
# results/tables/attractor_sets.csv compares each cell's set of attractors with the census on
# the claims' lattice. Run it beside that census:
#   snakemake --configfile config/paper_check.yaml <the census> <this file> --cores 2
#
# Estimated cost (solver.study.attractors.scene_cost):
#   census_28x56: 3 cells, 18 runs 608 CPU min + engine 171 CPU min = 779 CPU min (13.0 CPU h, about 390 min on 2 cores)
# (runs that settle on a stable steady state stop early and cost less)
#
# The cells, each with the claims that disagree there:
#   FFFF R1 = 0.3162, T0 = (0.5012, 0.5012), nu = 0.5, chi = 4, 28 x 56, split_ring (cell 7a952d209728765b; the claims' cell 3420d860616cc8a8)
#     fig02c-steady: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.03162, T0 = (0.5623, 0.5623), nu = 0, chi = 1, 28 x 56, split_ring (cell 9e5837cb15c6435e; the claims' cell b30662d4a93d6182)
#     fig03a-symmetric: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.1, T0 = (0.5623, 0.5623), nu = 0, chi = 1, 28 x 56, split_ring (cell 2c44f3d097dd5366; the claims' cell c8d43463786bf2bc)
#     fig09-steady-hump: long_time expected steady, measured periodic
#     fig09-steady-hump: symmetry expected symmetric, measured asymmetric

defaults:
  R3: 1.0
  n_chord: 20
  n_span: 40
  dt: 0.05
  output_every: 10
scenes:
  census_28x56:
    kind: attractors
    description: 'attractor census of the 3 cells whose paper-check claims disagree
      on an attractor feature (solver.study.census), on another lattice: n_chord =
      28, n_span = 56'
    fixed:
      stop: settled
    points:
    - R1: 0.31622776601683794
      T0: 0.5011872336272722
      bc: FFFF
      chi: 4.0
      n_chord: 28
      n_span: 56
      nu: 0.5
      t_end: 300.0
    - R1: 0.03162277660168379
      T0: 0.5623413251903491
      bc: FRFR
      chi: 1.0
      n_chord: 28
      n_span: 56
      nu: 0.0
      t_end: 300.0
    - R1: 0.1
      T0: 0.5623413251903491
      bc: FRFR
      chi: 1.0
      n_chord: 28
      n_span: 56
      nu: 0.0
      t_end: 300.0
    ensemble:
      ics:
      - skewed
      - symmetric
      asymmetry_seeds:
      - 0.001
      seed_ics:
      - symmetric
      perturbations: 2
    plot:
      newton: true
      newton_from: all
