"""What would a looser `settle_tol` save, and would it stop a run on the wrong attractor?

The `settled` stop (solver.simulation._Run.check_settled) ends a run at a check (every
settle_every time units) where the membrane is nearly at rest (max |dz/dt| < settle_tol) and
Newton from the current state lands within settle_tol (max |dz| over the nodes) of a steady
state that the engine finds stable. With the default 1e-3, runs that approach their hump by a
slowly decaying oscillation (rate -0.014 to -0.03 at the FRFR cells) settle only at
t = 170-300. This script replays the rule on stored census runs for other tolerances, without
running anything:

* the steady states: each cell's stable Newton states (results/attractors/<cell_id>.json), and
  for a cell without one, the final state of a run that settled (the solver verified it);
* at each check time t_k (multiples of settle_every, from the case) the stored z field (every
  output_every steps), |dz/dt| by the backward difference of two stored fields (over
  output_every x dt, not one step: a replay, not the solver's exact check), and the distance
  max |z - z_s| to each stable state;
* a replayed stop at tolerance tau: the first t_k with |dz/dt| < tau and a distance < tau.

It reports, per run and tau, the replayed stop time against the run's own end, the checks that
would run Newton (|dz/dt| < tau: the check's cost beyond the velocity test), and whether the
stop is **false**: on a state the run did not end on (a run that swings, or one that settled on
another state). At tau = settle_tol (1e-3) the replay should reproduce the runs' own settled
times: that is its check.

    python studies/census-by-lattice/settle_tol.py [--results results] [--tau 1e-3 3e-3 1e-2 3e-2]

Writes settle_tol.csv (one row per run and tau) beside this file and prints a summary per tau.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
TAUS = (1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2)
#: two settled runs' final states closer than this (max |dz|) are one state
SAME = 1e-2
#: the settle_tol of the runs replayed (the default: a looser one ends a record early)
REPLAYED_TOL = 1e-3


def stable_states(results: Path, cell_id: str) -> list[tuple[str, np.ndarray]]:
    """(label, z (nc+1, ns+1)) of the cell's Newton states found stable by its engine job."""
    p = results / "attractors" / f"{cell_id}.json"
    if not p.exists():
        return []
    d = json.loads(p.read_text())
    return [
        (s["label"], np.asarray(s["z"], float)) for s in d.get("states", []) if s.get("stability") == "stable"
    ]


def replay(ds, states, taus) -> list[dict]:
    """The replayed settled stop of one stored run for each tau (see the module doc)."""
    case = json.loads(ds.attrs["case"])
    t = ds["t"].values.astype(float)
    z = ds["r"].values[..., 2].astype(float)  # (t, nc+1, ns+1): the flat reference has z = 0
    every = float(case.get("settle_every", 10.0))
    end_reason = ds.attrs.get("stop_reason", "")
    # the state the run ended on: the nearest stable state to its final field, if it is within
    # the default settle_tol; else none (a swing, or still moving)
    d_end = [float(np.abs(z[-1] - zs).max()) for _, zs in states]
    end_state = int(np.argmin(d_end)) if d_end and min(d_end) < SAME else None
    rows = []
    checks = np.arange(every, t[-1] + 1e-9, every)
    for tau in taus:
        stop, state, newton = None, None, 0
        for tk in checks:
            k = int(np.argmin(np.abs(t - tk)))
            if k == 0 or abs(t[k] - tk) > 1e-6:
                continue
            vel = float(np.abs(z[k] - z[k - 1]).max() / (t[k] - t[k - 1]))
            if vel >= tau:
                continue
            newton += 1  # the check would run Newton here
            d = [float(np.abs(z[k] - zs).max()) for _, zs in states]
            if d and min(d) < tau:
                stop, state = float(t[k]), int(np.argmin(d))
                break
        rows.append(
            {
                "tau": tau,
                "t_end": float(t[-1]),
                "end_reason": end_reason,
                "end_state": None if end_state is None else states[end_state][0],
                "t_stop": stop,
                "stop_state": None if state is None else states[state][0],
                "false_stop": stop is not None and (end_state is None or state != end_state),
                "newton_checks": newton,
            }
        )
    return rows


def main(argv=None):
    import pandas as pd

    from solver.case import Case
    from solver.study.attractors import cell_key
    from solver.study.outcomes import open_run

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--tau", nargs="+", type=float, default=list(TAUS))
    ap.add_argument("--out", default=str(HERE / "settle_tol.csv"))
    a = ap.parse_args(argv)
    res = Path(a.results)
    att = pd.read_csv(res / "tables" / "attractors.csv")
    runs = {}  # run id -> (scene, cell id)
    for _, row in att.iterrows():
        for rid in str(row["runs"]).split(";"):
            if rid and rid != "nan":
                runs[rid] = (row["scene"], row["cell_id"])
    # census runs whose cell has no attractor row yet: grouped by cell key, each cell's settled
    # runs' final states are its stable states
    extra = {}
    for p in sorted((res / "runs").glob("*.zarr")):
        rid = p.name[: -len(".zarr")]
        if rid in runs:
            continue
        ds = open_run(p)
        c = json.loads(ds.attrs.get("case", "{}"))
        if c.get("stop") != "settled" or "r" not in ds or c.get("settle_tol", REPLAYED_TOL) != REPLAYED_TOL:
            continue  # (a run stopped at a looser tolerance does not show where it would have gone)
        extra.setdefault(cell_key(Case.from_dict(c)), []).append(rid)
    out = []
    for rid, (scene, cid) in sorted(runs.items()):
        ds = open_run(res / "runs" / f"{rid}.zarr")
        if "r" not in ds:
            continue
        for r in replay(ds, stable_states(res, cid), a.tau):
            out.append({"scene": scene, "cell": cid, "run_id": rid, **r})
    for key, rids in sorted(extra.items()):
        opened = {rid: open_run(res / "runs" / f"{rid}.zarr") for rid in rids}
        states = []  # one per distinct state (two runs that settled on one hump give it once)
        for rid, ds in opened.items():
            zs = ds["r"].values[-1, ..., 2].astype(float)
            if ds.attrs.get("stop_reason") == "settled" and all(
                np.abs(zs - z).max() >= SAME for _, z in states
            ):
                states.append((rid, zs))
        for rid, ds in opened.items():
            for r in replay(ds, states, a.tau):
                out.append({"scene": "census_frfr_steady", "cell": key, "run_id": rid, **r})
    df = pd.DataFrame(out)
    df.to_csv(a.out, index=False)
    for tau, g in df.groupby("tau"):
        settled = g[g.end_reason == "settled"]
        same = settled[settled.t_stop.notna()]
        saved = (same.t_end - same.t_stop).sum()
        print(
            f"tau {tau:g}: {g.t_stop.notna().sum()} of {len(g)} runs stop; false stops {int(g.false_stop.sum())}; "
            f"of {len(settled)} settled runs {len(same)} stop, at t_stop/t_end {same.t_stop.sum() / max(same.t_end.sum(), 1e-9):.2f} "
            f"({saved:.0f} time units saved); Newton at {g.newton_checks.sum()} checks "
            f"({g[g.t_stop.isna()].newton_checks.sum()} in runs that do not stop)"
        )


if __name__ == "__main__":
    main()
