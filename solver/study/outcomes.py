"""Outcome of one run: what its Zarr store means, as one flat row (see docs/user-guide/outputs.md).

:func:`classify` reads a store (or an opened :class:`xarray.Dataset`) with the layout of
``solver.simulate`` and returns a dict of plain values (``None`` for "not applicable"). Every
decision is a small function on arrays, validated on synthetic signals of each class
(tests/test_outcomes.py), with its thresholds in :data:`DEFAULTS` (override with ``classify:`` in the
config):

* **status passthrough**: status, reason, stop_reason, t_reached, cost (wall time, steps, iterations).
* **growth phase** (:func:`growth_phase`) on A(t) = max over the membrane of |z|, for t >= t_transient:
  if A grows by ``growth_factor`` after its minimum (or ends at >= linear_max, twice its minimum)
  the run is unstable and the rate is the
  least-squares slope of log A from a quarter of the way between the minimum and the first time A
  reaches ``min(linear_max, linear_rel * max A)`` (the linear phase) up to that time; otherwise the
  slope is fitted over the last three quarters of the record and gives stable (< -growth_tol),
  unstable (> growth_tol) or neutral; a record at large amplitude (>= linear_max) from the start-up
  on is unstable without a rate. The solver's ``stop_reason`` ``grew``/``decayed`` overrides.
  The type is read from the sign of z at the point of largest |z| at the end of the fit window,
  divided by the fitted exponential: at most one sign change -> divergence; three or more with
  regular spacing (coefficient of variation of half periods < irregular_cv) -> flutter_divergence
  with its frequency; otherwise oscillatory_irregular (paper fig. 19, empty triangles).
* **late window**: the last ``late_fraction`` of the record; for a run stopped by ``settled``, the
  trailing samples within ``steady_tol`` (relative to its max|z|) of the final field
  (:func:`settled_slice`), so that the approach to the state is not read as fluctuation. A settled
  run's long-time class is ``steady``: the solver verified it (Newton's state within settle_tol,
  the engine's leading rate < 0). Otherwise the long-time class (:func:`long_time`)
  from the full z field: flat (stable, or max|z| < flat_abs), undetermined (fewer than
  min_late_points samples), growing (still growing: stopped on
  growth, or the late window's log-amplitude slope > growth_tol with a twofold rise or with
  max|z| still < linear_max), steady
  (rms fluctuation / rms level < steady_tol), periodic (the multichannel autocorrelation has a peak
  >= 1 - periodic_tol at a lag <= half the window), else nonperiodic; dominant frequency = peak of
  the summed periodogram (Hann window).
* spanwise **symmetry** (median of z_asymm in the late window < symmetric_tol), **sidedness** of
  z_center (up_down when it spends >= updown_frac of the window on each side and swings past
  +-updown_level x max|z_center|; else one_sided_up / one_sided_down), and spanwise **waves**
  (:func:`spanwise_waves`) from the leading complex orthogonal mode of the analytic signal (in t)
  of <z>_c(alpha2, t): travelling index (Feeny 2008, J. Sound Vib. 310: 1/condition number of
  [Re psi, Im psi]; 0 standing, 1 travelling) >= travelling_tol -> travelling (with direction and
  speed), else standing (interior nodes) or in_phase (no interior node); none when the motion is not
  oscillating or its spanwise fluctuation is < wave_rel of the deflection.

Frequencies are in cycles per unit time (time unit L/U); growth rates in 1/time.
"""

from __future__ import annotations

import math
import os
import warnings

import numpy as np

__all__ = [
    "DEFAULTS",
    "COLUMNS",
    "classify",
    "growth_phase",
    "long_time",
    "settled_slice",
    "symmetry",
    "sidedness",
    "spanwise_waves",
    "open_run",
]

#: classifier thresholds (documented in docs/user-guide/outputs.md, "Classifier thresholds")
DEFAULTS = {
    "t_transient": 1.0,  # ignore t < t_transient in the growth fit (start-up, prescribed steps)
    "linear_max": 0.05,  # the linear phase ends where max|z| reaches this (chord = 2) ...
    "linear_rel": 0.1,  # ... or this fraction of the run's maximum, whichever is smaller
    "growth_factor": 10.0,  # growth by this factor after the minimum -> unstable
    "growth_tol": 0.002,  # |rate| below this is neutral (1/time)
    "hysteresis": 0.2,  # sign changes count when |u| exceeds this fraction of its envelope
    "irregular_cv": 0.3,  # half-period coefficient of variation above this -> irregular
    "late_fraction": 0.3,  # late window: last 30 % of the record
    "flat_abs": 1e-6,  # max|z| below this in the late window -> flat
    "steady_tol": 0.01,  # rms fluctuation / rms level below this -> steady
    "periodic_tol": 0.05,  # autocorrelation peak >= 1 - periodic_tol -> periodic
    "symmetric_tol": 0.01,  # median z_asymm below this -> symmetric
    "updown_frac": 0.1,  # up_down: at least this fraction of the window on each side ...
    "updown_level": 0.25,  # ... and swings beyond +-updown_level * max|z_center|
    "wave_rel": 0.01,  # spanwise fluctuation rms / max|<z>_c| below this -> no waves
    "travelling_tol": 0.5,  # travelling index above this -> travelling
    "min_points": 6,  # fewer samples than this in a fit window -> undetermined
    "min_late_points": 20,  # fewer samples than this in the late window -> long_time undetermined
}

#: outcome columns in table order (see docs/user-guide/outputs.md, "Tables and their columns", for
#: their meaning)
COLUMNS = [
    "status",
    "reason",
    "stop_reason",
    "t_reached",
    "stability",
    "growth_rate",
    "growth_t0",
    "growth_t1",
    "instability",
    "growth_frequency",
    "long_time",
    "frequency",
    "period",
    "late_t0",
    "late_t1",
    "symmetry",
    "z_asymm_late",
    "asymm_growth_rate",
    "sidedness",
    "z_center_mean",
    "z_center_amp",
    "waves",
    "travelling_index",
    "wave_nodes",
    "wave_direction",
    "wave_speed",
    "wave_mode_energy",
    "amplitude",
    "dz_mean",
    "min_tension",
    "wall_time",
    "n_steps",
    "n_iterations",
    "iterations_per_step",
    "iterations_max",
    "solver_version",
]


def _p(params) -> dict:
    p = dict(DEFAULTS)
    if params:
        unknown = set(params) - set(DEFAULTS)
        if unknown:
            raise ValueError(f"unknown classify parameter(s) {sorted(unknown)}; allowed {sorted(DEFAULTS)}")
        p.update(params)
    return p


def _f(x):
    """Plain float or None (JSON-able)."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


# ----- growth phase ------------------------------------------------------------------------------


def _slope(t, y) -> float:
    if len(t) < 2:
        return float("nan")
    A = np.vstack([t - t.mean(), np.ones_like(t)]).T
    return float(np.linalg.lstsq(A, y, rcond=None)[0][0])


def _running_max(a, m: int) -> np.ndarray:
    """max of a over the centred window [k - m, k + m] (clipped at the ends)."""
    a = np.asarray(a, float)
    if m < 1 or len(a) < 2:
        return a.copy()
    pad = np.concatenate([np.full(m, -np.inf), a, np.full(m, -np.inf)])
    return np.lib.stride_tricks.sliding_window_view(pad, 2 * m + 1).max(axis=1)


def _sign_changes(t, u, hysteresis) -> list[float]:
    """Times of sign changes of u, counted with hysteresis relative to a running envelope."""
    n = len(u)
    if n < 3:
        return []
    a = np.abs(u)
    env = _running_max(a, max(2, n // 10))
    state, last_k, times = 0, None, []
    for k in range(n):
        if env[k] == 0 or a[k] <= hysteresis * env[k]:
            continue
        s = 1 if u[k] > 0 else -1
        if state == 0:
            state, last_k = s, k
        elif s != state:
            # zero crossing between the last sample of the old sign and this one
            j = k
            while j > last_k and np.sign(u[j - 1]) != state:
                j -= 1
            t0, t1, u0, u1 = t[j - 1], t[j], u[j - 1], u[j]
            tc = t0 + (t1 - t0) * (u0 / (u0 - u1)) if u0 != u1 else t0
            times.append(float(tc))
            state, last_k = s, k
        else:
            last_k = k
    return times


def oscillation(t, u, params=None) -> tuple[str, float]:
    """('none' | 'regular' | 'irregular', frequency) of the sign changes of u (already detrended)."""
    p = _p(params)
    tc = _sign_changes(np.asarray(t, float), np.asarray(u, float), p["hysteresis"])
    if len(tc) <= 1:
        return "none", float("nan")
    half = np.diff(tc)
    freq = 1.0 / (2.0 * half.mean())
    if len(tc) < 3:
        return "irregular", freq
    cv = half.std() / half.mean()
    return ("regular" if cv < p["irregular_cv"] else "irregular"), freq


def growth_phase(t, amp, probe=None, stop_reason=None, params=None) -> dict:
    """Stability, growth rate and instability type from the amplitude A(t) = max|z| and a probe.

    ``probe`` is z(t) at one point (or a callable ``k -> z(t)`` at the point of largest |z| at sample
    ``k``); see the module docstring for the rules.
    """
    p = _p(params)
    t = np.asarray(t, float)
    amp = np.asarray(amp, float)
    out = {
        "stability": "undetermined",
        "growth_rate": None,
        "growth_t0": None,
        "growth_t1": None,
        "instability": None,
        "growth_frequency": None,
    }
    ok = (t >= p["t_transient"]) & np.isfinite(amp) & (amp > 0)
    idx = np.nonzero(ok)[0]
    if len(idx) < p["min_points"]:
        if stop_reason == "grew":
            out["stability"] = "unstable"
        elif stop_reason == "decayed":
            out["stability"] = "stable"
        return out
    tt = t[idx]
    # log of the running-max envelope (fills the dips of max|z| at sign changes)
    la = np.log(_running_max(amp[idx], max(1, len(idx) // 40)))
    k_min = int(np.argmin(la))
    # sustained growth: the last tenth of the record lies growth_factor above the minimum
    tail = la[-max(1, len(la) // 10) :].mean()
    # ... or it ends deflected (max|z| >= linear_max), at least twice its minimum: the flat state
    # did not come back even though the start-up transient was large
    grew = tail - la[k_min] >= math.log(p["growth_factor"]) or (
        tail >= math.log(p["linear_max"]) and tail - la[k_min] >= math.log(2.0)
    )
    if grew:
        thr = min(math.log(p["linear_max"]), math.log(p["linear_rel"]) + la[k_min:].max())
        thr = max(thr, la[k_min] + math.log(2.0))
        above = np.nonzero(la[k_min:] >= thr)[0]
        k_sat = k_min + (int(above[0]) if above.size else len(la) - k_min - 1)
        k_a = k_min + (k_sat - k_min) // 4
        if k_sat - k_a + 1 < p["min_points"]:
            k_a = max(0, k_sat - p["min_points"] + 1)
        w = slice(k_a, k_sat + 1)
    else:
        # decay (or neutral): up to where the envelope first comes within a factor 2 of its minimum
        # (beyond that lies the noise floor), without the first quarter (faster modes)
        k_end = int(np.nonzero(la <= la[k_min] + math.log(2.0))[0][0])
        if k_end + 1 < p["min_points"]:
            k_end = len(la) - 1
        k_a = k_end // 4
        if k_end - k_a + 1 < p["min_points"]:
            k_a = max(0, k_end - p["min_points"] + 1)
        w = slice(k_a, k_end + 1)
    rate = _slope(tt[w], la[w])
    if not grew and stop_reason != "decayed" and tail >= math.log(p["linear_max"]):
        # at large amplitude from the start-up on (no linear phase to fit): the flat state did
        # not come back, the growth rate is not measurable
        out["stability"] = "unstable"
        return out
    out["growth_rate"] = _f(rate)
    out["growth_t0"], out["growth_t1"] = _f(tt[w][0]), _f(tt[w][-1])
    if stop_reason == "grew" or grew:
        stab = "unstable"
    elif stop_reason == "decayed":
        stab = "stable"
    elif rate < -p["growth_tol"]:
        stab = "stable"
    elif rate > p["growth_tol"]:
        stab = "unstable"
    else:
        stab = "neutral"
    out["stability"] = stab
    if probe is not None:
        k_end = idx[w][-1]
        z = probe(k_end) if callable(probe) else np.asarray(probe, float)
        zz = np.asarray(z, float)[idx][w]
        u = zz * np.exp(-rate * (tt[w] - tt[w][0]))
        kind, freq = oscillation(tt[w], u, p)
        out["growth_frequency"] = _f(freq)
        if stab == "unstable":
            out["instability"] = {
                "none": "divergence",
                "regular": "flutter_divergence",
                "irregular": "oscillatory_irregular",
            }[kind]
    return out


# ----- late window -------------------------------------------------------------------------------


def _uniform(t, X):
    """Resample X (along axis 0) onto a uniform grid when t is not uniform."""
    t = np.asarray(t, float)
    if len(t) < 3:
        return t, X
    dt = np.diff(t)
    if np.allclose(dt, dt.mean(), rtol=1e-6, atol=1e-12):
        return t, X
    tu = np.linspace(t[0], t[-1], len(t))
    Xf = X.reshape(len(t), -1)
    Xu = np.stack([np.interp(tu, t, Xf[:, c]) for c in range(Xf.shape[1])], axis=1)
    return tu, Xu.reshape((len(t),) + X.shape[1:])


def late_slice(t, params=None) -> slice:
    p = _p(params)
    t = np.asarray(t, float)
    if len(t) == 0:
        return slice(0, 0)
    t0 = t[-1] - p["late_fraction"] * (t[-1] - t[0])
    k = int(np.searchsorted(t, t0))
    k = min(k, max(0, len(t) - p["min_points"]))
    return slice(k, len(t))


def settled_slice(zf, params=None) -> slice:
    """The late window of a run stopped by ``settled``: the trailing samples of zf (t, nodes) whose
    field is within ``steady_tol`` x max|z| of the final one (at least the final sample)."""
    p = _p(params)
    zf = np.asarray(zf, float)
    if len(zf) == 0:
        return slice(0, 0)
    off = np.abs(zf - zf[-1]).max(axis=1) > p["steady_tol"] * np.abs(zf[-1]).max()
    # the final sample is never off, so the window holds at least it
    k = len(zf) - int(np.argmax(off[::-1])) if off.any() else 0
    return slice(k, len(zf))


def _autocorr(X) -> np.ndarray:
    """Normalized multichannel autocorrelation (unbiased), X: (n, channels), mean removed."""
    n = X.shape[0]
    nfft = 1 << (2 * n - 1).bit_length()
    F = np.fft.rfft(X, n=nfft, axis=0)
    r = np.fft.irfft((F * F.conj()).real.sum(axis=1), n=nfft)[:n]
    r = r / (n - np.arange(n))
    return r / r[0] if r[0] > 0 else r


def _parabolic(y, k):
    if 0 < k < len(y) - 1:
        a, b, c = y[k - 1], y[k], y[k + 1]
        den = a - 2 * b + c
        if den < 0:
            d = min(0.5, max(-0.5, 0.5 * (a - c) / den))
            return k + d, b - 0.25 * (a - c) * d
    return float(k), y[k]


def dominant_frequency(t, X) -> float:
    t, X = _uniform(t, np.asarray(X, float))
    X = X.reshape(len(t), -1)
    n = len(t)
    if n < 4:
        return float("nan")
    X = X - X.mean(axis=0)
    P = (np.abs(np.fft.rfft(X * np.hanning(n)[:, None], axis=0)) ** 2).sum(axis=1)
    if len(P) < 3 or P[1:].max() <= 0:
        return float("nan")
    k = 1 + int(np.argmax(P[1:]))
    kk, _ = _parabolic(np.log(P + 1e-300), k)
    return float(kk / (n * (t[1] - t[0])))


def long_time(t, Z, stability="unstable", stop_reason=None, params=None) -> dict:
    """Long-time class of the late window of the field Z (t, ...): see the module docstring."""
    p = _p(params)
    out = {"long_time": None, "frequency": None, "period": None}
    t = np.asarray(t, float)
    Z = np.asarray(Z, float)
    if len(t) < p["min_points"]:
        return out
    X = Z.reshape(len(t), -1)
    amp = np.abs(X).max(axis=1)
    if stability == "stable" or stop_reason == "decayed" or amp.max() < p["flat_abs"]:
        out["long_time"] = "flat"
        return out
    if len(t) < p["min_late_points"]:
        out["long_time"] = "undetermined"
        return out
    la = np.log(np.maximum(amp, 1e-300))
    q = max(1, len(la) // 4)
    # still growing: a rising log-amplitude that doubled over the window, or any steady rise while
    # the amplitude is still in the linear range
    if stop_reason == "grew" or (
        _slope(t, la) > p["growth_tol"]
        and (la[-q:].mean() - la[:q].mean() > math.log(2.0) or amp.max() < p["linear_max"])
    ):
        out["long_time"] = "growing"
        return out
    level = math.sqrt(float(np.mean(X**2)))
    fl = math.sqrt(float(np.mean(X.var(axis=0))))
    if level == 0 or fl / level < p["steady_tol"]:
        out["long_time"] = "steady"
        return out
    tu, Xu = _uniform(t, X)
    Xc = Xu - Xu.mean(axis=0)
    r = _autocorr(Xc)
    n = len(r)
    below = np.nonzero(r < 0.5)[0]
    periodic = False
    if below.size and below[0] < n // 2:
        k0 = int(below[0])
        seg = r[k0 : n // 2 + 1]
        if seg.size:
            kmax = int(np.argmax(seg))
            best = seg[kmax]
            # first local maximum that is nearly as high as the best one
            cand = None
            for k in range(1, len(seg) - 1):
                if seg[k] >= seg[k - 1] and seg[k] >= seg[k + 1] and seg[k] >= best - 0.02:
                    cand = k0 + k
                    break
            kk, val = _parabolic(r, cand) if cand is not None and cand >= 3 else (0.0, -1.0)
            if val >= 1 - p["periodic_tol"]:
                periodic = True
                out["period"] = _f(kk * (tu[1] - tu[0]))
    out["long_time"] = "periodic" if periodic else "nonperiodic"
    f = dominant_frequency(tu, Xc)
    out["frequency"] = _f(f)
    if periodic and out["period"] and math.isfinite(f) and f > 0:
        # the spectral peak is a harmonic m of the period: use it to sharpen the lag estimate
        m = round(f * out["period"])
        if m >= 1 and abs(f * out["period"] - m) < 0.1:
            out["period"] = _f(m / f)
    return out


def symmetry(z_asymm, params=None) -> dict:
    p = _p(params)
    za = np.asarray(z_asymm, float)
    za = za[np.isfinite(za)]
    if za.size == 0:
        return {"symmetry": None, "z_asymm_late": None}
    med = float(np.median(za))
    return {"symmetry": "symmetric" if med < p["symmetric_tol"] else "asymmetric", "z_asymm_late": med}


def sidedness(z_center, params=None) -> dict:
    p = _p(params)
    zc = np.asarray(z_center, float)
    zc = zc[np.isfinite(zc)]
    out = {"sidedness": None, "z_center_mean": None, "z_center_amp": None}
    if zc.size == 0:
        return out
    out["z_center_mean"] = float(zc.mean())
    out["z_center_amp"] = float(0.5 * (zc.max() - zc.min()))
    A = np.abs(zc).max()
    if A == 0:
        return out
    fpos = float(np.mean(zc > 0))
    swings = zc.max() > p["updown_level"] * A and zc.min() < -p["updown_level"] * A
    if swings and min(fpos, 1 - fpos) >= p["updown_frac"]:
        out["sidedness"] = "up_down"
    else:
        out["sidedness"] = "one_sided_up" if zc.mean() > 0 else "one_sided_down"
    return out


def spanwise_waves(t, zc, alpha2, params=None) -> dict:
    """Standing vs travelling spanwise waves from <z>_c(t, alpha2) over a window (see module doc)."""
    from scipy.signal import hilbert

    p = _p(params)
    out = {
        "waves": "none",
        "travelling_index": None,
        "wave_nodes": None,
        "wave_direction": None,
        "wave_speed": None,
        "wave_mode_energy": None,
    }
    t = np.asarray(t, float)
    zc = np.asarray(zc, float)
    a2 = np.asarray(alpha2, float)
    if len(t) < p["min_points"] or zc.size == 0:
        return out
    t, zc = _uniform(t, zc)
    X = zc - zc.mean(axis=0)
    scale = np.abs(zc).max()
    if scale == 0 or math.sqrt(float(np.mean(X**2))) < p["wave_rel"] * scale:
        return out
    A = hilbert(X, axis=0)
    _, S, Vh = np.linalg.svd(A, full_matrices=False)
    psi = Vh[0]  # spatial pattern as it appears in A[t, j] = u(t) s psi[j]
    out["wave_mode_energy"] = float(S[0] ** 2 / np.sum(S**2))
    sv = np.linalg.svd(np.column_stack([psi.real, psi.imag]), compute_uv=False)
    tau = float(sv[1] / sv[0]) if sv[0] > 0 else 0.0
    out["travelling_index"] = tau
    # nodes: sign changes of the phase-aligned real part where the mode is not negligible
    theta = 0.5 * np.angle(np.sum(psi**2))
    re = (psi * np.exp(-1j * theta)).real
    mag = np.abs(psi)
    keep = mag > 0.1 * mag.max()
    s = np.sign(re[keep])
    out["wave_nodes"] = int(np.sum(s[1:] != s[:-1]))
    if tau >= p["travelling_tol"]:
        out["waves"] = "travelling"
        dphi = np.angle(psi[1:] * psi[:-1].conj())
        wgt = mag[1:] * mag[:-1]
        mid = 0.5 * (a2[1:] + a2[:-1])
        da = np.diff(a2)

        def mean_grad(sel):
            return float(np.sum((dphi / da * wgt)[sel]) / max(np.sum(wgt[sel]), 1e-300))

        gl, gr = mean_grad(mid < 0), mean_grad(mid > 0)
        # phase decreasing with alpha2 = a wave moving towards +alpha2
        if gl < 0 and gr < 0:
            out["wave_direction"] = "+"
        elif gl > 0 and gr > 0:
            out["wave_direction"] = "-"
        elif gl < 0 < gr:
            out["wave_direction"] = "inward"
        else:
            out["wave_direction"] = "outward"
        k = float(np.sum(np.abs(dphi / da) * wgt) / max(np.sum(wgt), 1e-300))
        f = dominant_frequency(t, X)
        if k > 0 and math.isfinite(f):
            out["wave_speed"] = 2 * math.pi * f / k
    else:
        out["waves"] = "standing" if out["wave_nodes"] >= 1 else "in_phase"
    return out


# ----- one run ---------------------------------------------------------------------------------


def open_run(path):
    """Open a run store lazily with xarray (consolidated or not)."""
    import xarray as xr

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return xr.open_zarr(str(path), consolidated=None)


def _attr(ds, name, default=None):
    v = ds.attrs.get(name, default)
    if isinstance(v, (np.generic,)):
        v = v.item()
    return v


def classify(ds_or_path, params=None) -> dict:
    """One outcome row (dict) for a run store or dataset; ``run_id`` first, then :data:`COLUMNS`."""
    p = _p(params)
    ds = open_run(ds_or_path) if isinstance(ds_or_path, (str, os.PathLike)) else ds_or_path
    row = {"run_id": _attr(ds, "run_id")}
    row.update({c: None for c in COLUMNS})
    status = _attr(ds, "status", "error")
    stop_reason = _attr(ds, "stop_reason")
    row.update(
        status=status,
        reason=_attr(ds, "reason", ""),
        stop_reason=stop_reason,
        t_reached=_f(_attr(ds, "t_reached")),
        wall_time=_f(_attr(ds, "wall_time")),
        n_steps=_attr(ds, "n_steps"),
        n_iterations=_attr(ds, "n_iterations"),
        solver_version=_attr(ds, "solver_version"),
    )
    if row["n_steps"] and row["n_iterations"] is not None:
        row["iterations_per_step"] = _f(row["n_iterations"] / row["n_steps"])
    if "iterations" in ds and ds.sizes.get("step", 0):
        row["iterations_max"] = int(np.nanmax(ds["iterations"].values))
    if "t" not in ds.dims or ds.sizes["t"] == 0 or "r" not in ds:
        return row
    if "min_tension" in ds and np.isfinite(ds["min_tension"].values).any():
        row["min_tension"] = _f(np.nanmin(ds["min_tension"].values))
    t = ds["t"].values.astype(float)
    z = ds["r"].sel(xyz="z").values.astype(float)  # (t, i, j)
    zf = z.reshape(len(t), -1)
    amp = np.abs(zf).max(axis=1)

    def probe(k):
        return zf[:, int(np.argmax(np.abs(zf[k])))]

    row.update(growth_phase(t, amp, probe, stop_reason=stop_reason, params=p))
    if status != "ok":
        return row  # late-time outcomes only for runs that finished
    settled = stop_reason == "settled"
    late = settled_slice(zf, p) if settled else late_slice(t, p)
    tl = t[late]
    row["late_t0"], row["late_t1"] = _f(tl[0]), _f(tl[-1])
    row["amplitude"] = _f(np.abs(zf[late]).max())
    row["dz_mean"] = _f(np.mean(zf[late].max(axis=1) - zf[late].min(axis=1)))
    if settled:  # verified by the solver (Newton's state, the engine's rate < 0): not re-derived
        flat = row["stability"] == "stable" or row["amplitude"] < p["flat_abs"]
        row.update(long_time="flat" if flat else "steady")
    else:
        row.update(long_time(tl, z[late], stability=row["stability"], stop_reason=stop_reason, params=p))
    if row["long_time"] in ("flat", "growing", "undetermined"):
        return row
    if row["long_time"] == "steady":
        row["waves"] = "none"
    if "z_asymm" in ds:
        za = ds["z_asymm"].values[late]
        row.update(symmetry(za, p))
        ok = np.isfinite(za) & (za > 0)
        if ok.sum() >= 2:
            row["asymm_growth_rate"] = _f(_slope(tl[ok], np.log(za[ok])))
    if "z_center" in ds:
        row.update(sidedness(ds["z_center"].values[late], p))
    if "zc_mean" in ds and row["long_time"] in ("periodic", "nonperiodic"):
        a2 = ds["alpha2"].values if "alpha2" in ds.coords else np.linspace(-1, 1, ds.sizes["j"])
        row.update(spanwise_waves(tl, ds["zc_mean"].values[late], a2, p))
    return row
