"""The figure kinds (solver.study.figures) on synthetic stores, drawn directly (no Snakemake): the
paper's conventions that the captions state -- colours per initial condition, hash marks, the
highlighted lines, z = 0 marks, the t / Delta z titles -- and labelled axes."""

import copy

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from synthetic import synthetic_dataset  # noqa: E402

from solver.store import write_store  # noqa: E402
from solver.study.figure_layout import layout_problems, log_axis  # noqa: E402
from solver.study.figures import (  # noqa: E402
    LOG_ZASYMM,
    LOG_ZCENTER,
    T_LABEL,
    ZC_MEAN,
    ZCENTER,
    draw_scene,
    format_value,
    math_value,
    stability_bracket,
)
from solver.study.outcomes import classify  # noqa: E402
from solver.study.scenes import Sweep  # noqa: E402

DEFAULTS = {"n_chord": 4, "n_span": 4, "t_end": 20.0, "output_every": 4}  # 51 stored times
GRID = {"R1": [0.1, 1.0], "T0": [0.3, 0.5]}
SCENES = {
    "mosaic": {"kind": "phase_mosaic", "fixed": {"ic": "skewed"}, "axes": GRID, "plot": {"n_snapshots": 5}},
    "zasymm": {"kind": "zasymm_mosaic", "axes": {**GRID, "ic": ["skewed", "symmetric"]}},
    "zasymm_one": {"kind": "zasymm_mosaic", "fixed": {"ic": "symmetric"}, "axes": GRID},
    "zcenter": {"kind": "zcenter_mosaic", "fixed": {"ic": "skewed"}, "axes": GRID},
    "detail": {
        "kind": "detail",
        "points": [{"R1": 0.1, "T0": 0.3}],
        "axes": {"ic": ["skewed", "symmetric"]},
        "plot": {"n_snapshots": 3, "n_overlay": 4, "colour_windows": 2},
    },
    "ic": {
        "kind": "ic_comparison",
        "fixed": {"R1": 0.1, "T0": 0.3},
        "axes": {"ic": ["skewed", "symmetric"]},
        "plot": {"times": [0.0, 5.0, 10.0]},
    },
    "stability": {
        "kind": "stability_map",
        # long enough to wrap to three lines over one panel: the title must not run into the axes
        "description": "chi = 1, nu = 0; symmetric IC, sigma = 1e-5, stop once growth/decay is measured; "
        "a description long enough to wrap to several lines",
        "axes": {"bc": ["FFFF"], **GRID},
        "plot": {"method": "time_domain"},
    },
    # eigen scenes: no runs; their lines' results are made up below (fake_lines)
    "eigen": {
        "kind": "stability_map",
        "axes": {"bc": ["FFFF", "FRFR"], "R1": [0.1, 1.0, 10.0], "T0": [0.3, 1.0, 3.0]},
    },
    "boundary": {
        "kind": "stability_boundary",
        "axes": {"bc": ["FFFF", "FRFR"], "R1": [10**-1.5, 10**-0.5, 10**0.5], "T0": [0.3, 1.0, 3.0]},
    },
}
CONFIG = {"defaults": DEFAULTS, "scenes": SCENES}
FAILED = {"R1": 1.0, "T0": 0.5, "ic": "skewed"}  # this run stops early: blank cells with its status


def zfunc(case):
    """A hump oscillating in time; the skewed start carries a decaying spanwise-antisymmetric part
    (z_asymm from ~1 down), the symmetric one a growing one from 1e-12."""
    lam = -0.5 if case.ic == "skewed" else 0.6

    def zf(t, a1, a2):
        hump = np.cos(0.5 * np.pi * a1) * np.cos(0.5 * np.pi * a2 / case.chi)
        eps = np.minimum((1.0 if case.ic == "skewed" else 1e-12) * np.exp(lam * t), 1.0)
        asym = np.sin(np.pi * a2 / case.chi) * np.cos(0.5 * np.pi * a1)
        amp = 0.1 * (1.0 + case.R1) * (1.0 + case.tensions[0])  # differs from cell to cell
        return amp * (1.0 + 0.3 * np.cos(0.7 * t + a1)) * (hump + eps * asym)

    return zf


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """(sweep, outcome table, run_id -> store) of CONFIG."""
    wd = tmp_path_factory.mktemp("figures")
    sweep = Sweep(copy.deepcopy(CONFIG))
    rows, stores = [], {}
    for rid, case in sweep.runs.items():
        t = np.arange(0.0, case.t_end + 1e-9, case.dt * case.output_every)
        failed = all(getattr(case, k) == v for k, v in FAILED.items())
        if failed:
            t = t[: len(t) // 3]
        ds = synthetic_dataset(
            case,
            zfunc(case),
            t=t,
            status="not_converged" if failed else "ok",
            stop_reason="failed" if failed else "t_end",
        )
        path = str(wd / f"{rid}.zarr")
        write_store(ds, path)
        rows.append(classify(path))
        stores[rid] = path
    return sweep, pd.DataFrame(rows), stores


def draw(study, name, out=None):
    sweep, table, stores = study
    return draw_scene(sweep.scenes[name].spec(), table, stores.get, out=out)


def texts(fig):
    return [t.get_text() for t in fig.findobj(matplotlib.text.Text)]


def lines(fig, gid_prefix):
    return [
        ln for ln in fig.findobj(matplotlib.lines.Line2D) if str(ln.get_gid() or "").startswith(gid_prefix)
    ]


def same_colour(a, b):
    return np.allclose(mcolors.to_rgba(a), mcolors.to_rgba(b))


def test_value_labels():
    assert format_value("R1", 10**-0.5) == "R1=10^-0.5" and format_value("nu", 0.0) == "nu=0.0"
    assert math_value("R1", 10**-0.5) == "$R_1 = 10^{-0.5}$" and math_value("T0", 1.0) == "$T_0 = 1$"
    assert math_value("nu", 0.5) == r"$\nu = 0.5$" and math_value("ic", "skewed") == "ic=skewed"


def test_zasymm_mosaic_pairs_colours_and_hash_marks(study, tmp_path):
    fig = draw(study, "zasymm", out=None)
    black, purple = lines(fig, "z_asymm:skewed"), lines(fig, "z_asymm:symmetric")
    assert len(black) == 3 and len(purple) == 4  # one skewed run failed
    assert all(same_colour(ln.get_color(), "black") for ln in black)
    assert all(same_colour(ln.get_color(), "purple") for ln in purple)
    # a pair of plots per cell: the two initial conditions never share an axes
    assert not {id(ln.axes) for ln in black} & {id(ln.axes) for ln in purple}
    assert len({id(ln.axes) for ln in black + purple}) == 7
    # green and orange hash marks at -7 and 0, one of each per pair, across the pair's left edge
    for level, col in ((-7, "green"), (0, "orange")):
        marks = lines(fig, f"hash:{level}")
        assert len(marks) == 4 and all(same_colour(m.get_color(), col) for m in marks)
        assert all(
            np.allclose(m.get_ydata(), level) and min(m.get_xdata()) < 0 < max(m.get_xdata()) for m in marks
        )
    axes = [ax for ax in fig.axes if ax.lines]
    lo, hi = axes[0].get_ylim()
    assert lo < -7 and hi > 0 and all(ax.get_ylim() == (lo, hi) for ax in axes)  # one scale
    labels = texts(fig)
    assert LOG_ZASYMM in [ax.get_ylabel() for ax in fig.axes]
    assert T_LABEL in [ax.get_xlabel() for ax in fig.axes]
    assert "$R_1 = 10^{-1}$" in labels and "$T_0 = 0.5$" in labels
    assert any(s.startswith("not_converged") for s in labels)
    assert {"skewed initial condition (asymmetric)", "symmetric initial condition"} <= set(labels)
    fig.savefig(tmp_path / "zasymm.png")
    plt.close(fig)
    assert_not_blank(tmp_path / "zasymm.png")


def test_zasymm_mosaic_fixed_ic_colour_from_the_store(study):
    """ic fixed by the scene (not a coordinate): still purple for the symmetric start."""
    fig = draw(study, "zasymm_one")
    drawn = lines(fig, "z_asymm:symmetric")
    assert len(drawn) == 4 and all(same_colour(ln.get_color(), "purple") for ln in drawn)
    plt.close(fig)


def test_phase_mosaic_snapshots_surface_and_zero_marks(study, tmp_path):
    fig = draw(study, "mosaic")
    red, blue = lines(fig, "midspan"), lines(fig, "midchord")
    assert len(red) == len(blue) == 3  # the 3-D surfaces' highlighted lines (one run failed)
    assert all(same_colour(ln.get_color(), "red") for ln in red)
    assert all(same_colour(ln.get_color(), "blue") for ln in blue)
    flat = [ax for ax in fig.axes if ax.name != "3d" and ax.lines]
    assert len(flat) == 6  # midspan and midchord axes of 3 cells
    for ax in flat:
        colours = [ln.get_color() for ln in ax.lines]
        snaps = [c for c in colours if not same_colour(c, "orange")]
        assert len(snaps) == 5  # n_snapshots, gray to red / blue at the last time
        assert same_colour(snaps[-1], "red") or same_colour(snaps[-1], "blue")
        orange = [ln for ln in ax.lines if same_colour(ln.get_color(), "orange")]
        if same_colour(snaps[-1], "blue"):  # midchord: z = 0 marked by small orange lines
            assert len(orange) == 2 and all(np.allclose(ln.get_ydata(), 0.0) for ln in orange)
        else:
            assert not orange
    titles = [ax.get_title() for ax in flat if ax.get_title()]
    assert len(titles) == 3 and all(r"$t\in[" in t and r"|z|_{\max}" in t for t in titles)
    labels = texts(fig)
    assert {"$R_1 = 10^{-1}$", "$R_1 = 1$", "$T_0 = 0.3$", "$T_0 = 0.5$"} <= set(labels)
    assert any(s.startswith("midspan") for s in labels) and any(s.startswith("midchord") for s in labels)
    assert any(s.startswith("not_converged") for s in labels)
    fig.savefig(tmp_path / "mosaic.png")
    plt.close(fig)
    assert_not_blank(tmp_path / "mosaic.png")


def test_zcenter_mosaic_labels(study):
    fig = draw(study, "zcenter")
    assert LOG_ZCENTER in [ax.get_ylabel() for ax in fig.axes]
    assert T_LABEL in [ax.get_xlabel() for ax in fig.axes]
    drawn = [ax for ax in fig.axes if ax.lines]
    assert len(drawn) == 3 and len({ax.get_ylim() for ax in drawn}) == 3  # each on its own range
    plt.close(fig)


def test_detail_labels_and_zero_marks(study):
    fig = draw(study, "detail")
    xl = [ax.get_xlabel() for ax in fig.axes]
    yl = [ax.get_ylabel() for ax in fig.axes]
    assert T_LABEL in xl and ZCENTER in yl and r"$\alpha_2$" in yl and ZC_MEAN in yl  # colourbar
    assert "$x$" in xl and "$y$" in xl and "$z$" in yl
    assert any(s.startswith(r"$t\in[") for s in xl)  # the colour plots' time windows
    green = [ln for ax in fig.axes for ln in ax.lines if same_colour(ln.get_color(), "green")]
    assert len(green) == 4  # the two window lines of each run's z_center(t)
    # z = 0 marks beside every midchord snapshot: the overlay and the 3 arrayed ones, per run
    orange = [ln for ax in fig.axes for ln in ax.lines if same_colour(ln.get_color(), "orange")]
    assert len(orange) == 2 * 2 * (1 + 3)
    plt.close(fig)


def test_ic_comparison_titles_t_and_delta_z(study):
    sweep, _, stores = study
    fig = draw(study, "ic")
    titles = [ax.get_title() for ax in fig.axes if ax.name == "3d"]
    assert len(titles) == 6
    assert [t.split("\n")[0] for t in titles[:3]] == ["$t$ = 0", "$t$ = 5", "$t$ = 10"]
    from solver.study.outcomes import open_run

    rid = sweep.scenes["ic"].runs[0].run_id
    z = open_run(stores[rid])["r"].sel(xyz="z").sel(t=5.0).values
    assert titles[1].split("\n")[1] == rf"$\Delta z$ = {np.ptp(z):.3g}"
    plt.close(fig)


def test_stability_map_axis_symbols(study):
    fig = draw(study, "stability")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "$R_1$" and ax.get_ylabel() == "$T_0$"
    plt.close(fig)


def fake_lines(spec, crit_of=lambda R1, bc: 0.94 + 0.04 * np.log10(R1) + 0.1 * (bc == "FRFR")):
    """Results of an eigen scene's lines as solver.study.stability_scene.compute_line gives
    them: stable above a critical T0 (0.9 ... 1.06 as the default config's), flutter below it;
    the R1 = 10 line of FRFR without a crossing (all unstable)."""
    out = {}
    for line in spec["lines"]:
        pts, crossings = [], []
        for pid, coords, cd in line["points"]:
            crit = crit_of(cd.get("R1", 1.0), cd.get("bc", "FFFF"))
            if cd.get("bc") == "FRFR" and cd.get("R1") == 10.0:
                crit = 100.0
            g = np.log10(crit / cd["T0"])
            pts.append(
                {"point_id": pid, "coords": coords, "value": cd["T0"], "status": "ok", "growth_rate": g,
                 "stability": "stable" if g < 0 else "unstable", "instability": None if g < 0 else "flutter",
                 "type": "stable" if g < 0 else "flutter"}
            )  # fmt: skip
        for a, b in zip(pts[:-1], pts[1:]):
            if a["growth_rate"] * b["growth_rate"] <= 0:
                cd = next(c for p, _, c in line["points"] if p == a["point_id"])
                crossings.append(
                    {"status": "ok", "critical": crit_of(cd.get("R1", 1.0), cd.get("bc", "FFFF")),
                     "crossing": "flutter", "coords": {k: v for k, v in a["coords"].items() if k != "T0"}}
                )  # fmt: skip
        out[line["id"]] = {"id": line["id"], "points": pts, "crossings": crossings}
    return out


def draw_eigen(study, name):
    from solver.study.stability_scene import crossing_table, point_table

    sweep, _, _ = study
    spec = sweep.scenes[name].spec()
    lines = fake_lines(spec)
    table = crossing_table(spec, lines) if spec["kind"] == "stability_boundary" else point_table(spec, lines)
    return draw_scene(spec, table, lambda rid: None, lines=lines)


def tick_labels(axis, which="both"):
    """(value, text, font size) of the labelled ticks of ``axis`` inside its view."""
    axis.axes.figure.canvas.draw()
    lo, hi = sorted(axis.get_view_interval())
    out = []
    for minor in [False, True] if which == "both" else [which == "minor"]:
        locs = axis.get_minorticklocs() if minor else axis.get_majorticklocs()
        labs = axis.get_minorticklabels() if minor else axis.get_majorticklabels()
        for v, lab in zip(locs, labs):
            if lo * (1 - 1e-9) <= v <= hi * (1 + 1e-9) and lab.get_text() and lab.get_visible():
                out.append((v, lab.get_text(), lab.get_fontsize()))
    return out


@pytest.mark.parametrize(
    "name", ["mosaic", "zasymm", "zasymm_one", "zcenter", "detail", "ic", "stability", "eigen", "boundary"]
)
def test_layout_no_clipped_legend_no_title_over_axes(study, name):
    """Measured with the renderer: every legend and text inside the figure, the (wrapped) title
    clear of every axes, its ticks and labels."""
    fig = draw_eigen(study, name) if name in ("eigen", "boundary") else draw(study, name)
    assert layout_problems(fig) == []
    plt.close(fig)


def test_layout_problems_sees_the_defects():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([1, 2], [1, 2], label="a long legend entry that cannot fit")
    fig.legend(loc="lower left", bbox_to_anchor=(0.6, 0.0))
    fig.suptitle("a title\nof three\nlines", y=0.98, va="top")
    problems = layout_problems(fig)
    assert any("legend past" in p for p in problems) and any("title over an axes" in p for p in problems)
    plt.close(fig)


def test_log_axis_labels_are_powers_of_ten_or_plain_numbers():
    fig, (a, b, c) = plt.subplots(1, 3)
    for ax, lim in ((a, (2e-4, 0.5)), (b, (0.93, 1.06)), (c, (0.02, 0.4))):
        ax.set_yscale("log")
        ax.set_ylim(*lim)
        log_axis(ax.yaxis)
    wide, narrow, mid = tick_labels(a.yaxis), tick_labels(b.yaxis), tick_labels(c.yaxis)
    assert [t for _, t, _ in wide] == ["$\\mathdefault{10^{" + str(k) + "}}$" for k in (-3, -2, -1)]
    assert [t for _, t, _ in narrow] == ["0.95", "1", "1.05"]
    assert [t for _, t, _ in mid] == ["0.02", "0.05", "0.1", "0.2"]
    for labs in (wide, narrow, mid):
        assert len({s for *_, s in labs}) == 1  # one font size, minor labels none
    a.set_xscale("log")  # a scene's grid values: at those, as powers of ten where they are
    a.set_xlim(0.1, 3)
    log_axis(a.xaxis, values=[10**-0.75, 10**-0.25, 1.0, 10**0.25, 0.3])
    assert [t for _, t, _ in tick_labels(a.xaxis)] == [
        "$10^{-0.75}$",
        "0.3",
        "$10^{-0.25}$",
        "$1$",
        "$10^{0.25}$",
    ]
    plt.close(fig)


def test_stability_boundary_ticks_readable(study):
    """Critical T0 in 0.9 ... 1.06 (less than a decade): plain numbers, not 9.4 x 10^-1."""
    fig = draw_eigen(study, "boundary")
    ax = fig.axes[0]
    ys = tick_labels(ax.yaxis)
    assert len(ys) >= 3 and all("times" not in t and float(t) > 0 for _, t, _ in ys), ys
    assert [t for _, t, _ in tick_labels(ax.xaxis)] == ["$10^{-1.5}$", "$10^{-0.5}$", "$10^{0.5}$"]
    assert len({s for *_, s in ys + tick_labels(ax.xaxis)}) == 1
    plt.close(fig)


def test_stability_map_boundary_only_where_resolved(study):
    """Time-domain map: per R1 a bar between the last unstable and the first stable T0 (the grid
    resolves no more), never a line across R1 values; eigen map: the root-found T0 joined along
    R1, broken where a line has no crossing."""
    assert stability_bracket([(1, 0.3, "unstable"), (1, 0.5, "stable"), (2, 0.3, "stable")]) == [
        (1, 0.3, 0.5)
    ]
    sweep, _, _ = study
    spec = sweep.scenes["stability"].spec()
    rows = [
        {"run_id": rid, "status": "ok", "stability": "unstable" if c["T0"] < 0.4 else "stable",
         "instability": "divergence" if c["T0"] < 0.4 else None}
        for rid, c in spec["runs"]
    ]  # fmt: skip
    fig = draw_scene(spec, pd.DataFrame(rows), lambda rid: None)
    ax = fig.axes[0]
    bars = [ln for ln in ax.lines if ln.get_gid() == "bracket"]
    assert len(bars) == 2 and all(np.allclose(sorted(b.get_ydata()), [0.3, 0.5]) for b in bars)
    assert all(len(set(np.round(ln.get_xdata(), 9))) == 1 for ln in ax.lines)  # nothing joins R1 values
    assert [t for _, t, _ in tick_labels(ax.xaxis)] == ["$10^{-1}$", "$1$"]
    assert [t for _, t, _ in tick_labels(ax.yaxis)] == ["0.3", "0.5"]
    plt.close(fig)
    fig = draw_eigen(study, "eigen")
    joined = [ln for ax in fig.axes for ln in ax.lines if len(ln.get_xdata()) > 1]
    assert len(joined) == 2  # one boundary per bc
    frfr = [ln for ln in joined if "FRFR" in ln.get_label()][0]
    assert np.isnan(frfr.get_ydata()[-1]) and np.isfinite(frfr.get_ydata()[:-1]).all()
    plt.close(fig)


def test_movie_frames(study, tmp_path):
    from PIL import Image

    from solver.study.movies import render_movie

    sweep, _, stores = study
    rid = sweep.scenes["ic"].runs[0].run_id
    res = render_movie(stores[rid], tmp_path / "m.gif", max_frames=2, fps=2, dpi=40)
    assert res["frames"] == 2 and Image.open(res["path"]).n_frames == 2


def assert_not_blank(png):
    import matplotlib.image as mpimg

    img = mpimg.imread(png)[..., :3]
    assert img.shape[0] > 100 and img.shape[1] > 100
    assert np.mean(np.any(img < 0.9, axis=-1)) > 0.01 and img.std() > 0.02


def test_seed_switch_figure_reads_the_seed_table(tmp_path):
    """studies/fig2-two-attractors/seed_switch_figure.py: the numbers come from the Markdown table (any column order,
    a '0 (round-off)' seed, Unicode minus signs), and the figure is drawn."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "studies" / "fig2-two-attractors" / "seed_switch_figure.py"
    spec = importlib.util.spec_from_file_location("seed_switch_figure", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    md = tmp_path / "SEED.md"
    md.write_text(
        "# t\n\ntext\n\n| switch time | asymmetry_seed | z_center(120) |\n|---|---|---|\n"
        "| 30.4 | 0 (round-off) | \u22120.32 |\n| 12.4 | 1e-4 | +0.32 |\n\nafter\n| x |\n",
        encoding="utf-8",
    )
    rows = mod.read_table(md)
    assert [(r["seed"], r["switch"], r["z_center_end"]) for r in rows] == [
        (0.0, 30.4, -0.32),
        (1e-4, 12.4, 0.32),
    ]
    out = mod.draw(rows, tmp_path / "seed.png")
    assert_not_blank(out)
    real = mod.read_table(path.parent / "README.md")  # the committed table parses
    assert real and all(r["switch"] > 0 for r in real)
