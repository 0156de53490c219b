# config/attractors.yaml at 8 x 8 panels: fig. 2's cell, six starts to t = 300 (studies/fig2-two-attractors/README.md)
#   snakemake --configfile studies/fig2-two-attractors/census_8x8/config.yaml --cores 2   (2:10 on 2 cores)
defaults:
  n_chord: 8
  n_span: 8
  dt: 0.05
  t_end: 300.0
scenes:
  fig02_attractors:
    kind: attractors
    description: 'fig. 2''s cell, FFFF, R1 = T0 = 10^-0.5, nu = 0, chi = 1: attractors
      and basin fractions'
    fixed:
      bc: FFFF
      nu: 0.0
      chi: 1.0
      R1:
        log10: -0.5
      T0:
        log10: -0.5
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
