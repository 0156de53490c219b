"""The two discrete forms of the pressure jump (Case.pressure; issue 10, item 3) side by side.

    python studies/panel-schemes/pressure_forms.py steady          # flat-plate lift slope against n_chord
    python studies/panel-schemes/pressure_forms.py thresholds      # divergence threshold T0*, FFFF / FRFR
    python studies/panel-schemes/pressure_forms.py engine          # leading mode (linear engine) vs n
    python studies/panel-schemes/pressure_forms.py long [--t-end 400] [--cases 0 1 2] [--pressure P]
                                             [--scheme S] [--seed A] [--store DIR] [--out FILE]
        # the FRFR, nu = 0.5, chi = 1, T0 = 10^-0.5 cells at R1 = 10^-2, 10^-1.5, 10^-1, skewed
        # start, 20 x 40, with pressure = te_zero: the long-time class (the paper: up-down);
        # --seed: Case.asymmetry_seed (breaks the start's spanwise symmetries; default 0: exact
        # symmetry, round-off only); --store: keep each trajectory as DIR/<run_id>.zarr

"bernoulli" (default): the unsteady Bernoulli expression per panel from ring-strength differences
(Katz & Plotkin). "te_zero": the paper's form, d[p]/dalpha1 integrated from the trailing edge with
[p](1) = 0, i.e. on the lattice the Bernoulli expression minus its trailing-edge value,
extrapolated from the last two load points. Writes JSON lines (stdout, --out).
"""

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

FORMS = ("bernoulli", "te_zero")
#: the scheme both forms are compared on: "te_zero" needs one that applies the whole pressure at
#: one point (the Case default "split_te" splits it; its tables here were measured on cubic_te)
SCHEME = "cubic_te"
LONG = [10**-2, 10**-1.5, 10**-1]


def steady(a, out):
    from solver.fluid.geometry import flat_nodes
    from solver.fluid.lattice import VortexLattice

    s = math.sin(math.radians(5.0))
    for nc in (4, 8, 16, 32, 64):
        res = {"what": "cl_slope", "chi": 1.0, "n_chord": nc, "n_span": 16}
        for pr in FORMS:
            f = VortexLattice(nc, 16, 1.0, 0.05, 20.0, pressure=pr)
            res[pr] = f.solve_steady(flat_nodes(nc, 16, 1.0), v=[0.0, 0.0, -s]).cl / s
        emit(res, out)


def thresholds(a, out):
    """The static problem (A_s - K_b) z = T0 L z (solver.linear): its largest real eigenvalue
    (the divergence threshold T0*) and its eigenvalue of largest real part (with "te_zero" a
    complex pair: no static divergence on the lattice; its zero eigenvalues are the strip-constant
    pressures that the trailing-edge subtraction removes)."""
    import numpy as np
    import scipy.linalg as sla

    from solver import Case
    from solver.linear import divergence_threshold, laplacian_stiffness, steady_aero_stiffness

    for bc in ("FFFF", "FRFR"):
        for n in (8, 12, 16, 20):
            res = {"what": "T0_star", "bc": bc, "n": f"{n} x {2 * n}"}
            for pr in FORMS:
                c = Case(bc=bc, R1=1.0, T0=0.3, n_chord=n, n_span=2 * n, pressure=pr, panel_scheme=SCHEME)
                res[pr] = divergence_threshold(c)[0]
                A, free = steady_aero_stiffness(c)
                w = sla.eigvals(A, laplacian_stiffness(c, free))
                w = w[np.isfinite(w)]
                lead = w[np.argmax(w.real)]
                res[pr + "_leading"] = [float(lead.real), float(abs(lead.imag))]
            emit(res, out)


def engine(a, out):
    from solver import Case
    from solver.stability import point

    for pr in FORMS:
        for T0 in (1.0, 0.6):
            for n in (8, 12, 16, 20, 28):
                c = Case(bc="FFFF", R1=1.0, T0=T0, n_chord=n, n_span=2 * n, pressure=pr, panel_scheme=SCHEME)
                rec, _ = point(c)
                emit(
                    {
                        "what": "leading_mode",
                        "pressure": pr,
                        "bc": "FFFF",
                        "R1": 1.0,
                        "T0": T0,
                        "n": f"{n} x {2 * n}",
                        "type": rec["type"],
                        "growth_rate": rec["growth_rate"],
                        "frequency": rec["frequency"],
                    },
                    out,
                )


def long(a, out):
    from solver import Case, simulate
    from solver.study.outcomes import classify

    for k in a.cases:
        c = Case(
            bc="FRFR",
            ic="skewed",
            R1=LONG[k],
            T0=10**-0.5,
            nu=0.5,
            chi=1.0,
            t_end=a.t_end,
            output_every=10,
            pressure=a.pressure,
            panel_scheme=a.scheme,
            asymmetry_seed=a.seed,
        )
        t0 = time.perf_counter()
        ds = simulate(c, store=f"{a.store}/{c.run_id}.zarr" if a.store else None)
        row = classify(ds)
        keep = (
            "status",
            "t_reached",
            "stability",
            "long_time",
            "frequency",
            "symmetry",
            "sidedness",
            "z_center_mean",
            "z_center_amp",
            "waves",
            "amplitude",
            "iterations_per_step",
        )
        emit(
            {
                "what": "long",
                "pressure": a.pressure,
                "panel_scheme": c.panel_scheme,
                "asymmetry_seed": c.asymmetry_seed,
                "z_asymm_last": float(ds["z_asymm"][-1]),
                "chord_clustering": c.chord_clustering,
                "bc": "FRFR",
                "nu": 0.5,
                "log10_R1": round(math.log10(LONG[k]), 2),
                "log10_T0": -0.5,
                **{x: row[x] for x in keep},
                "reason": ds.attrs["reason"],
                "n_fd_jacobians": ds.attrs["n_fd_jacobians"],
                "wall_s": round(time.perf_counter() - t0, 1),
            },
            out,
        )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["steady", "thresholds", "engine", "long"])
    ap.add_argument("--t-end", type=float, default=400.0)
    ap.add_argument("--cases", nargs="*", type=int, default=[0, 1, 2])
    ap.add_argument("--pressure", default="te_zero", choices=FORMS)
    ap.add_argument("--scheme", default=SCHEME, help="panel_scheme (split_te only with --pressure bernoulli)")
    ap.add_argument("--seed", type=float, default=0.0, help="Case.asymmetry_seed")
    ap.add_argument("--store", default=None, help="directory for the trajectories")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    {"steady": steady, "thresholds": thresholds, "engine": engine, "long": long}[a.what](a, out)


if __name__ == "__main__":
    main()
