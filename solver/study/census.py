"""The attractor census of the paper check's disagreeing cells, as a config to run.

A paper-check row that disagrees on a feature of an attractor (``long_time``, ``symmetry``,
``sidedness``, ...: :data:`solver.study.paper_check.ATTRACTOR_FEATURES`) is one trajectory's
verdict; the cell's attractors decide whether the model has the paper's state at all (issue 37;
docs/user-guide/paper-checks.md, "Verdicts"). :func:`census_config` turns a paper-check table
into an attractors config with one cell per disagreeing claim's case; then::

    python -m solver census results/tables/paper_check.csv --config config/paper_check.yaml --out config/census.yaml
    snakemake --configfile config/paper_check.yaml config/census.yaml --cores 2

runs the census and judges the claims again on it (``agree: coexisting attractor``,
``disagree: no such attractor``). The census cell of a claim is the claim's case without its
start and run length (:data:`solver.study.attractors.CELL_KEY_EXCLUDED`), so it has the claim's
:func:`~solver.study.attractors.cell_key` and the paper check finds it; every cell runs the
ensemble :data:`ENSEMBLE` (the paper's two starts, the symmetric start seeded either way, two
random perturbations of the flat state: six starts) to t_end = max(``t_min``, the claim's t_end)
with the stop rule ``settled``, and Newton's steady states with their stability.

A start that the paper check has run already is taken as it is: where the paper check's run of
the cell from one of the paper's starts goes to the census's t_end (stop rule ``t_end``: a
claim's run to t = 300-600), the census's start from that IC is that run (the same case, its
stop rule instead of ``settled``), so beside the paper check it costs nothing. Such cells go to
their own scene (``census_<ic>`` with the reused IC), since a scene's starts are the same for
all its cells; the header says which runs are reused and what that saves.

The same cells on another lattice (:func:`select_cells`, :func:`on_lattice`; ``python -m solver
census ... --cell KEY --panel-scheme cubic_te`` or ``--n 28 56``) ask whether a cell's set of
attractors is the model's or the lattice's: each such cell has its own ``cell_key`` (the paper
check keeps judging the claims at their own lattice) and the claims' ``lattice_key``, by which
:mod:`solver.study.attractor_sets` sets the two censuses side by side.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import pandas as pd

from ..case import Case
from .attractors import CELL_KEY_EXCLUDED, LATTICE_FIELDS, cell_key, scene_cost
from .config_errors import ConfigError
from .paper_check import ATTRACTOR_FEATURES

__all__ = [
    "ENSEMBLE",
    "disagreeing_cells",
    "select_cells",
    "on_lattice",
    "transfer_starts",
    "turning_time",
    "census_config",
    "census_header",
]

#: the starts of every census cell (six: the issue's "at least 6 starts")
ENSEMBLE = {
    "ics": ["skewed", "symmetric"],
    "asymmetry_seeds": [1.0e-3],
    "seed_ics": ["symmetric"],
    "perturbations": 2,
}
#: shortest run of a census start (time units; the issue's "t >= 300 or the claim's time")
T_MIN = 300.0
#: settle_tol of a census start (half-chords; Case's default is 1e-3). Replayed on the 54 stored
#: census runs of twelve cells (studies/census-by-lattice/settle_tol.py), 1e-2 stops no run on a
#: state it did not end on (no swing is that slow near a stable hump at a check), the runs that
#: settle stop after 0.55 of their time at 1e-3, and no swing's check runs Newton (at 2e-2, 53
#: would); it is half the grouping's z_tol
SETTLE_TOL = 1e-2
#: the late part of a stored run in which :func:`turning_time` looks for a turning point
TURNING_LATE = 1.0 / 3.0
#: the verdict that asks for a census (a row with a census already says which attractors it has)
DISAGREE = "disagree"
#: the verdicts of a claim whose run disagreed, once its cell has a census
#: (solver.study.paper_check.VERDICTS)
CENSUS_VERDICTS = ("agree: coexisting attractor", "disagree: no such attractor")
#: stop rules of a paper-check run that the census may take as one of its starts (a run to its
#: t_end, or one that stopped on a stable steady state; not one stopped once growth is measured)
REUSABLE_STOPS = ("t_end", "settled")


def _pc_table(table) -> pd.DataFrame:
    df = pd.read_csv(table) if not isinstance(table, pd.DataFrame) else table
    missing = {"claim_id", "quantity", "verdict", "status", "run_id"} - set(df.columns)
    if missing:
        raise ConfigError(
            f"not a paper-check table (results/tables/paper_check.csv): no column {sorted(missing)[0]!r}"
        )
    return df


def disagreeing_cells(table, sweep, censused: bool = False) -> list[dict]:
    """The cells to take a census of, from a paper-check table (a path or DataFrame of
    results/tables/paper_check.csv) and the :class:`~solver.study.scenes.Sweep` of its config:
    rows with verdict ``disagree`` on an attractor feature whose run finished (status ok) and
    whose cell has no census yet (column ``census`` false or absent). With ``censused`` also the
    cells that have one, whose claims the census has judged (:data:`CENSUS_VERDICTS`: their
    runs disagreed; for a repeat on another lattice). One entry per distinct cell, in table
    order: {cell_key, case (the claim's Case), t_end, claims (their ids), checks (``quantity``:
    expected / measured)}. A run id that the config does not have raises ConfigError (the table
    is from another config)."""
    df = _pc_table(table)
    has = (
        df["census"].fillna(False).astype(bool)
        if "census" in df.columns
        else pd.Series(False, index=df.index)
    )
    asks = (df["verdict"] == DISAGREE) & ~has
    if censused:
        asks = asks | (df["verdict"].isin(CENSUS_VERDICTS) & has)
    rows = df[asks & (df["status"] == "ok") & df["quantity"].isin(list(ATTRACTOR_FEATURES))]
    cells: dict[str, dict] = {}
    for r in rows.itertuples(index=False):
        if r.run_id not in sweep.runs:
            raise ConfigError(
                f"run {r.run_id} of claim {r.claim_id!r} is not a run of this config: "
                "give the config the table was made from (--config)"
            )
        case = sweep.runs[r.run_id]
        key = cell_key(case)
        cell = cells.setdefault(
            key, {"cell_key": key, "case": case, "t_end": case.t_end, "claims": [], "checks": []}
        )
        cell["t_end"] = max(cell["t_end"], case.t_end)
        if r.claim_id not in cell["claims"]:
            cell["claims"].append(r.claim_id)
        cell["checks"].append(f"{r.claim_id}: {r.quantity} expected {r.expected}, measured {r.measured}")
    return list(cells.values())


def _point(case: Case) -> dict:
    """A census point: the case's fields that differ from Case's defaults, without its start and
    run length (CELL_KEY_EXCLUDED); floats as plain numbers."""
    d = case.to_dict(drop_defaults=True)
    return {k: v for k, v in d.items() if k not in CELL_KEY_EXCLUDED}


def select_cells(cells: list[dict], keys) -> list[dict]:
    """The :func:`disagreeing_cells` entries whose ``cell_key`` is in ``keys``, in table order;
    a key that is none of them raises ConfigError (naming the cells there are)."""
    keys = list(keys)
    known = {c["cell_key"] for c in cells}
    unknown = [k for k in keys if k not in known]
    if unknown:
        raise ConfigError(
            f"no disagreeing cell {unknown[0]!r} in the table; its cells: {', '.join(sorted(known)) or 'none'}"
        )
    return [c for c in cells if c["cell_key"] in set(keys)]


def on_lattice(cells: list[dict], lattice: dict) -> list[dict]:
    """The census ``cells`` moved to another lattice: each case with ``lattice``'s fields
    (:data:`~solver.study.attractors.LATTICE_FIELDS`: e.g. {"panel_scheme": "cubic_te"} or
    {"n_chord": 28, "n_span": 56}), its ``cell_key`` that of the new case; ``claim_cell_key``
    keeps the claim's. Such a census is not a census of the claims' cells (the paper check does
    not judge claims on it); results/tables/attractor_sets.csv compares the two lattices' sets
    (:mod:`solver.study.attractor_sets`). Raises ConfigError on a field that is not a lattice's
    or a value the Case refuses."""
    bad = sorted(set(lattice) - set(LATTICE_FIELDS))
    if bad:
        raise ConfigError(f"{bad[0]!r} is not a lattice field (one of {', '.join(LATTICE_FIELDS)})")
    out = []
    for c in cells:
        try:
            case = c["case"].replace(**lattice)
        except (TypeError, ValueError) as err:
            raise ConfigError(f"lattice {lattice}: {err}") from err
        out.append(
            {
                **c,
                "case": case,
                "cell_key": cell_key(case),
                "claim_cell_key": c["cell_key"],
                "lattice": dict(lattice),
            }
        )
    return out


def turning_time(ds, late: float = TURNING_LATE) -> float:
    """A start time on a stored run's attractor: for a run that oscillates, the stored time of
    the largest |z_center| in its last ``late`` fraction (a turning point, where the membrane
    is nearly at rest, so a start at rest there is on the swing); the last stored time
    otherwise (max |z_center| over that window within 1 % of its mean |z_center|: steady)."""
    import numpy as np

    t = np.asarray(ds["t"].values, float)
    zc = np.asarray(ds["z_center"].values, float)
    w = np.nonzero(t >= t[-1] - late * (t[-1] - t[0]))[0]
    a = np.abs(zc[w])
    k = len(t) - 1 if a.max() - a.min() <= 0.01 * max(a.mean(), 1e-12) else int(w[int(np.argmax(a))])
    return float(f"{t[k]:.10g}")  # (the stored time, without its clock's rounding: Case matches it to 1e-6)


def transfer_starts(table, cells: list[dict], results="results") -> dict:
    """Starts on another lattice's attractors for census ``cells`` (moved by :func:`on_lattice`):
    cell_key -> variants ``{ic: state, start_run, start_t}``, one per attractor (A1, A2, ...
    that a run reached) of the rows of ``table`` (results/tables/attractors.csv, a path or
    DataFrame) with the cell's ``lattice_key`` on any other lattice; the start is the
    attractor's first run at :func:`turning_time`, read from ``results``/runs/<id>.zarr.
    Rows whose store is missing are skipped; ConfigError when the table lacks the columns."""
    from .attractors import lattice_key
    from .outcomes import open_run

    lattice = ("panel_scheme", "n_chord", "n_span")  # the lattice's columns of attractors.csv

    df = pd.read_csv(table) if not isinstance(table, pd.DataFrame) else table
    need = {"attractor", "lattice_key", "runs", *lattice}  # (transfers: newer tables only)
    if need - set(df.columns):
        raise ConfigError(
            f"{table}: not an attractors table (no column {sorted(need - set(df.columns))[0]!r})"
        )
    out = {}
    for c in cells:
        case = c["case"]
        mine = tuple(getattr(case, f) for f in lattice)
        rows = df[(df["lattice_key"] == lattice_key(case)) & df["attractor"].astype(str).str.startswith("A")]
        starts = []
        for _, r in rows.iterrows():
            if tuple(r[f] for f in lattice) == mine:
                continue  # the cell's own lattice
            ids = [x for x in f"{r['runs']};{r.get('transfers', '')}".split(";") if x and x != "nan"]
            path = next((p for p in (Path(results) / "runs" / f"{i}.zarr" for i in ids) if p.is_dir()), None)
            if path is None:
                continue
            ds = open_run(path)
            v = {"ic": "state", "start_run": str(ds.attrs["run_id"]), "start_t": turning_time(ds)}
            if v not in starts:
                starts.append(v)
        if starts:
            out[c["cell_key"]] = starts
    return out


def _lattice_of(cells: list[dict]) -> dict | None:
    """The lattice the cells were moved to (:func:`on_lattice`), or None."""
    return next((c["lattice"] for c in cells if c.get("lattice")), None)


def census_config(
    table,
    config: dict,
    t_min: float = T_MIN,
    stop: str = "settled",
    name: str = "census",
    cells=None,
    settle_tol: float = SETTLE_TOL,
    transfers: dict | None = None,
) -> dict:
    """An attractors config (a dict: ``defaults`` of ``config``, scenes of kind attractors) with
    one cell per :func:`disagreeing_cells` entry of the paper-check ``table`` of ``config`` (a
    config dict, e.g. :func:`solver.study.scenes.load_config` of config/paper_check.yaml): the
    cell's fields as points (every point with the same keys, a missing one at Case's default),
    t_end = max(``t_min``, the claim's t_end), ``stop`` for every start (``settled``, with
    ``settle_tol``, or ``t_end``), the ensemble :data:`ENSEMBLE`, Newton from the hump guesses and every run. A
    start that is a paper-check run but for its stop rule takes that run (module doc): scene
    ``name`` holds the cells without such a start, ``<name>_<ic>`` those whose start from ``ic``
    is the paper check's. ``cells``: :func:`disagreeing_cells` of the table when the caller has
    it already, or a choice of them (:func:`select_cells`), or those moved to another lattice
    (:func:`on_lattice`: then no start is the paper check's and every cell is in ``name``).
    ``transfers``: cell_key -> more starts of that cell (:func:`transfer_starts`: on another
    lattice's attractors); cells with their own such starts get scenes of their own
    (``<name>_1``, ``<name>_2``, ...), since a scene's starts are its cells'.
    Raises ConfigError when no check disagrees (nothing to take a census of)."""
    from .scenes import Sweep

    pc = Sweep(config)
    if cells is None:
        cells = disagreeing_cells(table, pc)
    if not cells:
        raise ConfigError("no check of the table disagrees on an attractor feature: no census to take")
    # (a lattice's fields stated in every point: a Case default left out would take the config's)
    points = [
        {**_point(c["case"]), **c.get("lattice", {}), "t_end": float(max(t_min, c["t_end"]))} for c in cells
    ]
    keys = sorted({k for p in points for k in p})
    defaults = {f: Case.__dataclass_fields__[f].default for f in keys}
    points = [{k: p.get(k, defaults[k]) for k in keys} for p in points]
    base = {"defaults": copy.deepcopy(config.get("defaults", {}))}
    if "cost" in config:
        base["cost"] = copy.deepcopy(config["cost"])
    # the cells grouped by which of the paper's starts they take from the paper check as they are
    fixed = {"stop": stop, **({"settle_tol": float(settle_tol)} if stop == "settled" else {})}
    groups: dict[tuple, list[dict]] = {}
    for c, p in zip(cells, points):
        more = (transfers or {}).get(c["cell_key"], [])
        key = (_reused_starts(base, p, fixed, pc), json.dumps(more, sort_keys=True))
        groups.setdefault(key, []).append(p)
    scenes, k = {}, 0
    for (reused, more), ps in groups.items():
        sname = name + "".join(f"_{ic}" for ic, _ in reused)
        if more != "[]":
            k += 1
            sname += f"_{k}"
        scenes[sname] = _scene(ps, fixed, reused, json.loads(more))
    lattice = _lattice_of(cells)
    for sc in scenes.values() if lattice else ():
        sc["description"] += ", on another lattice: " + ", ".join(f"{k} = {v}" for k, v in lattice.items())
    out = {**base, "scenes": scenes}
    # the census finds each claim's cell: the point's case has the claim's cell_key
    sw = Sweep(out)
    found = {cell_key(r.case) for sc in sw.scenes.values() for r in sc.runs}
    lost = [c["claims"] for c in cells if c["cell_key"] not in found]
    if lost:  # a field that the point cannot carry: a defect of this module, not of the input
        raise RuntimeError(f"census cells do not match the claims' cells: {lost}")
    missing = [
        (sc.name, r.run_id)
        for sc in sw.scenes.values()
        for r in sc.runs
        if r.case.stop != stop and r.run_id not in pc.runs
    ]
    if missing:  # likewise: a reused start must be the paper check's run itself
        raise RuntimeError(f"reused starts that are not the paper check's runs: {missing}")
    return out


def _scene(points: list[dict], fixed: dict, reused: tuple = (), more: list | None = None) -> dict:
    """An attractors scene of census ``points`` with the starts' ``fixed`` fields (stop, and
    settle_tol with settled): the ensemble :data:`ENSEMBLE`, with the paper's starts in
    ``reused`` ((ic, stop) pairs) as variants at the paper check's stop rule, and the starts
    ``more`` (variants: :func:`transfer_starts`)."""
    ensemble = copy.deepcopy(ENSEMBLE)
    ensemble["ics"] = [ic for ic in ensemble["ics"] if ic not in {r[0] for r in reused}]
    n = len(points)
    what = f"attractor census of the {n} cell{'s' if n != 1 else ''} whose paper-check claims disagree on an attractor feature (solver.study.census)"
    scene = {"kind": "attractors", "description": what, "fixed": dict(fixed), "points": points}
    scene["ensemble"] = ensemble
    if reused:
        scene["description"] += (
            "; the start"
            + "s" * (len(reused) > 1)
            + " from "
            + " and ".join(ic for ic, _ in reused)
            + " is the paper check's own run, to the same t_end"
        )
        scene["variants"] = [{"ic": ic, "stop": st} for ic, st in reused]
    if more:
        scene["variants"] = scene.get("variants", []) + [dict(v) for v in more]
        scene["description"] += (
            f"; {len(more)} start{'s' * (len(more) > 1)} on another lattice's attractors (transfers)"
        )
    scene["plot"] = {"newton": True, "newton_from": "all"}
    return scene


def _reused_starts(base: dict, point: dict, fixed: dict, pc) -> tuple:
    """The paper's starts (ENSEMBLE ics, unseeded) of the census ``point`` that the paper check
    (Sweep ``pc``) has run with the census's case but for the stop rule (one of
    :data:`REUSABLE_STOPS`): ((ic, stop), ...) in ENSEMBLE order. ``base``: the census config
    without scenes (defaults, cost)."""
    from .scenes import Sweep

    stop = fixed["stop"]
    trial = Sweep({**base, "scenes": {"trial": _scene([point], fixed)}}).scenes["trial"]
    found = []
    for r in trial.runs:
        if r.case.ic not in ENSEMBLE["ics"] or r.case.asymmetry_seed != 0.0:
            continue
        for st in REUSABLE_STOPS:
            # (the census's own stop rule needs no variant: the same case is the same run)
            if st != stop and r.case.replace(stop=st).run_id in pc.runs:
                found.append((r.case.ic, st))
                break
    return tuple(found)


def census_header(
    table_path: str, config_path: str, config: dict, cells: list[dict], pc=None, command_options: str = ""
) -> str:
    """The comment block of a written census config: how it was made (``command_options``: the
    command's further options, as typed, e.g. `` --panel-scheme cubic_te``), the cells and their
    claims, and the cost model's estimate (:func:`solver.study.attractors.scene_cost`); with
    ``pc`` (the :class:`~solver.study.scenes.Sweep` of the paper-check config), the runs that are
    the paper check's own and what the census costs beside it. Cells on another lattice
    (:func:`on_lattice`) say so, and name the claim's cell beside their own."""
    from .cost import estimate_runtime_minutes
    from .scenes import Sweep

    sw = Sweep(config)
    total = 0.0
    lattice = _lattice_of(cells)
    lines = [
        "# Attractor census of the paper check's disagreeing cells (issue 37), written by",
        f"#   python -m solver census {table_path} --config {config_path}{command_options}",
    ]
    if lattice:
        what = ", ".join(f"{k} = {v}" for k, v in lattice.items())
        lines += [
            f"# The cells on another lattice ({what}): the paper check does not judge its claims on them;",
            "# results/tables/attractor_sets.csv compares each cell's set of attractors with the census on",
            "# the claims' lattice. Run it beside that census:",
            f"#   snakemake --configfile {config_path} <the census> <this file> --cores 2",
        ]
    else:
        lines += [
            "# Run it with the paper check, which then judges the claims on it as well:",
            f"#   snakemake --configfile {config_path} <this file> --cores 2",
        ]
    lines += ["#", "# Estimated cost (solver.study.attractors.scene_cost):"]
    for name, sc in sw.scenes.items():
        e = scene_cost(sc, sw.cost)
        total += e["total_minutes"]
        lines.append(
            f"#   {name}: {e['cells']} cell{'s' if e['cells'] != 1 else ''}, {e['runs']} runs "
            f"{e['run_minutes']:.0f} CPU min + engine {e['steady_minutes']:.0f} CPU min = "
            f"{e['total_minutes']:.0f} CPU min ({e['total_minutes'] / 60:.1f} CPU h, about "
            f"{math.ceil(e['total_minutes'] / 2)} min on 2 cores)"
        )
    shared = (
        {}
        if pc is None
        else {r.run_id: r.case for sc in sw.scenes.values() for r in sc.runs if r.run_id in pc.runs}
    )
    if shared:
        spent = sum(estimate_runtime_minutes(case, sw.cost) for case in shared.values())
        lines.append(
            f"#   {len(shared)} of the runs are the paper check's own ({spent:.0f} CPU min, spent by the paper "
            f"check): beside it the census costs {total - spent:.0f} CPU min ({(total - spent) / 60:.1f} CPU h)"
        )
    lines.append("# (runs that settle on a stable steady state stop early and cost less)")
    lines.append("#")
    lines.append("# The cells, each with the claims that disagree there:")
    for c in cells:
        case = c["case"]
        lines.append(
            f"#   {case.bc} R1 = {case.R1:.4g}, T0 = ({case.tensions[0]:.4g}, {case.tensions[1]:.4g}), "
            f"nu = {case.nu:g}, chi = {case.chi:g}, {case.n_chord} x {case.n_span}"
            + (f", {case.panel_scheme}" if c.get("lattice") else "")
            + f" (cell {c['cell_key']}"
            + (f"; the claims' cell {c['claim_cell_key']})" if c.get("lattice") else ")")
        )
        for ch in c["checks"]:
            lines.append(f"#     {ch}")
    return "\n".join(lines) + "\n"
