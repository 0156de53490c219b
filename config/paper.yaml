# Paper-scale study of "Spanwise variations in membrane flutter dynamics": one scene (or two, where
# a figure has two parts) for every figure from 2 to 20, numbered as in the paper's source
# (fig. 17/18 anisotropic pretension, fig. 19 stability map, fig. 20 log10|z_center| mosaic).
#
#   snakemake --profile workflow/profiles/default --configfile config/paper.yaml          (local)
#   snakemake --executor slurm --profile workflow/profiles/slurm --configfile config/paper.yaml
#
# Expected cost (solver.study.cost.estimate_runtime_minutes with the constants of solver.study.cost.COST,
# refitted on whole 20 x 40 runs measured two at a time, benchmarks/real_runs.py --fit;
# results/tables/runs.csv, column est_runtime_min, has every run's estimate):
#   381 distinct runs, ~182 CPU hours (solver 0.8, predictor order 2; ~171 with solver 0.6-0.7's
#   order 4, its refactorization half as costly as solver 0.5's; ~183 with solver 0.5; ~193 with
#   solver 0.4, ~236 at its former tol 1e-6);
#   343 dynamics runs to t = 1000 at 20 x 40 panels: ~31 CPU minutes each, ~175 CPU hours (the
#   fit also charges refactorizations per step over the whole run and the mean iteration count
#   of unsteady runs, so settled cells cost less; six fig. 5 cells measured to t = 1000 with
#   cubic_te: studies/large-amplitude-cells/README.md);
#   the two accuracy scenes (40 runs to t = 200, with the dt: adaptive variants): ~7 CPU hours;
#   the stability map (fig. 19) and its boundary come from the linear stability engine, no runs
#   (method: time_domain would add the paper's 1,404 stability runs).
#   With dt: adaptive on every dynamic run (an option, not the default; cost model refitted on
#   fig. 5 runs side by side with the fixed step): ~131 CPU hours, fig. 5 13.8 -> 9.9 h on 2
#   cores; stop: settled on a run that reaches a stable steady state at t ~ 150 costs ~12 instead
#   of ~31 CPU minutes (python studies/adaptive-step/recost.py; studies/adaptive-step/README.md).
#   On SLURM each run asks for 2x its estimate, capped at cost.max_runtime_minutes (48 h); a run
#   killed at the limit resumes from its checkpoint on the retry.
#
# Values are 10**k written {log10: k}; R1 = 10^-2 ... 10^2 in steps of 10^0.5 where the paper's
# mosaics span R1. Snapshot times of figs. 2-3 are read from the text where it gives them.

defaults:
  R3: 1.0
  n_chord: 20
  n_span: 40          # "using 40 instead of 10 spanwise panels"
  dt: 0.05
  t_end: 1000.0
  wake_length: 20.0
  output_every: 10
  checkpoint_every: 2000

scenes:
  # ---- section 3: effect of initial conditions --------------------------------------------------
  fig02_ab:
    kind: ic_comparison
    description: "Fig. 2(a,b): FFFF, chi = 1, nu = 0, (R1, T0) = (10^-0.5, 10^-0.5); skewed vs symmetric IC"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.0, R1: {log10: -0.5}, T0: {log10: -0.5}}
    axes: {ic: [skewed, symmetric]}
    plot: {times: [0.05, 5, 11, 17, 23, 29, 35, 41]}
  movies_fig02_ab:
    kind: movie
    description: "Supplementary movies Fig2a/Fig2b: the runs of fig. 2(a,b)"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.0, R1: {log10: -0.5}, T0: {log10: -0.5}}
    axes: {ic: [skewed, symmetric]}
  fig02_cd:
    kind: ic_comparison
    description: "Fig. 2(c,d): FFFF, chi = 4, nu = 0.5, (R1, T0) = (10^-0.5, 10^-0.3)"
    fixed: {bc: FFFF, chi: 4.0, nu: 0.5, R1: {log10: -0.5}, T0: {log10: -0.3}}
    axes: {ic: [skewed, symmetric]}
    plot: {times: [0.05, 5, 15, 35, 75, 115, 155, 200]}
  fig03_ab:
    kind: ic_comparison
    description: "Fig. 3(a,b): FRFR, chi = 1, nu = 0, (R1, T0) = (10^-1.5, 10^-0.25)"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.0, R1: {log10: -1.5}, T0: {log10: -0.25}}
    axes: {ic: [skewed, symmetric]}
    plot: {times: [0.05, 5, 10, 15, 20, 30, 45, 100]}
  fig03_cd:
    kind: ic_comparison
    description: "Fig. 3(c,d): FRFR, chi = 4, nu = 0.5, (R1, T0) = (10^0, 10^-0.375)"
    fixed: {bc: FRFR, chi: 4.0, nu: 0.5, R1: 1.0, T0: {log10: -0.375}}
    axes: {ic: [skewed, symmetric]}
    plot: {times: [0.05, 15, 45, 85, 125, 165, 300, 1000]}
  fig04:
    kind: detail
    description: "Fig. 4: FRFR, chi = 1, nu = 0.5; three (R1, T0), skewed and symmetric IC"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.5}
    points:
      - {R1: {log10: -1.5}, T0: {log10: -0.5}}
      - {R1: {log10: -1.0}, T0: {log10: -0.5}}
      - {R1: {log10: -1.5}, T0: {log10: -0.375}}
    axes: {ic: [skewed, symmetric]}
    plot: {n_snapshots: 6, colour_windows: 4}

  # ---- section 4: all edges fixed (FFFF), chi = 1 -------------------------------------------------
  fig05_mosaic:
    kind: phase_mosaic
    description: "Fig. 5 (top): FFFF, chi = 1, nu = 0, skewed IC, late-time snapshots"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.0, ic: skewed}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.3, -0.5, -0.75]}
  fig05_zasymm:
    kind: zasymm_mosaic
    description: "Fig. 5 (bottom): log10|z_asymm(t)|, black skewed, purple symmetric IC"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.0}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.3, -0.5, -0.75]}
      ic: [skewed, symmetric]
  fig06:
    kind: detail
    description: "Fig. 6: FFFF, chi = 1, nu = 0, six long-time cases"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.0, ic: skewed}
    points:
      - {R1: {log10: 0.5}, T0: {log10: -0.3}}
      - {R1: {log10: 1.0}, T0: {log10: -0.3}}
      - {R1: {log10: 1.0}, T0: {log10: -0.5}}
      - {R1: {log10: -1.0}, T0: {log10: -0.75}}
      - {R1: {log10: -0.5}, T0: {log10: -0.75}}
      - {R1: {log10: 0.0}, T0: {log10: -0.75}}
  fig07_mosaic:
    kind: phase_mosaic
    description: "Fig. 7 (top): FFFF, chi = 1, nu = 0.5, skewed IC"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.5, ic: skewed}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.3, -0.5, -0.75]}
  fig07_zasymm:
    kind: zasymm_mosaic
    description: "Fig. 7 (bottom): FFFF, chi = 1, nu = 0.5, both ICs"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.5}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.3, -0.5, -0.75]}
      ic: [skewed, symmetric]
  fig08:
    kind: detail
    description: "Fig. 8: FFFF, chi = 1, nu = 0.5, six long-time cases"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.5, ic: skewed}
    points:
      - {R1: {log10: 0.5}, T0: {log10: -0.5}}
      - {R1: {log10: 1.0}, T0: {log10: -0.5}}
      - {R1: {log10: -0.5}, T0: {log10: -0.75}}
      - {R1: {log10: 0.0}, T0: {log10: -0.75}}
      - {R1: {log10: 0.5}, T0: {log10: -0.75}}
      - {R1: {log10: 1.0}, T0: {log10: -0.75}}

  # ---- section 5: free side edges (FRFR), chi = 1 -------------------------------------------------
  fig09_mosaic:
    kind: phase_mosaic
    description: "Fig. 9 (top): FRFR, chi = 1, nu = 0, skewed IC"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.0, ic: skewed}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.25, -0.375, -0.5, -0.75]}
  fig09_zasymm:
    kind: zasymm_mosaic
    description: "Fig. 9 (bottom): FRFR, chi = 1, nu = 0, both ICs"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.0}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.25, -0.375, -0.5, -0.75]}
      ic: [skewed, symmetric]
  fig10:
    kind: detail
    description: "Fig. 10: FRFR, chi = 1, nu = 0, seven long-time cases"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.0, ic: skewed}
    points:
      - {R1: {log10: 0.0}, T0: {log10: -0.25}}
      - {R1: {log10: 0.5}, T0: {log10: -0.25}}
      - {R1: {log10: -2.0}, T0: {log10: -0.375}}
      - {R1: {log10: -1.0}, T0: {log10: -0.375}}
      - {R1: {log10: 0.0}, T0: {log10: -0.375}}
      - {R1: {log10: -1.5}, T0: {log10: -0.5}}
      - {R1: {log10: -0.5}, T0: {log10: -0.5}}
  fig11_mosaic:
    kind: phase_mosaic
    description: "Fig. 11 (top): FRFR, chi = 1, nu = 0.5, skewed IC"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.5, ic: skewed}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.1, -0.25, -0.375, -0.5]}
  fig11_zasymm:
    kind: zasymm_mosaic
    description: "Fig. 11 (bottom): FRFR, chi = 1, nu = 0.5, both ICs"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.5}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.1, -0.25, -0.375, -0.5]}
      ic: [skewed, symmetric]
  fig12:
    kind: detail
    description: "Fig. 12: FRFR, chi = 1, nu = 0.5, seven long-time cases"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.5, ic: skewed}
    points:
      - {R1: {log10: -1.5}, T0: {log10: -0.25}}
      - {R1: {log10: 0.5}, T0: {log10: -0.25}}
      - {R1: {log10: 1.0}, T0: {log10: -0.25}}
      - {R1: {log10: -1.0}, T0: {log10: -0.375}}
      - {R1: {log10: 1.0}, T0: {log10: -0.375}}
      - {R1: {log10: 2.0}, T0: {log10: -0.375}}
      - {R1: {log10: -1.0}, T0: {log10: -0.5}}

  # ---- section 6: aspect ratio ------------------------------------------------------------------
  fig13:
    kind: detail
    description: "Fig. 13: FFFF, nu = 0, aspect ratios 1, 2 (and 4 in (a))"
    fixed: {bc: FFFF, nu: 0.0, ic: skewed}
    points:
      - {R1: 1.0, T0: {log10: -0.3}, chi: 1.0}
      - {R1: 1.0, T0: {log10: -0.3}, chi: 2.0}
      - {R1: 1.0, T0: {log10: -0.3}, chi: 4.0}
      - {R1: {log10: 1.0}, T0: {log10: -0.3}, chi: 1.0}
      - {R1: {log10: 1.0}, T0: {log10: -0.3}, chi: 2.0}
      - {R1: 1.0, T0: {log10: -0.5}, chi: 1.0}
      - {R1: 1.0, T0: {log10: -0.5}, chi: 2.0}
  fig14:
    kind: detail
    description: "Fig. 14: FFFF, nu = 0.5, aspect ratio 2 (with 1 for comparison)"
    fixed: {bc: FFFF, nu: 0.5, ic: skewed}
    points:
      - {R1: 1.0, T0: {log10: -0.3}}
      - {R1: {log10: 0.5}, T0: {log10: -0.3}}
      - {R1: {log10: 1.0}, T0: {log10: -0.3}}
      - {R1: {log10: -0.5}, T0: {log10: -0.5}}
      - {R1: 1.0, T0: {log10: -0.5}}
      - {R1: {log10: 0.5}, T0: {log10: -0.5}}
    axes: {chi: [1.0, 2.0]}
  fig15:
    kind: detail
    description: "Fig. 15: FRFR, nu = 0, aspect ratio 2 (with 1, and 4 in (a))"
    fixed: {bc: FRFR, nu: 0.0, ic: skewed}
    points:
      - {R1: 1.0, T0: {log10: -0.25}, chi: 1.0}
      - {R1: 1.0, T0: {log10: -0.25}, chi: 2.0}
      - {R1: 1.0, T0: {log10: -0.25}, chi: 4.0}
      - {R1: {log10: 1.0}, T0: {log10: -0.25}, chi: 1.0}
      - {R1: {log10: 1.0}, T0: {log10: -0.25}, chi: 2.0}
      - {R1: 1.0, T0: {log10: -0.375}, chi: 1.0}
      - {R1: 1.0, T0: {log10: -0.375}, chi: 2.0}
      - {R1: {log10: 1.0}, T0: {log10: -0.375}, chi: 1.0}
      - {R1: {log10: 1.0}, T0: {log10: -0.375}, chi: 2.0}
      - {R1: {log10: 1.5}, T0: {log10: -0.375}, chi: 1.0}
      - {R1: {log10: 1.5}, T0: {log10: -0.375}, chi: 2.0}
      - {R1: {log10: -0.5}, T0: {log10: -0.5}, chi: 1.0}
      - {R1: {log10: -0.5}, T0: {log10: -0.5}, chi: 2.0}
      - {R1: 1.0, T0: {log10: -0.5}, chi: 1.0}
      - {R1: 1.0, T0: {log10: -0.5}, chi: 2.0}
  fig16:
    kind: detail
    description: "Fig. 16: FRFR, nu = 0.5, aspect ratio 2 (with 1), parameters of fig. 15(b)-(g)"
    fixed: {bc: FRFR, nu: 0.5, ic: skewed}
    points:
      - {R1: {log10: 1.0}, T0: {log10: -0.25}}
      - {R1: 1.0, T0: {log10: -0.375}}
      - {R1: {log10: 1.0}, T0: {log10: -0.375}}
      - {R1: {log10: 1.5}, T0: {log10: -0.375}}
      - {R1: {log10: -0.5}, T0: {log10: -0.5}}
      - {R1: 1.0, T0: {log10: -0.5}}
    axes: {chi: [1.0, 2.0]}

  # ---- section 7: anisotropic pretension ----------------------------------------------------------
  fig17:
    kind: phase_mosaic
    description: "Fig. 17: FFFF, chi = 1, nu = 0, (T0c, T0s) = (10^-0.3, 10^-0.75) and (10^-0.75, 10^-0.3)"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.0, ic: skewed}
    points:
      - {T0c: {log10: -0.3}, T0s: {log10: -0.75}}
      - {T0c: {log10: -0.75}, T0s: {log10: -0.3}}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
    plot: {x: R1, y: T0c, surface: false}
  fig18:
    kind: phase_mosaic
    description: "Fig. 18: FRFR, chi = 1, nu = 0.5, four anisotropic (T0c, T0s)"
    fixed: {bc: FRFR, chi: 1.0, nu: 0.5, ic: skewed}
    points:
      - {T0c: {log10: -0.1}, T0s: {log10: -0.5}}
      - {T0c: {log10: -0.25}, T0s: {log10: -0.5}}
      - {T0c: {log10: -0.5}, T0s: {log10: -0.25}}
      - {T0c: {log10: -0.5}, T0s: {log10: -0.1}}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
    plot: {x: R1, y: T0c, surface: false}

  # ---- appendix B: stability boundaries ----------------------------------------------------------
  # by the linear stability engine (solver.stability; no runs): the leading eigenvalues of the
  # time stepper's linear map at every grid point (the paper's sigma = 1e-5 runs measure the same
  # growth; tests/test_stability.py), the boundary root-found in T0 between grid values.
  # 108 lines of 13 points (results/stability/<line>.json); method: time_domain gives the paper's
  # runs instead (1,404 of them)
  fig19:
    kind: stability_map
    description: >-
      Fig. 19: stability and instability type (divergence / flutter / both), FFFF and FRFR,
      nu = 0 and 0.5, chi = 1, 2, 4; leading eigenvalues of the linearized time stepper
      (the default split_ring lattice: docs/model/numerics.md, "Panel schemes")
    axes:
      bc: [FFFF, FRFR]
      nu: [0.0, 0.5]
      chi: [1.0, 2.0, 4.0]
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10_range: [-1, 0.5, 0.125]}
    plot: {x: R1, y: T0, color_by: bc, method: eigen}
  # T0_crit(R1) by the engine (one row per crossing: results/tables/fig19_boundary.csv), the
  # appendix's cases; the scan's sign changes root-found to 1e-4 in log10 T0
  fig19_boundary:
    kind: stability_boundary
    description: "Appendix: critical T0 against R1, FFFF and FRFR, nu = 0 and 0.5, chi = 1, 2, 4 (split_ring)"
    axes:
      bc: [FFFF, FRFR]
      nu: [0.0, 0.5]
      chi: [1.0, 2.0, 4.0]
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10_range: [-1, 0.5, 0.25]}
    plot: {x: R1, y: T0, color_by: bc}
  fig20:
    kind: zcenter_mosaic
    description: "Fig. 20: log10|z_center(t)|, FFFF, chi = 1, nu = 0, skewed IC, t in [0, 1000]"
    fixed: {bc: FFFF, chi: 1.0, nu: 0.0, ic: skewed}
    axes:
      R1: {log10_range: [-2, 2, 0.5]}
      T0: {log10: [-0.25, -0.3, -0.5, -0.75]}

  # ---- what accuracy costs in time (not paper figures) -------------------------------------------
  # numerics varied one at a time around the defaults above; errors against the finest run
  # (variant 0): results/tables/accuracy*_errors.csv and results/figures/accuracy*.png. The
  # paper's up-down case (10^0.5, 10^-0.3) is linearly stable in our discretization at 20 x 40
  # (T0* = 10^-0.32 there, converged ~10^-0.28), so the oscillating point uses T0 = 10^-0.5.
  # The reference keeps fluid_update = per_step (4e-8 from the exact scheme at 8 x 8; the exact
  # scheme with an uncoarsened 40 half-chord wake would cost ~40x more per step); the
  # fluid_update = iterate variant measures that difference at 20 x 40.
  accuracy:
    kind: accuracy
    description: FFFF, chi = 1, nu = 0, symmetric IC, 20 x 40 panels; a steady hump and an oscillating case
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric, t_end: 200.0}
    points:
      - {R1: {log10: -0.5}, T0: {log10: -0.5}}
      - {R1: {log10: 0.5}, T0: {log10: -0.5}}
    variants:
      - {dt: 0.025, wake_length: 40.0, wake_coarsening: 0.0, tol: 1.0e-8}
      - {}
      - {dt: 0.1}
      - {dt: 0.025}
      - {wake_length: 10.0}
      - {wake_length: 40.0}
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
    description: FFFF, chi = 1, nu = 0, symmetric IC; panel counts against 32 x 64
    fixed: {bc: FFFF, nu: 0.0, chi: 1.0, ic: symmetric, t_end: 200.0}
    points:
      - {R1: {log10: -0.5}, T0: {log10: -0.5}}
      - {R1: {log10: 0.5}, T0: {log10: -0.5}}
    variants:
      - {n_chord: 32, n_span: 64}
      - {}
      - {n_chord: 10, n_span: 20}
      - {n_chord: 16, n_span: 32}
      - {n_chord: 24, n_span: 48}
      - {n_chord: 20, n_span: 20}
    plot: {reference: 0}
