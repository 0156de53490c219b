"""The paper's fig. 2(b) case under the two panel schemes (issue 10): FFFF, chi = 1, nu = 0,
R1 = T0 = 10^-0.5, symmetric start. The paper: a single hump by t = 41 that stays spanwise
symmetric. Writes JSON lines (stdout, --out).

    python studies/fig2-two-attractors/fig2_schemes.py run --scheme cubic_te split_te --n 14x14 20x40 32x32 64x16 [--t-end 50]
    python studies/fig2-two-attractors/fig2_schemes.py wake --n 14x14      # which part of split_te: its load or its wake line
    python studies/fig2-two-attractors/fig2_schemes.py switch --n 14x14    # continue cubic_te's steady hump with each scheme
    python studies/fig2-two-attractors/fig2_schemes.py switch --n 14x14 --from-scheme split_te --switch-at 200 --switch-for 200
        # continue split_te's up-down oscillation with each scheme
    python studies/fig2-two-attractors/fig2_schemes.py steady --n 14x14 20x20 28x28 40x40 56x56
        # the steady lattice load of each scheme on cubic_te's 14 x 14 hump (splined) vs panels

``run``: z_center every 2 time units and the classifier's columns. ``wake``: the two parts of
split_te apart (its load with the classic wake line h/4 behind the trailing edge; cubic_te's load
with the wake line on the trailing edge), t <= 90. ``switch``: cubic_te to t = 120, then its
integrator state (membrane history, wake, last evaluation) continued for 100 time units with
cubic_te and with split_te. ``steady``: the steady flow (dGamma/dt = 0, steady wake) past that
hump, interpolated by a bicubic spline onto n x n node lattices: lift, the generalized force
sum F_z phi (phi = z / max|z| of the hump) and the chordwise moment sum F_z x of each scheme.
"""

import argparse
import pickle
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))  # jsonl.py
from jsonl import emit, open_out  # noqa: E402

BASE = dict(bc="FFFF", R1=10**-0.5, T0=10**-0.5, nu=0.0, chi=1.0, ic="symmetric", output_every=10)


def _n(s):
    a, b = s.split("x")
    return int(a), int(b)


def _zc_series(ds, every=2.0):
    t, zc = ds.t.values, ds.z_center.values
    return [
        (round(float(a), 1), round(float(b), 3))
        for a, b in zip(t, zc)
        if abs(a / every - round(a / every)) < 1e-6
    ]


def run(a, out):
    from solver import Case, simulate
    from solver.study.outcomes import classify

    for n in a.n:
        for scheme in a.scheme:
            nc, ns = _n(n)
            c = Case(**BASE, n_chord=nc, n_span=ns, t_end=a.t_end, panel_scheme=scheme)
            t0 = time.perf_counter()
            ds = simulate(c)
            row = classify(ds)
            emit(
                {
                    "what": "run",
                    "scheme": scheme,
                    "n": n,
                    "status": ds.attrs["status"],
                    "t_reached": ds.attrs["t_reached"],
                    **{
                        k: row[k]
                        for k in ("long_time", "sidedness", "symmetry", "amplitude", "z_center_mean")
                    },
                    "z_center": _zc_series(ds),
                    "wall_s": round(time.perf_counter() - t0, 1),
                },
                out,
            )


def wake(a, out):
    import solver.fluid.geometry as geometry
    from solver import Case, simulate
    from solver.study.outcomes import classify

    nc, ns = _n(a.n[0])
    for scheme, offset in (("split_te", 0.25), ("cubic_te", 0.0), ("split_te", 0.0), ("cubic_te", 0.25)):
        saved = dict(geometry.WAKE_OFFSET)
        geometry.WAKE_OFFSET[scheme] = offset
        try:
            ds = simulate(Case(**BASE, n_chord=nc, n_span=ns, t_end=90.0, panel_scheme=scheme))
        finally:
            geometry.WAKE_OFFSET.clear()
            geometry.WAKE_OFFSET.update(saved)
        row = classify(ds)
        late = ds.z_center.values[ds.t.values > 75]
        emit(
            {
                "what": "wake",
                "load": scheme,
                "wake_line_behind_te": offset,
                "n": a.n[0],
                "status": ds.attrs["status"],
                "long_time": row["long_time"],
                "sidedness": row["sidedness"],
                "z_center_late": [round(float(late.min()), 4), round(float(late.max()), 4)],
            },
            out,
        )


def switch(a, out):
    from solver import Case
    from solver.simulation import _Run

    nc, ns = _n(a.n[0])
    _, Ia = hump(nc, ns, scheme=a.from_scheme, t_end=a.switch_at)
    state = Ia.get_state()

    def zc(I):
        return float(I.r_of(I.u[0]).reshape(I.shape)[nc // 2, ns // 2, 2])

    for scheme in ("cubic_te", "split_te"):
        I = _Run(Case(**BASE, n_chord=nc, n_span=ns, t_end=400.0, panel_scheme=scheme), None).integ
        I.set_state(pickle.loads(pickle.dumps(state)))
        I.force_refactor = True
        series, status = [], "ok"
        try:
            while I.t < Ia.t + a.switch_for - 1e-9:
                I.step()
                if abs(I.t / 2.0 - round(I.t / 2.0)) < 1e-6:
                    series.append((round(I.t, 1), round(zc(I), 4)))
        except Exception as e:  # a failed step ends the record
            status = f"failed: {e}"
        emit(
            {
                "what": "switch",
                "from": a.from_scheme,
                "at": a.switch_at,
                "to": scheme,
                "n": a.n[0],
                "z_center_at_switch": round(zc(Ia), 4),
                "status": status,
                "z_center": series,
            },
            out,
        )


def hump(nc, ns, t_end=120.0, base=BASE, scheme="cubic_te"):
    """The state of a time-domain run of the case ``base`` with ``scheme`` at t_end (node
    positions and the integrator; cubic_te at t = 120: its steady hump)."""
    from solver import Case
    from solver.simulation import _Run

    ca = Case(**base, n_chord=nc, n_span=ns, t_end=t_end, panel_scheme=scheme)
    I = _Run(ca, None).integ
    I.start()
    while I.t < ca.t_end - 1e-9:
        I.step()
    return I.r_of(I.u[0]).reshape(I.shape), I


def steady(a, out):
    import numpy as np
    from scipy.interpolate import RectBivariateSpline

    from solver.fluid.lattice import VortexLattice

    nc0, ns0 = 14, 14
    r, _ = hump(nc0, ns0)
    chi = BASE["chi"]
    spl = [
        RectBivariateSpline(
            np.linspace(-1, 1, nc0 + 1), np.linspace(-chi, chi, ns0 + 1), r[..., k], kx=3, ky=3
        )
        for k in range(3)
    ]
    zmax = float(np.abs(r[..., 2]).max())
    for n in a.n:
        nc, ns = _n(n)
        rn = np.stack([s(np.linspace(-1, 1, nc + 1), np.linspace(-chi, chi, ns + 1)) for s in spl], axis=-1)
        phi = rn[..., 2] / zmax
        res = {
            "what": "steady",
            "hump": f"cubic_te {nc0}x{ns0}, z_center {r[nc0 // 2, ns0 // 2, 2]:.4f}",
            "n": n,
        }
        for scheme in a.scheme:
            F = VortexLattice(nc, ns, chi, 0.05, 20.0, scheme=scheme).solve_steady(rn).force
            res[scheme] = {
                "lift": round(float(F[..., 2].sum()), 6),
                "generalized_force": round(float((F[..., 2] * phi).sum()), 6),
                "moment": round(float((F[..., 2] * rn[..., 0]).sum()), 6),
            }
        emit(res, out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["run", "wake", "switch", "steady"])
    ap.add_argument("--scheme", nargs="*", default=["cubic_te", "split_te"])
    ap.add_argument("--n", nargs="*", default=["14x14"])
    ap.add_argument("--t-end", type=float, default=50.0)
    ap.add_argument("--from-scheme", default="cubic_te", help="switch: whose state to continue")
    ap.add_argument("--switch-at", type=float, default=120.0, help="switch: t of that state")
    ap.add_argument("--switch-for", type=float, default=100.0, help="switch: time units after")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    {"run": run, "wake": wake, "switch": switch, "steady": steady}[a.what](a, open_out(a.out))


if __name__ == "__main__":
    main()
