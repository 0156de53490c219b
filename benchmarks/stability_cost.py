"""Cost per stability-map point: the eigen method (solver.stability.modes) against the
time-domain probe (sigma = 1e-5 run with stop = growth_measured, t_end = 60, as the
stability_map scene runs it), same case, same resolution, same dt, one thread.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python benchmarks/stability_cost.py [n_chord n_span]
"""

import sys
import time

from solver import Case, simulate
from solver.stability import modes
from solver.study.outcomes import classify


def main(nc=10, ns=10):
    c = Case(bc="FFFF", R1=0.1, T0=0.08, n_chord=nc, n_span=ns, ic="symmetric", sigma=1e-5,
             stop="growth_measured", t_end=60.0, output_every=4)
    simulate(Case(bc="FFFF", R1=0.1, T0=0.08, n_chord=4, n_span=4, ic="symmetric",
                  t_end=1.0))  # JIT
    t0 = time.perf_counter()
    ds = simulate(c)
    t_td = time.perf_counter() - t0
    row = classify(ds)
    t0 = time.perf_counter()
    df = modes(c, k=4)
    t_eig = time.perf_counter() - t0
    print(f"{nc} x {ns}: time domain {t_td:.1f} s ({ds.attrs['n_steps']} steps, growth rate "
          f"{row['growth_rate']:.6f}); eigen {t_eig:.1f} s ({df.attrs['n_applied']} map "
          f"applications, state {df.attrs['n_state']}, growth rate {df.growth_rate.iloc[0]:.6f}); "
          f"ratio eigen / time domain {t_eig / t_td:.2f}")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
