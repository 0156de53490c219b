"""Issue 13, item 2, the figure: the symmetric-switch time of fig. 2(a) against Case.asymmetry_seed.

Reads the table of studies/fig2-two-attractors/README.md (written from ``studies/fig2-two-attractors/seed_switch.py``; the numbers live
only there) and draws studies/fig2-two-attractors/seed_switch.png: the switch time against the seed amplitude on a
log axis, the unseeded run (seed 0, symmetry broken by round-off only) as an open marker left of
the axis break, each point coloured by the sign of the final hump (z_center at the end), and the
window in which the paper's fig. 2(a) shows the switch as a shaded band.

    python studies/fig2-two-attractors/seed_switch_figure.py [--table studies/fig2-two-attractors/README.md] [--out studies/fig2-two-attractors/seed_switch.png]
"""

from __future__ import annotations

import argparse
import math
import re
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: the paper's fig. 2(a) (text of section 3): "Near t = 29, the membrane suddenly shifts to a
#: spanwise-symmetric shape ... by t = 41, the membrane has assumed a single-hump shape"
PAPER_WINDOW = (29.0, 41.0)


def _number(cell: str) -> float:
    """The first number of a table cell ('0 (round-off)' -> 0.0, '−0.3215' -> -0.3215)."""
    m = re.search(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", cell.replace("\u2212", "-"))
    if not m:
        raise ValueError(f"no number in table cell {cell!r}")
    return float(m.group(0))


def read_table(path) -> list[dict]:
    """The rows of the first Markdown table of ``path`` whose header has an ``asymmetry_seed`` and a
    ``switch time`` column: ``[{"seed", "switch", "z_center_end", "label"}]``."""
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    for k, line in enumerate(lines):  # noqa: B007 (k: where the table starts, used after the loop)
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.lstrip().startswith("|") and "asymmetry_seed" in cells and "switch time" in cells:
            header = cells
            break
    else:
        raise ValueError(f"{path}: no table with 'asymmetry_seed' and 'switch time' columns")
    i_seed, i_switch = header.index("asymmetry_seed"), header.index("switch time")
    i_zc = next((i for i, h in enumerate(header) if h.startswith("z_center")), None)
    rows = []
    for line in lines[k + 1 :]:
        if not line.lstrip().startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if all(set(c) <= set("-: ") for c in cells):  # the |---| separator
            continue
        rows.append(
            {
                "seed": _number(cells[i_seed]),
                "switch": _number(cells[i_switch]),
                "z_center_end": _number(cells[i_zc]) if i_zc is not None else float("nan"),
                "label": cells[i_seed],
                "z_center_header": header[i_zc] if i_zc is not None else "",
            }
        )
    if not rows:
        raise ValueError(f"{path}: the seed table has no rows")
    return rows


def draw(rows, out, window=PAPER_WINDOW, subtitle=""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    seeded = sorted((r for r in rows if r["seed"] > 0), key=lambda r: r["seed"])
    zero = [r for r in rows if r["seed"] == 0]
    lo = math.floor(math.log10(seeded[0]["seed"])) if seeded else -14
    hi = math.ceil(math.log10(seeded[-1]["seed"])) if seeded else -4
    x_zero = 10.0 ** (lo - 2)  # where the unseeded run is drawn, left of an axis break

    def colour(r):
        zc = r["z_center_end"]
        return "tab:red" if zc > 0 else "tab:blue" if zc < 0 else "0.3"

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=130)
    ax.axhspan(*window, color="tab:green", alpha=0.18, lw=0)
    ax.set_xscale("log")
    if seeded:
        ax.plot([r["seed"] for r in seeded], [r["switch"] for r in seeded], "-", color="0.55", lw=1, zorder=2)
    for r in seeded:
        ax.plot(r["seed"], r["switch"], "o", ms=7, color=colour(r), zorder=3)
    for r in zero:
        ax.plot(x_zero, r["switch"], "o", ms=8, mfc="white", mec=colour(r), mew=1.6, zorder=3)
    for r in rows:
        ax.annotate(
            f"{r['switch']:g}",
            (x_zero if r["seed"] == 0 else r["seed"], r["switch"]),
            xytext=(7, 4),
            textcoords="offset points",
            fontsize=8,
        )
    # the axis break between the unseeded position and the log axis proper
    xb = 10.0 ** (lo - 1)
    for dx in (0.82, 1.0):
        ax.plot(
            [xb * dx, xb * dx * 1.25],
            [0.0, 0.035],
            transform=ax.get_xaxis_transform(),
            color="k",
            lw=1,
            clip_on=False,
        )
    ticks = [10.0**e for e in range(lo, hi + 1, 2 if hi - lo > 6 else 1)]
    ax.set_xticks([x_zero, *ticks])
    ax.set_xticklabels(
        ["0\n(round-off)", *[f"$10^{{{e}}}$" for e in range(lo, hi + 1, 2 if hi - lo > 6 else 1)]]
    )
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.set_xlim(x_zero / 4, 10.0 ** (hi + 0.5))
    ys = [r["switch"] for r in rows] + list(window)
    ax.set_ylim(0.0, max(ys) * 1.15)
    ax.set_xlabel("asymmetry_seed: amplitude of the symmetry-breaking seed ($L$)")
    ax.set_ylabel("symmetric-switch time $t$ ($L/U$)")
    ax.grid(True, axis="y", color="0.9", lw=0.6)
    zc_name = next((r["z_center_header"] for r in rows if r["z_center_header"]), "z_center(end)")
    handles = [
        Line2D([], [], marker="o", ls="none", color="tab:red", ms=7),
        Line2D([], [], marker="o", ls="none", color="tab:blue", ms=7),
        Line2D([], [], marker="o", ls="none", mfc="white", mec="0.3", mew=1.6, ms=8),
        matplotlib.patches.Patch(color="tab:green", alpha=0.18),
    ]
    names = [
        f"final hump up ({zc_name} > 0)",
        f"final hump down ({zc_name} < 0)",
        "unseeded (seed 0: round-off only)",
        f"paper, fig. 2(a): switch at t $\\approx$ {window[0]:g}\u2013{window[1]:g}",
    ]
    ax.legend(handles, names, fontsize=7.5, loc="upper right", framealpha=0.9)
    ax.set_title(
        "Symmetric switch of fig. 2(a) against the seed" + (f"\n{subtitle}" if subtitle else ""), fontsize=9
    )
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    plt.close(fig)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", default=str(HERE / "README.md"), help="Markdown file with the seed table")
    ap.add_argument("--out", default=str(HERE / "seed_switch.png"))
    ap.add_argument(
        "--window",
        type=float,
        nargs=2,
        default=PAPER_WINDOW,
        metavar=("T0", "T1"),
        help="the paper's switch window (default: %(default)s)",
    )
    a = ap.parse_args(argv)
    rows = read_table(a.table)
    text = Path(a.table).read_text(encoding="utf-8")
    m = re.search(r"\(R1, T0\) = \(([^)]*)\)", text)
    n = re.search(r"(\d+\s*[×x]\s*\d+) panels", text)
    scheme = re.search(r"panel scheme `(\w+)`", text)
    subtitle = ", ".join(
        s
        for s in [
            "FFFF, skewed start" if "FFFF" in text else "",
            f"(R1, T0) = ({m.group(1)})" if m else "",
            f"{n.group(1)} panels" if n else "",
            f"panel scheme {scheme.group(1)}" if scheme else "",
        ]
        if s
    )
    out = draw(rows, a.out, tuple(a.window), subtitle)
    for r in rows:
        print(f"seed {r['label']:>14}: switch at t = {r['switch']:g}")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
