"""Is the steady hump of a panel scheme a stable state of that scheme's time stepper? (issue 10)

    python studies/fig2-two-attractors/hump_stability.py --scheme cubic_te split_te --n 14x14 20x20 [--t 96] [--out F]
    python studies/fig2-two-attractors/hump_stability.py --scheme split_te --n 14x14 --amp 0.01 0.03 0.1  # the basin
    python studies/fig2-two-attractors/hump_stability.py --scheme split_ring --n 20x20 --bc FRFR --nu 0.5 \
        --R1 -2 -1.5 -1 --parity antisymmetric symmetric --drift-free --t 72 --sample 0.1 \
        --amp 1e-4 --case-kw '{"tol": 1e-8}'                       # issue 10 item 3's cells

The paper's fig. 2 case (FFFF, chi = 1, nu = 0, R1 = T0 = 10^-0.5) by default; --bc, --nu and
--R1 (log10, several) select other cells of T0 = 10^-0.5, e.g. item 3's FRFR nu = 0.5 cells.
--case-kw (JSON) sets other Case fields of the time-domain runs, e.g. '{"tol": 1e-8}' for the
DMD (at the default tol 1e-4 the iteration's noise floor is ~1e-7 in z). The hump is solved by
Newton's method on the steady problem (steady_hump.py); the time stepper is then put on it: the
membrane at rest on the hump at every history level, the lattice's ring strengths at their
steady values, and the wake saturated by committing the steady flow past the fixed hump
(wake_length / dt + 4 commits, so that the wake rows, the lumped far ring and its coarsening
are the time stepper's own). A random perturbation of z (max --amp, default 1e-5) is added,
spanwise symmetric or antisymmetric (--parity), and the run goes on for --t time units. The hump
is symmetric and the stepper keeps parity to round-off, so the two parities are the two
invariant families of the hump's linear modes. Prints the deviation every time unit
(symmetric: max|z - z_hump|; antisymmetric: max|z - z mirrored| / 2, which the hump does not
contribute to) and its growth rate fitted over the second half, and the leading modes by DMD:
a growing deviation means the hump is unstable in that scheme (the drift to the time stepper's own steady state, whose finite wake differs from
the Newton solve's, is a small constant part of the deviation).
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from fig2_schemes import BASE
from steady_hump import solve, start_shape

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

#: time units per window of the deviation's envelope
WINDOW = 12.0
#: time units between the snapshots of the deviation field that dmd() reads
SAMPLE = 0.5


def dmd(snaps, dt, rank=10, rel=1e-8):
    """Leading linear modes of a sequence of deviation fields by exact dynamic mode decomposition
    (Schmid 2010; Tu et al. 2014): snaps (n_times, n_points) at spacing dt. Returns
    [(growth rate, angular frequency, amplitude)] for the DMD eigenvalues mu = exp(lambda dt),
    rank at most ``rank`` (singular values below rel x the largest dropped), sorted by growth
    rate, largest first; amplitude is the mode's share of the first snapshot (max norm)."""
    X, Y = snaps[:-1].T, snaps[1:].T
    U, S, Vh = np.linalg.svd(X, full_matrices=False)
    r = int(min(rank, np.sum(S > rel * S[0])))
    U, S, V = U[:, :r], S[:r], Vh[:r].conj().T
    At = U.T @ Y @ V / S
    mu, W = np.linalg.eig(At)
    Phi = Y @ V / S @ W
    b = np.linalg.lstsq(Phi, snaps[0].astype(complex), rcond=None)[0]
    lam = np.log(mu.astype(complex)) / dt
    amp = np.abs(b) * np.abs(Phi).max(axis=0)
    out = sorted(zip(lam.real, lam.imag, amp), key=lambda m: -m[0])
    return [(float(a), float(w), float(c)) for a, w, c in out if w >= -1e-12]


def _trajectory(base, scheme, nc, ns, u_hump, t_run, dz, sample=SAMPLE, case_kw=None):
    """z of every node each ``sample`` time units, from the hump at rest plus dz (node array of
    z) on its saturated steady wake."""
    from solver import Case
    from solver.steady import integrator_at_rest

    c = Case(
        **{**base, "ic": "symmetric", **(case_kw or {})},
        n_chord=nc,
        n_span=ns,
        panel_scheme=scheme,
        t_end=1e4,
    )
    I, mem = integrator_at_rest(c, u_hump, dz)
    ref = mem.reference()
    t = I.t
    out = []
    while I.t < t + t_run - 1e-9:
        I.step()
        k = (I.t - t) / sample
        if abs(k - round(k)) < 1e-6:
            out.append((round(I.t - t, 2), I.u[0].reshape(ref.shape)[..., 2].copy()))
    return out


def on_hump(
    base,
    scheme,
    nc,
    ns,
    u_hump,
    t_run,
    amp=1e-5,
    seed=0,
    parity="symmetric",
    drift_free=False,
    sample=SAMPLE,
    case_kw=None,
):
    """(growth rate of the deviation's envelope over the second half, [(t, deviation,
    z_center)] each time unit, dmd() of the deviation field over the last two thirds).
    drift_free (symmetric parity): the deviation from an unperturbed run on the same hump instead of from the Newton hump, which removes the slow drift to the stepper's
    own steady state (its finite wake differs from the Newton solve's) at twice the cost."""
    rng = np.random.default_rng(seed)
    dz = rng.standard_normal((nc + 1, ns + 1))
    dz = 0.5 * (dz + (1.0 if parity == "symmetric" else -1.0) * dz[:, ::-1])
    dz *= amp / np.abs(dz).max()
    run = _trajectory(base, scheme, nc, ns, u_hump, t_run, dz, sample, case_kw)
    z_h = u_hump.reshape(nc + 1, ns + 1, 3)[..., 2]
    if parity == "symmetric" and drift_free:
        ref = [z for _, z in _trajectory(base, scheme, nc, ns, u_hump, t_run, 0.0 * dz, sample, case_kw)]
    else:
        ref = [z_h] * len(run)
    series, fields = [], []
    for (tk, z), zr in zip(run, ref):
        d = z - zr if parity == "symmetric" else 0.5 * (z - z[:, ::-1])
        if tk >= t_run / 3.0:
            fields.append(d.reshape(-1))
        if abs(tk - round(tk)) < 1e-9:
            series.append((tk, float(np.abs(d).max()), float(z[nc // 2, ns // 2])))
    modes = dmd(np.array(fields), sample, rank=16)
    tt = np.array([s[0] for s in series])
    dev = np.array([s[1] for s in series])
    # the envelope: the deviation's maximum over windows of WINDOW time units (longer than the
    # periods of the hump's least stable modes, ~10 or less), fitted over the second half
    k = int(round(WINDOW))
    env_t = [tt[i : i + k].mean() for i in range(0, tt.size - k + 1, k)]
    env = [dev[i : i + k].max() for i in range(0, tt.size - k + 1, k)]
    env_t, env = np.array(env_t), np.array(env)
    half = env_t >= 0.5 * t_run
    rate = float(np.polyfit(env_t[half], np.log(env[half]), 1)[0])
    return rate, series, modes


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheme", nargs="*", default=["cubic_te", "split_te"])
    ap.add_argument("--n", nargs="*", default=["14x14", "20x20"])
    ap.add_argument("--t", type=float, default=96.0)
    ap.add_argument(
        "--amp",
        nargs="*",
        type=float,
        default=[1e-5],
        help="max|dz| of the perturbation (several: the basin of the hump)",
    )
    ap.add_argument("--bc", default=BASE["bc"])
    ap.add_argument("--nu", type=float, default=BASE["nu"])
    ap.add_argument("--R1", nargs="*", type=float, default=[-0.5], help="log10 R1 (several)")
    ap.add_argument(
        "--parity",
        nargs="*",
        default=["symmetric"],
        choices=["symmetric", "antisymmetric"],
        help="of the perturbation",
    )
    ap.add_argument(
        "--sample",
        type=float,
        default=SAMPLE,
        help="time between the deviation snapshots of the DMD (a multiple of dt)",
    )
    ap.add_argument("--case-kw", default="{}", help="other Case fields of the time-domain runs, as JSON")
    ap.add_argument(
        "--drift-free",
        action="store_true",
        help="symmetric deviation from an unperturbed run on the hump (2x cost)",
    )
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = open_out(a.out)
    base = {**BASE, "bc": a.bc, "nu": a.nu}
    case_kw = json.loads(a.case_kw)
    spl = start_shape(base)  # R1 does not enter the steady state: BASE's for the start shape
    for n in a.n:
        nc, ns = (int(x) for x in n.split("x"))
        for scheme in a.scheme:
            t0 = time.perf_counter()
            rec, u_hump = solve(base, scheme, nc, ns, spl)
            for lr1, parity, amp in ((r, p, x) for r in a.R1 for p in a.parity for x in a.amp):
                cell = {**base, "R1": 10**lr1}
                rate, series, modes = on_hump(
                    cell,
                    scheme,
                    nc,
                    ns,
                    u_hump,
                    a.t,
                    amp=amp,
                    parity=parity,
                    drift_free=a.drift_free,
                    sample=a.sample,
                    case_kw=case_kw,
                )
                emit(
                    {
                        "what": "hump_stability",
                        "scheme": scheme,
                        "n": n,
                        "amp": amp,
                        **(
                            {}
                            if a.bc == BASE["bc"] and a.nu == BASE["nu"] and lr1 == -0.5
                            else {"bc": a.bc, "nu": a.nu, "log10_R1": lr1, "log10_T0": -0.5}
                        ),
                        "parity": parity,
                        **({"drift_free": True} if a.drift_free else {}),
                        **({"case_kw": case_kw} if case_kw else {}),
                        "sample": a.sample,
                        "z_center": rec["z_center"],
                        "deviation_rate": rate,
                        "dmd_modes": [(round(g, 5), round(w, 4), f"{x:.2e}") for g, w, x in modes],
                        "deviation": [(a_, f"{b:.3e}", round(c_, 4)) for a_, b, c_ in series],
                        "wall_s": round(time.perf_counter() - t0, 1),
                    },
                    out,
                )


if __name__ == "__main__":
    main()
