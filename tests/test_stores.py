"""The one store comparison behind every bit-for-bit check (solver.store.store_differences).

The broken-resume case (a checkpoint that drops a field fails the comparison) is in
tests/test_stepper.py, beside the resume tests that use it."""

import math

import numpy as np
import xarray as xr

from solver.store import WALL_ATTRS, store_differences


def run_like(**attrs):
    ds = xr.Dataset(
        {
            "z_center": ("t", np.array([0.0, 0.1, np.nan])),
            "iterations": ("step", np.array([3, 4], dtype=np.int32)),
            "wall_step": ("step", np.array([0.01, 0.02])),
        },
        coords={"t": [0.0, 0.2, 0.4]},
    )
    ds.attrs.update(status="ok", wall_time=1.0, compressed_first_t=math.nan, n_steps=2, **attrs)
    return ds


def test_nan_attributes_and_nan_values_on_both_sides_are_the_same_run():
    a, b = run_like(), run_like()
    b.attrs["wall_time"] = 2.0  # wall clock: ignored by default
    b["wall_step"].values[:] = 0.5
    assert store_differences(a, b) == []


def test_nan_against_a_number_is_a_difference():
    a, b = run_like(), run_like(compressed_min=0.1)
    a.attrs["compressed_min"] = math.nan
    b.attrs["compressed_first_t"] = 3.0
    diffs = store_differences(a, b)
    assert [d.split(":")[0] for d in diffs] == [
        "attribute 'compressed_first_t'",
        "attribute 'compressed_min'",
    ]


def test_a_changed_value_names_the_variable_and_where_it_starts():
    a, b = run_like(), run_like()
    b["z_center"].values[1] = 0.1 + 1e-15
    (d,) = store_differences(a, b)
    assert d.startswith("variable 'z_center': 1 values differ, from index (1,)")


def test_signed_zero_and_missing_fields_are_differences():
    a, b = run_like(), run_like()
    b["z_center"].values[0] = -0.0  # equal as numbers, not bit for bit
    b.attrs["resumed_from"] = "[1.5]"
    del b["iterations"]
    diffs = store_differences(a, b)
    assert "variable 'iterations' only in the first store" in diffs
    assert "attribute 'resumed_from' only in the second store" in diffs
    assert any(d.startswith("variable 'z_center': equal values with different bit patterns") for d in diffs)
    assert store_differences(a, b, ignore_vars={"iterations", "z_center", "wall_step"},
                             ignore_attrs=WALL_ATTRS | {"resumed_from"}) == []  # fmt: skip


def test_stores_on_disk_compare_like_datasets(tmp_path):
    a, b = run_like(), run_like()
    a.to_zarr(tmp_path / "a.zarr", zarr_format=2, consolidated=True)
    b.attrs["status"] = "blew_up"
    b.to_zarr(tmp_path / "b.zarr", zarr_format=2, consolidated=True)
    assert store_differences(tmp_path / "a.zarr", a) == []
    assert store_differences(tmp_path / "a.zarr", tmp_path / "b.zarr") == [
        "attribute 'status': 'ok' != 'blew_up'"
    ]
