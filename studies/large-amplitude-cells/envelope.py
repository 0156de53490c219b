"""Is a run's late "steady" hump a decaying oscillation or a sustained one? The envelope of z_center.

The classifier calls a late window steady when its rms fluctuation is below steady_tol (1 %) of
its rms level, so a slowly decaying or a small sustained oscillation about a hump can both read
`steady`. This prints, for each run store, the peak-to-peak of z_center over consecutive windows
of ``--window`` time units, the decay rate fitted to those peak-to-peaks (1/time; < 0 decays),
and the dominant frequency of the last window (cycles per time unit).

    python studies/large-amplitude-cells/envelope.py results/runs/<run_id>.zarr ... [--window 50] [--from 100]
"""

from __future__ import annotations

import argparse
import json

import numpy as np


def envelope(path, window: float = 50.0, t_from: float = 100.0) -> dict:
    from solver.study.outcomes import dominant_frequency, open_run

    ds = open_run(path)
    t, zc = ds["t"].values.astype(float), ds["z_center"].values.astype(float)
    starts = np.arange(t_from, t[-1] - window + 1e-9, window)
    ptp = [float(np.ptp(zc[(t >= a) & (t < a + window)])) for a in starts]
    mid = starts + 0.5 * window
    ok = np.array(ptp) > 0
    rate = float(np.polyfit(mid[ok], np.log(np.array(ptp)[ok]), 1)[0]) if ok.sum() >= 2 else float("nan")
    last = t >= t[-1] - window
    case = json.loads(ds.attrs["case"])
    return {
        "run_id": ds.attrs.get("run_id"),
        "cell": {k: case[k] for k in ("bc", "R1", "T0", "nu", "chi", "ic")},
        "windows": [[float(a), p] for a, p in zip(starts, ptp)],
        "rate": rate,
        "frequency": dominant_frequency(t[last], zc[last]),
        "z_center_end": float(zc[-1]),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("stores", nargs="+")
    ap.add_argument("--window", type=float, default=50.0)
    ap.add_argument("--from", dest="t_from", type=float, default=100.0)
    a = ap.parse_args(argv)
    for s in a.stores:
        e = envelope(s, a.window, a.t_from)
        c = e["cell"]
        ptp = ", ".join(f"{p:.4f}" for _, p in e["windows"])
        print(
            f"{e['run_id']} {c['bc']} R1 = 10^{np.log10(c['R1']):.3g} T0 = 10^{np.log10(c['T0']):.3g} nu = {c['nu']} "
            f"({c['ic']}): z_center peak-to-peak by {a.window:g} from t = {a.t_from:g}: {ptp}; "
            f"rate {e['rate']:+.4f}, {e['frequency']:.3f} cycles, z_center {e['z_center_end']:+.4f} at the end"
        )


if __name__ == "__main__":
    main()
