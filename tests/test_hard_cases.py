"""Hard cases of the paper (short horizons): each computes with finite, bounded energy and no NaN,
or ends with the status that names its failure; none raises or hangs.

Measured (8 x 8 panels, symmetric IC sigma = 0.05, t = 10, dt = 0.05): with the default lattice
("split_te", chord_clustering 0.5) every family reaches t = 10 without compression (the smallest
principal tensions: -0.85 T0 in the paper's fig. 5 lower-right family, FFFF, R1 = 10,
T0 = 10^-0.75, max|z| 0.61; -0.87 T0 at aspect ratio 4, FFFF, R1 = 1, T0 = 10^-0.5, max|z| 1.11,
energy per unit span 3.0; on uniform nodes -0.88 T0 / 0.52 and -0.70 T0 / 1.12, the same to
t = 20). These two are where the paper's own runs failed (fig. 5 and the chi = 4 cells at
R1 >= 1), and where the former default "cubic_te" (uniform nodes) passes through compression
(recorded, on_compression="record"): first compressed at t = 9.00 (principal tension down to
-1.22 T0, 0.65 time units compressed, max|z| 0.37) and t = 7.65 (-1.03 T0, 0.55 time units,
max|z| 1.05); the compression tests below use it. (Before split_te's convective load took the bound vortex's own
line, normal and velocity, split_te compressed them at t = 7.25 and 6.25; the one-sided "cubic"
scheme at t = 8.4 and 4.55; the bilinear lattice, 2.5x stiffer than the continuum at 8 x 8, not at
all.) The near-slack membrane (T0 = 1e-3) fails soon after it is compressed and is reported as
'compressed'.

Under dt halving (dt = 0.05, 0.025, 0.0125, max over t <= 10 of the differences of max|z| and
z_center between successive dt) the families converge at first order -- the paper's start holds
the initial shape for three steps, an O(dt) perturbation of the early transient: fig. 9 lower
right (FRFR, R1 = 10^0.5, T0 = 10^-0.5) ratios 0.61 (max|z|) and 0.56 (z_center), order
0.71 / 0.84, the dt/2-dt/4 difference 2.0 % of max|z| (cubic_te: 0.51 / 0.52, 2.2 %; bilinear
scheme: ratios 0.39-0.63 over all families). (`python -m pytest -m slow
tests/test_hard_cases.py -s` prints them.)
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


#: families that pass through compression at 8 x 8 with COMPRESSING: time of the first
#: compressed step (measured; see the module docstring)
COMPRESSED = {"fig5_lower_right": 9.00, "aspect_ratio_4": 7.65}
#: the lattice of those measurements: cubic_te on uniform nodes (with the default clustering 0.5
#: cubic_te compresses the aspect-ratio-4 family from t = 4.9 and fails at t = 7.6)
COMPRESSING = dict(panel_scheme="cubic_te", chord_clustering=0.0)


def _bounded(ds, case):
    assert ds.attrs["status"] == "ok", ds.attrs["reason"]
    assert ds.attrs["t_reached"] == pytest.approx(10.0)
    z = ds.r.sel(xyz="z").values
    E = (ds.energy_kinetic + ds.energy_elastic).values
    assert np.all(np.isfinite(z)) and np.all(np.isfinite(E))
    # energy per unit span (the energies scale with the area 4 chi; measured max 3.0, chi = 4)
    assert np.max(np.abs(z)) < Z_LIMIT and np.max(E) / case.chi < 10.0


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_hard_case_computes_with_bounded_energy(name):
    case = Case(**{**BASE, **FAMILIES[name]})
    ds = simulate(case)
    _bounded(ds, case)
    assert np.isnan(ds.attrs["compressed_first_t"]) and ds.attrs["compressed_time"] == 0.0


@pytest.mark.parametrize("name", sorted(COMPRESSED))
def test_a_compression_is_recorded_and_the_run_goes_on(name):
    case = Case(**{**BASE, **FAMILIES[name]}, **COMPRESSING)
    ds = simulate(case)
    _bounded(ds, case)
    assert ds.attrs["compressed_first_t"] == pytest.approx(COMPRESSED[name], abs=0.2)
    assert ds.attrs["compressed_min"] < -max(case.tensions) and ds.attrs["compressed_time"] > 0


@pytest.mark.parametrize("name", sorted(COMPRESSED))
def test_on_compression_stop_ends_the_run_at_the_first_compressed_step(name):
    ds = simulate(Case(**{**BASE, **FAMILIES[name]}, **COMPRESSING, on_compression="stop"))
    assert ds.attrs["status"] == "compressed" and "ill-posed" in ds.attrs["reason"]
    assert ds.attrs["t_reached"] == pytest.approx(COMPRESSED[name], abs=0.2)


@pytest.mark.parametrize(
    "name",
    [pytest.param(n, marks=() if n == "fig9_lower_right" else pytest.mark.slow) for n in sorted(FAMILIES)],
)
def test_hard_case_converges_under_dt_halving(name):
    # the light membrane (R1 = 1e-2) with split_te is asymptotic only from dt = 0.025: measured
    # zmax differences 0.0172, 0.0138, 0.0081 (ratios 0.80, 0.59) and z_center 0.032, 0.020, 0.013
    # (0.62, 0.63) over dt = 0.05 ... 0.00625 (cubic_te: ratios 0.65, 0.64 and 0.60, 0.44)
    dt0 = 0.025 if name == "R1_1e-2" else 0.05
    runs = []
    for k in range(3):
        dt = dt0 / 2**k
        ds = simulate(Case(**{**BASE, **FAMILIES[name], "dt": dt, "output_every": int(round(0.25 / dt))}))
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


def test_compression_limit_sets_what_counts_as_compressed():
    # measured (8 x 8, the fig. 5 lower-right family, cubic_te): tensions down to -1.22 T0 by
    # t = 10; with the limit raised nothing counts as compressed, and min_tension still shows it
    kw = {**BASE, **FAMILIES["fig5_lower_right"], **COMPRESSING}
    ds = simulate(Case(**kw, compression_limit=1e9, on_compression="stop"))
    assert ds.attrs["status"] == "ok" and ds.attrs["t_reached"] == pytest.approx(10.0)
    assert ds.attrs["compressed_time"] == 0.0
    assert np.nanmin(ds.min_tension.values) < -1.1 * kw["T0"]


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_hard_case_computes_with_bounded_energy_with_the_adaptive_step(name):
    """The same families with ``dt: adaptive`` (Case defaults rtol 1e-3, atol 1e-9). Measured at
    8 x 8 to t = 10: all ok without compression, 34 (R1 = 100) to 231 (R1 = 10^-2) steps against
    the fixed step's 197, 0-5 of them rejected."""
    case = Case(**{**BASE, **FAMILIES[name]}, step_control="adaptive")
    ds = simulate(case)
    _bounded(ds, case)
    assert ds.attrs["n_rejected"] <= 0.1 * ds.attrs["n_steps"]


def test_a_light_frfr_membrane_has_no_step_size_oscillation():
    """FRFR, R1 = 10^-2, T0 = 10^-0.5, skewed start, 8 x 8, t <= 40, ``dt: adaptive``: the
    light membrane whose step is dominated by the fluid's added mass (where predictor orders 3
    and 4 went unstable). Measured: 619 accepted steps (fixed: 797), 22 rejected by the error
    test, 39 changes of the step of which 19 reverse the previous one's direction, max|z| 0.82
    in the last snapshots (an elementary controller that also shrank on accepted steps: 126
    changes, 91 reversals)."""
    c = Case(
        bc="FRFR", ic="skewed", R1=1e-2, T0=10**-0.5, n_chord=8, n_span=8, t_end=40.0, step_control="adaptive"
    )
    ds = simulate(c)
    assert ds.attrs["status"] == "ok", ds.attrs["reason"]
    d = ds.dt_step.values
    change = np.sign(np.diff(d))
    change = change[change != 0]
    print("steps", d.size, "rejected", ds.attrs["n_rejected"], "changes", change.size,
          "reversals", int(np.sum(change[1:] != change[:-1])))  # fmt: skip
    assert ds.attrs["n_rejected"] <= 0.05 * d.size
    assert change.size <= 0.1 * d.size
    assert np.all(np.isfinite(ds.zmax.values)) and float(ds.zmax.max()) < 2.0
