"""Biot-Savart kernel throughput (point-segment evaluations per second), single thread.

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/bench_kernel.py

Problem: the wake-velocity evaluation of a 20 x 40 lattice (800 collocation points slightly off
the z = 0 plane) from a flat wake of ``rows`` ring rows x 40 strips (segments = (rows+1)*40 +
rows*41). Compared, on the same points/segments and strengths:
  * ``scalar``: a plain scalar numba loop written here (per point, per segment: both end-point
    vectors, both norms, the Katz-Plotkin formula with the same Rankine core), i.e. what one
    writes first;
  * ``segments_velocity``: solver.fluid.biot_savart's arbitrary-segment kernel (SoA segment layout);
  * ``lattice_velocity``: solver.fluid.biot_savart's ring-lattice kernel (shared nodes: one unit vector
    per node, each shared segment once), the one the solver uses for the wake.
Median of repeats; all variants run side by side in one process.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from solver.fluid import biot_savart as bs  # noqa: E402


@njit(cache=False)
def scalar_velocity(points, a, b, gamma, core, out):
    core2 = core * core
    for p in range(points.shape[0]):
        ux = uy = uz = 0.0
        for s in range(a.shape[0]):
            r1x = points[p, 0] - a[s, 0]
            r1y = points[p, 1] - a[s, 1]
            r1z = points[p, 2] - a[s, 2]
            r2x = points[p, 0] - b[s, 0]
            r2y = points[p, 1] - b[s, 1]
            r2z = points[p, 2] - b[s, 2]
            cx = r1y * r2z - r1z * r2y
            cy = r1z * r2x - r1x * r2z
            cz = r1x * r2y - r1y * r2x
            c2 = cx * cx + cy * cy + cz * cz
            n1 = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
            n2 = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
            r0x, r0y, r0z = r1x - r2x, r1y - r2y, r1z - r2z
            l2 = r0x * r0x + r0y * r0y + r0z * r0z
            den = max(c2, core2 * l2, 1e-300)
            if n1 < 1e-100 or n2 < 1e-100:
                continue
            f = (
                gamma[s]
                * (r0x * (r1x / n1 - r2x / n2) + r0y * (r1y / n1 - r2y / n2) + r0z * (r1z / n1 - r2z / n2))
                / den
            )
            ux += cx * f
            uy += cy * f
            uz += cz * f
        out[p, 0] = ux / (4 * np.pi)
        out[p, 1] = uy / (4 * np.pi)
        out[p, 2] = uz / (4 * np.pi)


def problem(rows, nc=20, ns=40, dt=0.05):
    rng = np.random.default_rng(0)
    x = np.linspace(-1, 1, nc + 1)
    y = np.linspace(-1, 1, ns + 1)
    xc = (x[:-1] + 0.75 * np.diff(x))[:, None] * np.ones(ns)
    yc = (0.5 * (y[:-1] + y[1:]))[None, :] * np.ones((nc, 1))
    pts = np.stack([xc, yc, 0.01 * np.sin(xc)], -1).reshape(-1, 3)
    nodes = np.zeros((rows + 1, ns + 1, 3))
    nodes[..., 0] = 1.0 + 0.025 + dt * np.arange(rows + 1)[:, None]
    nodes[..., 1] = y[None, :]
    g = rng.standard_normal((rows, ns))
    return pts, nodes, g


def median_time(f, repeats):
    f()
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main(rows=400, repeats=7):
    pts, nodes, g = problem(rows)
    a, b = bs.ring_segments(nodes)  # each ring's 4 segments (shared ones twice)
    gspan, gchord = bs.lattice_segment_strengths(g)
    # unique segments with net strengths (what the lattice kernel evaluates)
    sa = np.concatenate([nodes[:, :-1].reshape(-1, 3), nodes[:-1].reshape(-1, 3)])
    sb = np.concatenate([nodes[:, 1:].reshape(-1, 3), nodes[1:].reshape(-1, 3)])
    sg = np.concatenate([gspan.reshape(-1), gchord.reshape(-1)])
    n_unique = sg.size
    P = pts.shape[0]
    out = np.empty((P, 3))
    ref = bs.lattice_velocity(pts, nodes, g)
    scalar_velocity(pts, sa, sb, sg, 1e-3, out)
    err = np.max(np.abs(out - ref)) / np.max(np.abs(ref))
    res = {}
    res["scalar"] = median_time(lambda: scalar_velocity(pts, sa, sb, sg, 1e-3, out), repeats)
    res["segments_velocity"] = median_time(lambda: bs.segments_velocity(pts, sa, sb, sg), repeats)
    res["lattice_velocity"] = median_time(lambda: bs.lattice_velocity(pts, nodes, g), repeats)
    work = P * n_unique
    print(
        f"points {P}, wake rows {rows}, unique segments {n_unique} "
        f"(ring segments incl. shared: {a.shape[0]}); scalar vs lattice max rel diff {err:.1e}"
    )
    for k, t in res.items():
        print(
            f"{k:18s} {1e3 * t:8.2f} ms  {work / t / 1e6:8.1f} M point-seg/s  "
            f"{1e9 * t / work:6.2f} ns/point-seg  x{res['scalar'] / t:5.2f} vs scalar"
        )


if __name__ == "__main__":
    import sys

    main(int(sys.argv[1]) if len(sys.argv) > 1 else 400)
