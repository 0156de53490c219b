"""The paper-check page, generated at build time from a committed snapshot of the pipeline's table.

``results/`` is not committed, so ``docs/data/paper_check.csv`` is a copy of
``results/tables/paper_check.csv`` (columns: ``solver.study.paper_check.table_columns``: with
``census`` and ``attractor`` where that run had an attractor census) of one pipeline run, and
``docs/data/paper_check.json`` says which: the config, the solver version of its runs, the date
and the command. Directives (MyST: ```` ```{paper-check-summary} ```` ...):

* ``paper-check-provenance``: where the snapshot came from and how to refresh it;
* ``paper-check-summary``: the verdict counts, overall and by figure (the attractor verdicts
  where the snapshot has a census);
* ``paper-check-claims``: one row per claim (the paper's words and the case);
* ``paper-check-table``: one row per checked expectation;
* ``attractor-sets``: where the run had censuses of one cell on several lattices,
  ``docs/data/attractor_sets.csv`` (a copy of ``results/tables/attractor_sets.csv``,
  :mod:`solver.study.attractor_sets`): each cell's set of attractors on each lattice, and whether
  the lattices agree.

Refresh the snapshot after a pipeline run (here: the default ``snakemake --cores 2``)::

    python docs/_ext/paper_check_table.py results --config config/config.yaml [--commit SHA]
"""

from __future__ import annotations

import argparse
import csv
import datetime as _dt
import json
import math
import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
DATA = DOCS / "data"
CSV = DATA / "paper_check.csv"
META = DATA / "paper_check.json"
SETS = DATA / "attractor_sets.csv"
#: solver.study.paper_check.VERDICTS (tests/test_paper_check.py checks they are the same); the
#: two attractor verdicts are only possible in a table built with an attractor census
VERDICTS = ("agree", "agree: coexisting attractor", "disagree", "disagree: no such attractor", "not computed")
BASE_VERDICTS = ("agree", "disagree", "not computed")
REFRESH = "python docs/_ext/paper_check_table.py results --config {config}"


# ----- reading the snapshot (no Sphinx needed) ---------------------------------------------------


def read_rows(path: Path = CSV) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_meta(path: Path = META) -> dict:
    return json.loads(path.read_text())


def counts(rows: list[dict]) -> dict:
    return {v: sum(r["verdict"] == v for r in rows) for v in VERDICTS}


def has_census(rows: list[dict]) -> bool:
    """Whether the table was built with an attractor census (it has the column ``census``)."""
    return bool(rows) and "census" in rows[0]


def shown_verdicts(rows: list[dict]) -> tuple:
    """The verdicts the summary counts: all of them for a table with a census (or any attractor
    verdict), the three of a run-only table otherwise."""
    c = counts(rows)
    if has_census(rows) or any(c[v] for v in VERDICTS if v not in BASE_VERDICTS):
        return VERDICTS
    return BASE_VERDICTS


def verdict_text(r: dict) -> str:
    """A row's verdict with what the census says: the attractor's id, or that there is none."""
    v = r["verdict"]
    if r.get("attractor"):
        return f"{v} ({r['attractor']})"
    if has_census([r]) and v == "disagree" and r.get("census") in ("False", "false", "0", ""):
        return f"{v} (no census)"
    return v


def _num(text: str) -> str:
    """A number as the table shows it: 4 significant digits, powers of ten as 10^k."""
    try:
        x = float(text)
    except (TypeError, ValueError):
        return text or ""
    if not math.isfinite(x):
        return ""
    if x > 0 and not float(x).is_integer():
        k = math.log10(x)
        if abs(k * 8 - round(k * 8)) < 1e-9 and abs(k) > 1e-12:  # 10^-0.5, 10^-0.375, ...
            return f"10^{round(k, 3):g}"
    return f"{x:.4g}"


def cell_text(r: dict) -> str:
    """A table row's cell as the page shows it: 'FFFF, chi = 1, nu = 0, R1 = 10^-0.5, T0 = ...'."""
    T0 = _num(r["T0"]) if r["T0"] else f"({_num(r['T0c'])}, {_num(r['T0s'])})"
    return f"{r['bc']}, chi = {_num(r['chi'])}, nu = {_num(r['nu'])}, R1 = {_num(r['R1'])}, T0 = {T0}"


def lattice_rows(rows: list[dict]) -> tuple[int, int, list[list[str]]]:
    """The rows of results/tables/attractor_sets.csv (dicts of text) whose cell has more than one
    lattice, as the page shows them: (cells, cells whose lattices all give the same set, table
    rows [cell, lattice, starts, attractors, same set])."""
    rows = [r for r in rows if int(r.get("n_lattices") or 0) > 1]
    body = []
    for r in rows:
        cell = cell_text(r)
        same = {"True": "yes", "False": "no"}.get(r["same_set"], "")
        starts = r["n_starts"] + ("" if r["complete"] == "True" else f" ({_num(r['unresolved'])} unresolved)")
        body.append([cell, r["lattice"], starts, r["attractors"], same])
    keys = {r["lattice_key"] for r in rows}
    same = keys - {r["lattice_key"] for r in rows if r["same_set"] != "True"}
    return len(keys), len(same), body


# ----- Sphinx directives -------------------------------------------------------------------------


def _table(header: list[str], rows: list[list[str]], widths=None):
    from docutils import nodes

    table = nodes.table(classes=["paper-check"])
    group = nodes.tgroup(cols=len(header))
    table += group
    for w in widths or [10] * len(header):
        group += nodes.colspec(colwidth=w)
    head = nodes.thead()
    group += head
    body = nodes.tbody()
    group += body

    def row(cells, parent):
        r = nodes.row()
        for c in cells:
            entry = nodes.entry()
            entry += nodes.paragraph(text=str(c))
            r += entry
        parent += r

    row(header, head)
    for cells in rows:
        row(cells, body)
    return table


def _directives():
    from docutils import nodes
    from sphinx.util.docutils import SphinxDirective

    class _Base(SphinxDirective):
        has_content = False

        def load(self):
            self.env.note_dependency(str(CSV))
            self.env.note_dependency(str(META))
            return read_rows(), read_meta()

    class Provenance(_Base):
        def run(self):
            rows, meta = self.load()
            p = nodes.paragraph()
            p += nodes.Text("This page is generated from ")
            p += nodes.literal(text="docs/data/paper_check.csv")
            p += nodes.Text(", a snapshot of ")
            p += nodes.literal(text=meta["source"])
            p += nodes.Text(" of the pipeline run ")
            p += nodes.literal(text=meta["command"])
            p += nodes.Text(" with the config ")
            p += nodes.literal(text=meta["config"])
            where = f" at commit {meta['commit']}" if meta.get("commit") else ""
            p += nodes.Text(
                f" (scene {', '.join(meta['scenes'])}), on solver {meta['solver_version']}{where}, "
                f"{meta['date']}: {len(rows)} checks of {len({r['claim_id'] for r in rows})} claims "
                f"at {', '.join(sorted({r['resolution'] for r in rows}))}. Refresh it after a new "
                "run of that pipeline with "
            )
            p += nodes.literal(text=REFRESH.format(config=meta["config"]))
            p += nodes.Text(" and commit the two files under docs/data/.")
            return [p]

    class Summary(_Base):
        def run(self):
            rows, meta = self.load()
            total = counts(rows)
            kinds = shown_verdicts(rows)
            census = ""
            if has_census(rows):
                cells = {r["run_id"] for r in rows if r.get("census") in ("True", "true", "1")}
                runs = {r["run_id"] for r in rows}
                census = f" An attractor census exists for the cells of {len(cells)} of the {len(runs)} runs."
            out = [
                nodes.paragraph(
                    text=(
                        f"Solver {meta['solver_version']}, {meta['config']}: "
                        + ", ".join(f"{total[v]} {v}" for v in kinds)
                        + f" of {len(rows)} checks."
                        + census
                    )
                )
            ]
            figures = sorted({r["figure"] for r in rows}, key=lambda f: (len(f), f))
            body = []
            for fig in figures:
                c = counts([r for r in rows if r["figure"] == fig])
                body.append([fig, *(str(c[v]) for v in kinds), str(sum(c.values()))])
            body.append(["all", *(str(total[v]) for v in kinds), str(len(rows))])
            widths = [10] + [14 if ":" in v or v == "not computed" else 10 for v in kinds] + [10]
            out.append(_table(["figure", *kinds, "checks"], body, widths))
            return out

    class Claims(_Base):
        def run(self):
            rows, _ = self.load()
            seen, body = set(), []
            for r in rows:
                if r["claim_id"] in seen:
                    continue
                seen.add(r["claim_id"])
                case = f"{cell_text(r)}, {r['ic']}"
                body.append([r["claim_id"], f"{r['figure']} {r['panel']}".strip(), r["quote"], case])
            return [_table(["claim", "figure", "the paper says", "case"], body, [16, 12, 44, 28])]

    class Table(_Base):
        def run(self):
            rows, _ = self.load()
            body = [
                [
                    r["claim_id"],
                    r["quantity"],
                    r["expected"],
                    r["measured"] or "–",
                    verdict_text(r),
                    r["status"] + (f" (t = {_num(r['t_reached'])})" if r["t_reached"] else ""),
                ]
                for r in rows
            ]
            return [
                _table(
                    ["claim", "quantity", "expected", "measured", "verdict", "status"],
                    body,
                    [18, 12, 24, 22, 12, 12],
                )
            ]

    class Sets(_Base):
        def run(self):
            self.env.note_dependency(str(SETS))
            n, same, body = lattice_rows(read_rows(SETS) if SETS.exists() else [])
            if not body:
                return [nodes.paragraph(text="This snapshot has no census of a cell on several lattices.")]
            head = nodes.paragraph(
                text=(
                    f"{n} cell{'s' * (n != 1)} censused on more than one lattice; the set of attractor kinds "
                    f"is the same on all of a cell's lattices for {same} of them."
                )
            )
            table = _table(
                ["cell", "lattice", "starts", "attractors (basin fraction; stability; z_center)", "same set"],
                body,
                [24, 14, 8, 46, 8],
            )
            return [head, table]

    return {
        "attractor-sets": Sets,
        "paper-check-provenance": Provenance,
        "paper-check-summary": Summary,
        "paper-check-claims": Claims,
        "paper-check-table": Table,
    }


def setup(app):
    for name, cls in _directives().items():
        app.add_directive(name, cls)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}


# ----- refreshing the snapshot -------------------------------------------------------------------


def refresh(results: Path, config: str, command: str, commit: str = "", data: Path = DATA) -> dict:
    """Copy ``results/tables/paper_check.csv`` (and ``attractor_sets.csv``, where the run has
    one) to ``data`` (docs/data/) and write its provenance."""
    table = results / "tables" / "paper_check.csv"
    rows = read_rows(table)
    ids = {r["run_id"] for r in rows if r["run_id"]}
    versions = set()
    outcomes = results / "tables" / "outcomes.csv"
    if outcomes.exists():
        versions = {
            r["solver_version"] for r in read_rows(outcomes) if r["run_id"] in ids and r.get("solver_version")
        }
    if len(versions) != 1:
        sys.exit(f"the runs of {table} carry solver versions {sorted(versions)}: expected exactly one")
    data = Path(data)
    data.mkdir(exist_ok=True)
    shutil.copyfile(table, data / CSV.name)
    sets = results / "tables" / "attractor_sets.csv"
    if sets.exists():
        shutil.copyfile(sets, data / SETS.name)
    elif (data / SETS.name).exists():  # not of this run
        (data / SETS.name).unlink()
    meta = {
        "config": config,
        "scenes": sorted({r["scene"] for r in rows}),
        "solver_version": versions.pop(),
        "date": _dt.datetime.fromtimestamp(table.stat().st_mtime, _dt.timezone.utc).strftime("%Y-%m-%d"),
        "source": "results/tables/paper_check.csv",
        "command": command,
        "commit": commit,
        "counts": counts(rows),
        "attractor_sets": sets.exists(),
    }
    (data / META.name).write_text(json.dumps(meta, indent=2) + "\n")
    return meta


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description="Refresh docs/data/paper_check.csv from a pipeline run.")
    ap.add_argument("results", type=Path, help="the pipeline's results folder")
    ap.add_argument("--config", default="config/config.yaml", help="the config that pipeline ran")
    ap.add_argument("--command", default="snakemake --cores 2", help="how that pipeline was run")
    ap.add_argument("--commit", default="", help="the commit it ran (default: not stated)")
    a = ap.parse_args(argv)
    meta = refresh(a.results, a.config, a.command, a.commit)
    print(json.dumps(meta, indent=2))


if __name__ == "__main__":
    main()
