"""The sweep explorer (solver.study.explore, ``python -m solver explore``) on a tiny synthetic
sweep: the pages and per-run files it writes (fast), and the page in a real Chromium driven by
Playwright (``-m browser``; skipped with the reason where Chromium or Playwright is missing).

Browser test: ``pip install -e ".[browser]" && apt-get install -y chromium`` then
``python -m pytest -m browser tests/test_explorer.py`` (docs/user-guide/explorer.md).
"""

import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from synthetic_sweep import make_results

from solver.cli import case_from_args, main
from solver.study.explore import build_explorer, case_line, decimate

CONFIG = {
    "simulator": "synthetic:synthetic_simulate",
    "defaults": {"n_chord": 4, "n_span": 4, "t_end": 30.0, "output_every": 2},
    "scenes": {
        "grid": {
            "kind": "zasymm_mosaic",
            "description": "tiny grid",
            "fixed": {"bc": "FFFF", "chi": 1.0},
            "axes": {"R1": [0.1, 1.0], "T0": [0.2, 0.5], "ic": ["skewed", "symmetric"]},
        },
        "detail": {
            "kind": "detail",
            "description": "one ok, one not converged, one error run",
            "points": [
                {"R1": 0.1, "T0": 0.2},
                {"R1": 0.1, "T0": 0.2, "max_iter": 1},
                {"R1": 0.1, "T0": 0.2, "max_iter": 2},
            ],
        },
        "m": {"kind": "movie", "fixed": {"R1": 0.1, "T0": 0.2}, "axes": {"ic": ["skewed"]}},
    },
}
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


@pytest.fixture(scope="module")
def explorer(tmp_path_factory):
    """(results folder, sweep, index page) of CONFIG, with a stand-in movie file for scene m."""
    res = tmp_path_factory.mktemp("explore") / "results"
    sweep = make_results(CONFIG, res)
    rid = sweep.scenes["m"].runs[0].run_id
    (res / "movies" / "m").mkdir(parents=True)
    (res / "movies" / "m" / f"{rid}.mp4").write_bytes(b"\0" * 64)  # only its presence is read
    index = build_explorer(res, config=CONFIG, progress=lambda *a: None)
    return res, sweep, index


def _grid_data(page: Path) -> dict:
    m = re.search(r"window\.MFX_DATA = (\{.*?\});</script>", page.read_text(), re.S)
    return json.loads(m.group(1))


def _run_file(res: Path, rid: str) -> dict:
    text = (res / "explorer" / "runs" / f"{rid}.js").read_text()
    return json.loads(text[text.index(",") + 1 : text.rindex(")")])


def test_case_line_reproduces_the_run_id(explorer):
    _, sweep, _ = explorer
    for rid, case in sweep.runs.items():
        line = case_line(case.to_dict(), out=f"{rid}.zarr")
        assert line.startswith("python -m solver run ") and line.endswith(f"--out {rid}.zarr")
        args = line.split()[4:-2]
        assert case_from_args(args).run_id == rid, line
    case = next(iter(sweep.runs.values())).replace(R1=10**-0.5, T0=10**-0.25)
    assert "R1=10^-0.5 T0=10^-0.25" in case_line(case.to_dict())


def test_decimate_keeps_the_envelope():
    t = np.linspace(0, 100, 20001)
    y = np.sin(7 * t) * np.exp(-0.01 * t)
    y[5] = np.nan
    k = decimate(t, y, 600)
    assert len(k) <= 605 and 5 not in k and k[-1] == len(t) - 1
    assert np.isclose(y[k].max(), np.nanmax(y)) and np.isclose(y[k].min(), np.nanmin(y))
    assert len(decimate(t[:100], y[:100], 600)) == 99  # short series: every finite sample


def test_pages_and_run_files(explorer):
    res, sweep, index = explorer
    assert index == res / "explorer" / "index.html"
    text = index.read_text()
    for name in CONFIG["scenes"]:
        assert f'href="{name}.html"' in text
    grid = _grid_data(res / "explorer" / "grid.html")
    assert (grid["x"], grid["y"]) == ("R1", "T0") and grid["selectors"] == ["ic"]
    assert set(grid["filters"]) == {"bc", "ic", "nu", "chi"} and grid["fixed"]["bc"] == ["FFFF"]
    assert len(grid["runs"]["id"]) == 8 and set(grid["runs"]["status"]) == {"ok"}
    assert "long_time" in grid["colour_by"] and "type" in grid["colour_by"]
    detail = _grid_data(res / "explorer" / "detail.html")
    assert sorted(detail["runs"]["status"]) == ["error", "not_converged", "ok"]
    assert detail["labels"]["point"][0] == "R1=10^-1, T0=0.2, max_iter=40"
    movie = _grid_data(res / "explorer" / "m.html")["movies"]
    rid = sweep.scenes["m"].runs[0].run_id
    assert movie == {rid: f"../movies/m/{rid}.mp4"}
    # one file a run, never a whole store: series decimated, frames quantized
    for rid in sweep.runs:
        body = _run_file(res, rid)
        assert body["id"] == rid and body["row"]["status"] in ("ok", "not_converged", "error")
        assert (res / "explorer" / "runs" / f"{rid}.js").stat().st_size < 100_000
        if body["row"]["status"] == "error":
            assert "series" not in body and "frames" not in body
            continue
        assert body["series"]["n"] >= 10 and len(body["frames"]["t"]) <= 40
        assert len(body["snapshots"]["t"]) == len(body["snapshots"]["z_span"]) <= 8


def test_rebuild_reuses_run_files(explorer, tmp_path):
    res, sweep, _ = explorer
    copy = tmp_path / "results"
    shutil.copytree(res, copy)
    runs = copy / "explorer" / "runs"
    before = {p.name: p.stat().st_mtime_ns for p in runs.glob("*.js")}
    lines = []
    build_explorer(copy, scene="grid", config=CONFIG, progress=lines.append)
    assert "(0 run files written)" in lines[-1]
    assert {p.name: p.stat().st_mtime_ns for p in runs.glob("*.js")} == before


def test_cli_explore_writes_without_opening(explorer, tmp_path, capsys):
    res, _, _ = explorer
    cfg = tmp_path / "config.yaml"
    import yaml

    cfg.write_text(yaml.safe_dump(CONFIG))
    out = tmp_path / "pages"
    assert (
        main(["explore", str(res), "--scene", "grid", "--config", str(cfg), "--out", str(out), "--no-open"])
        == 0
    )
    assert (out / "grid.html").exists() and (out / "runs").is_dir()
    assert main(["explore", str(res), "--scene", "nope", "--config", str(cfg), "--no-open"]) == 2
    assert "no scene 'nope'" in capsys.readouterr().err


# ----- in a real browser -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser():
    """A headless Chromium (the Debian package) driven by Playwright; skips with the reason."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("Playwright for Python is not installed: pip install -e '.[browser]'")
    if not Path(CHROMIUM).exists():
        pytest.skip(f"Chromium not found at {CHROMIUM}: apt-get install -y chromium (or set CHROMIUM=path)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


def _open(browser, page_path: Path):
    page = browser.new_page(viewport={"width": 1500, "height": 1100})
    problems = []
    page.on(
        "console", lambda m: problems.append(f"console {m.type}: {m.text}") if m.type == "error" else None
    )
    page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
    page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url}"))
    page.goto(page_path.as_uri())
    page.wait_for_function("document.body.dataset.mfxReady === '1'", timeout=30_000)
    return page, problems


def _click_cell(page, rid: str):
    """Click the cell of run ``rid`` on the grid's canvas (where its scales put it)."""
    xy = None
    for _ in range(50):  # the position once the layout has settled
        new = page.evaluate("(id) => MFX.cellCenter(id)", rid)
        if new is not None and new == xy:
            break
        xy = new
        page.wait_for_timeout(50)
    assert xy is not None, f"cell of {rid} not on the grid"
    # a click that lands while the page redraws the grid after the previous selection is lost
    # (Bokeh re-renders the canvas): click again, a few times, before calling it a failure
    for attempt in range(5):
        page.mouse.click(xy["x"], xy["y"])
        try:
            page.wait_for_function("(id) => document.body.dataset.mfxRun === id", arg=rid, timeout=3_000)
            return
        except Exception:
            if attempt == 4:
                raise
            xy = page.evaluate("(id) => MFX.cellCenter(id)", rid)


def _lengths(page) -> dict:
    return page.evaluate(
        """() => { const out = {};
        const get = (n) => Bokeh.documents.map((d) => d.get_model_by_name(n)).find((m) => m);
        for (const n of ["grid_src", "zc_src", "za_src", "ms_src", "mc_src", "surf_src"])
          out[n] = get(n).data[n.startsWith("grid") ? "id" : (n.startsWith("z") ? "t" : "xs")].length;
        return out; }"""
    )


@pytest.mark.browser
def test_browser_select_a_cell(explorer, browser):
    res, sweep, _ = explorer
    page, problems = _open(browser, res / "explorer" / "grid.html")
    assert _lengths(page)["grid_src"] == 4  # R1 x T0 at the first ic
    # a cell of the other ic: switch the selector (a filter), then click it on the canvas
    target = next(
        r for r in sweep.scenes["grid"].runs if r.coords["ic"] == "symmetric" and r.coords["R1"] == 1.0
    )
    page.select_option("#mfx-sel-ic", label="symmetric")
    _click_cell(page, target.run_id)
    n = _lengths(page)
    assert n["zc_src"] >= 10 and n["za_src"] == n["zc_src"], n  # z_center(t), log10 z_asymm(t)
    assert n["ms_src"] == n["mc_src"] >= 2 and n["surf_src"] == 16, n  # snapshots; 4 x 4 panels
    head = page.inner_text("#mfx-run-head")
    assert target.run_id in head and "status ok" in head and "ic = symmetric" in head
    line = page.input_value("#mfx-case")
    assert case_from_args(line.split()[4:-2]).run_id == target.run_id
    outcome = page.inner_text("#mfx-outcome")
    assert "long_time" in outcome and "stability" in outcome
    # the 3-D shape follows the slider
    page.eval_on_selector("#mfx-slider", "(el) => { el.value = '0'; el.dispatchEvent(new Event('input')); }")
    assert "t = 0 " in page.inner_text("#mfx-slider-row")
    assert problems == [], problems
    page.close()


@pytest.mark.browser
def test_browser_failed_run_and_movie(explorer, browser):
    res, sweep, _ = explorer
    page, problems = _open(browser, res / "explorer" / "detail.html")
    failed = next(r for r in sweep.scenes["detail"].runs if r.case.max_iter == 1)
    _click_cell(page, failed.run_id)
    head = page.inner_text("#mfx-run-head")
    assert "not_converged" in head and "quasi-Newton did not converge" in head
    errored = next(r for r in sweep.scenes["detail"].runs if r.case.max_iter == 2)
    _click_cell(page, errored.run_id)
    assert "status error" in page.inner_text("#mfx-run-head")
    assert _lengths(page)["zc_src"] == 0
    page.close()
    assert problems == [], problems
    page, problems = _open(browser, res / "explorer" / "m.html")
    rid = sweep.scenes["m"].runs[0].run_id
    _click_cell(page, rid)
    assert page.get_attribute("#mfx-video", "src") == f"../movies/m/{rid}.mp4"
    page.close()
