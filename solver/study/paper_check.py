"""Paper checks: the paper's statements about named parameter points, checked against the runs.

A scene of kind ``paper_check`` lists ``points``; each point is a case (Case fields, as in any
scene) plus a ``claim`` (or a list of claims) in machine-checkable form::

    points:
      - R1: {log10: -0.5}
        T0: {log10: -0.5}
        ic: skewed
        t_end: 100.0
        claim:
          id: fig02a-switch              # unique in the config
          figure: "2"                    # the paper's figure (numbering of its source)
          panel: "(a)"                   # free text: the panel or cell
          quote: "Near t = 29, the membrane suddenly shifts to a spanwise-symmetric shape"
          note: "t_end = 100 covers the switch and the single hump by t = 41"   # optional
          expect:                        # one row of results/tables/paper_check.csv per key
            symmetry: symmetric          # an outcome column: a value or a list of accepted values
            shape: single_hump           # shape of the late-time spanwise profile (see below)
            switch_time: {series: z_asymm, level: 0.1, direction: down, min: 23, max: 35}

What an expectation checks (:data:`QUANTITIES`):

* the **categorical outcome columns** of :func:`solver.study.outcomes.classify` (:data:`CATEGORICAL`:
  stability, instability, long_time, symmetry, sidedness, waves, wave_direction): the measured
  class must be the value given, or one of the list;
* the **numeric outcome columns** (:data:`NUMERIC`: growth_rate, frequency, z_center_mean, ...):
  ``{min: a, max: b}`` (either bound may be left out) or ``{value: v, tol: d}`` (= [v - d, v + d]);
  ``abs: true`` compares the absolute value (a mean deflection whose sign the paper leaves open);
* ``shape``: the shape class of a profile (:func:`profile_shape`): ``flat``, ``single_hump``,
  ``two_bumps`` (a peak and a trough), ``two_peaks`` (two extrema of one sign), ``three_extrema``,
  ``multi_extrema``; written as a class (or list), or
  ``{is: <class or list>, section: span | midchord | midspan, at: mean | last | <time>, rel: 0.05}``:
  ``section`` ``span`` is the chordwise mean <z>_c(alpha2) (default), ``midchord`` z(0, alpha2),
  ``midspan`` z(alpha1, 0) (the chordwise section); ``at`` ``mean`` (default) is the time mean over
  the classifier's late window, ``last`` the last stored time, a number the stored time nearest it;
* ``switch_time``: the first time after ``after`` (default 0) at which a series crosses ``level``
  going ``down`` (from >= level to < level) or ``up``; ``series`` is ``z_asymm`` or ``z_center``
  (its absolute value); the expected window is ``{min, max}`` or ``{value, tol}`` as above. A
  record without such a crossing disagrees.

Verdicts (:data:`VERDICTS`): ``agree`` (the measured value is in the expected set or window),
``disagree``, or ``not computed``: the run is missing or did not finish (status other than
``ok``); the row then carries the run's status and time reached. A late-time class that the
classifier leaves empty for a finished run (e.g. ``symmetry`` of a run that decayed to flat) is
measured as ``none`` and disagrees. Every row names the resolution that produced it (panels, dt)
and t_end.

The attractors of the cell (issue 37). One run from the paper's start is one trajectory of a
possibly multistable cell; with an attractor census (``results/tables/attractors.csv`` of the
scenes of kind ``attractors``, :mod:`solver.study.attractors`) a disagreeing check is also
judged on the cell's attractors:

* ``agree: coexisting attractor``: the run disagrees, but an attractor of the cell (an
  attractors-table row ``A1``, ``A2``, ... that some start reached, or that no start reached and
  Newton found linearly stable) satisfies *every* check of the claim that is a feature of an
  attractor (:data:`ATTRACTOR_FEATURES`: the paper's state is that conjunction); column
  ``attractor`` names it (``;``-separated when several do; ``scene:A2`` when the cell has
  censuses in several scenes);
* ``disagree: no such attractor``: the cell has a census and none of its attractors does;
* ``disagree`` stays where the cell has no census (column ``census`` false), where the census has
  no attractor (no start settled, no stable Newton state: said in ``note``), and for checks that
  are not attractor features: the growth phase (stability, instability, growth rates), the
  spanwise waves, ``period`` (a run's autocorrelation lag, a multiple of the period of
  ``frequency``), ``dz_mean``, and the checks that need the run's store (``shape``,
  ``switch_time``): these are judged on the run only.

A claim's case and a census cell are the same cell when their
:func:`solver.study.attractors.cell_key` is (every Case field but the start and the run's length,
stop rule and output: bc, R1, R3, the pretensions, nu, chi, n_chord, n_span, dt, panel_scheme,
the solver's options, ...; a census to t = 300 serves a claim at t_end = 100). The columns
``census`` and ``attractor`` (after ``verdict``) are in the table only when it is built with an
attractors table (``attractors=`` of :func:`paper_check_table`); without one it is the table of
:data:`TABLE_COLUMNS`, as before.

:func:`parse_claims` normalizes and checks one point's claims at config expansion (errors are
:class:`solver.study.config_errors.ConfigError` naming the scene, the point and the key);
:func:`check_scene` evaluates the claims of one scene from its outcome table and run stores;
:func:`paper_check_table` gives ``results/tables/paper_check.csv`` for all paper_check scenes.
"""

from __future__ import annotations

import math

import numpy as np

from .config_errors import ConfigError
from .config_errors import close_hint as _close

__all__ = [
    "CATEGORICAL",
    "NUMERIC",
    "SHAPES",
    "QUANTITIES",
    "TABLE_COLUMNS",
    "CENSUS_COLUMNS",
    "VERDICTS",
    "ATTRACTOR_FEATURES",
    "turning_points",
    "profile_shape",
    "crossing_time",
    "parse_claims",
    "evaluate",
    "table_columns",
    "on_attractors",
    "is_attractor",
    "attractor_outcome",
    "satisfying_attractors",
    "census_of",
    "check_scene",
    "paper_check_table",
    "verdict_counts",
]

#: categorical outcome columns and their classes (solver.study.outcomes)
CATEGORICAL = {
    "stability": ("stable", "unstable", "neutral", "undetermined"),
    "instability": ("divergence", "flutter_divergence", "oscillatory_irregular"),
    "long_time": ("flat", "steady", "periodic", "nonperiodic", "growing", "undetermined"),
    "symmetry": ("symmetric", "asymmetric"),
    "sidedness": ("up_down", "one_sided_up", "one_sided_down"),
    "waves": ("travelling", "standing", "in_phase", "none"),
    "wave_direction": ("+", "-", "inward", "outward"),
}
#: numeric outcome columns a claim may bound
NUMERIC = (
    "growth_rate",
    "growth_frequency",
    "frequency",
    "period",
    "z_asymm_late",
    "asymm_growth_rate",
    "z_center_mean",
    "z_center_amp",
    "travelling_index",
    "wave_nodes",
    "wave_speed",
    "amplitude",
    "dz_mean",
)
#: shape classes of :func:`profile_shape`
SHAPES = ("flat", "single_hump", "two_bumps", "two_peaks", "three_extrema", "multi_extrema")
SECTIONS = ("span", "midchord", "midspan")
SERIES = ("z_asymm", "z_center")
QUANTITIES = (*CATEGORICAL, *NUMERIC, "shape", "switch_time")
CLAIM_KEYS = ("id", "figure", "panel", "quote", "note", "expect")
#: significance of an extremum of a profile: fraction of max |profile| (see profile_shape)
SHAPE_REL = 0.05
ID_CHARS = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.")
#: columns of results/tables/paper_check.csv
TABLE_COLUMNS = [
    "claim_id",
    "figure",
    "panel",
    "quote",
    "quantity",
    "expected",
    "measured",
    "verdict",
    "status",
    "t_reached",
    "resolution",
    "t_end",
    "scene",
    "run_id",
    "bc",
    "chi",
    "nu",
    "ic",
    "R1",
    "T0",
    "T0c",
    "T0s",
    "asymmetry_seed",
    "note",
]
#: columns after ``verdict`` of a table built with an attractors table (module doc)
CENSUS_COLUMNS = ["census", "attractor"]
#: the verdicts of a check (module doc), in the order the counts list them
VERDICTS = ("agree", "agree: coexisting attractor", "disagree", "disagree: no such attractor", "not computed")
#: the check quantities that are features of an attractor: quantity -> its column in
#: results/tables/attractors.csv (solver.study.attractors: the medians over the runs that reached
#: it, else the Newton state's); every other quantity is judged on the run only
ATTRACTOR_FEATURES = {
    "long_time": "long_time",
    "symmetry": "symmetry",
    "sidedness": "sidedness",
    "z_center_mean": "z_center_mean",
    "z_center_amp": "z_center_amp",
    "amplitude": "amplitude",
    "frequency": "frequency",
    "z_asymm_late": "z_asymm",
}
#: case fields copied into the claim entries of a scene spec (and the table)
CASE_SUMMARY = (
    "bc",
    "chi",
    "nu",
    "ic",
    "R1",
    "T0",
    "T0c",
    "T0s",
    "asymmetry_seed",
    "sigma",
    "n_chord",
    "n_span",
    "dt",
    "t_end",
    "stop",
)


# ----- the shape classifier ----------------------------------------------------------------------


def turning_points(p, h: float) -> list[tuple[int, int]]:
    """Alternating maxima (+1) and minima (-1) of the sequence ``p``, ends included, that stand out
    by at least ``h`` from their neighbouring turning points (zig-zag with hysteresis ``h``).

    Returns [(index, +1 | -1), ...] in order along ``p``; [] when p varies by less than h.
    """
    p = np.asarray(p, float)
    n = len(p)
    if n == 0:
        return []
    pts: list[tuple[int, int]] = []
    imax = imin = 0
    state, cand = 0, 0
    for k in range(1, n):
        if state == 0:
            if p[k] > p[imax]:
                imax = k
            if p[k] < p[imin]:
                imin = k
            if p[imax] - p[imin] >= h:
                if imin < imax:
                    pts.append((imin, -1))
                    state, cand = 1, imax
                else:
                    pts.append((imax, 1))
                    state, cand = -1, imin
        elif state == 1:
            if p[k] > p[cand]:
                cand = k
            elif p[cand] - p[k] >= h:
                pts.append((cand, 1))
                state, cand = -1, k
        else:
            if p[k] < p[cand]:
                cand = k
            elif p[k] - p[cand] >= h:
                pts.append((cand, -1))
                state, cand = 1, k
    if state != 0:
        pts.append((cand, state))
    return pts


def profile_shape(p, rel: float = SHAPE_REL, flat_abs: float = 1e-6) -> dict:
    """Shape class of a profile from its count of sign-consistent extrema.

    An extremum counts when it is a turning point of the zig-zag with hysteresis
    ``rel * max|p|`` (ends included, so a monotone profile of a free edge has its extremum there)
    and it is *sign-consistent*: a maximum above ``+rel * max|p|`` (a peak) or a minimum below
    ``-rel * max|p|`` (a trough). A dip between two peaks that stays positive is not counted.
    A profile that varies by less than the hysteresis is one extremum (a uniform deflection).

    Returns ``{"shape", "n_extrema", "signs"}``: shape ``flat`` (max|p| < flat_abs),
    ``single_hump`` (1), ``two_bumps`` (a peak and a trough), ``two_peaks`` (two of one sign),
    ``three_extrema`` (3), ``multi_extrema`` (4 or more); signs e.g. ``"+-+"`` along the profile.
    """
    p = np.asarray(p, float)
    p = p[np.isfinite(p)]
    scale = float(np.abs(p).max()) if p.size else 0.0
    if scale < flat_abs:
        return {"shape": "flat", "n_extrema": 0, "signs": ""}
    thr = rel * scale
    pts = turning_points(p, thr)
    if not pts:
        k = int(np.argmax(np.abs(p)))
        pts = [(k, 1 if p[k] > 0 else -1)]
    ext = [(k, s) for k, s in pts if s * p[k] > thr]
    signs = "".join("+" if s > 0 else "-" for _, s in ext)
    n = len(ext)
    if n == 0:
        shape = "flat"
    elif n == 1:
        shape = "single_hump"
    elif n == 2:
        shape = "two_bumps" if signs[0] != signs[1] else "two_peaks"
    elif n == 3:
        shape = "three_extrema"
    else:
        shape = "multi_extrema"
    return {"shape": shape, "n_extrema": n, "signs": signs}


def crossing_time(t, y, level: float, direction: str = "down", after: float = 0.0):
    """First time >= ``after`` at which ``y`` crosses ``level`` going ``down`` (from >= level to
    < level) or ``up`` (from < level to >= level), linearly interpolated between the two samples;
    None without such a crossing. Non-finite samples are skipped."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    ok = np.isfinite(t) & np.isfinite(y) & (t >= after)
    t, y = t[ok], y[ok]
    if len(t) < 2:
        return None
    above = y >= level
    if direction == "down":
        hit = np.nonzero(above[:-1] & ~above[1:])[0]
    elif direction == "up":
        hit = np.nonzero(~above[:-1] & above[1:])[0]
    else:
        raise ValueError(f"direction {direction!r}: allowed 'down' or 'up'")
    if hit.size == 0:
        return None
    k = int(hit[0])
    y0, y1 = y[k], y[k + 1]
    f = 0.0 if y1 == y0 else (level - y0) / (y1 - y0)
    return float(t[k] + min(max(f, 0.0), 1.0) * (t[k + 1] - t[k]))


# ----- claims in the config ----------------------------------------------------------------------


def _config_error(msg):
    return ConfigError(msg)


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _window(where: str, spec: dict, allowed_extra=()) -> dict:
    """{min, max} or {value, tol} -> {"min": a | None, "max": b | None}."""
    keys = set(spec) - set(allowed_extra)
    if keys <= {"min", "max"} and keys:
        lo, hi = spec.get("min"), spec.get("max")
        for k, v in (("min", lo), ("max", hi)):
            if v is not None and not _num(v):
                raise _config_error(f"{where}.{k} = {v!r} is invalid: allowed a number")
        if lo is not None and hi is not None and lo > hi:
            raise _config_error(f"{where}: min = {lo!r} > max = {hi!r}; allowed min <= max")
        return {"min": None if lo is None else float(lo), "max": None if hi is None else float(hi)}
    if keys == {"value", "tol"}:
        v, d = spec["value"], spec["tol"]
        if not _num(v) or not _num(d) or d < 0:
            raise _config_error(f"{where}: value = {v!r}, tol = {d!r} is invalid: allowed numbers, tol >= 0")
        return {"min": float(v - d), "max": float(v + d)}
    raise _config_error(
        f"{where} = {spec!r} is invalid: allowed {{min: a, max: b}} (either may be left out) "
        "or {value: v, tol: d}" + (f", with optional {', '.join(allowed_extra)}" if allowed_extra else "")
    )


def _classes(where: str, v, allowed) -> list[str]:
    vals = v if isinstance(v, list) else [v]
    if not vals:
        raise _config_error(f"{where}: empty list; allowed one of {', '.join(allowed)} or a list of them")
    for x in vals:
        if x not in allowed:
            raise _config_error(
                f"{where} = {x!r} is not allowed: allowed one of {', '.join(allowed)} (or a list of them)"
            )
    return list(dict.fromkeys(vals))


def _parse_check(where: str, q: str, v, case) -> dict:
    if q in CATEGORICAL:
        return {"quantity": q, "kind": "categorical", "allowed": _classes(where, v, CATEGORICAL[q])}
    if q in NUMERIC:
        if not isinstance(v, dict):
            raise _config_error(
                f"{where} = {v!r} is invalid: allowed {{min: a, max: b}} or {{value: v, tol: d}}"
            )
        absval = v.get("abs", False)
        if not isinstance(absval, bool):
            raise _config_error(f"{where}.abs = {absval!r} is invalid: allowed true or false")
        return {"quantity": q, "kind": "numeric", "abs": absval, **_window(where, v, ("abs",))}
    if q == "shape":
        spec = v if isinstance(v, dict) else {"is": v}
        for k in spec:
            if k not in ("is", "section", "at", "rel"):
                raise _config_error(f"{where}: unknown key {k!r}; allowed keys are: is, section, at, rel")
        if "is" not in spec:
            raise _config_error(f"{where}: 'is' is required (the expected shape: one of {', '.join(SHAPES)})")
        section = spec.get("section", "span")
        if section not in SECTIONS:
            raise _config_error(
                f"{where}.section = {section!r} is not allowed: allowed one of {', '.join(SECTIONS)}"
            )
        at = spec.get("at", "mean")
        if not (at in ("mean", "last") or (_num(at) and at >= 0)):
            raise _config_error(
                f"{where}.at = {at!r} is invalid: allowed 'mean' (late window), 'last' or a time >= 0"
            )
        if _num(at) and at > case.t_end + 1e-9:
            raise _config_error(f"{where}.at = {at!r} is after the point's t_end = {case.t_end:g}")
        rel = spec.get("rel", SHAPE_REL)
        if not _num(rel) or not 0 < rel < 1:
            raise _config_error(f"{where}.rel = {rel!r} is invalid: allowed a number in (0, 1)")
        return {
            "quantity": q,
            "kind": "shape",
            "allowed": _classes(f"{where}.is", spec["is"], SHAPES),
            "section": section,
            "at": at if isinstance(at, str) else float(at),
            "rel": float(rel),
        }
    if q == "switch_time":
        if not isinstance(v, dict):
            raise _config_error(
                f"{where} = {v!r} is invalid: allowed a mapping with series, level, "
                "direction, after and the window {min, max} or {value, tol}"
            )
        own = ("series", "level", "direction", "after")
        for k in ("series", "level", "direction"):
            if k not in v:
                raise _config_error(f"{where}: {k!r} is required")
        if v["series"] not in SERIES:
            raise _config_error(
                f"{where}.series = {v['series']!r} is not allowed: allowed one of {', '.join(SERIES)}"
            )
        if not _num(v["level"]) or v["level"] <= 0:
            raise _config_error(f"{where}.level = {v['level']!r} is invalid: allowed a number > 0")
        if v["direction"] not in ("down", "up"):
            raise _config_error(f"{where}.direction = {v['direction']!r} is not allowed: allowed down or up")
        after = v.get("after", 0.0)
        if not _num(after) or after < 0:
            raise _config_error(f"{where}.after = {after!r} is invalid: allowed a time >= 0")
        win = _window(where, {k: x for k, x in v.items() if k not in own})
        if win["min"] is not None and win["min"] > case.t_end:
            raise _config_error(
                f"{where}: the window starts at {win['min']:g}, after the point's t_end = {case.t_end:g}"
            )
        return {
            "quantity": q,
            "kind": "switch",
            "series": v["series"],
            "level": float(v["level"]),
            "direction": v["direction"],
            "after": float(after),
            **win,
        }
    raise AssertionError(q)  # pragma: no cover


def parse_claims(where: str, raw, case) -> list[dict]:
    """The claims of one point (a mapping or a list of mappings), checked and normalized.

    ``where`` names the scene and point (``"scene 'x': points[3]"``); ``case`` is the point's
    :class:`solver.case.Case` (times are checked against its t_end). Raises ConfigError.
    """
    items = raw if isinstance(raw, list) else [raw]
    if not items:
        raise _config_error(f"{where}: claim: an empty list; give at least one claim")
    out, seen = [], set()
    for n, c in enumerate(items):
        w = f"{where}: claim" + (f"[{n}]" if isinstance(raw, list) else "")
        if not isinstance(c, dict):
            raise _config_error(f"{w}: must be a mapping with keys {', '.join(CLAIM_KEYS)}, got {c!r}")
        for k in c:
            if k not in CLAIM_KEYS:
                raise _config_error(
                    f"{w}: unknown key {k!r}{_close(k, CLAIM_KEYS)}; allowed keys are: "
                    + ", ".join(CLAIM_KEYS)
                )
        for k in ("id", "figure", "quote", "expect"):
            if k not in c or c[k] in (None, ""):
                raise _config_error(f"{w}: {k!r} is required")
        cid = c["id"]
        if not isinstance(cid, str) or not set(cid) <= ID_CHARS:
            raise _config_error(f"{w}.id = {cid!r} is invalid: allowed letters, digits, '_', '-' and '.'")
        if cid in seen:
            raise _config_error(f"{w}.id = {cid!r} is used twice in this point")
        seen.add(cid)
        for k in ("figure", "panel", "quote", "note"):
            if k in c and not isinstance(c[k], (str, int, float)):
                raise _config_error(f"{w}.{k} = {c[k]!r} is invalid: allowed text")
        exp = c["expect"]
        if not isinstance(exp, dict) or not exp:
            raise _config_error(
                f"{w}.expect must be a non-empty mapping of quantities to expectations; "
                f"allowed quantities are: {', '.join(QUANTITIES)}"
            )
        checks = []
        for q, v in exp.items():
            if q not in QUANTITIES:
                raise _config_error(
                    f"{w}.expect: unknown quantity {q!r}{_close(q, QUANTITIES)}; "
                    f"allowed quantities are: {', '.join(QUANTITIES)}"
                )
            checks.append(_parse_check(f"{w}.expect.{q}", q, v, case))
        out.append(
            {
                "id": cid,
                "figure": str(c["figure"]),
                "panel": str(c.get("panel", "")),
                "quote": str(c["quote"]).strip(),
                "note": str(c.get("note", "") or "").strip(),
                "checks": checks,
            }
        )
    return out


def case_summary(case) -> dict:
    d = case.to_dict()
    return {k: d[k] for k in CASE_SUMMARY}


# ----- evaluation --------------------------------------------------------------------------------


def _g(x) -> str:
    return f"{x:.4g}"


def expected_text(check: dict) -> str:
    k = check["kind"]
    if k in ("categorical", "shape"):
        s = " | ".join(check["allowed"])
        if k == "shape":
            at = check["at"]
            at_s = "late mean" if at == "mean" else ("last" if at == "last" else f"t = {_g(at)}")
            s += f" ({check['section']}, {at_s})"
        return s
    lo, hi = check["min"], check["max"]
    if lo is not None and lo == hi:
        win = f"= {_g(lo)}"
    elif lo is not None and hi is not None:
        win = f"[{_g(lo)}, {_g(hi)}]"
    elif lo is not None:
        win = f">= {_g(lo)}"
    else:
        win = f"<= {_g(hi)}"
    if k == "numeric":
        return ("|value| " if check["abs"] else "") + win
    sign = "<" if check["direction"] == "down" else ">="
    series = "|z_center|" if check["series"] == "z_center" else check["series"]
    after = f" after t = {_g(check['after'])}" if check["after"] else ""
    return f"first {series} {sign} {_g(check['level'])}{after} at t {win}"


def _in_window(x, check) -> bool:
    lo, hi = check["min"], check["max"]
    return (lo is None or x >= lo - 1e-12) and (hi is None or x <= hi + 1e-12)


def _profile(ds, check, params):
    """The profile (alpha along it) of a shape check from a run dataset."""
    from .outcomes import late_slice

    t = ds["t"].values.astype(float)
    sec = check["section"]
    if sec == "span":
        P = ds["zc_mean"].values.astype(float)  # (t, j)
    else:
        z = ds["r"].sel(xyz="z").values.astype(float)  # (t, i, j)
        axis = 1 if sec == "midchord" else 2
        n = z.shape[axis] - 1
        k0, k1 = (n // 2, n // 2) if n % 2 == 0 else (n // 2, n // 2 + 1)
        P = 0.5 * (np.take(z, k0, axis=axis) + np.take(z, k1, axis=axis))
    at = check["at"]
    if at == "mean":
        P = P[late_slice(t, params)].mean(axis=0)
        label = "late mean"
    elif at == "last":
        P, label = P[-1], f"t = {_g(t[-1])}"
    else:
        k = int(np.argmin(np.abs(t - at)))
        P, label = P[k], f"t = {_g(t[k])}"
    return P, label


def evaluate(check: dict, row: dict | None, ds=None, params=None) -> dict:
    """One check against a run: ``{"measured", "verdict", "value"}``.

    ``row``: the run's outcome row (None: missing); ``ds``: its opened store (needed by shape and
    switch_time checks; None: missing); ``params``: classifier thresholds (late window, flat_abs).
    """
    from .outcomes import _p

    p = _p(params)
    status = (row or {}).get("status") or "missing"
    if status != "ok":
        return {"measured": "", "verdict": "not computed", "value": None}
    k = check["kind"]
    if k == "categorical":
        v = row.get(check["quantity"])
        v = None if v is None or (isinstance(v, float) and math.isnan(v)) else str(v)
        if v is None:
            # why the classifier left it empty: the growth phase (stability) or the late window
            ref = "stability" if check["quantity"] == "instability" else "long_time"
            why = f" ({ref} {row[ref]})" if check["quantity"] != ref and row.get(ref) else ""
            return {"measured": "none" + why, "verdict": "disagree", "value": None}
        return {"measured": v, "verdict": "agree" if v in check["allowed"] else "disagree", "value": v}
    if k == "numeric":
        v = row.get(check["quantity"])
        if v is None or (isinstance(v, float) and math.isnan(v)):
            return {"measured": "none", "verdict": "disagree", "value": None}
        v = float(v)
        x = abs(v) if check["abs"] else v
        return {"measured": _g(v), "verdict": "agree" if _in_window(x, check) else "disagree", "value": v}
    if ds is None:
        return {"measured": "no store", "verdict": "not computed", "value": None}
    if k == "shape":
        P, label = _profile(ds, check, p)
        sh = profile_shape(P, rel=check["rel"], flat_abs=p["flat_abs"])
        signs = f", extrema {sh['signs']}" if sh["signs"] else ""
        return {
            "measured": f"{sh['shape']} ({label}{signs})",
            "verdict": "agree" if sh["shape"] in check["allowed"] else "disagree",
            "value": sh["shape"],
        }
    if k == "switch":
        t = ds["t"].values.astype(float)
        y = ds[check["series"]].values.astype(float)
        if check["series"] == "z_center":
            y = np.abs(y)
        tc = crossing_time(t, y, check["level"], check["direction"], check["after"])
        if tc is None:
            return {"measured": f"no crossing up to t = {_g(t[-1])}", "verdict": "disagree", "value": None}
        return {
            "measured": f"t = {_g(tc)}",
            "verdict": "agree" if _in_window(tc, check) else "disagree",
            "value": tc,
        }
    raise AssertionError(k)  # pragma: no cover


def _clean(v):
    if isinstance(v, float) and math.isnan(v):
        return None
    if isinstance(v, np.generic):
        return v.item()
    return v


# ----- the cell's attractors ---------------------------------------------------------------------


def table_columns(census: bool = False) -> list[str]:
    """Columns of results/tables/paper_check.csv: :data:`TABLE_COLUMNS`, with
    :data:`CENSUS_COLUMNS` after ``verdict`` when built with an attractors table."""
    if not census:
        return list(TABLE_COLUMNS)
    k = TABLE_COLUMNS.index("verdict") + 1
    return TABLE_COLUMNS[:k] + CENSUS_COLUMNS + TABLE_COLUMNS[k:]


def on_attractors(check: dict) -> bool:
    """Whether a check can be judged on an attractors-table row (its quantity is a feature of an
    attractor: :data:`ATTRACTOR_FEATURES`); the others are judged on the run only."""
    return check["kind"] in ("categorical", "numeric") and check["quantity"] in ATTRACTOR_FEATURES


def is_attractor(row: dict) -> bool:
    """Whether an attractors-table row is an attractor of the model: ``A1``, ``A2``, ... that a
    start reached (an ensemble start, or a start from a stored state: ``transfers``), or that
    none reached and Newton found linearly stable (not ``U1``, ... (an unstable steady state),
    not ``unresolved``, not a Newton state of untested stability)."""
    aid = _clean(row.get("attractor"))
    if not isinstance(aid, str) or not aid.startswith("A"):
        return False
    n = _clean(row.get("n_runs"))
    reached = (n is not None and float(n) > 0) or bool(_clean(row.get("transfers")))
    return reached or _clean(row.get("stability")) == "stable"


def attractor_outcome(row: dict) -> dict:
    """An attractors-table row as an outcome row for :func:`evaluate`: status ``ok`` and each
    check quantity of :data:`ATTRACTOR_FEATURES` from its column (``z_asymm_late`` from
    ``z_asymm``; an empty class is None, as a run's)."""
    out = {"status": "ok"}
    for q, col in ATTRACTOR_FEATURES.items():
        out[q] = _clean(row.get(col))
    return out


def satisfying_attractors(checks, rows) -> list[str]:
    """The ids (column ``attractor``; ``scene:A2`` where :func:`census_of` found the cell in
    several scenes) of the attractors among ``rows`` (attractors-table rows of one cell, dicts)
    that satisfy every one of ``checks`` (a check or a list of them, each
    :func:`on_attractors`), in table order; [] where none does. A check that is not a feature of
    an attractor raises ValueError."""
    checks = [checks] if isinstance(checks, dict) else list(checks)
    for ch in checks:
        if not on_attractors(ch):
            raise ValueError(
                f"check of {ch['quantity']!r} is not a feature of an attractor: judged on the run only"
            )
    out = []
    for r in rows:
        if not is_attractor(r):
            continue
        o = attractor_outcome(r)
        if all(evaluate(ch, o)["verdict"] == "agree" for ch in checks):
            out.append(str(r.get("_label") or r["attractor"]))
    return out


def census_of(attractors) -> dict:
    """cell_key -> the attractors-table rows (dicts) of that cell, from results/tables/attractors.csv
    (a path or a DataFrame). Each row's ``_label`` is its ``attractor``, or ``scene:A2`` where the
    cell has censuses in more than one scene (the ids are per scene). A table without ``cell_key`` (built
    before it had one) raises ValueError."""
    import pandas as pd

    df = attractors
    if not isinstance(df, pd.DataFrame):
        df = pd.read_csv(df, dtype={"cell_id": str, "cell_key": str, "runs": str})
    if len(df) and "cell_key" not in df.columns:
        raise ValueError(
            "the attractors table has no column cell_key (built by an older solver.study.attractors): "
            "rebuild it (snakemake --forcerun attractor_table)"
        )
    out: dict = {}
    for rec in df.to_dict("records"):
        out.setdefault(str(rec["cell_key"]), []).append({k: _clean(v) for k, v in rec.items()})
    for rows in out.values():
        several = len({r.get("scene") for r in rows}) > 1
        for r in rows:
            r["_label"] = f"{r.get('scene')}:{r['attractor']}" if several else str(r["attractor"])
    return out


def _census_note(rows) -> str:
    """Why a census cannot say which attractors a cell has, or '' where it can."""
    if not rows or any(is_attractor(r) for r in rows):
        return ""
    return "the census of this cell has no attractor (no start settled, no stable Newton state)"


# ----- a scene and the table ---------------------------------------------------------------------


def check_scene(spec: dict, table, store_of, params=None, attractors=None) -> list[dict]:
    """Rows of results/tables/paper_check.csv for one paper_check scene.

    spec: :meth:`solver.study.scenes.Scene.spec` (with ``claims``); table: its outcome table
    (pandas DataFrame with ``run_id`` and the outcome columns; None or missing rows: missing
    runs); store_of: run_id -> store path (or None); params: classifier thresholds; attractors:
    None (no census: the rows of :data:`TABLE_COLUMNS`) or the attractor census
    (results/tables/attractors.csv as a path or DataFrame, or :func:`census_of`'s dict): the
    rows then also have ``census`` and ``attractor`` and the attractor verdicts (module doc).
    """
    import os

    from .outcomes import open_run

    census = None
    if attractors is not None:
        census = attractors if isinstance(attractors, dict) else census_of(attractors)
    rows_of = {}
    if table is not None and len(table):
        for rec in table.to_dict("records"):
            rows_of[str(rec["run_id"])] = {k: _clean(v) for k, v in rec.items()}
    out = []
    for entry in spec.get("claims", []):
        rid, case = entry["run_id"], entry["case"]
        row = rows_of.get(rid)
        status = (row or {}).get("status") or "missing"
        cell = None if census is None else census.get(entry.get("cell_key"), [])
        ds = None
        needs_store = any(ch["kind"] in ("shape", "switch") for c in entry["claims"] for ch in c["checks"])
        if status == "ok" and needs_store:
            path = store_of(rid) if store_of else None
            ds = open_run(path) if path and os.path.exists(path) else None
        for claim in entry["claims"]:
            # the paper's state: every check of the claim that is a feature of an attractor
            state = [ch for ch in claim["checks"] if on_attractors(ch)]
            found = satisfying_attractors(state, cell) if cell and state else []
            for check in claim["checks"]:
                res = evaluate(check, row, ds, params)
                verdict, attractor = res["verdict"], None
                note = claim["note"]
                if verdict == "not computed":
                    tr = (row or {}).get("t_reached")
                    why = f"run {status}" + (f" at t = {_g(tr)}" if isinstance(tr, (int, float)) else "")
                    reason = (row or {}).get("reason")
                    if reason:
                        why += f": {reason}"
                    note = f"{why}; {note}" if note else why
                if verdict == "disagree" and cell and on_attractors(check):
                    why = _census_note(cell)
                    if found:
                        verdict, attractor = "agree: coexisting attractor", ";".join(found)
                    elif why:
                        note = f"{why}; {note}" if note else why
                    else:
                        verdict = "disagree: no such attractor"
                rec = {
                    "claim_id": claim["id"],
                    "figure": claim["figure"],
                    "panel": claim["panel"],
                    "quote": claim["quote"],
                    "quantity": check["quantity"],
                    "expected": expected_text(check),
                    "measured": res["measured"],
                    "verdict": verdict,
                }
                if census is not None:
                    rec.update(census=bool(cell), attractor=attractor)
                rec.update(
                    {
                        "status": status,
                        "t_reached": (row or {}).get("t_reached"),
                        "resolution": f"{case['n_chord']} x {case['n_span']}, dt = {case['dt']:g}",
                        "t_end": case["t_end"],
                        "scene": spec["name"],
                        "run_id": rid,
                        **{
                            k: case.get(k)
                            for k in ("bc", "chi", "nu", "ic", "R1", "T0", "T0c", "T0s", "asymmetry_seed")
                        },
                        "note": note,
                    }
                )
                out.append(rec)
        if ds is not None:
            ds.close()
    return out


def paper_check_table(specs, tables, store_of, params=None, attractors=None):
    """results/tables/paper_check.csv: one row per checked expectation of every claim of the
    paper_check scenes ``specs`` (scene specs), from their outcome ``tables`` (scene name ->
    DataFrame or CSV path) and run stores (``store_of``: run_id -> path). ``attractors``: the
    attractor census (results/tables/attractors.csv, a path or DataFrame) or None (none: the
    table of :data:`TABLE_COLUMNS`, without the columns census and attractor)."""
    import pandas as pd

    census = None if attractors is None else census_of(attractors)
    rows = []
    for spec in specs:
        tab = tables.get(spec["name"]) if tables else None
        if isinstance(tab, (str, bytes)) or hasattr(tab, "__fspath__"):
            tab = pd.read_csv(tab, dtype={"run_id": str})
        rows += check_scene(spec, tab, store_of, params, attractors=census)
    return pd.DataFrame(rows, columns=table_columns(census is not None))


def verdict_counts(df) -> dict:
    """{verdict: n} of a paper_check table, for every verdict of :data:`VERDICTS` (zeros
    included)."""
    return {v: int((df["verdict"] == v).sum()) for v in VERDICTS}
