"""The start from a stored state (Case.ic = "state", solver.steady.stored_state): a census start on
another run's state, on the same lattice or another one."""

import numpy as np
import pytest

from solver import Case, simulate
from solver.initial import mode_shape
from solver.membrane import Membrane
from solver.steady import stored_state
from solver.study.attractors import cell_key

# an in-vacuo mode (1, 1) oscillation at 6 x 6, stored every 5 steps to t = 1
SOURCE = dict(bc="FFFF", R1=1.0, T0=0.3, n_chord=6, n_span=6, fluid="none")


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    c = Case(**SOURCE, ic="flat", mode=(1, 1), mode_amplitude=1e-2, t_end=1.0, output_every=5)
    path = tmp_path_factory.mktemp("source") / "a.zarr"
    return c, simulate(c, store=path), path


def state_case(src, **kw):
    return Case(**{**SOURCE, "ic": "state", "start_run": src.run_id, **kw})


def test_a_state_start_is_the_stored_field_on_its_lattice_and_a_resampled_one_on_another(source):
    c, ds, path = source
    ref = Membrane.from_case(c).reference()
    k = int(np.argmin(np.abs(ds.t.values - 0.5)))
    u = stored_state(state_case(c, start_t=0.5), path)
    # the store keeps r in float32: its rounding at |r| ~ 1 (half an ulp, 6e-8; measured 2e-8)
    assert np.abs(u - (ds.r.values[k] - ref)).max() < 6e-8
    assert (
        np.abs(stored_state(state_case(c), path) - (ds.r.values[-1] - ref)).max() < 6e-8
    )  # start_t None: the last
    # on 10 x 12 the bicubic splines through 7 x 7 nodes of the mode's shape: measured 5.0e-3 of
    # its amplitude (the sine's fourth derivative over a spline of spacing 1/3)
    fine = state_case(c, start_t=0.5, n_chord=10, n_span=12)
    m, mc = Membrane.from_case(fine), Membrane.from_case(c)
    z = ds.r.values[k][..., 2]
    scale = z.max() / mode_shape(c, np.asarray(mc.alpha1), np.asarray(mc.alpha2)).max()
    want = scale * mode_shape(c, np.asarray(m.alpha1), np.asarray(m.alpha2))
    got = stored_state(fine, path)
    assert got.shape == (11, 13, 3)
    assert np.abs(got[..., 2] - want).max() < 1e-2 * np.abs(want).max()
    # the fixed DOFs are 0 (every edge node of FFFF)
    assert not got[0].any() and not got[-1].any() and not got[:, 0].any() and not got[:, -1].any()


def test_a_run_from_a_state_starts_there(source):
    c, ds, path = source
    s = state_case(c, start_t=0.5, t_end=0.5, output_every=5)
    out = simulate(s, start=path)
    ref = Membrane.from_case(s).reference()
    # the run's t = 0 is the source's t = 0.5 (both stored in float32)
    assert out.t.values[0] == 0.0
    assert np.abs(out.r.values[0] - ref - stored_state(s, path)).max() < 6e-8
    assert out.z_center.values[0] == pytest.approx(float(ds.z_center.sel(t=0.5, method="nearest")), rel=1e-6)
    # at rest there (the source is not: it passes through 0.5 with velocity), so in vacuo the
    # run then swings about the flat state from this shape with the mode's own period
    assert out.attrs["status"] == "ok" and out.t.values[-1] == pytest.approx(0.5)


def test_a_run_started_on_a_stable_hump_stays_on_it():
    # cubic_te at 6 x 6, fig. 2's cell: Newton's hump (z_center 0.1764, stable: the settled test
    # measures -0.0726) as a start, at rest on its steady wake. Measured: within 2.7e-4 of it to
    # t = 20 (the run's finite wake, ~1e-4 off Newton's, and the start's own small transient);
    # started impulsively, with no wake, the same shape strays 7.9e-3 at t ~ 1
    from solver.steady import hump_guesses, steady_state

    h = Case(
        bc="FFFF", ic="symmetric", R1=10**-0.5, T0=10**-0.5, n_chord=6, n_span=6, panel_scheme="cubic_te"
    )
    st = steady_state(h, hump_guesses(h)["hump_up"])
    assert st.converged and st.z_center > 0.17
    s = h.replace(ic="state", start_run="0" * 16, t_end=20.0, output_every=10)
    ds = simulate(s, start=st.u)
    assert ds.attrs["status"] == "ok"
    dev = np.abs(ds.r.values[..., 2] - st.u[..., 2]).max(axis=(1, 2))
    assert dev[0] < 1e-7 and dev.max() < 1e-3


def test_a_state_start_is_a_start_of_its_cell_and_its_own_run():
    a = Case(**SOURCE, ic="symmetric")
    s1 = a.replace(ic="state", start_run="0123456789abcdef", start_t=10.0)
    assert cell_key(s1) == cell_key(a)
    assert s1.run_id != s1.replace(start_t=20.0).run_id != s1.replace(start_run="fedcba9876543210").run_id
    # the start's run and time mean nothing with another ic: no new id
    assert Case(**SOURCE, ic="symmetric", start_run="0123456789abcdef", start_t=3.0).run_id == a.run_id


@pytest.mark.parametrize(
    "kw, text",
    [
        (dict(ic="state"), "start_run"),
        (dict(ic="state", start_run="xyz"), "16 hex digits"),
        (dict(ic="state", start_run="0123456789abcdef", start_t=-1.0), "start_t"),
    ],
)
def test_a_state_start_without_a_run_is_a_clear_error(kw, text):
    with pytest.raises(ValueError, match=text):
        Case(**SOURCE, **kw)


def test_the_start_store_must_be_the_named_run_and_hold_the_time(source):
    c, ds, path = source
    with pytest.raises(ValueError, match="not start_run"):
        stored_state(Case(**SOURCE, ic="state", start_run="0123456789abcdef"), path)
    with pytest.raises(ValueError, match=r"no field at t = 0.3 \(stored around it: 0.25, 0.5\)"):
        stored_state(state_case(c, start_t=0.3), path)
    with pytest.raises(ValueError, match="chi"):
        stored_state(state_case(c, chi=2.0), path)
    with pytest.raises(ValueError, match="needs the store of its start run"):
        simulate(state_case(c))
    with pytest.raises(ValueError, match="ic='state''s, not ic='symmetric''s"):
        simulate(Case(**SOURCE, ic="symmetric", t_end=0.5), start=path)


def test_cli_runs_a_state_start_from_a_store(source, tmp_path, capsys):
    from solver.cli import main

    c, ds, path = source
    args = ["run", "bc=FFFF", "R1=1", "T0=0.3", "n_chord=6", "n_span=6", "fluid=none", "t_end=0.5"]
    args += ["ic=state", f"start_run={c.run_id}", "--quiet"]
    assert main(args + ["--out", str(tmp_path / "b.zarr")]) == 2  # no --start: nothing run or written
    assert "needs the store of its start run" in capsys.readouterr().err
    assert not (tmp_path / "b.zarr").exists()
    assert main(args + ["--start", str(path), "--out", str(tmp_path / "b.zarr")]) == 0
    assert "status=ok" in capsys.readouterr().out and (tmp_path / "b.zarr").is_dir()
