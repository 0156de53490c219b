"""Bit-for-bit comparison of run stores before and after a change that must not change numbers
(issue 14's layout move used it).

    python studies/time-stepping/bit_for_bit.py run DIR        # five reference runs into DIR (~30 s)
    python studies/time-stepping/bit_for_bit.py compare A B    # every variable and attribute, wall times excepted

The five cases: 20 x 40 FFFF skewed (t = 1.5), FRFR nu = 0.5 chi = 2 at 8 x 16, the exact implicit
scheme with the full wake at 6 x 6, a prescribed flat plate, and an in-vacuo FRFR run. A change of
Case defaults changes the runs themselves: compare within one set of defaults only.
"""

import glob
import os
import sys

import numpy as np

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

CASES = {
    "ffff_skewed_20x40": dict(bc="FFFF", ic="skewed", R1=10**-0.5, T0=10**-0.5, t_end=1.5),
    "frfr_sym_8x16": dict(
        bc="FRFR", ic="symmetric", R1=0.1, T0=0.3, nu=0.5, chi=2.0, n_chord=8, n_span=16, t_end=6.0
    ),
    "ffff_iterate_6x6": dict(
        bc="FFFF",
        ic="skewed",
        R1=1.0,
        T0=0.2,
        n_chord=6,
        n_span=6,
        t_end=4.0,
        fluid_update="iterate",
        wake_coarsening=0.0,
    ),
    "prescribed": dict(
        R1=1.0,
        T0=1.0,
        membrane="prescribed",
        kinematics="flat_plate",
        alpha_deg=5.0,
        chi=1.0,
        n_chord=6,
        n_span=8,
        t_end=3.0,
    ),
    "vacuo": dict(R1=1.0, T0=1.0, fluid="none", bc="FRFR", ic="symmetric", n_chord=8, n_span=8, t_end=3.0),
}


def run(out):
    from solver import Case, simulate

    os.makedirs(out, exist_ok=True)
    for name, kw in CASES.items():
        simulate(Case(**kw), store=f"{out}/{name}.zarr")
        print(name, "done", flush=True)


def compare(a, b) -> int:
    import xarray as xr

    bad = 0
    for pa in sorted(glob.glob(a + "/*.zarr")):
        pb = os.path.join(b, os.path.basename(pa))
        A, B = xr.open_zarr(pa), xr.open_zarr(pb)
        for v in A.variables:
            if "wall" in v:
                continue
            if not np.array_equal(A[v].values, B[v].values, equal_nan=A[v].dtype.kind in "fc"):
                bad += 1
                print("DIFF", os.path.basename(pa), v)
        keys = {k for k in set(A.attrs) | set(B.attrs) if "wall" not in k and "timings" not in k}
        for k in sorted(keys):
            va, vb = A.attrs.get(k), B.attrs.get(k)
            if va != vb and not (
                isinstance(va, float) and isinstance(vb, float) and np.isnan(va) and np.isnan(vb)
            ):
                bad += 1
                print("ATTR DIFF", os.path.basename(pa), k)
    print("differences:", bad)
    return bad


if __name__ == "__main__":
    if sys.argv[1] == "run":
        run(sys.argv[2])
    else:
        sys.exit(1 if compare(sys.argv[2], sys.argv[3]) else 0)
