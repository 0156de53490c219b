# Attractor census of the paper check's disagreeing cells (issue 37), written by
#   python -m solver census results/tables/paper_check.csv --config config/paper_check.yaml --cell ed81c543192bbaed --cell 4d74e41201e215e1 --cell 82924883078e52ab --cell f30b75ef516e765f --cell f1d19c3f60c434b8 --cell 7ab7d153c6a36c72 --cell df8de3a5dfc8d60c --cell 53528683e97af7cd --name census_frfr_steady
# Fig. 4(a)'s cell (ed81c543192bbaed) was then moved by hand to census_frfr_fig4a.yaml, with its
# starts to t = 300 (its hump cannot settle at dt = 0.05; see there): this file holds seven cells.
# Run it with the paper check, which then judges the claims on it as well:
#   snakemake --configfile config/paper_check.yaml <this file> --cores 2
#
# Estimated cost (solver.study.attractors.scene_cost):
#   census_frfr_steady_skewed: 8 cells, 48 runs 684 CPU min + engine 123 CPU min = 807 CPU min (13.4 CPU h, about 404 min on 2 cores)
#   8 of the runs are the paper check's own (114 CPU min, spent by the paper check): beside it the census costs 693 CPU min (11.5 CPU h)
# (runs that settle on a stable steady state stop early and cost less)
#
# The cells, each with the claims that disagree there:
#   FRFR R1 = 0.03162, T0 = (0.3162, 0.3162), nu = 0.5, chi = 1, 20 x 40 (cell ed81c543192bbaed)
#     fig04a-final: long_time expected periodic, measured steady
#     fig04a-final: symmetry expected asymmetric, measured symmetric
#     fig04a-final: sidedness expected up_down, measured one_sided_up
#   FRFR R1 = 0.03162, T0 = (0.4217, 0.4217), nu = 0.5, chi = 1, 20 x 40 (cell 4d74e41201e215e1)
#     fig04e-final: long_time expected periodic, measured steady
#     fig04e-final: symmetry expected asymmetric, measured symmetric
#   FRFR R1 = 0.1, T0 = (0.3162, 0.3162), nu = 0, chi = 1, 20 x 40 (cell 82924883078e52ab)
#     fig09-asymmetric: symmetry expected asymmetric, measured symmetric
#   FRFR R1 = 0.3162, T0 = (0.3162, 0.3162), nu = 0, chi = 1, 20 x 40 (cell f30b75ef516e765f)
#     fig10g-herringbone: long_time expected periodic, measured steady
#   FRFR R1 = 0.03162, T0 = (0.3162, 0.3162), nu = 0, chi = 1, 20 x 40 (cell f1d19c3f60c434b8)
#     fig10f-one-sided: long_time expected nonperiodic, measured steady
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
  census_frfr_steady_skewed:
    kind: attractors
    description: attractor census of 7 of the 8 cells whose paper-check claims disagree
      on an attractor feature (solver.study.census); the start from skewed is the
      paper check's own run, to the same t_end
    fixed:
      stop: settled
      settle_tol: 0.01
    points:
    - R1: 0.03162277660168379
      T0: 0.4216965034285822
      bc: FRFR
      nu: 0.5
      t_end: 600.0
    - R1: 0.1
      T0: 0.31622776601683794
      bc: FRFR
      nu: 0.0
      t_end: 400.0
    - R1: 0.31622776601683794
      T0: 0.31622776601683794
      bc: FRFR
      nu: 0.0
      t_end: 500.0
    - R1: 0.03162277660168379
      T0: 0.31622776601683794
      bc: FRFR
      nu: 0.0
      t_end: 500.0
    - R1: 0.1
      T0: 0.4216965034285822
      bc: FRFR
      nu: 0.5
      t_end: 300.0
    - R1: 0.1
      T0: 0.31622776601683794
      bc: FRFR
      nu: 0.5
      t_end: 400.0
    - R1: 0.03162277660168379
      T0: 0.5623413251903491
      bc: FRFR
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
