"""Command line: ``python -m solver run bc=FFFF R1=0.3 T0=0.3 t_end=50 --out run.zarr``.

``key=value`` pairs set :class:`~solver.case.Case` fields (values parsed by the field's type;
``10^-0.5`` style powers are accepted for numbers, ``mode=1,1`` for pairs).

Subcommands: ``run`` (one case), ``show RUN.zarr`` (a readable summary of a stored run; ``--json``
for the attributes as JSON); from the study layer, imported only for them: ``scene NAME`` (a
summary of a scene's runs as one dataset, :func:`solver.study.sweep.open_scene`),
``movie RUN.zarr --out FILE.mp4`` (:func:`solver.study.movies.render_movie`) and
``explore RESULTS [--scene NAME]`` (a browsable page of a sweep's grids and runs, opened in the
browser: :func:`solver.study.explore.build_explorer`) and ``census PAPER_CHECK.csv --config
CONFIG [--out FILE]`` (an attractors config for the cells whose claims disagree:
:func:`solver.study.census.census_config`).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

from .case import Case

_FIELDS = {f.name: f for f in dataclasses.fields(Case)}


def parse_value(name: str, text: str):
    """Parse ``text`` for Case field ``name``; raises ValueError naming the field."""
    if name not in _FIELDS:
        raise ValueError(f"unknown Case field {name!r}; allowed: {', '.join(sorted(_FIELDS))}")
    default = _FIELDS[name].default
    t = text.strip()
    try:
        if isinstance(default, str):
            return t
        if name == "dt" and t.lower() == "adaptive":  # the error-controlled step
            return "adaptive"
        if t.lower() == "none":
            return None
        if isinstance(default, bool):
            if t.lower() in ("true", "1", "yes"):
                return True
            if t.lower() in ("false", "0", "no"):
                return False
            raise ValueError
        if name == "mode":
            return tuple(int(p) for p in t.split(","))
        if isinstance(default, int):
            return int(t)
        if "^" in t:
            base, exp = t.split("^")
            return float(base) ** float(exp)
        return float(t)
    except ValueError:
        kind = type(default).__name__ if default is not None else "float"
        raise ValueError(f"Case field {name!r}: cannot parse {text!r} as {kind}") from None


def case_from_args(pairs: list[str]) -> Case:
    kw = {}
    for p in pairs:
        if "=" not in p:
            raise ValueError(f"expected key=value, got {p!r}")
        k, v = p.split("=", 1)
        kw[k.strip()] = parse_value(k.strip(), v)
    return Case(**kw)


def write_census(args) -> int:
    """``census``: :func:`solver.study.census.census_config` of a paper-check table, written
    as YAML with its header (the cells, their claims, the cost estimate)."""
    import yaml

    from .study.census import (
        census_config,
        census_header,
        disagreeing_cells,
        on_lattice,
        select_cells,
        transfer_starts,
    )
    from .study.config_errors import ConfigError
    from .study.scenes import Sweep, load_config

    # the lattice of a repeat, and the options as the header states the command
    lattice, options = {}, "".join(f" --cell {k}" for k in args.cell or ())
    if args.panel_scheme:
        lattice["panel_scheme"] = args.panel_scheme
        options += f" --panel-scheme {args.panel_scheme}"
    if args.n:
        lattice.update(n_chord=args.n[0], n_span=args.n[1])
        options += f" --n {args.n[0]} {args.n[1]}"
    if args.name != "census":
        options += f" --name {args.name}"
    settle = {} if args.settle_tol is None else {"settle_tol": args.settle_tol}
    if settle:
        options += f" --settle-tol {args.settle_tol:g}"
    if args.transfer_from:
        options += f" --transfer-from {args.transfer_from}" + (
            f" --results {args.results}" if args.results != "results" else ""
        )
    try:
        pc = load_config(args.config)
        pc_sweep = Sweep(pc)
        # a chosen cell may have a census already (a repeat on another lattice, or with transfers)
        cells = disagreeing_cells(args.table, pc_sweep, censused=bool(args.cell))
        if args.cell:
            cells = select_cells(cells, args.cell)
        if lattice:
            cells = on_lattice(cells, lattice)
        if args.transfer_from:
            settle["transfers"] = transfer_starts(args.transfer_from, cells, args.results)
        cfg = census_config(
            args.table, pc, t_min=args.t_min, stop=args.stop, name=args.name, cells=cells, **settle
        )
    except (ConfigError, FileNotFoundError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    header = census_header(args.table, args.config, cfg, cells, pc=pc_sweep, command_options=options)
    text = header + "\n" + yaml.safe_dump(cfg, sort_keys=False)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
        print(f"wrote {args.out}: {len(cells)} cell{'s' if len(cells) != 1 else ''}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m solver", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = ap.add_subparsers(dest="cmd", required=True)
    run = sub.add_parser("run", help="run one case")
    run.add_argument("params", nargs="*", help="Case fields as key=value")
    run.add_argument("--out", help="Zarr store to write (atomic; resumes from its checkpoint)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--start", help="ic=state: the store of the run start_run (its field at start_t)")
    show = sub.add_parser("show", help="summarize a stored run")
    show.add_argument("store")
    show.add_argument("--json", action="store_true", help="the store's attributes as JSON")
    movie = sub.add_parser("movie", help="render the movie of a stored run (study layer)")
    movie.add_argument("store")
    movie.add_argument("--out", required=True, help="movie file: .mp4 (ffmpeg) or .gif (pillow)")
    movie.add_argument("--fps", type=int, default=20)
    movie.add_argument("--frames", type=int, default=300, help="at most this many frames")
    scene = sub.add_parser("scene", help="summarize the runs of a scene (study layer)")
    scene.add_argument("name")
    scene.add_argument("--results", default="results", help="results folder (default: results)")
    scene.add_argument("--config", default=None, help="config file (default: config/config.yaml)")
    explore = sub.add_parser("explore", help="browse a sweep in the browser (study layer)")
    explore.add_argument("results", nargs="?", default="results", help="results folder (default: results)")
    explore.add_argument("--scene", default=None, help="open this scene (default: the index of all scenes)")
    explore.add_argument("--config", default=None, help="config file (default: config/config.yaml)")
    explore.add_argument("--out", default=None, help="where the pages go (default: RESULTS/explorer)")
    explore.add_argument("--no-open", action="store_true", help="write the pages, do not open a browser")
    explore.add_argument(
        "--serve",
        action="store_true",
        help="serve the pages on http://127.0.0.1 (until Ctrl-C) and open that",
    )
    explore.add_argument("--port", type=int, default=0, help="port of --serve (default: a free one)")
    census = sub.add_parser(
        "census", help="an attractors config for the paper check's disagreeing cells (study layer)"
    )
    census.add_argument("table", help="the paper-check table, e.g. results/tables/paper_check.csv")
    census.add_argument("--config", default="config/paper_check.yaml", help="the config it was made from")
    census.add_argument("--out", default=None, help="config file to write (default: standard output)")
    census.add_argument("--t-min", type=float, default=300.0, help="shortest run of a start (default 300)")
    census.add_argument(
        "--stop", choices=("settled", "t_end"), default="settled", help="the starts' stop rule"
    )
    census.add_argument(
        "--cell", action="append", metavar="CELL_KEY", help="only this cell (its cell key; repeatable)"
    )
    census.add_argument(
        "--panel-scheme", default=None, help="the cells on this panel scheme (a repeat on another lattice)"
    )
    census.add_argument(
        "--n", nargs=2, type=int, metavar=("CHORD", "SPAN"), help="the cells at these panel counts (a repeat)"
    )
    census.add_argument(
        "--settle-tol",
        type=float,
        default=None,
        help="settle_tol of the settled starts (default solver.study.census.SETTLE_TOL, 1e-2)",
    )
    census.add_argument(
        "--transfer-from",
        metavar="ATTRACTORS_CSV",
        default=None,
        help="also start each cell on the attractors of its other lattices in this attractors table "
        "(ic: state; e.g. results/tables/attractors.csv)",
    )
    census.add_argument(
        "--results", default="results", help="where --transfer-from's run stores are (default results)"
    )
    census.add_argument("--name", default="census", help="the scene's name (default census)")
    args = ap.parse_args(argv)
    if args.cmd == "census":
        return write_census(args)
    if args.cmd == "explore":
        return explore_results(args)
    if args.cmd == "show":
        return show_run(args.store, as_json=args.json)
    if args.cmd == "movie":
        from .study.movies import render_movie

        res = render_movie(args.store, args.out, fps=args.fps, max_frames=args.frames)
        print(f"wrote {res['path']}: {res['frames']} frames ({res['writer']})")
        return 0
    if args.cmd == "scene":
        from .study.sweep import open_scene, summary

        try:
            print(summary(open_scene(args.name, results=args.results, config=args.config)))
        except (KeyError, FileNotFoundError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        return 0
    try:
        case = case_from_args(args.params)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    from .simulation import simulate

    try:
        ds = simulate(case, store=args.out, progress=not args.quiet, start=args.start)
    except ValueError as err:  # a start that does not fit the case: a clear error, nothing written
        print(f"error: {err}", file=sys.stderr)
        return 2
    a = ds.attrs
    print(
        f"run {a['run_id']}: status={a['status']} t_reached={a['t_reached']:.4g} "
        f"steps={a.get('n_steps')} iterations={a.get('n_iterations')} wall={a.get('wall_time', 0):.1f}s"
        + (f" reason: {a['reason']}" if a.get("reason") else "")
    )
    return 0 if a["status"] == "ok" else 1


def explore_results(args) -> int:
    """``explore``: write the explorer pages, then open them (file:// or --serve)."""
    from pathlib import Path

    from .study.explore import build_explorer, serve

    try:
        page = build_explorer(args.results, scene=args.scene, config=args.config, out=args.out)
    except (KeyError, FileNotFoundError, ValueError) as err:  # ValueError: ConfigError
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"explorer: {page}")
    if args.serve:
        serve(page.parent, port=args.port, open_page=None if args.no_open else page.name)
    elif not args.no_open:
        import webbrowser

        if not webbrowser.open(Path(page).resolve().as_uri()):
            print("no browser found: open the file above in one (or use --serve)")
    return 0


def _fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def show_run(store, as_json: bool = False) -> int:
    """Print a stored run: the case's fields that differ from the defaults, status, reason, time
    reached, cost, and its outcome class when ``results/outcomes/<id>.json`` exists beside it."""
    import warnings
    from pathlib import Path

    import xarray as xr

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ds = xr.open_zarr(str(store), consolidated=None)
    except Exception as err:  # noqa: BLE001 - any unreadable store
        print(f"error: cannot open {store}: {type(err).__name__}: {err}", file=sys.stderr)
        return 2
    a = dict(ds.attrs)
    if as_json:
        print(json.dumps(a, indent=2, default=str))
        return 0
    case = json.loads(a.get("case", "{}"))
    diff = Case.from_dict(case).to_dict(drop_defaults=True) if case else {}
    n_steps, n_it = a.get("n_steps", 0), a.get("n_iterations", 0)
    per = f" ({n_it / n_steps:.2f} per step)" if n_steps else ""
    lines = [
        f"run {a.get('run_id')}  ({store})",
        "  case: " + (" ".join(f"{k}={_fmt(v)}" for k, v in diff.items()) or "the defaults"),
        f"  status: {a.get('status')}"
        + (f" ({a['stop_reason']})" if a.get("stop_reason") else "")
        + (f"; reason: {a['reason']}" if a.get("reason") else ""),
        f"  t_reached {_fmt(float(a.get('t_reached', 0.0)))}, steps {n_steps}, iterations {n_it}{per}, "
        f"rejected steps {a.get('n_rejected', 0)}, wall {float(a.get('wall_time', 0.0)):.1f} s, "
        f"solver {a.get('solver_version')}",
    ]
    outcome = Path(store).resolve().parent.parent / "outcomes" / f"{a.get('run_id')}.json"
    if outcome.exists():
        row = json.loads(outcome.read_text())
        keys = (
            "stability",
            "growth_rate",
            "instability",
            "long_time",
            "frequency",
            "symmetry",
            "sidedness",
            "waves",
            "amplitude",
        )
        lines.append("  outcome: " + ", ".join(f"{k} {_fmt(row[k])}" for k in keys if row.get(k) is not None))
    else:
        lines.append(
            "  outcome: not classified (python -c 'from solver.study.outcomes import "
            "classify; print(classify(PATH))')"
        )
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
