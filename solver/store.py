"""Run stores on disk: the atomic writer, the integrity check, quarantine of a damaged store,
and the empty store of a run whose simulator raised.

A store is written to ``<store>.partial-<pid>`` and renamed into place only when complete, so a
half-written store is never taken for a finished one. The layout (the store contract of
DESIGN.md) is documented at :func:`solver.simulation.simulate`.
"""

from __future__ import annotations

import json
import os
import shutil
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from .grid import chord_nodes

__all__ = [
    "write_store",
    "verify_store",
    "quarantine_store",
    "error_dataset",
    "store_differences",
    "REQUIRED_VARS",
    "REQUIRED_ATTRS",
    "WALL_VARS",
    "WALL_ATTRS",
]


def write_store(ds: xr.Dataset, store) -> Path:
    """Write ``ds`` to ``store`` via ``<store>.partial-<pid>`` and an atomic rename."""
    store = Path(store)
    # a partial name of its own per process: two writers never share one
    partial = store.with_name(f"{store.name}.partial-{os.getpid()}")
    if partial.exists():
        shutil.rmtree(partial)
    enc = {v: {"chunks": _chunks(ds[v])} for v in ds.data_vars}
    ds.to_zarr(partial, mode="w", encoding=enc, consolidated=True, zarr_format=2)
    if store.exists():
        shutil.rmtree(store)
    os.replace(partial, store)
    _remove_stale_partials(store)
    return store


def _remove_stale_partials(store: Path) -> None:
    """Delete ``<store>.partial-<pid>`` left by writers that were killed (their pid is gone):
    the store they were writing is now complete, so they hold nothing of value."""
    for p in store.parent.glob(f"{store.name}.partial-*"):
        try:
            pid = int(p.name.rsplit("-", 1)[1])
            os.kill(pid, 0)  # raises if no such process
        except ProcessLookupError:
            shutil.rmtree(p, ignore_errors=True)
        except (ValueError, PermissionError, OSError):
            continue


def _chunks(da: xr.DataArray) -> tuple:
    # chunk along time so a store has few files: whole run in <= a few chunks per variable
    return tuple(max(1, min(s, 4096) if d in ("t", "step") else s) for d, s in zip(da.dims, da.shape))


#: variables every finished run store has (the store contract)
REQUIRED_VARS = ("r", "z_center", "z_asymm", "zc_mean", "iterations")
REQUIRED_ATTRS = ("case", "run_id", "status", "t_reached")


def verify_store(path, run_id: str | None = None, deep: bool = False) -> str | None:
    """Why the run store at ``path`` cannot be trusted, or None if it looks complete.

    Checks that it opens, carries the contract's attributes and variables, matches ``run_id``
    and has consistent lengths; ``deep=True`` also reads every array (catches damaged chunks).
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ds = xr.open_zarr(str(path), consolidated=None)
        missing = [a for a in REQUIRED_ATTRS if a not in ds.attrs]
        if missing:
            return f"missing attributes {missing}"
        if run_id is not None and ds.attrs["run_id"] != run_id:
            return f"run id {ds.attrs['run_id']!r} does not match {run_id!r}"
        if ds.attrs["status"] != "error":  # an "error" run may legitimately hold no trajectory
            missing = [v for v in REQUIRED_VARS if v not in ds.variables]
            if missing:
                return f"missing variables {missing}"
            if ds.sizes.get("t", 0) < 1:
                return "no output times"
        if deep:
            for v in ds.data_vars:
                ds[v].values  # noqa: B018 - read every chunk
    except Exception as err:  # unreadable in any way: corrupt
        return f"unreadable: {type(err).__name__}: {err}"
    return None


def quarantine_store(path, reason: str) -> Path:
    """Move a corrupt store aside (``<store>.corrupt-<n>``, nothing deleted) with a note."""
    path = Path(path)
    n = 0
    while (dest := path.with_name(f"{path.name}.corrupt-{n}")).exists():
        n += 1
    os.replace(path, dest)
    (dest.with_name(dest.name + ".txt")).write_text(reason + "\n")
    return dest


def error_dataset(case, reason: str, wall_time: float = 0.0) -> xr.Dataset:
    """An empty run (no output times, no steps) with status ``error``: a simulator exception,
    recorded as data (``on_error: record``) so that a sweep completes."""
    from ._version import __version__

    a1 = chord_nodes(case.n_chord, case.chord_clustering)
    a2 = np.linspace(-case.chi, case.chi, case.n_span + 1)
    ni, nj = len(a1), len(a2)
    ds = xr.Dataset(
        {
            "r": (("t", "i", "j", "xyz"), np.empty((0, ni, nj, 3))),
            "z_center": (("t",), np.empty(0)),
            "z_asymm": (("t",), np.empty(0)),
            "zc_mean": (("t", "j"), np.empty((0, nj))),
            "energy_kinetic": (("t",), np.empty(0)),
            "energy_elastic": (("t",), np.empty(0)),
            "iterations": (("step",), np.empty(0, dtype=np.int32)),
            "residual": (("step",), np.empty(0)),
            "t_step": (("step",), np.empty(0)),
        },
        coords={"t": np.empty(0), "alpha1": ("i", a1), "alpha2": ("j", a2), "xyz": ["x", "y", "z"]},
    )
    ds.attrs.update(
        case=json.dumps(case.to_dict()),
        run_id=case.run_id,
        status="error",
        reason=reason,
        t_reached=0.0,
        wall_time=float(wall_time),
        n_steps=0,
        n_iterations=0,
        solver_version=__version__,
        stop_reason="failed",
    )
    return ds


#: wall-clock fields of a run store: the only ones two runs of one case may differ in
WALL_VARS = frozenset({"wall_step"})
WALL_ATTRS = frozenset({"wall_time", "settle_wall"})


def store_differences(a, b, ignore_vars=WALL_VARS, ignore_attrs=WALL_ATTRS) -> list[str]:
    """Every way two run stores (paths or Datasets) differ, bit for bit; [] if they are the same run.

    Variables and coordinates are compared by their raw bytes (shape, dtype and values: -0.0 and
    0.0 differ, NaN equals NaN of the same payload), attributes by value with NaN equal to NaN
    (a run that never compressed has ``compressed_first_t = nan`` on both sides). Fields in
    ``ignore_vars`` / ``ignore_attrs`` (default: the wall-clock ones) are skipped. Each entry
    names the field and, for arrays, the first differing index along the first dimension and the
    largest relative difference. The one comparison behind every bit-for-bit check (resume after
    a kill, the cluster test, a refactoring that must not change numbers)."""
    da, db = (_open(x) for x in (a, b))
    out = []
    names_a, names_b = set(da.variables) - set(ignore_vars), set(db.variables) - set(ignore_vars)
    for v in sorted(names_a ^ names_b):
        out.append(f"variable {v!r} only in {'the first' if v in names_a else 'the second'} store")
    for v in sorted(names_a & names_b):
        why = _array_difference(da[v].values, db[v].values)
        if why:
            out.append(f"variable {v!r}: {why} (dims {da[v].dims})")
    keys = (set(da.attrs) | set(db.attrs)) - set(ignore_attrs)
    for k in sorted(keys):
        if k not in da.attrs or k not in db.attrs:
            out.append(f"attribute {k!r} only in {'the first' if k in da.attrs else 'the second'} store")
        elif not _same_value(da.attrs[k], db.attrs[k]):
            out.append(f"attribute {k!r}: {da.attrs[k]!r} != {db.attrs[k]!r}")
    return out


def _open(x) -> xr.Dataset:
    if isinstance(x, xr.Dataset):
        return x
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return xr.open_zarr(str(x), consolidated=None)


def _array_difference(x: np.ndarray, y: np.ndarray) -> str | None:
    if x.shape != y.shape or x.dtype != y.dtype:
        return f"shape/dtype {x.shape} {x.dtype} vs {y.shape} {y.dtype}"
    if x.dtype.kind == "O" or x.dtype.kind in "US":
        return None if np.array_equal(x, y) else "values differ"
    if x.tobytes() == y.tobytes():
        return None
    if x.dtype.kind in "fc":
        diff = ~((x == y) | (np.isnan(x) & np.isnan(y)))
        if not diff.any():  # equal values, different bytes: -0.0 against 0.0, or NaN payloads
            return "equal values with different bit patterns (signed zeros or NaN payloads)"
        scale = np.nanmax(np.abs(y)) if np.isfinite(y).any() else 1.0
        rel = float(np.nanmax(np.abs(x - y)[diff]) / max(scale, 1e-300))
    else:
        diff, rel = x != y, float("nan")
    first = np.argwhere(diff)[0]
    return f"{int(diff.sum())} values differ, from index {tuple(int(i) for i in first)} (max rel. diff {rel:.3g})"


def _same_value(x, y) -> bool:
    """Attribute equality with NaN == NaN (scalars, lists and arrays)."""
    if isinstance(x, (list, tuple, np.ndarray)) or isinstance(y, (list, tuple, np.ndarray)):
        try:
            ax, ay = np.asarray(x), np.asarray(y)
        except Exception:
            return x == y
        if ax.shape != ay.shape:
            return False
        if ax.dtype.kind in "fc" and ay.dtype.kind in "fc":
            return bool(np.array_equal(ax, ay, equal_nan=True))
        return bool(np.array_equal(ax, ay))
    if isinstance(x, (float, np.floating)) and isinstance(y, (float, np.floating)):
        return (np.isnan(x) and np.isnan(y)) or x == y
    return bool(x == y)
