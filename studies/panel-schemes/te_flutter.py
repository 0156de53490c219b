"""The heavy-membrane trailing-edge flutter mode by the linear stability engine under chordwise
refinement: FFFF, chi = 1, nu = 0, R1 = 10, T0 = 1 (stable to divergence), n_span fixed, n_chord
8 ... 48. Per lattice: the leading mode's growth rate, angular frequency, spanwise symmetry, and
where its amplitude sits (the chordwise position of max|z| over the span, in alpha1, and the
fraction of sum |z|^2 in the last quarter chord).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/panel-schemes/te_flutter.py [n_chord ...] [--n-span 8]
"""

import argparse
import json

import numpy as np

from solver import Case
from solver.stability import mode_shapes


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n_chord", nargs="*", type=int, default=[8, 16, 24, 32, 48])
    ap.add_argument("--n-span", type=int, default=8)
    ap.add_argument("--R1", type=float, default=10.0)
    ap.add_argument("--T0", type=float, default=1.0)
    ap.add_argument("--max-frequency", type=float, default=12.0)
    a = ap.parse_args()
    for nc in a.n_chord:
        c = Case(bc="FFFF", R1=a.R1, T0=a.T0, n_chord=nc, n_span=a.n_span)
        ds = mode_shapes(c, k=1, max_frequency=a.max_frequency)
        z = np.abs(ds.z_real.values[0] + 1j * ds.z_imag.values[0])
        prof = z.max(axis=1)
        x = ds.alpha1.values
        e = (z**2).sum(axis=1)
        print(
            json.dumps(
                {
                    "n_chord": nc,
                    "n_span": a.n_span,
                    "R1": a.R1,
                    "T0": a.T0,
                    "growth_rate": float(ds.growth_rate.values[0]),
                    "frequency": float(ds.frequency.values[0]),
                    "symmetric": bool(ds.symmetric.values[0]),
                    "x_of_max": float(x[np.argmax(prof)]),
                    "last_quarter_energy": float(e[x >= 0.5].sum() / e.sum()),
                    "complete_below_frequency": ds.attrs["complete_below_frequency"],
                }
            ),
            flush=True,
        )


if __name__ == "__main__":
    main()
