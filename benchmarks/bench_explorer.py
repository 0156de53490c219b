"""How fast the sweep explorer opens in Chromium, by the browser's own clock.

Two cases:

* ``--results DIR [--scene NAME] [--config FILE]``: the explorer of real results (default: the
  largest time-domain scene of the config);
* ``--synthetic N``: a synthetic sweep of about N runs (tests/fixtures/synthetic_sweep.py, the
  synthetic simulator, 4 x 4 panels, one scene over R1 x T0 x bc x nu), built under ``--work``.

Each repeat opens the page in a fresh browser context (cold cache) and reads the Navigation
Timing entry (``responseEnd``, ``domContentLoadedEventEnd``, ``loadEventEnd``) and
``interactive``: the ``mfx-interactive`` performance mark, set two animation frames after the
grid was filled and its click handler attached; then it clicks a cell (its position from the
grid's scales) and times ``select_ms``, click to the run's plots and outcome drawn. All times in
ms from navigation start; one JSON line per case (median of the repeats, and all of them),
printed and appended to benchmarks/bench_explorer.jsonl.

    python benchmarks/bench_explorer.py --results /tmp/base/results
    python benchmarks/bench_explorer.py --synthetic 2000 --work /tmp/bench_explorer

Chromium from the OS (``apt-get install chromium``), Playwright for Python
(``pip install -e ".[browser]"``); never ``playwright install``.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "fixtures"))

from jsonl import commit, emit, open_out  # noqa: E402

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]

_TIMING = """() => {
  const n = performance.getEntriesByType("navigation")[0];
  const m = performance.getEntriesByName("mfx-interactive")[0];
  return { responseEnd: n.responseEnd, domContentLoaded: n.domContentLoadedEventEnd,
           load: n.loadEventEnd, interactive: m ? m.startTime : null,
           transfer_bytes: n.decodedBodySize, cells: MFX.state.visible.length };
}"""


def measure(page_path: Path, repeats: int, chromium: str) -> dict:
    from playwright.sync_api import sync_playwright

    runs = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        for _ in range(repeats):
            ctx = browser.new_context(viewport={"width": 1600, "height": 1100})
            page = ctx.new_page()
            errors = []
            page.on("console", lambda m, e=errors: e.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda x, e=errors: e.append(str(x)))
            page.goto(page_path.as_uri())
            page.wait_for_function("document.body.dataset.mfxReady === '1'", timeout=60_000)
            res = page.evaluate(_TIMING)
            rid = page.evaluate(
                "MFX_DATA.runs.id[MFX.state.visible[Math.floor(MFX.state.visible.length / 2)]]"
            )
            xy = None
            for _ in range(50):
                new = page.evaluate("(id) => MFX.cellCenter(id)", rid)
                if new == xy:
                    break
                xy = new
                page.wait_for_timeout(50)
            t0 = page.evaluate("performance.now()")
            page.mouse.click(xy["x"], xy["y"])
            page.wait_for_function("(id) => document.body.dataset.mfxRun === id", arg=rid, timeout=60_000)
            t1 = page.evaluate(f"performance.getEntriesByName('mfx-run-{rid}')[0].startTime")
            res["select_ms"] = t1 - t0
            res["console_errors"] = len(errors)
            runs.append(res)
            ctx.close()
        version = browser.version
        browser.close()
    keys = ["responseEnd", "domContentLoaded", "load", "interactive", "select_ms"]
    med = {k: round(statistics.median(r[k] for r in runs), 1) for k in keys}
    return {
        **med,
        "cells_shown": runs[0]["cells"],
        "page_bytes": page_path.stat().st_size,
        "console_errors": max(r["console_errors"] for r in runs),
        "repeats": [{k: round(r[k], 1) for k in keys} for r in runs],
        "chromium": version,
    }


def largest_scene(config) -> str:
    from solver.study.scenes import Sweep, load_config

    sweep = Sweep(load_config(config))
    cands = [(len(s.runs), n) for n, s in sweep.scenes.items() if not s.eigen and s.kind != "paper_check"]
    return max(cands)[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", help="a results folder of the workflow")
    ap.add_argument("--scene", help="scene to open (default: the largest time-domain scene)")
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--synthetic", type=int, help="a synthetic sweep of about this many runs instead")
    ap.add_argument("--work", help="where the synthetic sweep and the pages go (default: a temporary folder)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--chromium", default=os.environ.get("CHROMIUM", "/usr/bin/chromium"))
    ap.add_argument("--out", default=str(HERE / "bench_explorer.jsonl"), help="JSON lines appended here")
    args = ap.parse_args(argv)
    from solver.study.explore import build_scene

    work = Path(args.work or tempfile.mkdtemp(prefix="bench_explorer_"))
    if args.synthetic:
        from synthetic_sweep import large_config, make_results

        cfg = large_config(args.synthetic)
        results = work / "results"
        t0 = time.perf_counter()
        sweep = make_results(cfg, results)
        t_make = time.perf_counter() - t0
        scene, config, case = "big", cfg, f"synthetic {len(sweep.runs)} runs"
    else:
        if not args.results:
            ap.error("give --results DIR or --synthetic N")
        results, config = Path(args.results), args.config
        scene = args.scene or largest_scene(config)
        case, t_make = f"results {results}", None
    t0 = time.perf_counter()
    page = build_scene(scene, results, config, out=work / "explorer", progress=lambda *a: None)
    t_build = time.perf_counter() - t0
    res = {
        "bench": "explorer_open",
        "case": case,
        "scene": scene,
        "build_s": round(t_build, 2),
        "make_s": None if t_make is None else round(t_make, 1),
        **measure(page, args.repeats, args.chromium),
        "host": platform.node(),
        "load_avg": os.getloadavg()[0],
        "commit": commit(),
        "date": time.strftime("%Y-%m-%d %H:%M"),
    }
    out = open_out(args.out)
    emit(res, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
