"""The documentation agrees with the code: the Model page's defaults table is Case's defaults, the
cost-model table is the cost model's constants, no page is too long, and every relative link
(Markdown links and ``{repo}`` links of README.md and docs/) points to an existing file, and so does
every path under docs/, studies/ or benchmarks/ that a comment, docstring, config comment or page
names.

Fast and without Sphinx: the pages are read as text (``python -m pytest tests/test_docs.py``).
"""

from __future__ import annotations

import ast
import dataclasses
import re
import subprocess
from pathlib import Path

import pytest

from solver.case import Case

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
README = ROOT / "README.md"
PAGES = sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts)
MAX_PAGE = 25_000  # bytes
MAX_README = 12_000

_TABLE_ROW = re.compile(r"^\|\s*`([A-Za-z_][A-Za-z0-9_]*)`\s*\|\s*`([^`]*)`\s*\|")
_MD_LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^()\s]+)\)")
_REPO_LINK = re.compile(r"(?<!`)\{repo\}`([^`\n]+)`")
_FENCE = re.compile(r"^(```|~~~)")
_INLINE_CODE = re.compile(r"(\{[a-z:-]+\})?`[^`\n]*`")  # code spans, and {role}`...`

#: where the code, the configs and the studies name repository paths in their text
SOURCES = ("solver", "tests", "config", "workflow", "Snakefile", "studies", "benchmarks", "docs", "README.md")
_SOURCE_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".smk", ".toml", ".sh", ".js", ".html", ".css", ".cfg"}
#: written by a build, not part of the repository
GENERATED = ("docs/_build",)
# a path under docs/, studies/ or benchmarks/, not inside a URL or after "rev:" (lookbehind);
# patterns (studies/<topic>/README.md, benchmarks/*.py, f"studies/{name}") are matched whole and
# skipped by _PATTERN
_PATH_REF = re.compile(r"(?<![\w./:~$-])((?:docs|studies|benchmarks)/[\w./*?{}<>\[\]$-]*[\w/*?}>\]])")
_PATTERN = re.compile(r"[*?{}<>\[\]$]")
_GIT_SHOW = re.compile(r"git show [^\s:`'\"]+:([\w./-]+)")


def _section(text: str, heading: str) -> str:
    """The text of the section under ``heading`` (up to the next heading of the same level)."""
    m = re.search(rf"^(#+) {re.escape(heading)}\s*$", text, re.M)
    assert m, f"no section {heading!r}"
    level = len(m.group(1))
    rest = text[m.end() :]
    end = re.search(rf"^#{{1,{level}}} ", rest, re.M)
    return rest[: end.start()] if end else rest


def _table(text: str) -> dict[str, object]:
    """`name` | `python literal` | ... rows of the Markdown tables in ``text``."""
    rows = {}
    for line in text.splitlines():
        m = _TABLE_ROW.match(line)
        if m:
            rows[m.group(1)] = ast.literal_eval(m.group(2))
    return rows


def _prose(text: str) -> str:
    """``text`` without fenced code blocks (links there are examples, not links)."""
    out, fenced = [], False
    for line in text.splitlines():
        if _FENCE.match(line.strip()):
            fenced = not fenced
            continue
        if not fenced:
            out.append(line)
    return "\n".join(out)


def test_the_model_page_lists_every_case_default_as_the_code_has_it():
    table = _table(_section((DOCS / "model" / "index.md").read_text(), "Defaults"))
    fields = {f.name: f.default for f in dataclasses.fields(Case)}
    assert set(table) == set(fields), (
        f"missing from the table: {sorted(set(fields) - set(table))}; "
        f"not Case fields: {sorted(set(table) - set(fields))}"
    )
    wrong = {k: (v, fields[k]) for k, v in table.items() if v != fields[k] or type(v) is not type(fields[k])}
    assert not wrong, f"documented default != Case default (doc, code): {wrong}"


def test_the_cost_model_table_states_the_code_s_constants():
    from solver.study.cost import COST

    table = _table(_section((DOCS / "user-guide" / "running.md").read_text(), "The cost model"))
    assert {"seconds_per_interaction", "seconds_per_point2", "iterations_per_step"} <= set(table)
    unknown = sorted(set(table) - set(COST))
    assert not unknown, f"documented constants the cost model does not have: {unknown}"
    wrong = {k: (v, COST[k]) for k, v in table.items() if v != COST[k]}
    assert not wrong, f"documented constant != the cost model's (doc, code): {wrong}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_page_is_over_25_kb(page):
    assert page.stat().st_size <= MAX_PAGE, f"{page.relative_to(ROOT)}: {page.stat().st_size} bytes"


def test_readme_is_at_most_12_kb():
    assert README.stat().st_size <= MAX_README, README.stat().st_size


def _links(page: Path) -> list[tuple[str, Path]]:
    """(link text, target) of every relative link of a page."""
    text = _prose(page.read_text())
    out = []
    for target in _MD_LINK.findall(_INLINE_CODE.sub("", text)):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue  # a URL, mailto:, or an anchor in the same page
        path = target.split("#", 1)[0]
        if path:
            out.append((target, (page.parent / path).resolve()))
    for target in _REPO_LINK.findall(text):
        m = re.match(r"^.*<([^<>]+)>$", target)
        path = (m.group(1) if m else target).split("#", 1)[0].rstrip("/")
        out.append((target, (ROOT / path).resolve()))
    return out


@pytest.mark.parametrize("page", [README, *PAGES], ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_points_to_an_existing_file(page):
    missing = [t for t, p in _links(page) if not p.exists()]
    assert not missing, f"{page.relative_to(ROOT)}: links to missing files: {missing}"


def test_the_paper_page_has_its_snapshot():
    """The generated page's data: the committed snapshot of the pipeline's paper-check table, in
    the columns the pipeline writes (with the census columns where it had a census), with its
    provenance."""
    import csv
    import json

    from solver.study.paper_check import table_columns

    with open(DOCS / "data" / "paper_check.csv", newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    assert reader.fieldnames in (table_columns(), table_columns(census=True)) and rows
    meta = json.loads((DOCS / "data" / "paper_check.json").read_text())
    assert {"config", "solver_version", "date", "command"} <= set(meta)
    assert sum(meta["counts"].values()) == len(rows)


def _source_files() -> list[Path]:
    """The text files under SOURCES that git tracks (not yet added work in progress is not
    checked); outside a git checkout every file there."""
    try:
        out = subprocess.run(
            ["git", "ls-files", "-z", "--", *SOURCES], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout
        files = [ROOT / f for f in out.split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = [p for s in SOURCES for p in ((ROOT / s).rglob("*") if (ROOT / s).is_dir() else [ROOT / s])]
    return sorted(
        p
        for p in files
        if p.is_file() and "_build" not in p.parts and (p.suffix in _SOURCE_SUFFIXES or p.name == "Snakefile")
    )


def _missing_paths(path: Path) -> list[str]:
    """'file:line: path' for every path ``path``'s text names that does not exist. A removed file
    may be named where the same file says how to get it back (``git show <rev>:<path>``)."""
    text = path.read_text(errors="replace")
    restorable = {p.rstrip(".") for p in _GIT_SHOW.findall(text)}
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        for ref in _PATH_REF.findall(line):
            if _PATTERN.search(ref) or ref in restorable or ref.startswith(GENERATED):
                continue
            if not (ROOT / ref).exists():
                out.append(f"{path.relative_to(ROOT)}:{i}: {ref}")
    return out


def test_every_path_the_sources_name_exists():
    """A docs/, studies/ or benchmarks/ path named in the code, tests, configs, workflow, studies,
    benchmarks or pages (e.g. ``docs/findings/<page>.md, "<section>"`` in a comment) exists: pages
    and experiments move, and the references must follow them."""
    files = _source_files()
    assert len(files) > 50, [str(f) for f in files]
    missing = [m for f in files for m in _missing_paths(f)]
    assert not missing, "paths named but not in the repository:\n" + "\n".join(missing)
