"""In-vacuo checks of the implicit time stepping (fluid='none').

Numbers behind the tolerances (8 x 8 panels, R1 = 1, T0 = 0.3, mode (1, 1); measured with a
script that was never committed; test_time_step_convergence_order_is_two and
test_large_amplitude_energy_dissipation_converges_away measure the frequency errors and the
large-amplitude losses again, `pytest -s` prints them, and test_small_amplitude_energy_bound the
small-amplitude loss):
  small amplitude, frequency error vs dt = 0.1/0.05/0.025/0.0125 (against dt = 0.00625):
      ratios 3.9, 4.0, 4.0 -> observed order 2.0;
  energy loss over t in [5, 30], small amplitude: ratios ~6 per halving (order ~2.6);
  large amplitude (0.3 half-chords, Green-Lagrange, in-plane free): loss 15%, 7.8%, 2.7%, 0.5%.
"""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from solver import Case, simulate
from solver.initial import edge_factor
from solver.store import WALL_ATTRS, store_differences


def crossings(t, z):
    s = np.sign(z)
    idx = np.where(s[1:] * s[:-1] < 0)[0]
    return t[idx] - z[idx] * (t[idx + 1] - t[idx]) / (z[idx + 1] - z[idx])


def mode_case(**kw):
    base = dict(
        R1=1.0, T0=0.3, ic="flat", mode=(1, 1), fluid="none", n_chord=8, n_span=8, t_end=30.0, output_every=1
    )
    base.update(kw)
    return Case(**base)


def omega_of(ds):
    tc = crossings(ds.t.values, ds.z_center.values)
    return np.pi / np.mean(np.diff(tc))


def test_time_step_convergence_order_is_two():
    om = [omega_of(simulate(mode_case(dt=dt, mode_amplitude=1e-4))) for dt in (0.1, 0.05, 0.025, 0.00625)]
    err = np.abs(np.array(om[:3]) - om[3])
    orders = np.log2(err[:-1] / err[1:])
    print("frequency errors", err, "orders", orders)
    assert np.all((orders > 1.8) & (orders < 2.3)), orders


def energy_loss(ds, t0=5.0):
    E = ds.energy_kinetic + ds.energy_elastic
    return float(1.0 - E.sel(t=slice(t0, None)).values[-1] / E.sel(t=t0, method="nearest").values)


def test_large_amplitude_energy_dissipation_converges_away():
    losses = [energy_loss(simulate(mode_case(dt=dt, mode_amplitude=0.3))) for dt in (0.05, 0.025, 0.0125)]
    print("energy losses", losses)
    assert all(l > 0 for l in losses)  # the scheme dissipates, never creates energy
    assert losses[0] / losses[1] > 1.8 and losses[1] / losses[2] > 3.0
    assert losses[2] < 0.01


def test_small_amplitude_energy_bound():
    losses = [energy_loss(simulate(mode_case(dt=dt, mode_amplitude=1e-4))) for dt in (0.05, 0.025)]
    assert losses[0] < 0.01 and losses[0] / losses[1] > 4.0, losses


def test_symmetric_state_stays_symmetric_in_vacuo():
    ds = simulate(
        Case(
            R1=0.5,
            T0=0.3,
            ic="symmetric",
            sigma=0.05,
            fluid="none",
            n_chord=8,
            n_span=10,
            t_end=10.0,
            output_every=5,
        )
    )
    assert ds.attrs["status"] == "ok"
    assert np.max(np.abs(ds.r.sel(xyz="z").values)) > 1e-3  # it does move
    assert np.max(ds.z_asymm.values) < 1e-12


@pytest.mark.parametrize("bc", ["FFFF", "FRFR"])
def test_skewed_edge_shape_at_first_step(bc):
    ds = simulate(
        Case(bc=bc, R1=0.5, T0=0.3, ic="skewed", fluid="none", n_chord=6, n_span=6, t_end=1.0, output_every=1)
    )
    z = ds.r.sel(xyz="z").isel(t=1).values.astype(float)
    a1, a2 = ds.alpha1.values, ds.alpha2.values
    assert ds.t.values[1] == pytest.approx(0.05)
    f = 0.1 * edge_factor(0.05, 0.2)
    np.testing.assert_allclose(z[0], -f * a2, atol=1e-7)
    np.testing.assert_allclose(z[-1], f * a2, atol=1e-7)
    if bc == "FFFF":
        np.testing.assert_allclose(z[:, -1], f * a1 * a2[-1], atol=1e-7)
    # edges relax back to flat once the transient is over
    zl = ds.r.sel(xyz="z").isel(t=-1).values
    assert np.max(np.abs(zl[0])) < 1e-8 and np.max(np.abs(zl[-1])) < 1e-8


def test_nonconvergence_is_data(tmp_path):
    store = tmp_path / "x.zarr"
    c = mode_case(mode_amplitude=0.3, max_iter=1, tol=1e-14, t_end=2.0)
    ds = simulate(c, store=store)
    assert ds.attrs["status"] == "not_converged"
    assert "did not converge" in ds.attrs["reason"]
    assert ds.attrs["t_reached"] < 2.0
    back = xr.open_zarr(store)
    assert back.attrs["status"] == "not_converged" and back.sizes["t"] >= 1


def test_checkpoint_resume_after_sigkill_is_bit_for_bit(tmp_path):
    params = [
        "R1=1",
        "T0=0.3",
        "ic=flat",
        "mode=1,1",
        "mode_amplitude=0.3",
        "fluid=none",
        "n_chord=8",
        "n_span=8",
        "t_end=1000",
        "output_every=20",
        "checkpoint_every=500",
    ]
    killed, clean = tmp_path / "killed.zarr", tmp_path / "clean.zarr"
    cmd = [sys.executable, "-m", "solver", "run", *params, "--quiet"]
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    p = subprocess.Popen(cmd + ["--out", str(killed)], env=env)
    ckpt = killed.with_name(killed.name + ".ckpt")
    deadline = time.time() + 120
    while not ckpt.exists() and time.time() < deadline and p.poll() is None:
        time.sleep(0.05)
    assert ckpt.exists(), "no checkpoint appeared"
    time.sleep(0.3)
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert not killed.exists()  # a killed run never leaves a finished-looking store
    subprocess.run(cmd + ["--out", str(killed)], env=env, check=True)
    subprocess.run(cmd + ["--out", str(clean)], env=env, check=True)
    a, b = xr.open_zarr(killed), xr.open_zarr(clean)
    assert a.attrs["status"] == b.attrs["status"] == "ok"
    # every variable and attribute bit for bit, but the wall clock and the record of the resume
    assert store_differences(a, b, ignore_attrs=WALL_ATTRS | {"resumed_from"}) == []
    assert json.loads(a.attrs["resumed_from"]) and json.loads(b.attrs["resumed_from"]) == []
    assert not ckpt.exists()


def test_rejected_steps_are_retried_with_smaller_dt_and_output_stays_on_cadence():
    # max_iter = 4 is too few for this large-amplitude state at dt = 0.05 and tol = 1e-6 (it
    # needs ~5; at the default tol 1e-4 four suffice), enough at dt/2 or below: the step-size
    # control must get through, and say so
    ds = simulate(mode_case(mode_amplitude=0.3, max_iter=4, t_end=10.0, output_every=4, tol=1e-6))
    assert ds.attrs["status"] == "ok"
    assert ds.attrs["n_rejected"] > 0 and ds.sizes["rejection"] == ds.attrs["n_rejected"]
    assert "did not converge" in ds.attrs["rejection_reasons"]
    assert ds.dt_step.min() < 0.05 and ds.dt_step.max() == pytest.approx(0.05)  # grown back
    np.testing.assert_allclose(np.diff(ds.t.values), 0.2, atol=1e-9)
    assert ds.t.values[-1] == pytest.approx(10.0)


def killed_and_resumed(c, tmp_path, monkeypatch, name="killed", drop=None):
    """``c`` run into ``<name>.zarr``, interrupted right after its first checkpoint and resumed
    with the same call; ``drop`` names a field of the integrator's checkpoint state to leave out
    (a deliberately broken resume, to show that the store comparison catches it)."""
    from solver.simulation import _Run
    from solver.stepper import Integrator

    save, get_state = _Run.save_checkpoint, Integrator.get_state

    def save_then_die(self, wall):
        save(self, wall)
        raise KeyboardInterrupt("killed after the checkpoint")

    def state_without(self):
        st = get_state(self)
        st.pop(drop)
        return st

    store = tmp_path / f"{name}.zarr"
    with monkeypatch.context() as m:
        m.setattr(_Run, "save_checkpoint", save_then_die)
        if drop is not None:
            m.setattr(Integrator, "get_state", state_without)
        with pytest.raises(KeyboardInterrupt):
            simulate(c, store=store)
    assert store.with_name(store.name + ".ckpt").exists() and not store.exists()
    return simulate(c, store=store)


LARGE_DEFLECTION = dict(
    bc="FFFF", ic="symmetric", sigma=0.05, R1=1.0, T0=0.3, n_chord=6, n_span=6, t_end=3.0,
    output_every=5, checkpoint_every=30,
)  # fmt: skip


def test_coupled_resume_at_large_deflection_is_bit_for_bit(tmp_path, monkeypatch):
    """A coupled run interrupted right after a checkpoint taken at large deflection (max|z| >
    JAC_FLAT_BELOW, where the refactored quasi-Newton Jacobian is built about the last fluid
    evaluation) resumes to the uninterrupted result bit for bit. (The last evaluation was not in
    the checkpoint: a resumed run refactored with the flat-state fluid Jacobian and differed by
    ~1e-7 from there on; found by the SLURM test, tests/cluster/repro_resume.py.)"""
    from solver.stepper import JAC_FLAT_BELOW

    c = Case(**LARGE_DEFLECTION)
    clean = simulate(c, store=tmp_path / "clean.zarr")
    assert float(clean.zmax.sel(t=1.5, method="nearest")) > 10 * JAC_FLAT_BELOW
    resumed = killed_and_resumed(c, tmp_path, monkeypatch)
    assert store_differences(resumed, clean, ignore_attrs=WALL_ATTRS | {"resumed_from"}) == []
    assert json.loads(clean.attrs["resumed_from"]) == []
    assert json.loads(resumed.attrs["resumed_from"]) == [pytest.approx(1.5)]  # checkpoint_every=30


def test_a_checkpoint_without_the_last_fluid_evaluation_fails_the_comparison(tmp_path, monkeypatch):
    """The store comparison catches a broken resume: the same interruption with the last fluid
    evaluation left out of the checkpoint (the bug the SLURM test once found) refactors with the
    flat-state Jacobian and ends ~1e-7 away, in the trajectory and the iteration counts."""
    c = Case(**LARGE_DEFLECTION)
    clean = simulate(c, store=tmp_path / "clean.zarr")
    broken = killed_and_resumed(c, tmp_path, monkeypatch, drop="last_ev")
    diffs = store_differences(broken, clean, ignore_attrs=WALL_ATTRS | {"resumed_from"})
    assert any(d.startswith("variable 'r'") for d in diffs), diffs
    assert any(d.startswith("variable 'iterations'") for d in diffs), diffs


def _dense_factor(n=40, seed=0):
    import scipy.linalg as sla
    import scipy.sparse as sp

    from solver.stepper import Factor

    rng = np.random.default_rng(seed)
    J0 = np.eye(n) * 4 + 0.3 * rng.standard_normal((n, n)) / np.sqrt(n)
    K = sp.random(n, n, density=0.1, random_state=seed, format="csr")
    return Factor(sla.lu_factor(J0), sparse=False, U=1.0, dt=0.05, K=K), J0, K, rng


def test_refreshed_start_is_the_richardson_operator_and_its_transpose():
    # Factor.refresh: H0 = the fixed operator of `inner` Richardson sweeps for (J0 + dK) x = v
    # preconditioned by J0; base_T must be its exact transpose (Broyden's "good" update and the
    # quasi-Newton theory use one fixed linear H0), and more sweeps converge to (J0 + dK)^-1
    import scipy.sparse as sp

    F, J0, K, rng = _dense_factor()
    n = J0.shape[0]
    dK = 0.2 * sp.random(n, n, density=0.1, random_state=1, format="csr")
    errs = []
    for inner in (1, 2, 4):
        F.refresh(K + dK, inner)
        B = np.column_stack([F.base(e) for e in np.eye(n)])
        BT = np.column_stack([F.base_T(e) for e in np.eye(n)])
        assert np.abs(BT - B.T).max() < 1e-13
        errs.append(np.abs(B - np.linalg.inv(J0 + dK.toarray())).max())
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-3 * errs[0]
    F.refresh(K + 1e-12 * dK, 1)  # below the float32 LU's precision: no sweep
    assert F.dK is None


def test_bad_broyden_update_keeps_the_secant_condition():
    import solver.stepper as stepper

    F, J0, K, rng = _dense_factor()
    for mode in ("bad", "good"):
        F.reset()
        for _ in range(3):  # several rank-one terms on top of each other
            s, y = rng.standard_normal(J0.shape[0]), rng.standard_normal(J0.shape[0])
            old = stepper.BROYDEN
            stepper.BROYDEN = mode
            try:
                assert F.update(s, y)
            finally:
                stepper.BROYDEN = old
            assert np.abs(F.H(y) - s).max() < 1e-10 * np.abs(s).max()


def test_predictor_is_exact_to_its_order_and_falls_back_to_order_two_after_a_step_change():
    """Integrator._predictor: the polynomial through the last predictor_order + 1 committed
    states, exact for trajectories of that degree; with unequally spaced states (a changed step)
    or fewer free steps than the order since the prescribed start, the order-2 polynomial through
    the last three, as before solver 0.5."""
    from solver.membrane import Membrane
    from solver.stepper import Integrator

    c = mode_case(predictor_order=6)
    I = Integrator(c, Membrane.from_case(c), None)
    assert len(I.u) == len(I.ts) == 7
    rng = np.random.default_rng(1)
    coef = rng.standard_normal((7, I.mask.size))  # u(t) = sum_j coef_j t^j

    def u_of(t, degree):
        return sum(coef[j] * t**j for j in range(degree + 1))

    h, t_new = 0.05, 1.0
    I.ts = [t_new - h * (k + 1) for k in range(7)]
    I.n = 3 + 6  # six free steps after the prescribed start
    for degree in (2, 4, 6):
        I.u = [u_of(t, degree) for t in I.ts]
        np.testing.assert_allclose(I._predictor(t_new, h), u_of(t_new, degree), rtol=0, atol=1e-9)
    # a degree-7 trajectory is beyond it
    I.u = [u_of(t, 6) + t**7 for t in I.ts]
    assert np.abs(I._predictor(t_new, h) - (u_of(t_new, 6) + t_new**7)).max() > 1e-9
    # right after the prescribed start (fewer free steps than the order): order 2
    I.n = 3 + 5
    I.u = [u_of(t, 3) for t in I.ts]
    assert np.abs(I._predictor(t_new, h) - u_of(t_new, 3)).max() > 1e-6
    I.n = 3 + 6
    # unequal spacing (the last step was halved): order 2, exact for quadratics, not for cubics
    I.ts = [t_new - h / 2] + [t_new - h / 2 - h * (k + 1) for k in range(6)]
    I.u = [u_of(t, 2) for t in I.ts]
    np.testing.assert_allclose(I._predictor(t_new, h / 2), u_of(t_new, 2), rtol=0, atol=1e-9)
    I.u = [u_of(t, 3) for t in I.ts]
    assert np.abs(I._predictor(t_new, h / 2) - u_of(t_new, 3)).max() > 1e-6


def test_higher_order_predictor_changes_only_where_the_iteration_starts():
    """predictor_order 4 against the default 2, coupled, through the skewed start (8 x 8,
    t <= 6; a heavy membrane, R1 = 10^0.5, where order 4 is stable). At tol 1e-8 with the flow recomputed at every iterate (fluid_update="iterate") both
    converge to the same steps: measured 4.7e-10 apart in z (1.2e-10 before solver 0.6's
    refactorization rules), the tolerance's level. With the
    default per-step flow (body influence frozen at the predictor's surface) the answer moves by
    that freezing's own error, which the better guess makes smaller (measured max|z - z_iterate|
    3.3e-5 with order 2, 4.0e-6 with order 4, max|z| 0.16). At the default tol 1e-4 it takes
    fewer iterations (measured 3.0 against 3.9 a step for t > 2; 4.0 before solver 0.6)."""
    base = dict(
        bc="FFFF", ic="skewed", R1=10**0.5, T0=10**-0.3, n_chord=8, n_span=8, t_end=6.0, output_every=5
    )
    assert Case(**base).predictor_order == 2
    z, it = {}, {}
    for po in (2, 4):
        for fu in ("iterate", "per_step"):
            ds = simulate(Case(**base, predictor_order=po, fluid_update=fu, tol=1e-8))
            assert ds.attrs["status"] == "ok"
            z[po, fu] = ds.r.values[..., 2]
        ds = simulate(Case(**base, predictor_order=po))
        it[po] = float(ds.iterations[ds.t_step > 2.0].mean())
    assert np.abs(z[4, "iterate"] - z[2, "iterate"]).max() < 1e-8
    err2 = np.abs(z[2, "per_step"] - z[2, "iterate"]).max()
    err4 = np.abs(z[4, "per_step"] - z[4, "iterate"]).max()
    assert 1e-7 < err4 < 0.5 * err2
    assert it[4] < it[2] - 0.5


@pytest.mark.slow
def test_the_default_predictor_keeps_a_light_membrane_stable_on_its_hump():
    """Orders 3 and 4 of the predictor make the per-step flow (frozen at the predictor) unstable
    for light membranes at large deflection (docs/findings/predictor-instability.md, "Evidence");
    the default, order 2, is stable. Item 3's FRFR cell (nu = 0.5, T0 = 10^-0.5, R1 = 10^-2) at 20 x 20: the
    time stepper at rest on Newton's hump on its saturated wake, plus a spanwise-antisymmetric
    random dz of 1e-4, for 8 time units. Measured (t > 2): the antisymmetric part of z peaks at
    9.9e-6 and decays (4.6e-6 at t = 8) with order 2, no rejected step after t = 1 (order 4 with
    fluid_update "iterate": 9.6e-6, 3.4e-6); with order 4 and the per-step flow it grows at
    ~1.5 a time unit to 3.6e-3 at t = 6.2, where the iteration fails and a dt halving brings it
    back (at tol 1e-6 the same, again and again). The hump's own antisymmetric modes decay
    (rate -0.025 at 14 x 14, studies/fig2-two-attractors/hump_stability.py)."""
    from solver.membrane import Membrane
    from solver.steady import integrator_at_rest, steady_state

    c = Case(bc="FRFR", ic="symmetric", nu=0.5, T0=10**-0.5, R1=1e-2, n_chord=20, n_span=20)
    mem = Membrane.from_case(c)
    a1, _ = np.meshgrid(mem.alpha1, mem.alpha2, indexing="ij")
    u0 = np.zeros(a1.shape + (3,))
    u0[..., 2] = 0.58 * (1.0 - a1**2)
    hump = steady_state(c, u0)
    assert hump.converged and hump.z_center == pytest.approx(0.578, abs=2e-3)
    dz = np.random.default_rng(0).standard_normal(a1.shape)
    dz = 0.5 * (dz - dz[:, ::-1])
    dz *= 1e-4 / np.abs(dz).max()

    def run(order):
        integ, _ = integrator_at_rest(c.replace(predictor_order=order), hump.u, dz)
        t0 = integ.t
        peak = 0.0
        while integ.t < t0 + 8.0 - 1e-9:
            integ.step()
            z = integ.u[0].reshape(integ.shape)[..., 2]
            asym = 0.5 * np.abs(z - z[:, ::-1]).max()
            if integ.t > t0 + 2.0:
                peak = max(peak, asym)
        late = [r for r in integ.rejections if r[0] > t0 + 1.0]
        return peak, len(late)

    assert c.predictor_order == 2
    peak2, rejected2 = run(c.predictor_order)
    assert rejected2 == 0 and peak2 < 3e-5
    peak4, _ = run(4)
    assert peak4 > 3e-4
