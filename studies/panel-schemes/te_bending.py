"""What a small bending rigidity does to the trailing-edge-localized mode (issue 10, item 2), by
the linear stability engine: FFFF, chi = 1, nu = 0, R1 = 0.1, T0 = 0.2 (0.38 of the divergence
threshold; the case of studies/panel-schemes/te_mode.py and docs/validation.md), n x n panels, bending
rigidity D (Case.bending) from 0 up. Per (D, n): the leading mode's growth rate and frequency,
where its amplitude sits (alpha1 of max|z| on the midspan line, the share of sum |z|^2 on the last
quarter chord), and the static divergence threshold T0* (solver.linear) of the same lattice.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/panel-schemes/te_bending.py [--n 12 16 24 32] \
        [--D 0 1e-4 1e-3 1e-2] [--n-span NS] [--out FILE]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from solver import Case
from solver.linear import divergence_threshold
from solver.stability import mode_shapes

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", nargs="*", type=int, default=[12, 16, 24, 32])
    ap.add_argument("--D", nargs="*", type=float, default=[0.0, 1e-4, 1e-3, 1e-2])
    ap.add_argument(
        "--n-span", type=int, default=None, help="fixed spanwise panels (then --n refines the chord only)"
    )
    ap.add_argument("--R1", type=float, default=0.1)
    ap.add_argument("--T0", type=float, default=0.2)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    for D in a.D:
        for n in a.n:
            ns = n if a.n_span is None else a.n_span
            c = Case(bc="FFFF", R1=a.R1, T0=a.T0, n_chord=n, n_span=ns, bending=D)
            t0 = time.perf_counter()
            ds = mode_shapes(c, k=1)
            z = np.abs(ds.z_real.values[0] + 1j * ds.z_imag.values[0])
            a1 = ds.alpha1.values
            mid = z[:, z.shape[1] // 2]
            res = {
                "D": D,
                "n": n,
                "n_span": ns,
                "growth_rate": float(ds.growth_rate.values[0]),
                "frequency": float(ds.frequency.values[0]),
                "peak_alpha1": float(a1[np.argmax(mid)]),
                "last_quarter_share": float((z[a1 > 0.5] ** 2).sum() / (z**2).sum()),
                "T0_star": divergence_threshold(c)[0],
                "wall_s": round(time.perf_counter() - t0, 1),
            }
            emit(res, out)


if __name__ == "__main__":
    main()
