"""What a heavy membrane's map point costs the stability engine, disk by disk (issue 12).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/disk_density.py [--out FILE]

The engine (solver.stability) covers the strip 0 <= Re s <= shift, 0 <= Im s <= 4 with
shift-invert disks centred at Re s = shift. At heavy membranes (R1 >= 10) the lightly damped
membrane modes crowd next to the neutral line Re s = 0, so a disk of k eigenvalues reaches the
line only for large k (the search doubles k up to 64) and each disk covers little frequency.
This script asks whether disks centred nearer the line (a second "row" at a smaller shift,
where a disk of fewer eigenvalues reaches it) would cover the line more cheaply: for one
heavy point (FFFF, chi = 1, R1 = 10, T0 = 10^-0.625, 20 x 40, the symmetric parity) it computes
single disks at several (shift, k, centre frequency) and reports the radius, whether it reaches
Re s = 0 (radius >= 1.25 shift, the engine's rule), the half-width of frequency it covers on
the neutral line, the solves and the wall time. One JSON line per disk.
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

DISKS = [
    (0.5, 64, 2.316),
    (0.5, 32, 2.316),
    (0.25, 32, 2.316),
    (0.25, 16, 2.316),
    (0.125, 16, 2.316),
    (0.5, 32, 1.2),
    (0.25, 32, 1.2),
]


def main():
    from solver import Case
    from solver import stability as st

    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    case = Case(bc="FFFF", R1=10.0, T0=10**-0.625, n_chord=20, n_span=40)
    m = st.LinearStep(case).fold(+1)
    for shift, k, freq in DISKS:
        n0, t0 = m.n_solves, time.perf_counter()
        mu, _, rho = m.eigs(k, shift, freq)
        wall = time.perf_counter() - t0
        r = rho / (abs(np.exp(complex(shift, freq) * m.dt)) * m.dt)
        half = math.sqrt(max(r * r - shift * shift, 0.0)) if r >= st.R_MIN * shift else 0.0
        s = np.log(mu.astype(complex)) / m.dt
        emit(
            {
                "what": "disk",
                "case": "FFFF chi=1 R1=10 T0=10^-0.625 20x40 symmetric parity",
                "n_state": m.n,
                "shift": shift,
                "k": k,
                "centre_frequency": freq,
                "radius": round(r, 4),
                "reaches_neutral_line": bool(r >= st.R_MIN * shift),
                "half_width_on_line": round(half, 4),
                "decaying_in_disk": int((s.real < 0).sum()),
                "solves": m.n_solves - n0,
                "wall_s": round(wall, 2),
                "half_width_per_s": round(half / wall, 4),
            },
            out,
        )


if __name__ == "__main__":
    main()
