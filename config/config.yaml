# Embedded default sweep: a reduced version of every figure type of the paper at coarse resolution,
# meant to finish end to end in about 10 minutes on 2 cores (JIT included). All numerics sit in the
# one `defaults:` block below: tune them there (e.g. t_end, n_chord, n_span, wake_length).
# Lattice: the Case default, `split_ring` on chordwise nodes clustered 0.5 toward both edges
# (solver 0.7; the same thresholds as split_te, growth rates at second order:
# studies/panel-schemes/README.md, "`split_ring`: the unsteady load on the ring's area (solver
# 0.7)"; its FFFF mosaic at 10 x 10 has the 20 x 40 class in all 6 cells): at 10 x 10 its
# divergence thresholds are FFFF 0.5275 =
# 10^-0.278 and FRFR 0.836, +0.35 % and -0.73 % off the converged 0.526 = 10^-0.279 and 0.842
# (uniform nodes, solver 0.2: 0.535 and 0.842, +1.8 % and +0.02 %; the former `cubic` of this
# config: 0.509 and 0.784, -3.2 % and -6.9 %; `cubic_te`: 0.485 = 10^-0.314, so the paper's
# unstable T0 = 10^-0.3 came out stable), and its near-boundary flutter is the converged model's.
# So the mosaics use the paper's T0 = 10^-0.3 and 10^-0.5 (config/paper.yaml has the full grids,
# at 20 x 40 panels). The paper's third value, 10^-0.75, is left out: at 10 x 10 its row
# computes (nonperiodic one-sided, compressed for up to 3.75 time units), but at the paper's
# 20 x 40 R1 = 1 fails at t = 10.2 when the trailing-edge corner cells fold over, and R1 = 0.1 runs
# compressed for 52.5 of 80 time units (studies/compression-and-wrinkling/low_t0_row.py). Where a region loses its
# tension the bending-free membrane in flow is ill-posed (growth unbounded under refinement,
# studies/compression-and-wrinkling/tensionless.py); relaxing the compression (wrinkling: tension_field) or a small
# bending term does not carry the run through (studies/compression-and-wrinkling/README.md,
# "Relaxing the stress, adding bending (solver 0.7)"). No lattice gives
# that row a class a finer one keeps, so it stays out. The snapshot mosaics use the symmetric IC: the
# skewed perturbation is exactly antisymmetric, the solver keeps the spanwise reflection symmetry
# to round-off, and skewed runs stay flat until round-off seeds the symmetric mode
# (Case.asymmetry_seed breaks the symmetry on purpose). Format: docs/user-guide/config.md, "The format".

# Numerics chosen from the accuracy scene below (results/tables/accuracy_errors.csv; measured
# against dt = 0.0125, a 40 half-chord wake and tol = 1e-8 at the same 10 x 10 panels, t = 60;
# both cells oscillate, nonperiodically; the default lattice of solver 0.3, 2026-12-21): the
# dt = 0.05 default is 0.07-1.9 % off in amplitude and 0.7 % in growth rate (dt = 0.1: 0.4-5.6 %
# and 1.8-3.4 %; dt = 0.025: 0.01-0.34 % and 0.3-0.45 %; on uniform nodes, solver 0.2, dt = 0.05
# was 0.04-0.18 % and 0.06-0.24 % off: the clustered edge cells carry faster motion, whose time
# error is larger); a wake of 4 or 8 half-chords or no far-wake coarsening change amplitude and
# rate by <= 6e-4; tol = 1e-4 changes them by < 1e-5 with 9-46 % fewer iterations than 1e-8.
# The dominant frequency of these nonperiodic signals (a periodogram peak) moves by 1-7 %
# between variants without order in dt. The panel counts dominate (accuracy_panels, against
# 16 x 16: at 10 x 10 amplitude 0.24-1.5 %, growth rate 0.44-1.4 %, frequency 5-53 %; uniform
# nodes: 0.1-3.1 %, 0.8-5.2 %, 14-38 %). dt: adaptive (rtol 1e-3 / 1e-4) is 3.1-7.6x / 1.2-2.4x
# cheaper per unit time but 4.8-6.1 % / 2.0-2.4 % off in growth rate (studies/adaptive-step).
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
    plot: {method: time_domain}

  # the same figure type by the linear stability engine (solver.stability; no runs): a reduced
  # version of the appendix's map (config/paper.yaml fig19_eigen), the boundary root-found in T0
  stability_eigen:
    kind: stability_map
    description: chi = 1, nu = 0; engine
    fixed: {nu: 0.0, chi: 1.0}
    axes:
      bc: [FFFF, FRFR]
      R1: {log10: [-1, 0, 1]}
      T0: {log10: [-0.75, -0.5, -0.25, 0.0, 0.25]}
    plot: {method: eigen}

  # T0_crit(R1) by the engine, both BCs: the scan's sign changes, root-found
  stability_boundary:
    kind: stability_boundary
    description: chi = 1, nu = 0; critical T0
    fixed: {nu: 0.0, chi: 1.0}
    axes:
      bc: [FFFF, FRFR]
      R1: {log10: [-1.5, -0.5, 0.5]}
      T0: {log10: [-0.75, -0.25, 0.25]}

  # what accuracy costs in time: numerics varied one at a time around the defaults above, errors
  # against the finest run (variant 0) -> results/tables/accuracy_errors.csv and the figure. The
  # time-step, wake, tolerance, strain-law and coupling variants are compared at the default
  # resolution (accuracy); the panel counts separately (accuracy_panels), because at these coarse
  # lattices a refinement can change the type of the long-time state. Both run to t = 60 and the
  # reference keeps the default far-wake coarsening (its own effect, 250x below the dt error, is
  # the wake_coarsening variants'): with split_te both cells oscillate (5 iterations a step), and
  # an uncoarsened 40 half-chord wake at dt = 0.0125 made each reference cost 6 minutes.
  accuracy:
    kind: accuracy
    description: FFFF, chi = 1, nu = 0, symmetric IC, 10 x 10 panels, t = 60; numerics one at a time at two cells of the mosaics
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric, t_end: 60.0}
    points:
      - {R1: {log10: 1}, T0: {log10: -0.5}}
      - {R1: {log10: 0.5}, T0: {log10: -0.6}}
    variants:
      - {dt: 0.0125, wake_length: 40.0, tol: 1.0e-8}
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
      - {dt: adaptive}
      - {dt: adaptive, rtol: 1.0e-4}
    plot: {reference: 0}

  accuracy_panels:
    kind: accuracy
    description: FFFF, chi = 1, nu = 0, symmetric IC, t = 60; panel counts against 16 x 16
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric, t_end: 60.0}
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

  # ---- paper checks: a reduced subset ----------------------------------------------------------
  # Five claims of config/paper_check.yaml's kind on runs this config already makes (the
  # stability_map and ic_comparison runs, 10 x 10 panels): no extra runs, only the paper_check
  # table (results/tables/paper_check.csv) and its figure, seconds. The full set, at the paper's
  # 20 x 40: snakemake --configfile config/paper_check.yaml --cores 2 (docs/paper.md,
  # "The full check at the paper's resolution").
  # BEGIN paper_check_quick
  paper_check_quick:
    kind: paper_check
    description: Five claims of the paper on runs of this config, 10 x 10 panels (coarse)
    fixed: {nu: 0.0, chi: 1.0}
    points:
      - {bc: FFFF, R1: {log10: 1}, T0: {log10: -0.25}, ic: symmetric, sigma: 1.0e-5, stop: growth_measured,
         stop_growth: 100.0, t_end: 40.0, output_every: 2,
         claim: {id: q-st-ffff-T025, figure: "20", panel: "row T0 = 10^-0.25, R1 = 10",
                 quote: "At the largest T0, 10^-0.25 (close to the stability boundary), the membranes become unstable by divergence with flutter.",
                 expect: {stability: unstable, instability: flutter_divergence}}}
      - {bc: FFFF, R1: {log10: -1}, T0: {log10: -0.75}, ic: symmetric, sigma: 1.0e-5, stop: growth_measured,
         stop_growth: 100.0, t_end: 40.0, output_every: 2,
         claim: {id: q-st-ffff-T075, figure: "20", panel: "row T0 = 10^-0.75, R1 = 10^-1",
                 quote: "At T0 = 10^-0.75, irregular (nonsinusoidal) oscillations are seen during the exponential growth regime; the type of instability is unclear here.",
                 expect: {stability: unstable, instability: oscillatory_irregular}}}
      - {bc: FFFF, R1: {log10: -1}, T0: {log10: 0.25}, ic: symmetric, sigma: 1.0e-5, stop: growth_measured,
         stop_growth: 100.0, t_end: 40.0, output_every: 2,
         claim: {id: q-st-ffff-stable, figure: "19", panel: "FFFF, (R1, T0) = (10^-1, 10^0.25)",
                 quote: "For some (R1, T0) values, as t exceeds 1 the membrane deflection decays exponentially in time and tends to the flat, horizontal state: a stable equilibrium.",
                 note: "T0 = 10^0.25 is above the boundary the paper puts just above 10^-0.25",
                 expect: {stability: stable}}}
      - {bc: FRFR, R1: {log10: -1}, T0: {log10: -0.75}, ic: symmetric, sigma: 1.0e-5, stop: growth_measured,
         stop_growth: 100.0, t_end: 40.0, output_every: 2,
         claim: {id: q-st-frfr-T075, figure: "19", panel: "FRFR, (R1, T0) = (10^-1, 10^-0.75)",
                 quote: "Divergence (without flutter) is the most common instability type, but flutter with divergence is also observed close to the stability boundary for FFFF membranes with aspect ratio one.",
                 expect: {stability: unstable, instability: divergence}}}
      - {bc: FFFF, R1: {log10: -0.5}, T0: {log10: -0.5}, ic: skewed,
         claim: {id: q-fig02a-switch, figure: "2", panel: "(a)",
                 quote: "Near t = 29, the membrane suddenly shifts to a spanwise-symmetric shape ... by t = 41, the membrane has assumed a single-hump shape that remains spanwise-symmetric at later times",
                 note: "switch = z_asymm falls below 0.1; to t = 80 only",
                 expect: {switch_time: {series: z_asymm, level: 0.1, direction: down, min: 23.0, max: 35.0},
                          symmetry: symmetric, shape: {is: single_hump, section: span, at: last}}}}
  # END paper_check_quick
