"""JSON-lines output of the benchmark scripts: one result per line, on stdout and appended to
an optional file (the ``--out FILE`` of each script)."""

import json
import subprocess
from pathlib import Path


def open_out(path):
    """The file to append results to, or None."""
    return open(path, "a") if path else None


def emit(res: dict, out=None) -> None:
    """Print one result as a JSON line (flushed) and append it to ``out`` if given."""
    line = json.dumps(res, default=str)
    print(line, flush=True)
    if out:
        out.write(line + "\n")
        out.flush()


def commit() -> str:
    """The short hash of the checkout the benchmarks run from (recorded with each result),
    with ``-dirty`` when tracked files under solver/, benchmarks/ or studies/ differ from it: a result
    measured on uncommitted code then says so instead of naming the commit before it."""
    cwd = Path(__file__).parent
    head = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=cwd
    ).stdout.strip()
    dirty = (
        subprocess.run(
            ["git", "diff", "--quiet", "HEAD", "--", "../solver", ".", "../studies"], cwd=cwd
        ).returncode
        != 0
    )
    return f"{head}-dirty" if head and dirty else head
