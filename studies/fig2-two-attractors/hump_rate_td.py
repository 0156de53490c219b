"""Does the hump's leading mode grow in the time domain at the deflected engine's rate? (issue 37)

    python studies/fig2-two-attractors/hump_rate_td.py --n 20 40 [--t 150] [--amp 1e-6] [--out F]
    python studies/fig2-two-attractors/hump_rate_td.py --n 28 56 --t 0         # the engine only
    python studies/fig2-two-attractors/hump_rate_td.py --scheme cubic_te --t 0  # another lattice

Fig. 2's cell (FFFF, chi = 1, nu = 0, R1 = T0 = 10^-0.5), at the default panel scheme or
``--scheme``. Newton's up
hump (solver.steady), the engine's leading mode about it (solver.deflected.deflected_modes,
k = 4, horizon 2), then the same stepper (the engine's DeflectedMap: the hump at rest on its
saturated steady wake) started twice: on the hump plus ``amp`` of the mode's real part
(normalised to max 1), and on the hump alone. The norm of the gap between the two states, every
step, grows at the mode's rate; fitted over t >= t/5 (after the other components have decayed)
by a line through log(gap), and through the log of the gap's maxima over windows of one
period of the mode. The issue's target: within 2 % of the engine's rate at the same lattice.
tests/test_stability.py's slow test is the same check at 6 x 6 with cubic_te (a decaying mode).
With ``--t 0`` only Newton and the engine (the hump's stability on another lattice).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import commit, emit, open_out  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", nargs=2, type=int, default=[20, 40], metavar=("N_CHORD", "N_SPAN"))
    ap.add_argument("--t", type=float, default=150.0, help="time units of the two runs")
    ap.add_argument("--amp", type=float, default=1e-6, help="max |perturbation| of the state vector")
    ap.add_argument("--scheme", default=None, help="panel_scheme (default: Case's)")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()

    from solver import Case
    from solver.deflected import DeflectedMap, deflected_modes
    from solver.steady import steady_states

    nc, ns = a.n
    kw = {} if a.scheme is None else {"panel_scheme": a.scheme}
    c = Case(bc="FFFF", R1=10**-0.5, T0=10**-0.5, n_chord=nc, n_span=ns, **kw)
    t0 = time.perf_counter()
    up = steady_states(c)[0]  # sorted by z_center: the up hump first
    t_newton = time.perf_counter() - t0
    df = deflected_modes(c, up, k=4, horizon=2.0)
    t_engine = time.perf_counter() - t0 - t_newton
    lead = df.iloc[0]
    rate, omega = float(lead.growth_rate), float(lead.frequency)
    print(f"hump z_center {up.z_center:.6f}; engine {rate:+.7f}, omega {omega:.5f}", flush=True)
    res = {
        "what": "hump_rate_td",
        "commit": commit(),
        "n": f"{nc}x{ns}",
        "panel_scheme": c.panel_scheme,
        "t": a.t,
        "z_center": float(up.z_center),
        "newton_residual": float(up.residual),
        "engine_rate": rate,
        "engine_omega": omega,
        "engine_symmetric": bool(lead.symmetric),
        "modes": [[float(r.growth_rate), float(r.frequency), bool(r.symmetric)] for r in df.itertuples()],
        "newton_s": round(t_newton, 1),
        "engine_s": round(t_engine, 1),
    }
    if a.t <= 0:
        emit(res, open_out(a.out))
        return
    v = df.attrs["_vectors"][0]
    v = v.real if np.linalg.norm(v.real) >= np.linalg.norm(v.imag) else v.imag
    pert, base = DeflectedMap(c, up), DeflectedMap(c, up)
    pert._write(pert.x0 + a.amp * v / np.abs(v).max())
    base._write(base.x0)
    n_steps = int(round(a.t / c.dt))
    t, gap = np.empty(n_steps), np.empty(n_steps)
    for k in range(n_steps):
        pert.integ.step()
        base.integ.step()
        t[k] = (k + 1) * c.dt
        gap[k] = np.linalg.norm(pert._read() - base._read())
        if (k + 1) % int(round(10 / c.dt)) == 0:
            print(f"t = {t[k]:.0f}: gap {gap[k]:.4e}", flush=True)
    t_runs = time.perf_counter() - t0 - t_newton - t_engine
    late = t >= a.t / 5
    fit = float(np.polyfit(t[late], np.log(gap[late]), 1)[0])
    period = 2 * np.pi / omega if omega > 0 else 10.0
    w = max(1, int(round(period / c.dt)))
    idx = np.flatnonzero(late)
    win = [idx[i : i + w] for i in range(0, idx.size - w + 1, w)]
    peaks_t = np.array([t[j[np.argmax(gap[j])]] for j in win])
    peaks = np.array([gap[j].max() for j in win])
    fit_peaks = float(np.polyfit(peaks_t, np.log(peaks), 1)[0])
    res.update(
        {
            "amp": a.amp,
            "td_rate": fit,
            "td_rate_peaks": fit_peaks,
            "rel_diff": (fit - rate) / abs(rate),
            "rel_diff_peaks": (fit_peaks - rate) / abs(rate),
            "fit_from": a.t / 5,
            "gap_first_last": [float(gap[0]), float(gap[-1])],
            "runs_s": round(t_runs, 1),
        }
    )
    emit(res, open_out(a.out))


if __name__ == "__main__":
    main()
