"""One cell's set of attractors across lattices: is it the same on another panel scheme or
resolution?

The census of a cell (:mod:`solver.study.attractors`) gives its attractors on one lattice. The
question of issue 37 is whether the *set* is a property of the model or of the lattice: the same
cell's census repeated with another ``panel_scheme`` or panel count (``python -m solver census
... --panel-scheme cubic_te`` or ``--n 28 56``) lands in the same results/tables/attractors.csv
with the same ``lattice_key`` (:func:`solver.study.attractors.lattice_key`: the cell without
its lattice) and another ``cell_key``. :func:`attractor_sets` reads that table and writes one row
per cell and lattice (rule ``attractor_sets``: ``results/tables/attractor_sets.csv``).

The rule. A cell's attractors on one lattice are its rows ``A1``, ``A2``, ...: what the starts
reached, and the stable Newton states that none reached (basin fraction 0). Unstable steady
states (``U`` rows) are not attractors; starts that reached none (``unresolved``) leave the set
incomplete, which column ``complete`` says. Each attractor counts by its *kind*: its late class,
its spanwise symmetry and its sidedness with up and down folded together (``one_sided``, since
the model is symmetric under z -> -z, so a hump up and a hump down are one kind, and the paper
often leaves the sign open). Two lattices give the *same set* when their kinds are the same
sets; the basin fractions (summed over each kind) and the features are reported beside it, not
compared: a basin fraction from six starts is a sample, and the features converge with the
lattice. A cell censused on one lattice only has ``same_set`` empty.

Columns (:data:`SET_COLUMNS`): ``lattice_key``, the cell's physics (bc, R1, T0, T0c, T0s, nu,
chi), the lattice (``panel_scheme``, ``n_chord``, ``n_span``, ``lattice``: its label, e.g.
``split_ring 20 x 40``), ``scene``, ``cell_key``, ``n_starts``, ``kinds`` (the set, ``; ``-
separated and sorted: e.g. ``periodic up_down symmetric; steady one_sided symmetric``),
``n_kinds``, ``attractors`` (each kind with its basin fraction, the stability of a steady one and
its mean z_center, in order of basin fraction), ``unresolved`` (the fraction of starts that
reached none), ``complete`` (no unresolved start and every start's run present),
``n_lattices`` (of this cell in the table), ``same_set`` (true / false; empty with one lattice),
``differs_from`` (the lattices whose set differs from this one's).
"""

from __future__ import annotations

import math

import pandas as pd

__all__ = ["SET_COLUMNS", "attractor_kind", "attractor_sets"]

#: the physics columns of a cell copied from results/tables/attractors.csv
_PHYSICS = ["bc", "R1", "T0", "T0c", "T0s", "nu", "chi"]
#: the columns of results/tables/attractor_sets.csv (module doc)
SET_COLUMNS = (
    ["lattice_key"]
    + _PHYSICS
    + ["panel_scheme", "n_chord", "n_span", "lattice", "scene", "cell_key", "n_starts", "kinds", "n_kinds"]
    + ["attractors", "unresolved", "complete", "n_lattices", "same_set", "differs_from"]
)
_FOLD = {"one_sided_up": "one_sided", "one_sided_down": "one_sided"}


def _text(v) -> str:
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v)


def attractor_kind(row: dict) -> str:
    """The kind of an attractor row: 'long_time sidedness symmetry' with the sidedness's up and
    down folded into one_sided (an empty sidedness, a centred steady state, is left out)."""
    side = _FOLD.get(_text(row.get("sidedness")), _text(row.get("sidedness")))
    return " ".join(p for p in (_text(row.get("long_time")), side, _text(row.get("symmetry"))) if p)


def _lattice(row: dict) -> str:
    return f"{row['panel_scheme']} {int(row['n_chord'])} x {int(row['n_span'])}"


def _cell_set(rows: list[dict]) -> dict:
    """One cell's set (its rows of the attractors table, one scene)."""
    attractors = [r for r in rows if str(r["attractor"]).startswith("A")]
    unresolved = sum(float(r["basin_fraction"] or 0.0) for r in rows if r["attractor"] == "unresolved")
    by_kind: dict[str, dict] = {}
    for r in attractors:
        k = by_kind.setdefault(attractor_kind(r), {"fraction": 0.0, "stability": set(), "z": []})
        k["fraction"] += float(r["basin_fraction"] or 0.0)
        if _text(r.get("stability")):
            k["stability"].add(str(r["stability"]))
        if _text(r.get("z_center_mean")):
            k["z"].append(float(r["z_center_mean"]))
    parts = []
    for kind, k in sorted(by_kind.items(), key=lambda kv: (-kv[1]["fraction"], kv[0])):
        extra = [f"{k['fraction']:.2f}"]
        if k["stability"]:
            extra.append("/".join(sorted(k["stability"])))
        if k["z"]:
            extra.append("z_center " + ", ".join(f"{z:+.3f}" for z in k["z"]))
        parts.append(f"{kind} ({'; '.join(extra)})")
    first = rows[0]
    n_starts = int(first["n_starts"]) if _text(first.get("n_starts")) else 0
    reached = sum(int(r["n_runs"] or 0) for r in rows if str(r["attractor"]).startswith("A"))
    return {
        **{c: first.get(c) for c in _PHYSICS},
        "lattice_key": first["lattice_key"],
        "panel_scheme": first["panel_scheme"],
        "n_chord": int(first["n_chord"]),
        "n_span": int(first["n_span"]),
        "lattice": _lattice(first),
        "scene": first["scene"],
        "cell_key": first["cell_key"],
        "n_starts": n_starts,
        "kinds": "; ".join(sorted(by_kind)),
        "n_kinds": len(by_kind),
        "attractors": "; ".join(parts),
        "unresolved": unresolved,
        "complete": unresolved == 0.0 and reached == n_starts,
    }


def attractor_sets(table) -> pd.DataFrame:
    """results/tables/attractor_sets.csv from results/tables/attractors.csv (a path or
    DataFrame): one row per cell and lattice, the set of attractor kinds and whether the other
    lattices of the same cell (``lattice_key``) give the same set (module doc). A cell censused
    in two scenes on one lattice gives a row for each. Raises ValueError on a table without
    ``lattice_key`` (built by an older :mod:`solver.study.attractors`: rerun rule
    attractor_table)."""
    df = (
        table
        if isinstance(table, pd.DataFrame)
        else pd.read_csv(table, dtype={"cell_id": str, "cell_key": str, "lattice_key": str})
    )
    if len(df) and "lattice_key" not in df.columns:
        raise ValueError(
            "the attractors table has no column lattice_key (built by an older solver.study.attractors): "
            "rerun rule attractor_table"
        )
    cells = (
        [_cell_set(g.to_dict("records")) for _, g in df.groupby(["scene", "cell_id"], sort=False)]
        if len(df)
        else []
    )
    for c in cells:
        same_cell = [o for o in cells if o["lattice_key"] == c["lattice_key"]]
        lattices = {o["lattice"] for o in same_cell}
        differ = {
            o["lattice"] for o in same_cell if o["lattice"] != c["lattice"] and o["kinds"] != c["kinds"]
        }
        c["n_lattices"] = len(lattices)
        c["same_set"] = None if len(lattices) == 1 else not differ
        c["differs_from"] = "; ".join(sorted(differ))
    out = pd.DataFrame(cells, columns=SET_COLUMNS)
    return out.sort_values(["lattice_key", "panel_scheme", "n_chord", "n_span"], kind="stable").reset_index(
        drop=True
    )
