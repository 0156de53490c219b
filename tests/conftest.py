"""Shared test setup: the synthetic simulator in tests/fixtures is importable as ``synthetic``,
in the test process and in the Snakemake jobs it starts (``simulator: synthetic:synthetic_simulate``)."""

import os
import sys
from pathlib import Path

FIXTURES = str(Path(__file__).resolve().parent / "fixtures")
if FIXTURES not in sys.path:
    sys.path.insert(0, FIXTURES)
if FIXTURES not in os.environ.get("PYTHONPATH", "").split(os.pathsep):
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (FIXTURES, os.environ.get("PYTHONPATH")) if p)
