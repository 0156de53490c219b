"""Hard cases of the paper (short horizons): each computes with finite, bounded energy and no NaN,
or ends with the status that names its failure; none raises or hangs.

Measured (8 x 8 panels, default panel scheme "cubic", symmetric IC sigma = 0.05, t = 10,
dt = 0.05): all 'ok' except two that stop as 'compressed' -- the paper's fig. 5 lower-right
family (FFFF, R1 = 10, T0 = 10^-0.75: principal tension -1.02 T0 at t = 8.4, max|z| 0.40) and
aspect ratio 4 (FFFF, R1 = 1, T0 = 10^-0.5: -1.04 T0 at t = 4.55, max|z| 0.75) -- which are
where the paper's own runs failed (fig. 5 and the chi = 4 cells at R1 >= 1). (The former
bilinear lattice, 2.5x stiffer than the continuum at 8 x 8, kept both 'ok'.) With
``compression_limit: 1e9`` the fig. 5 case computes through it to t = 10 (tensions down to
-1.25 T0, max|z| 0.69); the chi = 4 case then blows up at t = 4.67 (max|z| 0.79): the
bending-free model has no answer there. The near-slack membrane (T0 = 1e-3) stops as
'compressed' at t = 0.55.

Under dt halving (dt = 0.05, 0.025, 0.0125, max over t <= 10 of the differences of max|z| and
z_center between successive dt) the families converge at first order -- the paper's start holds
the initial shape for three steps, an O(dt) perturbation of the early transient: fig. 9 lower
right (FRFR, R1 = 10^0.5, T0 = 10^-0.5) ratios 0.51 (max|z|) and 0.52 (z_center), order
0.96 / 0.94, the dt/2-dt/4 difference 2.2 % of max|z| (bilinear scheme: ratios 0.39-0.63 over
all families). (`python -m pytest -m slow tests/test_hard_cases.py -s` prints them.)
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


#: families that end as 'compressed' at 8 x 8 (measured; see the module docstring)
COMPRESSED = {"fig5_lower_right": 8.4, "aspect_ratio_4": 4.55}


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_hard_case_computes_with_bounded_energy(name):
    ds = simulate(Case(**{**BASE, **FAMILIES[name]}))
    if name in COMPRESSED:
        assert ds.attrs["status"] == "compressed" and "ill-posed" in ds.attrs["reason"]
        assert ds.attrs["t_reached"] == pytest.approx(COMPRESSED[name], abs=0.2)
    else:
        assert ds.attrs["status"] == "ok", ds.attrs["reason"]
        assert ds.attrs["t_reached"] == pytest.approx(10.0)
    z = ds.r.sel(xyz="z").values
    E = (ds.energy_kinetic + ds.energy_elastic).values
    assert np.all(np.isfinite(z)) and np.all(np.isfinite(E))
    assert np.max(np.abs(z)) < Z_LIMIT and np.max(E) < 10.0


@pytest.mark.parametrize("name", [
    pytest.param(n, marks=() if n == "fig9_lower_right" else pytest.mark.slow)
    for n in sorted(FAMILIES) if n not in COMPRESSED])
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
    # measured (8 x 8, the fig. 5 lower-right family): the default limit stops the run at
    # t = 8.4 with a principal tension of -1.02 T0; with the limit raised it reaches t = 10 with
    # max|z| = 0.69 and tensions down to -0.222 = -1.25 T0
    kw = {**BASE, **FAMILIES["fig5_lower_right"]}
    ds = simulate(Case(**kw, compression_limit=1e9))
    assert ds.attrs["status"] == "ok" and ds.attrs["t_reached"] == pytest.approx(10.0)
    assert np.nanmin(ds.min_tension.values) < -1.1 * kw["T0"]  # it was compressed, and says so
