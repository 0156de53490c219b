# Attractor census of the paper check's disagreeing cells (issue 37), written by
#   python -m solver census results/tables/paper_check.csv --config config/paper_check.yaml
# Run it with the paper check, which then judges the claims on it as well:
#   snakemake --configfile config/paper_check.yaml <this file> --cores 2
#
# Estimated cost (solver.study.attractors.scene_cost):
#   census: 3 cells, 18 runs 167 CPU min + engine 46 CPU min = 214 CPU min (3.6 CPU h, about 107 min on 2 cores)
#   census_skewed: 16 cells, 96 runs 1167 CPU min + engine 246 CPU min = 1413 CPU min (23.5 CPU h, about 707 min on 2 cores)
#   16 of the runs are the paper check's own (194 CPU min, spent by the paper check): beside it the census costs 1432 CPU min (23.9 CPU h)
# (runs that settle on a stable steady state stop early and cost less)
#
# The cells, each with the claims that disagree there:
#   FFFF R1 = 0.3162, T0 = (0.5012, 0.5012), nu = 0.5, chi = 4, 20 x 40 (cell 3420d860616cc8a8)
#     fig02c-steady: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.03162, T0 = (0.5623, 0.5623), nu = 0, chi = 1, 20 x 40 (cell b30662d4a93d6182)
#     fig03a-symmetric: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.03162, T0 = (0.3162, 0.3162), nu = 0.5, chi = 1, 20 x 40 (cell ed81c543192bbaed)
#     fig04a-final: long_time expected periodic, measured steady
#     fig04a-final: symmetry expected asymmetric, measured symmetric
#     fig04a-final: sidedness expected up_down, measured one_sided_up
#   FRFR R1 = 0.03162, T0 = (0.4217, 0.4217), nu = 0.5, chi = 1, 20 x 40 (cell 4d74e41201e215e1)
#     fig04e-final: long_time expected periodic, measured steady
#     fig04e-final: symmetry expected asymmetric, measured symmetric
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
#   FRFR R1 = 0.1, T0 = (0.3162, 0.3162), nu = 0, chi = 1, 20 x 40 (cell 82924883078e52ab)
#     fig09-asymmetric: symmetry expected asymmetric, measured symmetric
#   FRFR R1 = 0.1, T0 = (0.5623, 0.5623), nu = 0, chi = 1, 20 x 40 (cell c8d43463786bf2bc)
#     fig09-steady-hump: long_time expected steady, measured periodic
#     fig09-steady-hump: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.3162, T0 = (0.3162, 0.3162), nu = 0, chi = 1, 20 x 40 (cell f30b75ef516e765f)
#     fig10g-herringbone: long_time expected periodic, measured steady
#   FRFR R1 = 0.03162, T0 = (0.3162, 0.3162), nu = 0, chi = 1, 20 x 40 (cell f1d19c3f60c434b8)
#     fig10f-one-sided: long_time expected nonperiodic, measured steady
#   FRFR R1 = 1, T0 = (0.7943, 0.7943), nu = 0.5, chi = 1, 20 x 40 (cell 058257ce2508adf3)
#     fig11-steady-T01: long_time expected steady, measured nonperiodic
#     fig11-steady-T01: symmetry expected symmetric, measured asymmetric
#   FRFR R1 = 0.1, T0 = (0.4217, 0.4217), nu = 0.5, chi = 1, 20 x 40 (cell 7ab7d153c6a36c72)
#     fig12d-periodic-asym: long_time expected periodic, measured steady
#     fig12d-periodic-asym: symmetry expected asymmetric, measured symmetric
#   FRFR R1 = 0.1, T0 = (0.3162, 0.3162), nu = 0.5, chi = 1, 20 x 40 (cell df8de3a5dfc8d60c)
#     fig12g-updown: sidedness expected up_down, measured one_sided_up
#     fig12g-updown: symmetry expected asymmetric, measured symmetric
#   FRFR R1 = 0.03162, T0 = (0.5623, 0.5623), nu = 0.5, chi = 1, 20 x 40 (cell 53528683e97af7cd)
#     fig12a-periodic: long_time expected periodic, measured steady
#     fig12a-periodic: symmetry expected asymmetric, measured symmetric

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
  census_skewed:
    kind: attractors
    description: attractor census of the 16 cells whose paper-check claims disagree
      on an attractor feature (solver.study.census); the start from skewed is the
      paper check's own run, to the same t_end
    fixed:
      stop: settled
    points:
    - R1: 0.03162277660168379
      T0: 0.31622776601683794
      bc: FRFR
      chi: 1.0
      nu: 0.5
      t_end: 600.0
    - R1: 0.03162277660168379
      T0: 0.4216965034285822
      bc: FRFR
      chi: 1.0
      nu: 0.5
      t_end: 600.0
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
    - R1: 0.1
      T0: 0.31622776601683794
      bc: FRFR
      chi: 1.0
      nu: 0.0
      t_end: 400.0
    - R1: 0.31622776601683794
      T0: 0.31622776601683794
      bc: FRFR
      chi: 1.0
      nu: 0.0
      t_end: 500.0
    - R1: 0.03162277660168379
      T0: 0.31622776601683794
      bc: FRFR
      chi: 1.0
      nu: 0.0
      t_end: 500.0
    - R1: 1.0
      T0: 0.7943282347242815
      bc: FRFR
      chi: 1.0
      nu: 0.5
      t_end: 300.0
    - R1: 0.1
      T0: 0.4216965034285822
      bc: FRFR
      chi: 1.0
      nu: 0.5
      t_end: 300.0
    - R1: 0.1
      T0: 0.31622776601683794
      bc: FRFR
      chi: 1.0
      nu: 0.5
      t_end: 400.0
    - R1: 0.03162277660168379
      T0: 0.5623413251903491
      bc: FRFR
      chi: 1.0
      nu: 0.5
      t_end: 400.0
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
