# Embedded default sweep: a reduced version of every figure type of the paper at coarse resolution,
# meant to finish end to end in about 10 minutes on 2 cores (JIT included). All numerics sit in the
# one `defaults:` block below: tune them there (e.g. t_end, n_chord, n_span, wake_length).
# With the default panel scheme ("cubic", docs/fidelity.md) the FFFF divergence threshold at
# 10 x 10 panels is 0.509 = 10^-0.293, within 3 % of its converged value 0.526 = 10^-0.279 (the
# former bilinear lattice: 0.32, 38 % low), so the mosaics use the paper's T0 = 10^-0.3 and
# 10^-0.5 (config/paper.yaml has the full grids, at 20 x 40 panels). The paper's third value,
# 10^-0.75, is left out: there every FFFF run of this config (R1 = 0.1, 1, 10; 8 to 16 panels,
# and R1 = 1 at 20 x 40) stops as `compressed` within t < 15 (principal tension below -T0), and
# computing through it (compression_limit: 1.0e9) fails a few time units later (wrinkling of the
# bending-free membrane); see docs/fidelity.md. The snapshot mosaics use the symmetric IC: the
# skewed perturbation is exactly antisymmetric, the solver keeps the spanwise reflection symmetry
# to round-off, and skewed runs stay flat until round-off seeds the symmetric mode
# (Case.asymmetry_seed breaks the symmetry on purpose). Format: docs/pipeline.md.

# Numerics chosen from the accuracy scene below (results/tables/accuracy_errors.csv; measured
# against dt = 0.0125, a 40 half-chord exact wake and tol = 1e-8 at the same 10 x 10 panels):
# the wake of 20 half-chords with the default far-wake coarsening costs what 8 half-chords cost
# and cuts the steady z_center error from 3.1 % (wake_length 8) to 0.44 %; tol = 1e-4 changes
# max|z|(t) by <= 3e-5 relative (dt halving: 0.6-16 %) with 25-57 % fewer iterations.
# The panel counts dominate every other error (accuracy_panels: z_center 80 % off 16 x 16).
defaults:
  n_chord: 10
  n_span: 10
  dt: 0.05
  t_end: 80.0
  tol: 1.0e-4
  output_every: 4
  R3: 1.0

scenes:
  # figure 2 type: 3-D snapshot sequences, skewed vs symmetric initial condition
  ic_comparison:
    kind: ic_comparison
    description: FFFF, chi = 1, nu = 0, (R1, T0) = (10^-0.5, 10^-0.5); skewed vs symmetric IC
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, R1: {log10: -0.5}, T0: {log10: -0.5}}
    axes:
      ic: [skewed, symmetric]
    plot: {times: 6}

  # the same two runs as movies (results/movies/ic_movies/<run_id>.mp4; paper's Fig2a/b movies)
  ic_movies:
    kind: movie
    description: FFFF, chi = 1, nu = 0, (R1, T0) = (10^-0.5, 10^-0.5); skewed vs symmetric IC
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, R1: {log10: -0.5}, T0: {log10: -0.5}}
    axes:
      ic: [skewed, symmetric]
    plot: {fps: 20, max_frames: 200}

  # figure 5/7/9/11 type: midspan/midchord snapshots + 3-D surface over an R1-T0 grid
  phase_mosaic:
    kind: phase_mosaic
    description: FFFF, chi = 1, nu = 0, symmetric IC, late-time snapshots
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric}
    axes:
      R1: {log10: [-1, 0, 1]}
      T0: {log10: [-0.3, -0.5]}

  # bottom of figure 5 type: log10|z_asymm(t)|, both ICs (the symmetric runs are shared with phase_mosaic)
  zasymm_mosaic:
    kind: zasymm_mosaic
    description: FFFF, chi = 1, nu = 0; black skewed, purple symmetric IC
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0}
    axes:
      R1: {log10: [-1, 0, 1]}
      T0: {log10: [-0.3, -0.5]}
      ic: [skewed, symmetric]

  # figure 20 type: log10|z_center(t)| over R1-T0 (all runs shared with phase_mosaic)
  zcenter_mosaic:
    kind: zcenter_mosaic
    description: FFFF, chi = 1, nu = 0, symmetric IC
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric}
    axes:
      R1: {log10: [-1, 0, 1]}
      T0: {log10: [-0.3, -0.5]}

  # figure 6 type: one column per case (runs shared with phase_mosaic)
  detail:
    kind: detail
    description: FFFF, chi = 1, nu = 0, symmetric IC
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric}
    points:
      - {R1: {log10: 1}, T0: {log10: -0.5}}
      - {R1: {log10: 0.5}, T0: {log10: -0.3}}
    plot: {n_snapshots: 6, colour_windows: 2}

  # figure 19 type: stability and instability type, symmetric IC with sigma = 1e-5, stop on growth
  stability_map:
    kind: stability_map
    description: chi = 1, nu = 0; symmetric IC, sigma = 1e-5, stop once growth/decay is measured
    fixed: {nu: 0.0, chi: 1.0, ic: symmetric, sigma: 1.0e-5, stop: growth_measured, stop_growth: 100.0,
            t_end: 40.0, output_every: 2}
    axes:
      bc: [FFFF, FRFR]
      R1: {log10: [-1, 1]}
      T0: {log10: [-0.75, -0.25, 0.25]}

  # what accuracy costs in time: numerics varied one at a time around the defaults above, errors
  # against the finest run (variant 0) -> results/tables/accuracy_errors.csv and the figure. The
  # time-step, wake, tolerance, strain-law and coupling variants are compared at the default
  # resolution (accuracy); the panel counts separately (accuracy_panels), because at these coarse
  # lattices a refinement can change the type of the long-time state.
  accuracy:
    kind: accuracy
    description: FFFF, chi = 1, nu = 0, symmetric IC, 10 x 10 panels; numerics one at a time at two cells of the mosaics
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric}
    points:
      - {R1: {log10: 1}, T0: {log10: -0.5}}
      - {R1: {log10: 0.5}, T0: {log10: -0.6}}
    variants:
      - {dt: 0.0125, wake_length: 40.0, wake_coarsening: 0.0, tol: 1.0e-8}
      - {}
      - {dt: 0.1}
      - {dt: 0.025}
      - {wake_length: 4.0}
      - {wake_length: 8.0}
      - {wake_coarsening: 0.0}
      - {wake_coarsening: 0.3}
      - {tol: 1.0e-6}
      - {tol: 1.0e-8}
      - {strain: linearized}
      - {fluid_update: iterate}
    plot: {reference: 0}

  accuracy_panels:
    kind: accuracy
    description: FFFF, chi = 1, nu = 0, symmetric IC; panel counts against 16 x 16
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric}
    points:
      - {R1: {log10: 1}, T0: {log10: -0.5}}
      - {R1: {log10: 0.5}, T0: {log10: -0.6}}
    variants:
      - {n_chord: 16, n_span: 16}
      - {}
      - {n_chord: 8, n_span: 8}
      - {n_chord: 12, n_span: 12}
      - {n_chord: 14, n_span: 14}
      - {n_chord: 10, n_span: 20}
    plot: {reference: 0}
