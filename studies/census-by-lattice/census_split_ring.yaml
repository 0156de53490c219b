# Attractor census of the paper check's disagreeing cells (issue 37), written by
#   python -m solver census results/tables/paper_check.csv --config config/paper_check.yaml --cell 3420d860616cc8a8 --cell b30662d4a93d6182 --cell c8d43463786bf2bc
# Run it with the paper check, which then judges the claims on it as well:
#   snakemake --configfile config/paper_check.yaml <this file> --cores 2
#
# Estimated cost (solver.study.attractors.scene_cost):
#   census: 3 cells, 18 runs 167 CPU min + engine 46 CPU min = 214 CPU min (3.6 CPU h, about 107 min on 2 cores)
# (runs that settle on a stable steady state stop early and cost less)
#
# The cells, each with the claims that disagree there:
#   FFFF R1 = 0.3162, T0 = (0.5012, 0.5012), nu = 0.5, chi = 4, 20 x 40 (cell 3420d860616cc8a8)
#     fig02c-steady: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.03162, T0 = (0.5623, 0.5623), nu = 0, chi = 1, 20 x 40 (cell b30662d4a93d6182)
#     fig03a-symmetric: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.1, T0 = (0.5623, 0.5623), nu = 0, chi = 1, 20 x 40 (cell c8d43463786bf2bc)
#     fig09-steady-hump: long_time expected steady, measured periodic
#     fig09-steady-hump: symmetry expected symmetric, measured asymmetric

defaults:
  R3: 1.0
  n_chord: 20
  n_span: 40
  dt: 0.05
  output_every: 10
scenes:
  census:
    kind: attractors
    description: attractor census of the 3 cells whose paper-check claims disagree
      on an attractor feature (solver.study.census)
    fixed:
      stop: settled
    points:
    - R1: 0.31622776601683794
      T0: 0.5011872336272722
      bc: FFFF
      chi: 4.0
      nu: 0.5
      t_end: 300.0
    - R1: 0.03162277660168379
      T0: 0.5623413251903491
      bc: FRFR
      chi: 1.0
      nu: 0.0
      t_end: 300.0
    - R1: 0.1
      T0: 0.5623413251903491
      bc: FRFR
      chi: 1.0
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
