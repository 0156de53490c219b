# Attractor census of the paper check's disagreeing cells (issue 37), written by
#   python -m solver census results/tables/paper_check.csv --config config/paper_check.yaml --cell ac01b76520697d03 --cell 11f9df64d7783b54 --cell c8fbb5a735593b57 --cell a0021e6e2b91f268 --cell b2cd76ceafa424ae --cell acca4971e2c19202 --cell ceb3f8987c947915 --cell 058257ce2508adf3 --name census_rest
# Run it with the paper check, which then judges the claims on it as well:
#   snakemake --configfile config/paper_check.yaml <this file> --cores 2
#
# Estimated cost (solver.study.attractors.scene_cost):
#   census_rest_skewed: 8 cells, 48 runs 483 CPU min + engine 123 CPU min = 606 CPU min (10.1 CPU h, about 304 min on 2 cores)
#   8 of the runs are the paper check's own (81 CPU min, spent by the paper check): beside it the census costs 526 CPU min (8.8 CPU h)
# (runs that settle on a stable steady state stop early and cost less)
#
# The cells, each with the claims that disagree there:
#   FFFF R1 = 1, T0 = (0.5012, 0.5012), nu = 0, chi = 1, 20 x 40 (cell ac01b76520697d03)
#     fig13a-ar1: symmetry expected symmetric, measured asymmetric
#   FFFF R1 = 1, T0 = (0.5012, 0.5012), nu = 0, chi = 2, 20 x 40 (cell 11f9df64d7783b54)
#     fig13a-ar2: long_time expected steady, measured periodic
#     fig13a-ar2: symmetry expected symmetric, measured asymmetric
#   FFFF R1 = 1, T0 = (0.3162, 0.3162), nu = 0, chi = 1, 20 x 40 (cell c8fbb5a735593b57)
#     fig13c-ar1: long_time expected steady, measured periodic
#   FFFF R1 = 3.162, T0 = (0.3162, 0.3162), nu = 0.5, chi = 1, 20 x 40 (cell a0021e6e2b91f268)
#     fig08a-updown: sidedness expected up_down, measured one_sided_down
#   FFFF R1 = 0.03162, T0 = (0.1778, 0.1778), nu = 0.5, chi = 1, 20 x 40 (cell b2cd76ceafa424ae)
#     fig07-T075-symmetric: symmetry expected symmetric, measured asymmetric
#   FFFF R1 = 1, T0 = (0.5012, 0.5012), nu = 0.5, chi = 2, 20 x 40 (cell acca4971e2c19202)
#     fig14a-periodic: symmetry expected symmetric, measured asymmetric
#   FFFF R1 = 0.3162, T0 = (0.3162, 0.3162), nu = 0.5, chi = 1, 20 x 40 (cell ceb3f8987c947915)
#     fig14d-ar1: long_time expected steady, measured periodic
#   FRFR R1 = 1, T0 = (0.7943, 0.7943), nu = 0.5, chi = 1, 20 x 40 (cell 058257ce2508adf3)
#     fig11-steady-T01: long_time expected steady, measured nonperiodic
#     fig11-steady-T01: symmetry expected symmetric, measured asymmetric

defaults:
  R3: 1.0
  n_chord: 20
  n_span: 40
  dt: 0.05
  output_every: 10
scenes:
  census_rest_skewed:
    kind: attractors
    description: attractor census of the 8 cells whose paper-check claims disagree
      on an attractor feature (solver.study.census); the start from skewed is the
      paper check's own run, to the same t_end
    fixed:
      stop: settled
      settle_tol: 0.01
    points:
    - R1: 1.0
      T0: 0.5011872336272722
      bc: FFFF
      chi: 1.0
      nu: 0.0
      t_end: 300.0
    - R1: 1.0
      T0: 0.5011872336272722
      bc: FFFF
      chi: 2.0
      nu: 0.0
      t_end: 300.0
    - R1: 1.0
      T0: 0.31622776601683794
      bc: FFFF
      chi: 1.0
      nu: 0.0
      t_end: 300.0
    - R1: 3.1622776601683795
      T0: 0.31622776601683794
      bc: FFFF
      chi: 1.0
      nu: 0.5
      t_end: 400.0
    - R1: 0.03162277660168379
      T0: 0.1778279410038923
      bc: FFFF
      chi: 1.0
      nu: 0.5
      t_end: 300.0
    - R1: 1.0
      T0: 0.5011872336272722
      bc: FFFF
      chi: 2.0
      nu: 0.5
      t_end: 400.0
    - R1: 0.31622776601683794
      T0: 0.31622776601683794
      bc: FFFF
      chi: 1.0
      nu: 0.5
      t_end: 300.0
    - R1: 1.0
      T0: 0.7943282347242815
      bc: FRFR
      chi: 1.0
      nu: 0.5
      t_end: 300.0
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
    plot:
      newton: true
      newton_from: all
