"""The steady deflected state (the 'hump') of a case solved directly, by Newton's method on
f_elastic(r) + f_fluid_steady(r) = 0 (issue 10: which hump does each panel scheme have?).

    python studies/fig2-two-attractors/steady_hump.py --scheme cubic_te split_te --n 14x14 20x20 28x28 [--out FILE]
    python studies/fig2-two-attractors/steady_hump.py --bc FRFR --nu 0.5 --n 14x14 20x20   # issue 10 item 3's cells

Case: the paper's fig. 2 (FFFF, chi = 1, nu = 0, R1 = T0 = 10^-0.5; R1 does not enter a steady
state). The fluid load is the lattice's steady solution (dGamma/dt = 0, every wake strip one ring
of the trailing-edge strength: the flat wake of a steady state), with the scheme's load transfer;
the membrane force and stiffness are the solver's own (solver.membrane). Newton: exact membrane
stiffness plus the fluid part by forward differences (one steady solve per free DOF), started
from the hump of a cubic_te time-domain run at 14 x 14 (t = 120) splined onto the lattice, until
the update is below 1e-10. Prints z_center and max|z| of the solution and the residual history.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from fig2_schemes import BASE, hump

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402


def start_shape(base, n0=14, t_end=120.0):
    """Bicubic splines (x, y, z) of the displacement of cubic_te's n0 x n0 time-domain hump."""
    from scipy.interpolate import RectBivariateSpline

    _, I = hump(n0, n0, t_end, base)
    u = I.u[0].reshape(I.shape)  # displacement from the flat pre-strained state
    a1 = np.linspace(-1, 1, n0 + 1)
    a2 = np.linspace(-base["chi"], base["chi"], n0 + 1)
    return [RectBivariateSpline(a1, a2, u[..., k], kx=3, ky=3) for k in range(3)]


def solve(base, scheme, nc, ns, spl, max_iter=12, tol=1e-10):
    """(record, u): Newton's steady hump of the scheme on an nc x ns lattice from the splined
    start (solver.steady), u its displacements from the flat state; LOAD_COMPONENTS (e.g. "2": z only) keeps only those components of the
    lattice load (a diagnostic, not the model)."""
    import os

    from solver import Case
    from solver.fluid.lattice import VortexLattice
    from solver.membrane import Membrane
    from solver.steady import steady_state

    c = Case(**base, n_chord=nc, n_span=ns, panel_scheme=scheme)
    mem = Membrane.from_case(c)
    u0 = np.stack([s(mem.alpha1, mem.alpha2) for s in spl], axis=-1)
    keep = [int(k) for k in os.environ.get("LOAD_COMPONENTS", "012")]
    force = None
    if keep != [0, 1, 2]:
        fl = VortexLattice.from_case(c)

        def force(r):
            f = fl.solve_steady(r).force
            f[..., [k for k in range(3) if k not in keep]] = 0.0
            return f

    st = steady_state(c, u0, tol=tol, max_iter=max_iter, fluid_force=force)
    return {
        "scheme": scheme,
        "n": f"{nc}x{ns}",
        "z_center": st.z_center,
        "zmax": float(np.abs(st.u[..., 2]).max()),
        "iterations": st.iterations,
        "residual_history": [f"{a:.2e}/{b:.2e}" for a, b in st.history],
    }, st.u.reshape(-1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheme", nargs="*", default=["cubic_te", "split_te"])
    ap.add_argument("--n", nargs="*", default=["14x14", "20x20", "28x28"])
    ap.add_argument("--bc", default=BASE["bc"])
    ap.add_argument("--nu", type=float, default=BASE["nu"])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    base = {**BASE, "bc": a.bc, "nu": a.nu}
    spl = start_shape(base)
    for n in a.n:
        nc, ns = (int(x) for x in n.split("x"))
        for scheme in a.scheme:
            t0 = time.perf_counter()
            emit(
                {
                    "what": "steady_hump",
                    "bc": a.bc,
                    "nu": a.nu,
                    **solve(base, scheme, nc, ns, spl)[0],
                    "wall_s": round(time.perf_counter() - t0, 1),
                },
                out,
            )


if __name__ == "__main__":
    main()
