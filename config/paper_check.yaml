# Estimated cost (solver.study.cost.estimate_runtime_minutes per run, summed; checked by
# tests/test_paper_check.py): 47 runs, 390 CPU minutes (6.5 CPU hours), about 195 minutes on 2 cores.
#   pc_stability    12 runs,  34 CPU min (costed at their cap t_end; they stop once growth or
#                                        decay by 100x is measured, mostly far earlier: measured
#                                        9.3 min on one core with split_te)
#   pc_transitions   8 runs,  62 CPU min (t_end 100-600)
#   pc_ffff         14 runs, 145 CPU min (t_end 300-400)
#   pc_frfr         13 runs, 148 CPU min (t_end 200-500)
# (cost model of solver 0.6, whose refactorization costs half of solver 0.5's, with solver 0.8's
# predictor order 2: 369 CPU minutes with the order 4 of solver 0.5-0.7, which the model
# charges fewer iterations but which costs light membranes 1.2-2.5x in rejected steps
# (docs/findings/predictor-instability.md, "Evidence"); 395 with solver 0.5's constants; tol 1e-4 by default,
# rescaled on whole real runs measured two at a time, studies/time-stepping/README.md "What sets the iteration count":
# 508 CPU minutes with solver 0.2's model at tol 1e-6, 584 before that; with the
# solver-0.1 cubic_te fit: 403 CPU minutes, and the full run of 2026-12-15 with cubic_te
# measured 325)
# 57 claims, 103 checks (rows of the table). Claims per BC: FFFF 33, FRFR 24; per nu: 0: 33,
# 0.5: 24; per chi: 1: 38, 2: 11, 4: 8; per figure: 2: 9, 3: 3, 4: 2, 5: 2, 6: 2, 7: 2, 8: 2,
# 9: 3, 10: 2, 11: 2, 12: 3, 13: 5, 14: 4, 15: 3, 16: 2, 19 (appendix): 7, 20 (appendix): 4.
#
# Paper checks of "Spanwise variations in membrane flutter dynamics": the statements of the
# captions and text of figs. 2-16 and of the appendix "Stability boundaries" about named
# parameter points, each with the outcome it predicts (solver.study.paper_check; format and
# meaning of each check: docs/user-guide/paper-checks.md, "Writing a claim" and "What each check
# means"). Figure numbers as in the paper's source
# (fig. 19 stability map, fig. 20 log10|z_center| mosaic).
#
#   snakemake --configfile config/paper_check.yaml --cores 2
#   -> results/tables/paper_check.csv (one row per checked expectation), results/figures/pc_*.png
#
# Resolution: the paper's, 20 x 40 panels, dt = 0.05, R3 = 1. t_end is set per point to the
# smallest value the claim needs (the paper runs to t ~ 1000): stability and instability type at
# small amplitude from the symmetric start z = sigma alpha1 with sigma = 1e-5 (the appendix's)
# and the stop rule growth_measured (stop once max|z| grew or decayed 100-fold; t_end is the
# cap); transition times and shapes to just past the time the paper gives; long-time classes
# over the classifier's late window (the last 30 % of the record), to t_end = 300-600 where the
# paper describes the state as reached by a few hundred time units. A long-time claim that the
# paper makes about t ~ 1000 may need a longer run: see each claim's note.
#
# asymmetry_seed is left at 0 (exact symmetry, round-off only) as chosen in studies/fig2-two-attractors/README.md
# (the unseeded fig. 2(a) switch at t = 30.4 lies inside the paper's 29-41); it is written out on
# the points whose claim is a symmetric switch. Both BCs, nu = 0 and 0.5, chi = 1, 2 and 4.

defaults:
  R3: 1.0
  n_chord: 20
  n_span: 40
  dt: 0.05
  output_every: 10

scenes:
  # ---- appendix "Stability boundaries" (figs. 19, 20) and small-amplitude growth ---------------
  pc_stability:
    kind: paper_check
    description: "Stability and instability type at small amplitude (appendix, figs. 19-20), symmetric start, sigma = 1e-5"
    fixed: {ic: symmetric, sigma: 1.0e-5, stop: growth_measured, stop_growth: 100.0, output_every: 2}
    points:
      - bc: FFFF
        chi: 1.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.25}
        t_end: 150.0
        claim:
          id: st-ffff-chi1-nu0-T025
          figure: "20"
          panel: "row T0 = 10^-0.25, R1 = 1"
          quote: "At the largest T0, 10^-0.25 (close to the stability boundary), the membranes become unstable by divergence with flutter."
          note: "near the boundary growth or decay is slow: t_end = 150 gives the classifier's fit > 100 time units"
          expect: {stability: unstable, instability: flutter_divergence}
      - bc: FFFF
        chi: 1.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.3}
        t_end: 100.0
        claim:
          id: st-ffff-chi1-nu0-T03
          figure: "20"
          panel: "row T0 = 10^-0.3, R1 = 1"
          quote: "At the next smaller T0, 10^-0.3, the duration of exponential growth is much shorter and the sign changes are not seen, corresponding to divergence without flutter."
          expect: {stability: unstable, instability: divergence}
      - bc: FFFF
        chi: 1.0
        nu: 0.0
        R1: {log10: -1.5}
        T0: {log10: -0.5}
        t_end: 60.0
        claim:
          id: st-ffff-chi1-nu0-T05
          figure: "20"
          panel: "row T0 = 10^-0.5, R1 = 10^-1.5"
          quote: "At T0 = 10^-0.5, divergence without oscillation is seen and no oscillations are seen at large amplitude."
          expect: {stability: unstable, instability: divergence}
      - bc: FFFF
        chi: 1.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.75}
        t_end: 60.0
        claim:
          id: st-ffff-chi1-nu0-T075
          figure: "20"
          panel: "row T0 = 10^-0.75, R1 = 1"
          quote: "At T0 = 10^-0.75, irregular (nonsinusoidal) oscillations are seen during the exponential growth regime; the type of instability is unclear here."
          note: "read as fig. 19's empty triangles: 'lose stability with oscillations but without a well-defined frequency'"
          expect: {stability: unstable, instability: oscillatory_irregular}
      - bc: FFFF
        chi: 1.0
        nu: 0.0
        R1: 1.0
        T0: 1.0
        t_end: 100.0
        claim:
          id: st-ffff-chi1-nu0-T1-stable
          figure: "19"
          panel: "FFFF, chi = 1, nu = 0, (R1, T0) = (1, 1)"
          quote: "For some (R1, T0) values, as t exceeds 1 the membrane deflection decays exponentially in time and tends to the flat, horizontal state: a stable equilibrium."
          note: "the paper draws the stable region only (fig. 19); it puts T0 = 10^-0.25 'close to the stability boundary', so T0 = 1 (10^0) lies on its stable side"
          expect: {stability: stable}
      - bc: FFFF
        chi: 1.0
        nu: 0.5
        R1: {log10: 0.5}
        T0: {log10: -0.3}
        t_end: 100.0
        claim:
          id: st-ffff-chi1-nu05-T03
          figure: "7"
          panel: "(R1, T0) = (10^0.5, 10^-0.3)"
          quote: "We now have one up-down symmetric oscillation at T0 = 10^-0.3 that eventually becomes spanwise-asymmetric (at R1 = 10^0.5)"
          note: "a large-amplitude motion there means the flat state is unstable"
          expect: {stability: unstable}
      - bc: FRFR
        chi: 1.0
        nu: 0.0
        R1: {log10: -1.0}
        T0: {log10: -0.375}
        t_end: 60.0
        claim:
          id: st-frfr-chi1-nu0-T0375
          figure: "19"
          panel: "FRFR, chi = 1, nu = 0, (R1, T0) = (10^-1, 10^-0.375)"
          quote: "Divergence (without flutter) is the most common instability type, but flutter with divergence is also observed close to the stability boundary for FFFF membranes with aspect ratio one."
          expect: {stability: unstable, instability: divergence}
      - bc: FRFR
        chi: 1.0
        nu: 0.5
        R1: 1.0
        T0: {log10: -0.1}
        t_end: 150.0
        claim:
          - id: st-frfr-chi1-nu05-T01
            figure: "11"
            panel: "T0 = 10^-0.1, R1 = 1"
            quote: "The panel at the upper left with T0 = 10^-0.1 is a steady configuration that occurs at all R1 from 10^-2 to 10^2 at this T0."
            note: "a steady deflected state means the flat state is unstable; t_end = 150: the growth may be slow this close to the boundary"
            expect: {stability: unstable}
          - id: st-frfr-chi1-nu05-T01-type
            figure: "19"
            panel: "FRFR, chi = 1, nu = 0.5, (R1, T0) = (1, 10^-0.1)"
            quote: "Divergence (without flutter) is the most common instability type, but flutter with divergence is also observed close to the stability boundary for FFFF membranes with aspect ratio one."
            expect: {instability: divergence}
      - bc: FFFF
        chi: 2.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.5}
        t_end: 60.0
        claim:
          id: st-ffff-chi2-nu0-T05
          figure: "19"
          panel: "FFFF, chi = 2, nu = 0, (R1, T0) = (1, 10^-0.5)"
          quote: "Divergence (without flutter) is the most common instability type, but flutter with divergence is also observed close to the stability boundary for FFFF membranes with aspect ratio one."
          expect: {stability: unstable, instability: divergence}
      - bc: FRFR
        chi: 2.0
        nu: 0.5
        R1: 1.0
        T0: {log10: -0.375}
        t_end: 60.0
        claim:
          id: st-frfr-chi2-nu05-T0375
          figure: "19"
          panel: "FRFR, chi = 2, nu = 0.5, (R1, T0) = (1, 10^-0.375)"
          quote: "Divergence (without flutter) is the most common instability type, but flutter with divergence is also observed close to the stability boundary for FFFF membranes with aspect ratio one."
          expect: {stability: unstable, instability: divergence}
      - bc: FFFF
        chi: 4.0
        nu: 0.5
        R1: {log10: -0.5}
        T0: {log10: -0.3}
        t_end: 60.0
        claim:
          id: st-ffff-chi4-nu05-T03
          figure: "19"
          panel: "FFFF, chi = 4, nu = 0.5, (R1, T0) = (10^-0.5, 10^-0.3)"
          quote: "Divergence (without flutter) is the most common instability type, but flutter with divergence is also observed close to the stability boundary for FFFF membranes with aspect ratio one."
          expect: {stability: unstable, instability: divergence}
      - bc: FRFR
        chi: 4.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.25}
        t_end: 100.0
        claim:
          id: st-frfr-chi4-nu0-T025
          figure: "19"
          panel: "FRFR, chi = 4, nu = 0, (R1, T0) = (1, 10^-0.25)"
          quote: "Divergence (without flutter) is the most common instability type, but flutter with divergence is also observed close to the stability boundary for FFFF membranes with aspect ratio one."
          expect: {stability: unstable, instability: divergence}

  # ---- section 3: effect of the initial conditions (figs. 2-4) -----------------------------------
  pc_transitions:
    kind: paper_check
    description: "Transitions from the two initial conditions (figs. 2-4): switch times, shapes, states reached"
    points:
      - bc: FFFF
        chi: 1.0
        nu: 0.0
        R1: {log10: -0.5}
        T0: {log10: -0.5}
        ic: skewed
        asymmetry_seed: 0.0
        t_end: 100.0
        claim:
          - id: fig02a-switch
            figure: "2"
            panel: "(a)"
            quote: "Near t = 29, the membrane suddenly shifts to a spanwise-symmetric shape with three extrema along the chordwise direction"
            note: "switch = z_asymm falls below 0.1 (it is 2 for the skewed, antisymmetric start); the snapshots show t = 23 asymmetric, t = 29 symmetric; window [23, 35]"
            expect:
              switch_time: {series: z_asymm, level: 0.1, direction: down, min: 23.0, max: 35.0}
          - id: fig02a-hump
            figure: "2"
            panel: "(a)"
            quote: "by t = 41, the membrane has assumed a single-hump shape that remains spanwise-symmetric at later times"
            note: "checked to t = 100"
            expect:
              symmetry: symmetric
              shape: {is: single_hump, section: span, at: last}
          - id: fig02a-hump-chord
            figure: "2"
            panel: "(a)"
            quote: "By t = 35 the small peak near the leading edge has disappeared and the trough has moved forward, and by t = 41, the membrane has assumed a single-hump shape"
            expect:
              shape: {is: single_hump, section: midspan, at: last}
      - bc: FFFF
        chi: 1.0
        nu: 0.0
        R1: {log10: -0.5}
        T0: {log10: -0.5}
        ic: symmetric
        t_end: 100.0
        claim:
          - id: fig02b-three-extrema
            figure: "2"
            panel: "(b)"
            quote: "the spanwise-symmetric initial condition instead leads directly to the three-extrema shape by t = 5"
            note: "three extrema along the chord (midspan section): 'a small peak and trough near the leading edge and a large peak near the trailing edge'"
            expect:
              shape: {is: three_extrema, section: midspan, at: 5.0}
          - id: fig02b-hump
            figure: "2"
            panel: "(b)"
            quote: "which is followed by a similar sequence of transformations leading to a single hump shape"
            expect:
              symmetry: symmetric
              shape: {is: single_hump, section: span, at: last}
      - bc: FFFF
        chi: 4.0
        nu: 0.5
        R1: {log10: -0.5}
        T0: {log10: -0.3}
        ic: skewed
        asymmetry_seed: 0.0
        t_end: 250.0
        claim:
          - id: fig02c-two-bumps
            figure: "2"
            panel: "(c)"
            quote: "By t = 35, the membrane assumes a smooth and nearly steady shape with one peak and one trough along the span, antisymmetric about the midspan cross-section."
            note: "shape of <z>_c(alpha2) at t = 100, inside the paper's [35, 155)"
            expect:
              shape: {is: two_bumps, section: span, at: 100.0}
          - id: fig02c-switch
            figure: "2"
            panel: "(c)"
            quote: "This shape is maintained until shortly before t = 155, when the trough grows and peak diminishes rapidly, leaving a single-hump shape."
            note: "switch = z_asymm falls below 0.1; the paper's snapshots show t = 115 two bumps, t = 155 single hump; window [115, 160]"
            expect:
              switch_time: {series: z_asymm, level: 0.1, direction: down, min: 115.0, max: 160.0}
          - id: fig02c-steady
            figure: "2"
            panel: "(c)"
            quote: "the membranes eventually reach the same steady state, which in this case is a steady single hump shape"
            note: "late window [175, 250]"
            expect:
              long_time: steady
              symmetry: symmetric
              shape: single_hump
      - bc: FFFF
        chi: 4.0
        nu: 0.5
        R1: {log10: -0.5}
        T0: {log10: -0.3}
        ic: symmetric
        t_end: 150.0
        claim:
          id: fig02d-steady
          figure: "2"
          panel: "(d)"
          quote: "The motion in panel (d) reaches a steady single-hump shape much earlier than in panel (c)"
          note: "'much earlier' than t = 155: late window [105, 150]"
          expect:
            long_time: steady
            symmetry: symmetric
            shape: single_hump
      - bc: FRFR
        chi: 1.0
        nu: 0.0
        R1: {log10: -1.5}
        T0: {log10: -0.25}
        ic: skewed
        asymmetry_seed: 0.0
        t_end: 100.0
        claim:
          - id: fig03a-switch
            figure: "3"
            panel: "(a)"
            quote: "the membrane first exhibits strong spanwise asymmetry, then becomes almost spanwise symmetric by t = 45"
            note: "switch = z_asymm falls below 0.1"
            expect:
              switch_time: {series: z_asymm, level: 0.1, direction: down, max: 45.0}
          - id: fig03a-symmetric
            figure: "3"
            panel: "(a)"
            quote: "and maintains this spanwise symmetry until the end of the simulation at t = 1000"
            note: "checked over the late window of a run to t = 100 only"
            expect: {symmetry: symmetric}
      - bc: FRFR
        chi: 1.0
        nu: 0.0
        R1: {log10: -1.5}
        T0: {log10: -0.25}
        ic: symmetric
        t_end: 100.0
        claim:
          id: fig03b-hump
          figure: "3"
          panel: "(b)"
          quote: "then reaches a single-hump shape like that in panel (a) but somewhat earlier (t = 20). ... it maintains spanwise symmetry until the end of the simulation."
          note: "checked to t = 100"
          expect:
            symmetry: symmetric
            shape: {is: single_hump, section: span, at: last}
      - bc: FRFR
        chi: 1.0
        nu: 0.5
        R1: {log10: -1.5}
        T0: {log10: -0.5}
        ic: skewed
        t_end: 600.0
        claim:
          id: fig04a-final
          figure: "4"
          panel: "(a)"
          quote: "both motions eventually transition to the same spanwise-asymmetric periodic up-and-down oscillation, shown in the green boxes"
          note: "the metastable state lasts ~180 time units in (b); the paper's green boxes lie before t = 850; late window [420, 600]"
          expect:
            long_time: periodic
            symmetry: asymmetric
            sidedness: up_down
      - bc: FRFR
        chi: 1.0
        nu: 0.5
        R1: {log10: -1.5}
        T0: {log10: -0.375}
        ic: skewed
        t_end: 600.0
        claim:
          id: fig04e-final
          figure: "4"
          panel: "(e)"
          quote: "Eventually both membranes reach the same spanwise-asymmetric upward-deflected periodic oscillations."
          note: "up or down is set by the sign round-off gives the symmetric mode (exact symmetry of the skewed start, studies/fig2-two-attractors/README.md): either side accepted; late window [420, 600]"
          expect:
            long_time: periodic
            symmetry: asymmetric
            sidedness: [one_sided_up, one_sided_down]

  # ---- all edges fixed (FFFF): figs. 5-8 (chi = 1), 13-14 (chi = 2, 4) --------------------------
  pc_ffff:
    kind: paper_check
    description: "FFFF: long-time states at chi = 1 (figs. 5-8) and chi = 2, 4 (figs. 13-14), skewed start"
    fixed: {bc: FFFF, ic: skewed}
    points:
      - chi: 1.0
        nu: 0.0
        R1: {log10: -1.0}
        T0: {log10: -0.3}
        t_end: 300.0
        claim:
          id: fig05-updown
          figure: "5"
          panel: "(R1, T0) = (10^-1, 10^-0.3)"
          quote: "at the largest T0, 10^-0.3 ... the membrane performs an up-down oscillation with traveling waves that move upstream"
          expect: {sidedness: up_down}
      - chi: 1.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.3}
        t_end: 300.0
        claim:
          id: fig13a-ar1
          figure: "13"
          panel: "(a), chi = 1"
          quote: "At these parameters, the aspect-ratio-one membrane motion is a spanwise-symmetric up-down oscillation"
          expect: {sidedness: up_down, symmetry: symmetric}
      - chi: 2.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.3}
        t_end: 300.0
        claim:
          id: fig13a-ar2
          figure: "13"
          panel: "(a), chi = 2"
          quote: "whereas the aspect-ratio-two and four membranes have steady, single-hump shapes"
          expect: {long_time: steady, symmetry: symmetric, shape: single_hump}
      - chi: 4.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.3}
        t_end: 300.0
        claim:
          id: fig13a-ar4
          figure: "13"
          panel: "(a), chi = 4"
          quote: "whereas the aspect-ratio-two and four membranes have steady, single-hump shapes"
          expect: {long_time: steady, symmetry: symmetric, shape: single_hump}
      - chi: 1.0
        nu: 0.0
        R1: {log10: -1.5}
        T0: {log10: -0.5}
        t_end: 300.0
        claim:
          id: fig05-T05-symmetric
          figure: "5"
          panel: "(R1, T0) = (10^-1.5, 10^-0.5)"
          quote: "Moving to the row below, T0 = 10^-0.5, the membranes are steady or perform spanwise symmetric oscillations."
          expect: {symmetry: symmetric, long_time: [steady, periodic, nonperiodic]}
      - chi: 1.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.5}
        t_end: 300.0
        claim:
          id: fig13c-ar1
          figure: "13"
          panel: "(c), chi = 1"
          quote: "here the aspect-ratio-two motion is almost a standing wave with three nodes, whereas the aspect-ratio-one membrane is steady"
          expect: {long_time: steady}
      - chi: 2.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.5}
        t_end: 400.0
        claim:
          id: fig13c-ar2
          figure: "13"
          panel: "(c), chi = 2"
          quote: "here the aspect-ratio-two motion is almost a standing wave with three nodes"
          expect:
            waves: standing
            wave_nodes: {value: 3, tol: 0}
      - chi: 1.0
        nu: 0.0
        R1: {log10: 0.5}
        T0: {log10: -0.3}
        t_end: 400.0
        claim:
          - id: fig06a-growth
            figure: "6"
            panel: "(a)"
            quote: "In panels (a)-(b) the z_center(t) plots show that the dynamics reach large amplitude slowly---after 150-200 time units."
            note: "large amplitude = |z_center| first reaches 0.1 (half-chords)"
            expect:
              switch_time: {series: z_center, level: 0.1, direction: up, min: 150.0, max: 200.0}
          - id: fig06a-updown
            figure: "6"
            panel: "(a)"
            quote: "Panels (a) and (b) show examples of up-down oscillations that occur when T0 = 10^-0.3."
            note: "late window [280, 400]"
            expect: {sidedness: up_down}
      - chi: 1.0
        nu: 0.5
        R1: {log10: 0.5}
        T0: {log10: -0.5}
        t_end: 400.0
        claim:
          id: fig08a-updown
          figure: "8"
          panel: "(a)"
          quote: "In the first two panels ((a)-(b)) the membrane pretension is equal to 10^-0.5. For (a) only, the membrane undergoes up-down oscillations."
          expect: {sidedness: up_down}
      - chi: 1.0
        nu: 0.5
        R1: 1.0
        T0: {log10: -0.75}
        t_end: 400.0
        claim:
          id: fig08d-standing
          figure: "8"
          panel: "(d)"
          quote: "The membrane in panel (d) at (R1, T0) = (10^0, 10^-0.75) has multiple peaks along the midchord ... corresponding to standing waves with fixed nodes and antinodes"
          expect: {waves: standing}
      - chi: 1.0
        nu: 0.5
        R1: {log10: -1.5}
        T0: {log10: -0.75}
        t_end: 300.0
        claim:
          id: fig07-T075-symmetric
          figure: "7"
          panel: "(R1, T0) = (10^-1.5, 10^-0.75)"
          quote: "Moving to T0 = 10^-0.75, in contrast to membranes with nu = 0, when R1 <= 10^-1.5, the z_asymm decays for both initial conditions."
          expect: {symmetry: symmetric}
      - chi: 2.0
        nu: 0.5
        R1: 1.0
        T0: {log10: -0.3}
        t_end: 400.0
        claim:
          - id: fig14-one-sided
            figure: "14"
            panel: "(a), chi = 2"
            quote: "Increasing the aspect ratio from one to two causes membranes to become upward- or downward-deflected shapes with small oscillations, rather than up-down oscillations ... The z_center(t) plots show deflections of about 0.5"
            note: "'about 0.5' read as |mean z_center| in [0.4, 0.6]"
            expect:
              sidedness: [one_sided_up, one_sided_down]
              z_center_mean: {min: 0.4, max: 0.6, abs: true}
          - id: fig14a-periodic
            figure: "14"
            panel: "(a), chi = 2"
            quote: "the membrane first becomes approximately steady at large amplitude before switching to periodic spanwise-symmetric oscillations about the single-hump shape"
            expect:
              long_time: periodic
              symmetry: symmetric
              shape: single_hump
      - chi: 2.0
        nu: 0.5
        R1: {log10: -0.5}
        T0: {log10: -0.5}
        t_end: 300.0
        claim:
          id: fig14d-ar2
          figure: "14"
          panel: "(d), chi = 2"
          quote: "The snapshots in panels (d) and (e), with smaller pretension (10^-0.5), show membrane dynamics that are spanwise asymmetric"
          expect: {symmetry: asymmetric}
      - chi: 1.0
        nu: 0.5
        R1: {log10: -0.5}
        T0: {log10: -0.5}
        t_end: 300.0
        claim:
          id: fig14d-ar1
          figure: "14"
          panel: "(d), chi = 1"
          quote: "while the corresponding aspect-ratio-one membranes are steady"
          expect: {long_time: steady}

  # ---- free side edges (FRFR): figs. 9-12 (chi = 1), 15-16 (chi = 2, 4) --------------------------
  pc_frfr:
    kind: paper_check
    description: "FRFR: long-time states at chi = 1 (figs. 9-12) and chi = 2, 4 (figs. 15-16), skewed start"
    fixed: {bc: FRFR, ic: skewed}
    points:
      - chi: 1.0
        nu: 0.0
        R1: {log10: -1.0}
        T0: {log10: -0.5}
        t_end: 400.0
        claim:
          - id: fig09-no-updown
            figure: "9"
            panel: "(R1, T0) = (10^-1, 10^-0.5)"
            quote: "up-down oscillations do not occur with free side-edges within the R1-T0 range shown. Instead, membranes oscillate about an upward- or downward-deflected state."
            expect: {sidedness: [one_sided_up, one_sided_down]}
          - id: fig09-asymmetric
            figure: "9"
            panel: "(R1, T0) = (10^-1, 10^-0.5)"
            quote: "When T0 is decreased to 10^-0.5 and 10^-0.75, spanwise asymmetric motions are typical ..., with the only spanwise symmetric cases occurring with R1 = 10^-0.5."
            expect: {symmetry: asymmetric}
      - chi: 1.0
        nu: 0.0
        R1: {log10: -1.0}
        T0: {log10: -0.25}
        t_end: 200.0
        claim:
          id: fig09-steady-hump
          figure: "9"
          panel: "(R1, T0) = (10^-1, 10^-0.25)"
          quote: "Some steady shapes occur at small R1 (< 10^0) when T0 = 10^-0.25. These single-hump steady motions were also seen in [2022, figure 12]."
          expect: {long_time: steady, symmetry: symmetric, shape: single_hump}
      - chi: 1.0
        nu: 0.0
        R1: {log10: -0.5}
        T0: {log10: -0.5}
        t_end: 500.0
        claim:
          id: fig10g-herringbone
          figure: "10"
          panel: "(g)"
          quote: "a spanwise-symmetric periodic oscillation like those in (c) and (d). The herringbone pattern indicates wave crests and troughs that move inward towards the center of the span"
          note: "the paper's colour plots run to t ~ 1000; late window [350, 500]"
          expect:
            long_time: periodic
            symmetry: symmetric
            waves: travelling
            wave_direction: inward
      - chi: 1.0
        nu: 0.0
        R1: {log10: -1.5}
        T0: {log10: -0.5}
        t_end: 500.0
        claim:
          id: fig10f-one-sided
          figure: "10"
          panel: "(f)"
          quote: "panel (f) shows an oscillation with larger z-amplitude, but still confined to one side (negative z). ... The z_center plot above indicates a nonperiodic motion"
          note: "the side is set by round-off (exact symmetry of the skewed start): either accepted"
          expect:
            sidedness: [one_sided_up, one_sided_down]
            long_time: nonperiodic
      - chi: 1.0
        nu: 0.5
        R1: 1.0
        T0: {log10: -0.1}
        t_end: 300.0
        claim:
          id: fig11-steady-T01
          figure: "11"
          panel: "T0 = 10^-0.1 (upper left), R1 = 1"
          quote: "only one panel is shown at T0 = 10^-0.1 because the same steady single-hump shape was seen across R1 at this T0 ... The steady symmetric single-hump shape instead occurs at T0 = 10^-0.1"
          expect: {long_time: steady, symmetry: symmetric, shape: single_hump}
      - chi: 1.0
        nu: 0.5
        R1: {log10: -1.0}
        T0: {log10: -0.375}
        t_end: 300.0
        claim:
          id: fig12d-periodic-asym
          figure: "12"
          panel: "(d)"
          quote: "the membrane evolves relatively quickly from a symmetric single-hump shape to a periodic asymmetric motion"
          expect: {long_time: periodic, symmetry: asymmetric}
      - chi: 1.0
        nu: 0.5
        R1: {log10: -1.0}
        T0: {log10: -0.5}
        t_end: 400.0
        claim:
          id: fig12g-updown
          figure: "12"
          panel: "(g)"
          quote: "In this region of parameter space the membranes undergo up-down oscillations with a side-to-side asymmetric spanwise oscillation."
          expect: {sidedness: up_down, symmetry: asymmetric}
      - chi: 1.0
        nu: 0.5
        R1: {log10: -1.5}
        T0: {log10: -0.25}
        t_end: 400.0
        claim:
          id: fig12a-periodic
          figure: "12"
          panel: "(a)"
          quote: "Panel (a) with R1 = 10^-1.5 shows a motion that evolves from a steady single-hump shape to a periodic side-to-side motion."
          expect: {long_time: periodic, symmetry: asymmetric}
      - chi: 4.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.25}
        t_end: 300.0
        claim:
          id: fig15a-ar4
          figure: "15"
          panel: "(a), chi = 4"
          quote: "At aspect ratio four, fewer membranes computed successfully. All those that did assumed a steady single-hump shape, symmetric and flatter along the span than at aspect ratios one and two."
          expect: {long_time: steady, symmetry: symmetric, shape: single_hump}
      - chi: 2.0
        nu: 0.0
        R1: 1.0
        T0: {log10: -0.25}
        t_end: 400.0
        claim:
          id: fig15a-ar2
          figure: "15"
          panel: "(a), chi = 2"
          quote: "The vertically-arrayed midchord snapshots and the color plots of <z>_c below show spanwise-symmetric oscillations in panels (b) and (f), and asymmetric oscillations in the other panels."
          expect: {symmetry: asymmetric, long_time: [periodic, nonperiodic]}
      - chi: 2.0
        nu: 0.0
        R1: {log10: -0.5}
        T0: {log10: -0.5}
        t_end: 400.0
        claim:
          id: fig15f-ar2
          figure: "15"
          panel: "(f), chi = 2"
          quote: "The vertically-arrayed midchord snapshots and the color plots of <z>_c below show spanwise-symmetric oscillations in panels (b) and (f)"
          expect: {symmetry: symmetric, long_time: [periodic, nonperiodic]}
      - chi: 2.0
        nu: 0.5
        R1: 1.0
        T0: {log10: -0.375}
        t_end: 400.0
        claim:
          id: fig16b-standing
          figure: "16"
          panel: "(b), chi = 2"
          quote: "Panel (b) is almost a standing wave motion with 3 nodes."
          expect:
            waves: standing
            wave_nodes: {value: 3, tol: 0}
      - chi: 2.0
        nu: 0.5
        R1: {log10: -0.5}
        T0: {log10: -0.5}
        t_end: 300.0
        claim:
          id: fig16e-two-bumps
          figure: "16"
          panel: "(e), chi = 2"
          quote: "the motions in panels (e) and (f) first become a two-bump shape in the large-amplitude regime at t in [10, 550]---with the peak and trough along the span."
          note: "shape of <z>_c(alpha2) at t = 300, inside [10, 550]"
          expect:
            shape: {is: two_bumps, section: span, at: 300.0}
