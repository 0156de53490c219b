"""Fig. 2's cell as a bifurcation diagram in T0: the steady hump branch by pseudo-arclength
continuation, the flat state's stability by the flat engine, the hump's by the deflected engine.

    python studies/fig2-two-attractors/bifurcation.py branch [--n 20 40]       # ~2 min at 20 x 40
    python studies/fig2-two-attractors/bifurcation.py stability [--n 8 8]      # the hump's modes
    python studies/fig2-two-attractors/bifurcation.py stability --n 20 40 --T0 0.316   # one point
    python studies/fig2-two-attractors/bifurcation.py stability --n 20 40 --T0 0.173 0.211 ...  # some
    python studies/fig2-two-attractors/bifurcation.py figure                   # bifurcation.png

FFFF, R1 = 10^-0.5 (R1 does not enter the steady problem, only the stability), nu = 0, chi = 1,
from T0 = 10^-0.5 up to the flat state (the pitchfork) and down to 10^-0.76. Writes
bifurcation_<nc>x<ns>.csv (branch), stability_<nc>x<ns>.csv (leading mode per branch point and
of the flat state) beside this script.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
import pandas as pd

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
HERE = Path(__file__).resolve().parent
CELL = dict(bc="FFFF", R1=10**-0.5, T0=10**-0.5, nu=0.0, chi=1.0)
UNTIL = (10**-0.76, 10**0.0)


def branch(nc: int, ns: int) -> pd.DataFrame:
    from solver import Case
    from solver.continuation import continue_branch
    from solver.steady import hump_guesses, steady_state

    c = Case(**CELL, n_chord=nc, n_span=ns)
    st = steady_state(c, hump_guesses(c)["hump_up"])
    t0 = time.perf_counter()
    up = continue_branch(c, st, until=UNTIL, direction=+1, ds=0.02, ds_max=0.03)
    down = continue_branch(c, st, until=UNTIL, direction=-1, ds=0.03)
    wall = time.perf_counter() - t0
    df = pd.concat([down.iloc[::-1], up.iloc[1:]], ignore_index=True)
    df["n_chord"], df["n_span"] = nc, ns
    df.attrs["pitchfork"] = up.attrs["pitchfork"]
    out = HERE / f"bifurcation_{nc}x{ns}.csv"
    df.to_csv(out, index=False)
    np.save(
        HERE / f"bifurcation_{nc}x{ns}_states.npy",
        np.array(down.attrs["states"][::-1] + up.attrs["states"][1:]),
    )
    print(f"{out.name}: {len(df)} points, pitchfork T0 = {up.attrs['pitchfork']:.5f}, {wall:.0f} s")
    return df


def stability(nc: int, ns: int, k: int = 2, only=None, flat: bool = True) -> pd.DataFrame:
    """The leading mode of every branch point (``only``: the points nearest these T0 values)
    and, with ``flat``, of the flat state at every branch point's T0 and at 0.98 / 1.02 of its
    divergence threshold; rows merged into stability_<nc>x<ns>.csv as they come (a row of the
    same state and T0 replaced, the others kept)."""
    from solver import Case
    from solver.deflected import deflected_modes
    from solver.linear import divergence_threshold
    from solver.stability import modes

    br = pd.read_csv(HERE / f"bifurcation_{nc}x{ns}.csv")
    states = np.load(HERE / f"bifurcation_{nc}x{ns}_states.npy")
    c = Case(**CELL, n_chord=nc, n_span=ns)
    out = HERE / f"stability_{nc}x{ns}.csv"
    old = pd.read_csv(out) if out.exists() else pd.DataFrame(columns=["state", "T0"])
    rows = []

    def save():
        new = pd.DataFrame(rows)
        key = set(zip(new["state"], np.round(new["T0"], 9)))
        kept = old[[(s_, t) not in key for s_, t in zip(old["state"], np.round(old["T0"].astype(float), 9))]]
        pd.concat([kept, new], ignore_index=True).sort_values(["state", "T0"]).to_csv(out, index=False)

    flat_T0 = np.unique(
        np.round(np.r_[br["T0"].to_numpy(), divergence_threshold(c)[0] * np.array([0.98, 1.02])], 6)
    )
    if only:
        keep = {int(np.argmin(np.abs(br["T0"] - v))) for v in only}
        br, states = br.iloc[sorted(keep)], states[sorted(keep)]
    for T0 in flat_T0 if flat else []:
        m = modes(c.replace(T0=float(T0)), k=k).iloc[0]
        rows.append({"state": "flat", "T0": T0, "z_center": 0.0, "growth_rate": m.growth_rate,
                     "frequency": m.frequency, "symmetric": m.symmetric})  # fmt: skip
    for (_, row), u in zip(br.iterrows(), states):
        if row.max_abs_z < 1e-4:
            continue
        t0 = time.perf_counter()
        df = deflected_modes(c.replace(T0=float(row.T0)), u, k=k, horizon=2.0, tol=1e-4)
        m, at = df.iloc[0], df.attrs
        rec = {"state": "hump", "T0": row.T0, "z_center": row.z_center, "growth_rate": m.growth_rate,
               "frequency": m.frequency, "symmetric": m.symmetric, "wall": time.perf_counter() - t0,
               "n_applied": at["n_applied"], "n_steps": at["n_steps"]}  # fmt: skip
        if len(df) > 1:
            rec.update(second_rate=df.growth_rate.iloc[1], second_frequency=df.frequency.iloc[1],
                       second_symmetric=df.symmetric.iloc[1])  # fmt: skip
        rows.append(rec)
        print(rows[-1], flush=True)
        save()
    if rows:
        save()
    return pd.read_csv(out)


def hopf_points(stab: pd.DataFrame) -> list[dict]:
    """Where the hump's leading growth rate changes sign between two branch points (linear
    interpolation in T0): the bifurcations of the hump branch, with the frequency and parity of
    the mode that crosses."""
    h = stab[stab.state == "hump"].sort_values("T0").reset_index(drop=True)
    out = []
    for a, b in zip(h.index[:-1], h.index[1:]):
        ra, rb = h.growth_rate[a], h.growth_rate[b]
        if ra * rb < 0:
            grow = a if ra > 0 else b
            T0 = h.T0[a] + (h.T0[b] - h.T0[a]) * ra / (ra - rb)
            out.append(
                {"T0": float(T0), "frequency": float(h.frequency[grow]), "symmetric": bool(h.symmetric[grow])}
            )
    return out


def figure(branch_n=(20, 40), stability_n=(8, 8)) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FixedLocator, NullFormatter

    fig, ax = plt.subplots(figsize=(6.6, 4.4), layout="constrained")
    for (nc, ns), colour in ((tuple(stability_n), "C0"), (tuple(branch_n), "C1")):
        p = HERE / f"bifurcation_{nc}x{ns}.csv"
        if not p.exists():
            continue
        br = pd.read_csv(p)
        hump = br[br.max_abs_z >= 1e-4]
        for sign in (1, -1):
            ax.plot(hump.T0, sign * hump.z_center, "-", color=colour, lw=1,
                    label=f"hump branch, {nc} x {ns}" if sign == 1 else None)  # fmt: skip
        st = HERE / f"stability_{nc}x{ns}.csv"
        if not st.exists():
            continue
        stab = pd.read_csv(st)
        h = stab[stab.state == "hump"]
        for stable in (True, False):
            sel = h[(h.growth_rate < 0) == stable]
            if sel.empty:  # no legend entry for a kind of point that the scan did not find
                continue
            for sign in (1, -1):
                ax.plot(sel.T0, sign * sel.z_center, "o", ms=5, mec=colour, mfc=colour if stable else "white",
                        ls="none", label=(f"{nc} x {ns}: " + ("stable" if stable else "unstable")) if sign == 1 else None)  # fmt: skip
        for hp in hopf_points(stab):
            kind = "symmetric" if hp["symmetric"] else "antisymmetric"
            ax.axvline(hp["T0"], color=colour, ls=":", lw=0.8)
            ax.annotate(f"Hopf ({nc} x {ns}): {kind},\n$\\omega$ = {hp['frequency']:.2f}, $T_0$ = {hp['T0']:.3f}",
                        (hp["T0"], -0.05), fontsize=6.5, rotation=90, ha="right", va="top", color=colour)  # fmt: skip
        f = stab[stab.state == "flat"].sort_values("T0")
        unstable = f[f.growth_rate >= 0]
        ax.plot(
            unstable.T0, 0 * unstable.T0, "--", color="k", lw=1, label=f"flat state, unstable ({nc} x {ns})"
        )
    ax.axvline(10**-0.5, color="gray", lw=0.6)
    ax.annotate("fig. 2: $T_0 = 10^{-0.5}$", (10**-0.5, -0.62), fontsize=7, color="gray", ha="left")
    ax.set_xscale("log")
    ticks = [0.2, 0.3, 0.4, 0.5]
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.set_xlabel("pretension $T_0$")
    ax.set_ylabel("$z$ at the centre (steady state)")
    ax.set_title(
        "Fig. 2's cell (FFFF, $\\chi$ = 1, $R_1 = 10^{-0.5}$): steady states and their stability", fontsize=9
    )
    ax.legend(fontsize=6.5, loc="upper right")
    fig.savefig(HERE / "bifurcation.png", dpi=150)
    print("bifurcation.png")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=["branch", "stability", "figure"])
    ap.add_argument("--n", type=int, nargs=2, default=None, help="panels (chordwise, spanwise)")
    ap.add_argument("--T0", type=float, nargs="*", help="stability: only the branch points nearest these T0")
    ap.add_argument("--no-flat", action="store_true", help="stability: not the flat state's rows")
    a = ap.parse_args()
    if a.what == "branch":
        branch(*(a.n or (20, 40)))
    elif a.what == "stability":
        stability(*(a.n or (8, 8)), only=a.T0, flat=not a.no_flat)
    else:
        figure()


if __name__ == "__main__":
    main()
