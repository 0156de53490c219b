"""One line of the appendix map (config/paper.yaml fig19) as the scene's line job runs it: the 13
T0 values 10^-1 ... 10^0.5 at one (bc, R1, nu, chi), then the crossings between sign changes
(solver.study.stability_scene.compute_line, xtol 1e-4, max_frequency 4), split_te lattice.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python studies/stability-engine-validation/map_line.py BC LOG10_R1 NU CHI [N]

Prints each point's type and wall time, then one JSON line: wall (s, including the flow
operators' build at the first point), points_s, crossings_s, types, solves and the cover
(complete_below_frequency) per point.
"""

import json
import sys
import time


def main():
    from solver import Case
    from solver.study.stability_scene import compute_line

    bc, lr, nu, chi = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    n = int(sys.argv[5]) if len(sys.argv) > 5 else 20
    pts = []
    for i in range(13):
        t0 = 10 ** (-1 + 0.125 * i)
        c = Case(bc=bc, R1=10**lr, T0=t0, nu=nu, chi=chi, n_chord=n, n_span=2 * n, panel_scheme="split_te")
        pts.append([f"p{i}", {"T0": t0}, c.to_dict()])
    line = {"id": "line", "axis": "T0", "max_frequency": 4.0, "xtol": 1e-4, "points": pts}
    t = time.perf_counter()
    res = compute_line(line, progress=lambda s: print(s, flush=True))
    print(
        json.dumps(
            {
                "bc": bc,
                "log10_R1": lr,
                "nu": nu,
                "chi": chi,
                "n": f"{n} x {2 * n}",
                "wall": round(time.perf_counter() - t, 1),
                "points_s": round(sum(p["wall_s"] for p in res["points"]), 1),
                "crossings_s": round(sum(c["wall_s"] for c in res["crossings"]), 1),
                "crossings": [c.get("critical") for c in res["crossings"]],
                "types": [p.get("type") for p in res["points"]],
                "solves": [p.get("n_solves") for p in res["points"]],
                "complete": [round(p.get("complete_below_frequency", -1), 2) for p in res["points"]],
            }
        )
    )


if __name__ == "__main__":
    main()
