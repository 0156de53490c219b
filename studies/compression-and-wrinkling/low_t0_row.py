"""The quick look's missing mosaic row, T0 = 10^-0.75 (FFFF, chi = 1, nu = 0, symmetric start,
t = 80, the defaults of config/config.yaml), at the config's 10 x 10 and at the paper's 20 x 40:
does the coarse class hold? One JSON line per run (class columns of solver.study.outcomes,
status, compression bookkeeping).

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/compression-and-wrinkling/low_t0_row.py R1 n_chord n_span \
        [wrinkling [bending]]

(run for R1 = 0.1, 1, 10 and both lattices; lines in studies/compression-and-wrinkling/low_t0_row.jsonl). ``wrinkling``:
the Case field, default "none" (the paper's law); "tension_field" relaxes compression;
``bending``: Case.bending (default 0, the paper's bending-free membrane).
"""

import json
import sys
import time

import solver
from solver import Case, simulate
from solver.study.outcomes import classify

R1, nc, ns = float(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
wrinkling = sys.argv[4] if len(sys.argv) > 4 else "none"
bending = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0
c = Case(
    bc="FFFF",
    ic="symmetric",
    nu=0.0,
    chi=1.0,
    R1=R1,
    T0=10**-0.75,
    n_chord=nc,
    n_span=ns,
    dt=0.05,
    t_end=80.0,
    tol=1e-4,
    output_every=4,
    R3=1.0,
    wrinkling=wrinkling,
    bending=bending,
)
t = time.perf_counter()
ds = simulate(c)
w = time.perf_counter() - t
r = classify(ds)
print(
    json.dumps(
        {
            "R1": R1,
            "n": [nc, ns],
            "wrinkling": wrinkling,
            "bending": bending,
            "scheme": c.panel_scheme,
            "solver": solver.__version__,
            "wall_s": round(w, 1),
            "status": ds.attrs["status"],
            "t_reached": ds.attrs["t_reached"],
            "reason": ds.attrs.get("reason"),
            "iterations_per_step": r.get("iterations_per_step"),
            "compressed_time": ds.attrs.get("compressed_time"),
            "compressed_min_over_T0": ds.attrs.get("compressed_min", float("nan")) / c.tensions[0],
            **{
                k: r.get(k)
                for k in ("stability", "long_time", "symmetry", "sidedness", "amplitude", "z_center_mean")
            },
        },
        default=str,
    ),
    flush=True,
)
