"""Is the steady hump of a panel scheme a stable state of that scheme's time stepper? (issue 10)

    python benchmarks/hump_stability.py --scheme cubic_te split_te --n 14x14 20x20 [--t 96] [--out F]
    python benchmarks/hump_stability.py --scheme split_te --n 14x14 --amp 0.01 0.03 0.1  # the basin

The paper's fig. 2 case (FFFF, chi = 1, nu = 0, R1 = T0 = 10^-0.5). The hump is solved by
Newton's method on the steady problem (steady_hump.py); the time stepper is then put on it: the
membrane at rest on the hump at every history level, the lattice's ring strengths at their
steady values, and the wake saturated by committing the steady flow past the fixed hump
(wake_length / dt + 4 commits, so that the wake rows, the lumped far ring and its coarsening
are the time stepper's own). A spanwise-symmetric random perturbation of z (max --amp, default 1e-5) is added
and the run goes on for --t time units. Prints the deviation max|z - z_hump| every time unit and
its growth rate fitted over the second half: a growing deviation means the hump is unstable in
that scheme (the drift to the time stepper's own steady state, whose finite wake differs from
the Newton solve's, is a small constant part of the deviation).
"""

import argparse
import time

import numpy as np

from fig2_schemes import BASE
from jsonl import emit, open_out
from steady_hump import solve, start_shape

#: time units per window of the deviation's envelope
WINDOW = 12.0


def on_hump(base, scheme, nc, ns, u_hump, t_run, amp=1e-5, seed=0):
    from solver import Case
    from solver.fluid.lattice import VortexLattice
    from solver.membrane import Membrane
    from solver.stepper import Integrator

    c = Case(**{**base, "ic": "symmetric"}, n_chord=nc, n_span=ns, panel_scheme=scheme,
             t_end=1e4)
    mem = Membrane.from_case(c)
    fl = VortexLattice.from_case(c)
    I = Integrator(c, mem, fl)
    ref = mem.reference()
    r = ref + u_hump.reshape(ref.shape)
    v = np.zeros_like(r)
    t = 0.0
    for _ in range(int(np.ceil(c.wake_length / c.dt)) + 4):
        t += c.dt
        ev = fl.evaluate(r, v, t, 1.0)
        fl.commit(ev, t, 1.0)
    u0 = u_hump.reshape(-1).copy()
    rng = np.random.default_rng(seed)
    dz = rng.standard_normal(I.shape[:2])
    dz = 0.5 * (dz + dz[:, ::-1])
    pert = np.zeros(I.shape)
    pert[..., 2] = amp * dz / np.abs(dz).max()
    pert = pert.reshape(-1) * I.mask  # free DOFs only
    I.at_rest(u0, t)
    I.u[0] = u0 + pert
    z_h = u_hump.reshape(ref.shape)[..., 2]
    series = []
    t_stop = t + t_run
    while I.t < t_stop - 1e-9:
        I.step()
        if abs((I.t - t) - round(I.t - t)) < 1e-6:
            z = I.u[0].reshape(ref.shape)[..., 2]
            series.append((round(I.t - t, 1), float(np.abs(z - z_h).max()),
                           float(z[nc // 2, ns // 2])))
    tt = np.array([s[0] for s in series])
    dev = np.array([s[1] for s in series])
    # the envelope: the deviation's maximum over windows of WINDOW time units (longer than the
    # periods of the hump's least stable modes, ~10 or less), fitted over the second half
    k = int(round(WINDOW))
    env_t = [tt[i:i + k].mean() for i in range(0, tt.size - k + 1, k)]
    env = [dev[i:i + k].max() for i in range(0, tt.size - k + 1, k)]
    env_t, env = np.array(env_t), np.array(env)
    half = env_t >= 0.5 * t_run
    rate = float(np.polyfit(env_t[half], np.log(env[half]), 1)[0])
    return rate, series


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheme", nargs="*", default=["cubic_te", "split_te"])
    ap.add_argument("--n", nargs="*", default=["14x14", "20x20"])
    ap.add_argument("--t", type=float, default=96.0)
    ap.add_argument("--amp", nargs="*", type=float, default=[1e-5],
                    help="max|dz| of the perturbation (several: the basin of the hump)")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    spl = start_shape(BASE)
    for n in a.n:
        nc, ns = (int(x) for x in n.split("x"))
        for scheme in a.scheme:
            t0 = time.perf_counter()
            rec, u_hump = solve(BASE, scheme, nc, ns, spl)
            for amp in a.amp:
                rate, series = on_hump(BASE, scheme, nc, ns, u_hump, a.t, amp=amp)
                emit({"what": "hump_stability", "scheme": scheme, "n": n, "amp": amp,
                      "z_center": rec["z_center"], "deviation_rate": rate,
                      "deviation": [(a_, f"{b:.3e}", round(c_, 4)) for a_, b, c_ in series],
                      "wall_s": round(time.perf_counter() - t0, 1)}, out)


if __name__ == "__main__":
    main()
