"""Error measures of the accuracy scene (solver.study.accuracy) on synthetic runs with known errors."""

import math

import numpy as np
import pandas as pd
import pytest
from synthetic import synthetic_dataset

from solver.case import Case
from solver.study.accuracy import error_table, pareto, shape_error


def hump(amp):
    return lambda t, a1, a2: amp * np.cos(0.5 * np.pi * a1) * np.cos(0.5 * np.pi * a2) + 0 * t


def test_shape_error_interpolates_the_reference():
    fine = synthetic_dataset(Case(R1=1.0, T0=0.3, n_chord=16, n_span=16, t_end=1.0), hump(0.1))
    coarse = synthetic_dataset(Case(R1=1.0, T0=0.3, n_chord=8, n_span=8, t_end=1.0), hump(0.1))
    scaled = synthetic_dataset(Case(R1=1.0, T0=0.3, n_chord=8, n_span=8, t_end=1.0), hump(0.105))
    # same field on nested grids: only the bilinear interpolation error of the reference, which is
    # bounded by h^2/8 max|z''| / max|z| = (1/8)^2 / 8 * (pi/2)^2 * 2 = 0.0096 here; nested nodes: 0
    assert shape_error(coarse, fine) == pytest.approx(0.0, abs=1e-12)
    assert shape_error(scaled, fine) == pytest.approx(0.05, rel=1e-9)


def test_pareto_front():
    wall = [1.0, 2.0, 3.0, 4.0, 0.5]
    err = [0.1, 0.05, 0.2, 0.01, math.nan]
    assert pareto(wall, err).tolist() == [True, True, False, True, False]


def test_error_table_per_point_and_measure():
    base = Case(R1=1.0, T0=0.3, n_chord=8, n_span=8, t_end=1.0)
    ref = Case(R1=1.0, T0=0.3, n_chord=16, n_span=16, t_end=1.0)
    stores = {
        "ref": synthetic_dataset(ref, hump(0.1)),
        "a": synthetic_dataset(base, hump(0.11)),
        "b": synthetic_dataset(base, hump(0.099)),
    }
    runs = [
        ["ref", {"R1": 1.0, "variant": "fine"}],
        ["a", {"R1": 1.0, "variant": "base"}],
        ["b", {"R1": 1.0, "variant": "dt=0.1"}],
        ["c", {"R1": 1.0, "variant": "tol=1e-4"}],
    ]
    spec = {"variants": ["fine", "base", "dt=0.1", "tol=1e-4"], "plot": {"reference": 0}, "runs": runs}
    table = pd.DataFrame(
        [
            dict(run_id="ref", status="ok", long_time="steady", growth_rate=0.2, wall_time=10.0, n_steps=100),
            dict(run_id="a", status="ok", long_time="steady", growth_rate=0.22, wall_time=1.0, n_steps=20),
            dict(run_id="b", status="ok", long_time="steady", growth_rate=0.21, wall_time=2.0, n_steps=10),
            dict(
                run_id="c", status="not_converged", long_time=None, growth_rate=0.3, wall_time=0.5, n_steps=10
            ),
        ]
    )
    df = error_table(spec, table, lambda rid: stores.get(rid)).set_index("run_id")
    assert df.loc["ref", "reference"] and np.isnan(df.loc["ref", "err_z_center"])
    assert df.loc["a", "err_z_center"] == pytest.approx(0.1, rel=1e-9)
    assert df.loc["b", "err_z_center"] == pytest.approx(0.01, rel=1e-9)
    assert df.loc["a", "err_growth_rate"] == pytest.approx(0.1)
    assert df.loc["a", "ms_per_step"] == pytest.approx(50.0)
    assert np.isnan(df.loc["a", "err_frequency"])  # the reference is steady: no frequency error
    assert np.isnan(df.loc["c", "err_growth_rate"])  # a failed run has no errors ...
    assert df.loc["c", "status"] == "not_converged"  # ... but its row and status are kept
    assert df.loc["a", "pareto_z_center"] and df.loc["b", "pareto_z_center"]
    assert df["point"].nunique() == 1
