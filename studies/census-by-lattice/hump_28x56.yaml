# Is the steady hump an attractor at 28 x 56 on each scheme, where it is one at 20 x 40?
# (issue 37: the set of attractors across resolution; studies/census-by-lattice/README.md)
#
# At 20 x 40 the hump is a stable steady state of FRFR's two nu = 0, T0 = 10^-0.25 cells and of
# the FFFF chi = 4 cell on both schemes, and of fig. 2's cell on cubic_te only (split_ring's is
# unstable there, and at 28 x 56 too: +0.0029, studies/fig2-two-attractors). swing_28x56.yaml
# found that cubic_te 28 x 56 falls onto its hump at fig. 2's and the FRFR cells. This probe
# starts each remaining (cell, scheme) at 28 x 56 on a hump
# (ic: state, at rest on its steady wake), to t = 150 with `settled` at the census's settle_tol:
# a start that stays and settles has found a stable hump (the settled check's Newton and modes
# say so); one that leaves it has not.
#   - split_ring at the two FRFR cells: started on cubic_te 28 x 56's settled hump
#     (swing_28x56.yaml's runs), since no split_ring run ends on a hump there;
#   - both schemes at the chi = 4 cell: started on split_ring 20 x 40's settled hump (census run
#     a8b261e52bac068c, t = 290; resampled to 28 x 56).
# A probe of one attractor, not a census: no ensemble, so no basin fractions. The source runs are
# swing_28x56.yaml's and census_split_ring.yaml's (and the swing probe's own sources are
# config/attractors.yaml's), so run it with them, naming the probe's outcomes as targets:
#
#   snakemake --configfile config/attractors.yaml studies/census-by-lattice/census_split_ring.yaml \
#       studies/census-by-lattice/swing_28x56.yaml studies/census-by-lattice/hump_28x56.yaml \
#       --cores 2 results/outcomes/32e3eae60058bcc7.json results/outcomes/55067064e470ebfa.json \
#       results/outcomes/991ffe4f14d4ca8c.json results/outcomes/3d3a04fd72cb2cc6.json
#
# Cost model: four runs at 28 x 56 to t = 150, ~17 CPU min each at most; a start that stays on a
# stable hump stops at its first settled check (t ~ 40, ~6 CPU min).
scenes:
  hump_28x56_frfr_r1m15:
    kind: attractors
    description: "FRFR, nu = 0, R1 = 10^-1.5, T0 = 10^-0.25 (fig. 3(a)) at 28 x 56 on split_ring, started on cubic_te 28 x 56's hump"
    fixed: {bc: FRFR, nu: 0.0, chi: 1.0, R1: {log10: -1.5}, T0: {log10: -0.25}, stop: settled, settle_tol: 0.01, t_end: 150.0, n_chord: 28, n_span: 56, panel_scheme: split_ring}
    ensemble: {ics: []}
    variants: [{ic: state, start_run: 67f9869fea20687c}]
    plot: {newton: false}
  hump_28x56_frfr_r1m1:
    kind: attractors
    description: "FRFR, nu = 0, R1 = 10^-1, T0 = 10^-0.25 (fig. 9) at 28 x 56 on split_ring, started on cubic_te 28 x 56's hump"
    fixed: {bc: FRFR, nu: 0.0, chi: 1.0, R1: 0.1, T0: {log10: -0.25}, stop: settled, settle_tol: 0.01, t_end: 150.0, n_chord: 28, n_span: 56, panel_scheme: split_ring}
    ensemble: {ics: []}
    variants: [{ic: state, start_run: e5ac236c71632555}]
    plot: {newton: false}
  hump_28x56_chi4:
    kind: attractors
    description: "FFFF, chi = 4, nu = 0.5, R1 = 10^-0.5, T0 = 10^-0.3 (fig. 2(c)) at 28 x 56, started on split_ring 20 x 40's hump"
    fixed: {bc: FFFF, nu: 0.5, chi: 4.0, R1: {log10: -0.5}, T0: {log10: -0.3}, stop: settled, settle_tol: 0.01, t_end: 150.0, n_chord: 28, n_span: 56}
    axes: {panel_scheme: [split_ring, cubic_te]}
    ensemble: {ics: []}
    variants: [{ic: state, start_run: a8b261e52bac068c}]
    plot: {newton: false}
