"""Hard cases of the paper (short horizons): each computes with finite, bounded energy and no NaN,
or ends with the status that names its failure; none raises or hangs.

Measured (8 x 8 panels, symmetric IC sigma = 0.05, t = 10, dt = 0.05 / 0.025): all 'ok' except
the near-slack membrane (T0 = 1e-3), which ends 'compressed' at t = 0.5-0.75; max|z| 0.05-0.67,
peak total energy 0.005-2.5.

Under dt halving (dt = 0.05, 0.025, 0.0125, max over t <= 10 of the differences of max|z| and
z_center between successive dt) every family converges at first order -- the paper's start holds
the initial shape for three steps, an O(dt) perturbation of the early transient -- with observed
orders 0.68-1.37 (max|z|) and 0.66-1.14 (z_center); the ratio of successive differences is
0.39-0.62 (max|z|) and 0.46-0.63 (z_center), asserted < 0.8; the dt/2-dt/4 difference of max|z|
is 0.6-6.5 % of max|z|. (`python -m pytest -m slow tests/test_hard_cases.py -s` prints them.)
"""

import numpy as np
import pytest

from solver import Case, simulate
from solver.stepper import Z_LIMIT

BASE = dict(ic="symmetric", sigma=0.05, n_chord=8, n_span=8, t_end=10.0, output_every=5)
FAMILIES = {
    "fig5_lower_right": dict(bc="FFFF", R1=10**1.0, T0=10**-0.75),
    "fig9_lower_right": dict(bc="FRFR", R1=10**0.5, T0=10**-0.5),
    "aspect_ratio_4": dict(bc="FFFF", R1=1.0, T0=10**-0.5, chi=4.0, n_span=16),
    "R1_1e-2": dict(bc="FFFF", R1=1e-2, T0=10**-0.5),
    "R1_1e2": dict(bc="FFFF", R1=1e2, T0=10**-0.5),
    "nu_0.5": dict(bc="FRFR", R1=1.0, T0=10**-0.5, nu=0.5),
    "anisotropic": dict(bc="FFFF", R1=1.0, T0c=10**-0.3, T0s=10**-0.75),
}


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_hard_case_computes_with_bounded_energy(name):
    ds = simulate(Case(**{**BASE, **FAMILIES[name]}))
    assert ds.attrs["status"] == "ok", ds.attrs["reason"]
    assert ds.attrs["t_reached"] == pytest.approx(10.0)
    z = ds.r.sel(xyz="z").values
    E = (ds.energy_kinetic + ds.energy_elastic).values
    assert np.all(np.isfinite(z)) and np.all(np.isfinite(E))
    assert np.max(np.abs(z)) < Z_LIMIT and np.max(E) < 10.0


@pytest.mark.parametrize("name", [
    pytest.param(n, marks=() if n == "fig5_lower_right" else pytest.mark.slow) for n in sorted(FAMILIES)])
def test_hard_case_converges_under_dt_halving(name):
    runs = []
    for k, dt in enumerate((0.05, 0.025, 0.0125)):
        ds = simulate(Case(**{**BASE, **FAMILIES[name], "dt": dt, "output_every": 5 * 2**k}))
        assert ds.attrs["status"] == "ok", ds.attrs["reason"]
        runs.append(ds)
    np.testing.assert_allclose(runs[2].t.values, runs[0].t.values)
    for var in ("zmax", "z_center"):
        d1 = np.max(np.abs(runs[0][var].values - runs[1][var].values))
        d2 = np.max(np.abs(runs[1][var].values - runs[2][var].values))
        print(name, var, d1, d2, "order", np.log2(d1 / d2))
        assert d2 < 0.8 * d1


def test_near_slack_membrane_stops_as_compressed(tmp_path):
    ds = simulate(Case(**{**BASE, "bc": "FFFF", "R1": 1.0, "T0": 1e-3}), store=tmp_path / "s.zarr")
    assert ds.attrs["status"] == "compressed" and "ill-posed" in ds.attrs["reason"]
    assert 0 < ds.attrs["t_reached"] < 10.0
    assert np.all(np.isfinite(ds.r.values))  # the last good state is kept


def test_compression_limit_lets_a_run_compute_through_compression():
    # measured (8 x 8, R1 = 1, T0 = 1e-3): the default limit stops the run at t = 0.75 with a
    # principal tension of -0.0028 = -2.8 T0; with the limit raised it reaches t = 3 with
    # max|z| = 0.17 and tensions down to -0.106 = -106 T0
    kw = {**BASE, "bc": "FFFF", "R1": 1.0, "T0": 1e-3, "t_end": 3.0}
    ds = simulate(Case(**kw, compression_limit=1e9))
    assert ds.attrs["status"] == "ok" and ds.attrs["t_reached"] == pytest.approx(3.0)
    assert np.nanmin(ds.min_tension.values) < -1e-2  # it was compressed, and says so
