"""The package's import graph: no cycles, and the layers of the design notes (DESIGN.md, "Layers").

Walks solver/**/*.py with ast (no imports executed): every ``import solver.x``, ``from solver.x
import y``, ``from . import y`` and ``from .x import y`` at module level *and* inside functions
(a function-level import is still an edge: it only hides a circle until the call). An edge goes
to the module named, and for ``from pkg import name`` to the submodule ``pkg.name`` when that is
a module of the package. Packages' ``__init__`` modules are nodes of their own. The command
line (FRONT_ENDS) is a front end above both layers and may import the study layer.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "solver"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py")) if "__pycache__" not in p.parts}


def _resolve(mod: str, is_pkg: bool, level: int, target: str | None) -> str:
    """The absolute name of a relative import ``from {'.' * level}{target} import ...`` in ``mod``."""
    base = mod.split(".")
    if not is_pkg:
        base = base[:-1]
    if level > 1:
        base = base[: len(base) - (level - 1)]
    return ".".join(base + ([target] if target else []))


def imports_of(mod: str, path: Path, known: set[str]) -> set[str]:
    """Modules of the package that ``mod`` imports anywhere in its body."""
    tree = ast.parse(path.read_text(), filename=str(path))
    is_pkg = path.name == "__init__.py"
    out: set[str] = set()

    def add(name: str) -> None:
        # the longest prefix that is a module of the package (solver.a.b.c -> solver.a.b)
        parts = name.split(".")
        for k in range(len(parts), 0, -1):
            cand = ".".join(parts[:k])
            if cand in known:
                out.add(cand)
                return

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name == "solver" or a.name.startswith("solver."):
                    add(a.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                target = _resolve(mod, is_pkg, node.level, node.module)
            elif node.module and (node.module == "solver" or node.module.startswith("solver.")):
                target = node.module
            else:
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                if sub in known:
                    out.add(sub)
                else:
                    add(target)
    out.discard(mod)
    return out


def graph() -> dict[str, set[str]]:
    mods = modules()
    known = set(mods)
    return {m: imports_of(m, p, known) for m, p in mods.items()}


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(g.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def _edges_within(g, comp):
    return sorted(f"{a} -> {b}" for a in comp for b in g[a] if b in comp)


def test_walker_sees_relative_and_function_level_imports():
    known = {"solver", "solver.case", "solver.study", "solver.study.scenes", "solver.study.cost"}
    src = (
        "from . import cost\nfrom .. import case as _c\nimport solver.case\n"
        "def f():\n    from .scenes import ConfigError\n"
    )
    p = ROOT / "tests" / "_import_probe.py"
    try:
        p.write_text(src)
        got = imports_of("solver.study.paper_check", p, known)
    finally:
        p.unlink()
    assert got == {"solver.study.cost", "solver.case", "solver.study.scenes"}
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycles():
    g = graph()
    assert "solver.study.scenes" in g and "solver.case" in g
    found = cycles(g)
    assert not found, "import cycles:\n" + "\n".join(
        f"  {', '.join(c)}: {'; '.join(_edges_within(g, c))}" for c in found
    )


#: the command line (``python -m solver``): a front end above both layers, like the workflow
#: (its ``scene`` and ``movie`` commands import the study layer inside the command only)
FRONT_ENDS = ("solver.cli", "solver.__main__")


def _study(m: str) -> bool:
    return m == "solver.study" or m.startswith("solver.study.")


def test_solver_core_never_imports_the_study_layer():
    """solver/*.py and solver/fluid/ (the core) never import solver.study, also not inside a
    function; the command line is the one front end allowed to (FRONT_ENDS)."""
    g = graph()
    core = [m for m in g if not _study(m) and m not in FRONT_ENDS]
    assert "solver.case" in core and "solver.fluid.lattice" in core and "solver.steady" in core
    bad = sorted(f"{m} -> {t}" for m in core for t in g[m] if _study(t))
    assert not bad, "the solver core imports the study layer: " + "; ".join(bad)
