"""Scenes: the sweep configuration, its validation and its expansion into :class:`Case` runs.

A config (``config/*.yaml``) has a ``defaults:`` block of Case overrides shared by every scene and a
``scenes:`` mapping. Each scene is a recipe for one figure::

    scenes:
      fig05_mosaic:
        kind: phase_mosaic             # figure type, one of KINDS
        description: FFFF, chi = 1, nu = 0   # free text (report caption)
        fixed: {bc: FFFF, nu: 0.0}     # Case overrides for this scene
        points:                        # optional list of explicit parameter points
          - {R1: {log10: -0.5}, T0: {log10: -0.5}}
        variants:                      # optional list of overrides crossed with the points
          - {}                         #   (e.g. numerics varied one at a time; coordinate
          - {dt: 0.025}                #   "variant" = their text, "base" for {})
        axes:                          # optional sweep axes; the runs are the product
          R1: {log10_range: [-2, 2, 0.5]}   #   10**-2, 10**-1.5, ..., 10**2
          T0: {log10: [-0.3, -0.5]}         #   10**k for each k
          ic: [skewed, symmetric]           #   a plain list of values
        plot: {n_snapshots: 11}        # options of the figure kind (see KINDS)

The runs of a scene are ``points x variants x axes`` (``points`` and ``variants`` default to one empty
mapping). A case's fields are merged from Case's own defaults, then ``defaults:``, then the scene's
``fixed``, its point, its variant (which may override ``fixed``), and its axis values. Giving ``T0`` in a later layer drops ``T0c``/``T0s`` of earlier layers and vice versa, so a scene
can switch between isotropic and anisotropic pretension. A scalar anywhere may be written
``{log10: k}`` for ``10**k``.

Runs are identified by :attr:`Case.run_id` (a content hash that leaves out default values), so a run
needed by several scenes is computed once, and adding an axis at its default value keeps every id.

Other top-level keys: ``cost`` (constants of :func:`solver.study.cost.estimate_runtime_minutes`), ``classify``
(thresholds of :mod:`solver.study.outcomes`), ``simulator`` (``"module:function"`` that runs one case;
default ``solver.simulate:simulate``), ``on_error`` (``fail``: a Python exception inside the simulator
fails the job; ``record``: it is recorded as a store with status ``error``), ``threads_per_run``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field, fields
from pathlib import Path

from .. import case as _case
from ..case import Case, _sig
from . import attractors as _attractors
from .config_errors import ConfigError
from .config_errors import close_hint as _close
from .cost import COST, estimate_eigen_minutes, estimate_mem_mb, estimate_runtime_minutes

__all__ = [
    "ConfigError",
    "KINDS",
    "CASE_FIELDS",
    "load_config",
    "check_config",
    "Sweep",
    "SceneRun",
    "Scene",
]


# ----- what a config may contain -------------------------------------------------------------

CASE_FIELDS: dict[str, dataclasses.Field] = {f.name: f for f in fields(Case)}

#: choices of the string-valued Case fields (from solver.case)
CHOICES = {
    "bc": _case.BCS,
    "ic": _case.ICS,
    "fluid": _case.FLUIDS,
    "membrane": _case.MEMBRANES,
    "strain": _case.STRAINS,
    "wrinkling": _case.WRINKLINGS,
    "stop": _case.STOPS,
    "solver": _case.SOLVERS,
}

_COMMON_PLOT = {"title": None, "select": None}
_GRID_PLOT = {"x": "R1", "y": "T0"}

#: figure kinds and their ``plot:`` options with defaults (see solver.study.figures for what they draw)
KINDS: dict[str, dict] = {
    # R1-T0 grid; per cell midspan and midchord snapshot sequences over a late window + a 3-D surface
    "phase_mosaic": {**_COMMON_PLOT, **_GRID_PLOT, "n_snapshots": 11, "window": "auto", "surface": True},
    # R1-T0 grid; log10|z_asymm(t)| per cell, a side-by-side pair per ic (black skewed, purple symmetric)
    "zasymm_mosaic": {**_COMMON_PLOT, **_GRID_PLOT},
    # stable/unstable, divergence/flutter markers and boundary line; one panel per remaining axes.
    # method eigen (default): each point's type from the linear stability engine (solver.stability,
    # no run stores), the boundary root-found along y between grid values of opposite growth;
    # time_domain: one sigma-start run per point, the boundary a staircase between grid values
    "stability_map": {
        **_COMMON_PLOT,
        **_GRID_PLOT,
        "color_by": "bc",
        "method": "eigen",
        "max_frequency": 4.0,
        "xtol": 1e-4,
    },
    # the critical y (T0) against x (R1) by the linear stability engine: per line of the other
    # coordinates, the leading growth rate on the scene's y values (the scan) and the root between
    # each sign change (results/tables/<scene>.csv: one row per crossing)
    "stability_boundary": {
        **_COMMON_PLOT,
        **_GRID_PLOT,
        "color_by": "bc",
        "max_frequency": 4.0,
        "xtol": 1e-4,
    },
    # R1-T0 grid; log10|z_center(t)| per cell, normalized by its maximum
    "zcenter_mosaic": {**_COMMON_PLOT, **_GRID_PLOT, "normalize": True},
    # one column per case: overlaid + vertically arrayed snapshots, z_center(t), <z>_c(alpha2, t)
    "detail": {**_COMMON_PLOT, "n_snapshots": 8, "n_overlay": 11, "window": "auto", "colour_windows": 4},
    # one row per case: 3-D snapshots at chosen times with t and dz = z_max - z_min in the titles
    "ic_comparison": {**_COMMON_PLOT, "times": 8},
    # error against wall time of each variant relative to the reference variant (by index), per
    # point; the Pareto front marked (solver.study.accuracy); needs ``variants``
    "accuracy": {**_COMMON_PLOT, "reference": 0},
    # one movie per run (results/movies/<scene>/<run_id>.mp4: surface, sections, z_center trace);
    # the scene's figure is a poster of ``times`` snapshots per run, as ic_comparison
    "movie": {**_COMMON_PLOT, "times": 4, "fps": 20, "max_frames": 300, "t_range": None},
    # the paper's claims about named points, checked against the runs' outcomes
    # (solver.study.paper_check -> results/tables/paper_check.csv); the figure is the verdict table.
    # Its points carry a ``claim`` each and it takes no axes or variants
    "paper_check": {**_COMMON_PLOT},
    # a cell's attractors from an ensemble of starts (its ``ensemble:`` and ``variants``) and
    # Newton's steady states with their stability, grouped by a stated rule
    # (solver.study.attractors -> results/tables/attractors.csv); one figure per cell
    "attractors": dict(_attractors.PLOT_OPTIONS),
}

SCENE_KEYS = ("kind", "description", "fixed", "points", "variants", "axes", "plot", "ensemble")
TOP_KEYS = ("defaults", "scenes", "cost", "classify", "simulator", "on_error", "threads_per_run")
RESERVED_SCENE_NAMES = ("outcomes", "runs", "paper_check", "attractors")
SCENE_NAME_CHARS = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-")


def _allowed_fields() -> str:
    return ", ".join(sorted(CASE_FIELDS))


def _unknown_key(where: str, key, allowed) -> ConfigError:
    allowed = list(allowed)
    hint = _close(key, allowed)
    return ConfigError(
        f"{where}: unknown key {key!r}{hint}; allowed keys are: {', '.join(map(str, allowed))}"
    )


def _unknown_field(where: str, key) -> ConfigError:
    hint = _close(key, CASE_FIELDS)
    return ConfigError(
        f"{where}: {key!r} is not a Case field{hint}; allowed Case fields are: {_allowed_fields()}"
    )


# ----- values ----------------------------------------------------------------------------------


def _field_kind(name: str) -> str:
    t = str(CASE_FIELDS[name].type).replace(" ", "")
    if t.startswith("tuple"):
        return "pair"
    return t.split("|")[0]  # 'float', 'int', 'str', 'bool'


def _nullable(name: str) -> bool:
    return "None" in str(CASE_FIELDS[name].type)


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _scalar(where: str, name: str, value):
    """One value of Case field ``name``: type-checked and normalized (ints to floats for floats)."""
    if isinstance(value, dict):
        if set(value) != {"log10"} or not _is_number(value["log10"]):
            raise ConfigError(
                f"{where}: value {value!r} of {name!r} is invalid: allowed a plain value "
                "or {log10: <number>} for 10**number"
            )
        value = 10.0 ** float(value["log10"])
    kind = _field_kind(name)
    if value is None:
        if _nullable(name):
            return None
        raise ConfigError(f"{where}: {name!r} may not be null; allowed: a value of type {kind}")
    if name == "dt" and isinstance(value, str) and value.strip().lower() == "adaptive":
        return "adaptive"  # the error-controlled step (Case: step_control="adaptive")
    if kind == "float":
        if not _is_number(value) or not math.isfinite(value):
            hint = ""
            if isinstance(value, str):
                try:
                    float(value)
                    hint = " (YAML reads a number like 1e-5 as text: write 1.0e-5)"
                except ValueError:
                    pass
            raise ConfigError(f"{where}: {name!r} = {value!r} has the wrong type: allowed a number{hint}")
        return float(value)
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: {name!r} = {value!r} has the wrong type: allowed an integer")
        return value
    if kind == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: {name!r} = {value!r} has the wrong type: allowed true or false")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise ConfigError(f"{where}: {name!r} = {value!r} has the wrong type: allowed a string")
        if name in CHOICES and value not in CHOICES[name]:
            raise ConfigError(
                f"{where}: {name!r} = {value!r} is not allowed: allowed one of " + ", ".join(CHOICES[name])
            )
        return value
    if kind == "pair":
        if (
            not isinstance(value, (list, tuple))
            or len(value) != 2
            or not all(isinstance(m, int) and not isinstance(m, bool) for m in value)
        ):
            raise ConfigError(
                f"{where}: {name!r} = {value!r} has the wrong type: allowed null or a pair of integers"
            )
        return [int(m) for m in value]
    raise AssertionError(kind)  # pragma: no cover


def _overrides(where: str, block) -> dict:
    """A mapping of Case overrides (``defaults``, ``fixed``, one point)."""
    if block is None:
        return {}
    if not isinstance(block, dict):
        raise ConfigError(f"{where}: must be a mapping of Case fields to values, got {block!r}")
    out = {}
    for k, v in block.items():
        if k not in CASE_FIELDS:
            raise _unknown_field(where, k)
        out[k] = _scalar(f"{where}.{k}", k, v)
    return out


def _range(where: str, spec) -> list[float]:
    if not isinstance(spec, (list, tuple)) or len(spec) != 3 or not all(_is_number(x) for x in spec):
        raise ConfigError(f"{where}: log10_range must be [start, stop, step] (numbers), got {spec!r}")
    start, stop, step = map(float, spec)
    if step == 0 or (stop - start) / step < -1e-9:
        raise ConfigError(
            f"{where}: log10_range [start, stop, step] = {spec!r} is empty: step must be nonzero "
            "and go from start towards stop"
        )
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    return [round(start + k * step, 10) for k in range(n)]


def _axis(where: str, name: str, spec) -> list:
    """The values of one axis: a list, {log10: [..]} or {log10_range: [start, stop, step]}."""
    if isinstance(spec, dict):
        if len(spec) != 1 or next(iter(spec)) not in ("log10", "log10_range"):
            raise ConfigError(
                f"{where}: axis {name!r} = {spec!r} is invalid: allowed a list of values, "
                "{log10: [k, ...]} or {log10_range: [start, stop, step]}"
            )
        ((form, arg),) = spec.items()
        if form == "log10":
            if not isinstance(arg, (list, tuple)) or not all(_is_number(x) for x in arg):
                raise ConfigError(f"{where}: axis {name!r}: log10 needs a list of numbers, got {arg!r}")
            exps = list(arg)
        else:
            exps = _range(f"{where}: axis {name!r}", arg)
        if not exps:
            raise ConfigError(f"{where}: axis {name!r} is empty: give at least one value")
        values = [_scalar(f"{where}: axis {name!r}", name, {"log10": k}) for k in exps]
    elif isinstance(spec, (list, tuple)):
        if len(spec) == 0:
            raise ConfigError(f"{where}: axis {name!r} is empty: give at least one value")
        values = [_scalar(f"{where}: axis {name!r}", name, v) for v in spec]
    else:
        raise ConfigError(
            f"{where}: axis {name!r} = {spec!r} is invalid: allowed a list of values, "
            "{log10: [k, ...]} or {log10_range: [start, stop, step]}"
        )
    seen = {}
    for v in values:
        key = json.dumps(_sig(v) if isinstance(v, float) else v)
        if key in seen:
            raise ConfigError(
                f"{where}: axis {name!r} has duplicated value {v!r}; each value may appear once"
            )
        seen[key] = v
    return values


def _merge(base: dict, layer: dict) -> dict:
    out = dict(base)
    if any(k in layer for k in ("T0c", "T0s")) and "T0" not in layer:
        out.pop("T0", None)
    if "T0" in layer and not any(k in layer for k in ("T0c", "T0s")):
        out.pop("T0c", None)
        out.pop("T0s", None)
    out.update(layer)
    return out


def _fmt(d: dict) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in d.items())


def variant_label(d: dict) -> str:
    """The ``variant`` coordinate of a variant's overrides, e.g. ``"n_chord=16, dt=0.025"``;
    ``"base"`` for no overrides."""

    def short(v):
        return f"{v:.4g}" if isinstance(v, float) else str(v)

    return ", ".join(f"{k}={short(v)}" for k, v in d.items()) or "base"


# ----- the expanded sweep ----------------------------------------------------------------------


@dataclass(frozen=True)
class SceneRun:
    """One run of a scene: its id, case and the scene's coordinates of it (point + axis values)."""

    run_id: str
    case: Case
    coords: dict


@dataclass
class Scene:
    name: str
    kind: str
    description: str
    plot: dict
    fixed: dict
    axes: dict  # name -> values
    point_keys: list
    runs: list = field(default_factory=list)
    variants: list = field(default_factory=list)  # labels (the "variant" coordinate), if any
    # paper_check scenes: per point {point, run_id, case (summary), cell_key, claims (normalized)}
    claims: list = field(default_factory=list)

    @property
    def eigen(self) -> bool:
        """Computed by the linear stability engine (no runs, no stores): stability_boundary
        scenes and stability_map scenes with method eigen."""
        return self.kind == "stability_boundary" or (
            self.kind == "stability_map" and self.plot.get("method") == "eigen"
        )

    def lines(self) -> list[dict]:
        """Eigen scenes: the points grouped into lines along plot y (every other coordinate
        equal), each {id, axis, max_frequency, xtol, points: [[point_id, coords, case]]} with
        the points in increasing y; ``id`` hashes the content (results/stability/<id>.json)."""
        if not self.eigen:
            return []
        y = self.plot["y"]
        groups: dict = {}
        for r in self.runs:
            key = json.dumps({k: v for k, v in r.coords.items() if k != y}, sort_keys=True, default=str)
            groups.setdefault(key, []).append(r)
        out = []
        for runs in groups.values():
            runs = sorted(runs, key=lambda r: getattr(r.case, y))
            body = {
                "axis": y,
                "max_frequency": float(self.plot["max_frequency"]),
                "xtol": float(self.plot["xtol"]),
                "points": [[r.run_id, r.coords, r.case.to_dict(drop_defaults=True)] for r in runs],
            }
            lid = hashlib.sha1(json.dumps(body, sort_keys=True, default=str).encode()).hexdigest()
            out.append({"id": lid[:16], **body})
        return out

    @property
    def coord_names(self) -> list[str]:
        return list(self.point_keys) + [a for a in self.axes if a not in self.point_keys]

    def spec(self) -> dict:
        """A JSON-able description (rule params: a change re-runs the scene's figure)."""
        out = {
            "name": self.name,
            "kind": self.kind,
            "description": self.description,
            "plot": self.plot,
            "coords": self.coord_names,
            "variants": self.variants,
            "runs": [[r.run_id, r.coords] for r in self.runs],
        }
        if self.kind == "paper_check":
            out["claims"] = self.claims
        if self.eigen:
            out["lines"] = self.lines()
        if self.kind == "attractors":
            out["cells"] = self.cells()
        return out

    def cells(self) -> list[dict]:
        """Attractors scenes: the cells (points x axis values) with their starts
        (:func:`solver.study.attractors.scene_cells`); other kinds: none."""
        return _attractors.scene_cells(self) if self.kind == "attractors" else []


class Sweep:
    """All scenes of a config, expanded; ``runs`` maps each distinct run id to its Case."""

    def __init__(self, config: dict):
        check_config(config)
        self.config = config
        self.defaults = _overrides("defaults", config.get("defaults"))
        self.cost = {**COST, **(config.get("cost") or {})}
        self.scenes: dict[str, Scene] = {}
        self.runs: dict[str, Case] = {}
        self.scenes_of: dict[str, list[str]] = {}
        for name, sc in config["scenes"].items():
            scene = _expand_scene(name, sc, self.defaults)
            self.scenes[name] = scene
            _check_claim_ids(scene, self.scenes)
            if scene.eigen:
                continue  # no runs: solver.stability computes these scenes (rule stability_line)
            for r in scene.runs:
                self.runs.setdefault(r.run_id, r.case)
                lst = self.scenes_of.setdefault(r.run_id, [])
                if name not in lst:
                    lst.append(name)

    @classmethod
    def from_config(cls, config) -> Sweep:
        if isinstance(config, (str, Path)):
            config = load_config(config)
        return cls(config)

    # ----- tables --------------------------------------------------------------------------
    @property
    def param_columns(self) -> list[str]:
        """Case fields shown in outcome tables: every axis/point field, every field that varies
        across the runs, and always bc, ic, R1, T0, T0c, T0s, nu, chi."""
        cols = ["bc", "ic", "R1", "T0", "T0c", "T0s", "nu", "chi"]
        for sc in self.scenes.values():
            for c in sc.coord_names:
                if c not in cols:
                    cols.append(c)
        dicts = [c.to_dict() for c in self.runs.values()]
        for f in CASE_FIELDS:
            if f in cols or not dicts:
                continue
            vals = {json.dumps(d[f], sort_keys=True) for d in dicts}
            if len(vals) > 1:
                cols.append(f)
        return [c for c in CASE_FIELDS if c in cols]

    def run_params(self, run_id: str) -> dict:
        d = self.runs[run_id].to_dict()
        return {k: (json.dumps(v) if isinstance(v, list) else v) for k, v in d.items()}

    def runs_table(self):
        """``results/tables/runs.csv``: run id -> scenes, every Case field, estimated cost."""
        import pandas as pd

        rows = []
        for rid, case in self.runs.items():
            row = {"run_id": rid, "scenes": ";".join(self.scenes_of[rid])}
            row.update(self.run_params(rid))
            row["est_runtime_min"] = round(estimate_runtime_minutes(case, self.cost), 3)
            rows.append(row)
        # the columns also without runs (a config of eigen scenes only)
        return pd.DataFrame(rows, columns=["run_id", "scenes", *CASE_FIELDS, "est_runtime_min"])

    def digest(self) -> str:
        blob = json.dumps(
            {"runs": sorted(self.runs), "scenes": {n: s.spec() for n, s in self.scenes.items()}},
            sort_keys=True,
            default=str,
        )
        return hashlib.sha1(blob.encode()).hexdigest()[:16]

    # ----- scheduling --------------------------------------------------------------------------
    def runtime_minutes(self, run_id: str, attempt: int = 1) -> int:
        """Scheduler time limit for a run: attempt x safety_factor x estimate, at least
        min_runtime_minutes, at most max_runtime_minutes."""
        est = estimate_runtime_minutes(self.runs[run_id], self.cost)
        m = max(self.cost["min_runtime_minutes"], math.ceil(attempt * self.cost["safety_factor"] * est))
        return int(min(m, self.cost["max_runtime_minutes"]))

    def eigen_lines(self) -> dict:
        """line id -> line (:meth:`Scene.lines`) of every eigen scene."""
        return {ln["id"]: ln for sc in self.scenes.values() for ln in sc.lines()}

    def line_runtime_minutes(self, line: dict, attempt: int = 1) -> int:
        case = Case.from_dict(line["points"][0][2])
        est = estimate_eigen_minutes(case, len(line["points"]), self.cost)
        m = max(self.cost["min_runtime_minutes"], math.ceil(attempt * self.cost["safety_factor"] * est))
        return int(min(m, self.cost["max_runtime_minutes"]))

    def mem_mb(self, run_id: str) -> int:
        return estimate_mem_mb(self.runs[run_id], self.cost)

    def total_cpu_hours(self) -> float:
        return sum(estimate_runtime_minutes(c, self.cost) for c in self.runs.values()) / 60.0


def _check_claim_ids(scene: Scene, scenes: dict) -> None:
    """Claim ids are unique across every paper_check scene of a config."""
    seen = {}
    for other in scenes.values():
        for entry in other.claims:
            for c in entry["claims"]:
                if c["id"] in seen and other is scene:
                    first = seen[c["id"]]
                    raise ConfigError(
                        f"scene {scene.name!r}: points[{entry['point']}]: claim id {c['id']!r} is "
                        f"used twice (first in scene {first[0]!r}, points[{first[1]}]); claim ids "
                        "must be unique in a config"
                    )
                seen.setdefault(c["id"], (other.name, entry["point"]))


def _split_claims(where: str, kind: str, sc: dict, points_raw):
    """Points of a paper_check scene without their ``claim`` (returned separately, by index);
    for other kinds a clear error where a point carries a claim."""
    if kind != "paper_check":
        if isinstance(points_raw, list):
            for i, p in enumerate(points_raw):
                if isinstance(p, dict) and "claim" in p:
                    raise ConfigError(
                        f"{where}: points[{i}]: 'claim' is allowed only in scenes of "
                        f"kind 'paper_check' (this scene is {kind!r})"
                    )
        return points_raw, None
    for key in ("axes", "variants"):
        if sc.get(key):
            raise ConfigError(
                f"{where}: kind 'paper_check' takes no {key!r}: give one point per "
                "checked case (several claims about one case: a list under 'claim')"
            )
    if not isinstance(points_raw, list) or not points_raw:
        raise ConfigError(
            f"{where}: kind 'paper_check' needs 'points': a non-empty list of Case "
            "fields, each point with a 'claim'"
        )
    points, claims = [], []
    for i, p in enumerate(points_raw):
        if not isinstance(p, dict):
            raise ConfigError(
                f"{where}: points[{i}]: must be a mapping of Case fields and a 'claim', got {p!r}"
            )
        if "claim" not in p:
            raise ConfigError(
                f"{where}: points[{i}]: 'claim' is required in a scene of kind "
                "'paper_check' (id, figure, panel, quote, expect)"
            )
        p = dict(p)
        claims.append(p.pop("claim"))
        points.append(p)
    return points, claims


def _expand_scene(name: str, sc: dict, defaults: dict) -> Scene:
    where = f"scene {name!r}"
    kind = sc["kind"]
    fixed = _overrides(f"{where}: fixed", sc.get("fixed"))
    points_raw, claims_raw = _split_claims(where, kind, sc, sc.get("points"))
    if points_raw is None:
        points = [{}]
    else:
        if not isinstance(points_raw, list) or not points_raw:
            raise ConfigError(f"{where}: points must be a non-empty list of mappings of Case fields")
        points = [_overrides(f"{where}: points[{i}]", p) for i, p in enumerate(points_raw)]
    point_keys: list[str] = []
    for p in points:
        point_keys += [k for k in p if k not in point_keys]
    variants_raw = sc.get("variants")
    if kind == "attractors":  # the starts: the ensemble's, then the explicit variants
        variants_raw = _attractors.ensemble_starts(where, sc.get("ensemble"), variants_raw)
    elif sc.get("ensemble") is not None:
        raise ConfigError(
            f"{where}: 'ensemble' is allowed only in scenes of kind 'attractors' (this scene is {kind!r})"
        )
    if variants_raw is None:
        variants = [None]
    else:
        if not isinstance(variants_raw, list) or not variants_raw:
            raise ConfigError(f"{where}: variants must be a non-empty list of mappings of Case fields")
        variants = [_overrides(f"{where}: variants[{i}]", v) for i, v in enumerate(variants_raw)]
        for i, v in enumerate(variants):
            clash = [k for k in v if k in point_keys]
            if clash:
                raise ConfigError(
                    f"{where}: variants[{i}] sets {clash[0]!r}, which the points "
                    "also set; give it in one of them"
                )
    if kind == "accuracy":
        ref = (sc.get("plot") or {}).get("reference", 0)
        if variants_raw is None or len(variants) < 2:
            raise ConfigError(
                f"{where}: kind 'accuracy' needs 'variants' (at least two: the reference and one to compare)"
            )
        if isinstance(ref, bool) or not isinstance(ref, int) or not 0 <= ref < len(variants):
            raise ConfigError(
                f"{where}: plot.reference = {ref!r} is invalid: allowed an index "
                f"into variants, 0 .. {len(variants) - 1}"
            )
    axes_raw = sc.get("axes") or {}
    if not isinstance(axes_raw, dict):
        raise ConfigError(f"{where}: axes must be a mapping of Case fields to value lists")
    axes = {}
    for a, spec in axes_raw.items():
        if a not in CASE_FIELDS:
            raise _unknown_field(f"{where}: axes", a)
        axes[a] = _axis(where, a, spec)
    for a in axes:
        if a in fixed:
            raise ConfigError(f"{where}: {a!r} is given both in fixed and in axes; give it once")
        if a in point_keys:
            raise ConfigError(f"{where}: {a!r} is given both in points and in axes; give it once")
        if any(v and a in v for v in variants):
            raise ConfigError(f"{where}: {a!r} is given both in variants and in axes; give it once")
    for k in point_keys:
        if k in fixed:
            raise ConfigError(f"{where}: {k!r} is given both in fixed and in points; give it once")

    plot_opts = dict(KINDS[kind])
    plot_opts.update(sc.get("plot") or {})
    if plot_opts.get("select") is not None:
        plot_opts["select"] = {
            k: _scalar(f"{where}: plot.select.{k}", k, v) for k, v in plot_opts["select"].items()
        }
    scene = Scene(
        name=name,
        kind=kind,
        description=str(sc.get("description") or ""),
        plot=plot_opts,
        fixed=fixed,
        axes=axes,
        point_keys=point_keys + (["variant"] if variants_raw is not None else []),
        variants=[] if variants_raw is None else [variant_label(v) for v in variants],
    )
    base = _merge(defaults, fixed)
    names = list(axes)
    seen = set()
    for p, var in itertools.product(points, variants):
        vcoord = {} if var is None else {"variant": variant_label(var)}
        for combo in itertools.product(*(axes[a] for a in names)):
            layer = dict(zip(names, combo))
            d = _merge(_merge(_merge(base, p), var or {}), layer)
            coords = {**p, **vcoord, **layer}
            try:
                c = Case.from_dict(d)
            except (ValueError, TypeError) as err:
                raise ConfigError(
                    f"{where}: the case with {_fmt(coords) or 'no axes'} is invalid: {err}"
                ) from err
            if c.run_id in seen:
                hint = (
                    " (several claims about one case: give them as a list under 'claim' of one point)"
                    if kind == "paper_check"
                    else ""
                )
                raise ConfigError(
                    f"{where}: the case with {_fmt(coords)} appears twice (duplicated point or "
                    f"axis value); each case may appear once per scene{hint}"
                )
            seen.add(c.run_id)
            scene.runs.append(SceneRun(c.run_id, c, coords))
    if claims_raw is not None:
        from .paper_check import case_summary, parse_claims

        for i, (raw, run) in enumerate(zip(claims_raw, scene.runs)):
            scene.claims.append(
                {
                    "point": i,
                    "run_id": run.run_id,
                    "case": case_summary(run.case),
                    "cell_key": _attractors.cell_key(run.case),  # its cell in an attractor census
                    "claims": parse_claims(f"{where}: points[{i}]", raw, run.case),
                }
            )
    _check_plot(scene)
    return scene


def _check_plot(scene: Scene) -> None:
    where = f"scene {scene.name!r}: plot"
    p = scene.plot
    coords = scene.coord_names
    for key in ("x", "y"):
        if key in KINDS[scene.kind] and p[key] not in coords:
            raise ConfigError(
                f"{where}.{key} = {p[key]!r} is not an axis or point field of the scene; "
                f"allowed: {', '.join(coords) or '(the scene has no axes)'}"
            )
    if (
        scene.kind in ("stability_map", "stability_boundary")
        and p["color_by"] is not None
        and p["color_by"] not in CASE_FIELDS
    ):
        raise _unknown_field(f"{where}.color_by", p["color_by"])
    if scene.kind == "stability_map" and p["method"] not in ("eigen", "time_domain"):
        raise ConfigError(
            f"{where}.method = {p['method']!r} is invalid: allowed 'eigen' (the "
            "linear stability engine, default) or 'time_domain' (one run per point)"
        )
    if scene.eigen:
        for key in ("max_frequency", "xtol"):
            if not _is_number(p[key]) or not p[key] >= (0 if key == "max_frequency" else 1e-12):
                raise ConfigError(
                    f"{where}.{key} = {p[key]!r} is invalid: allowed a number "
                    f"{'>= 0' if key == 'max_frequency' else '> 0'}"
                )
        if p["y"] not in ("T0", "T0c", "T0s", "R1", "nu", "R3"):
            raise ConfigError(
                f"{where}.y = {p['y']!r}: the linear stability engine scans a "
                "membrane parameter; allowed T0, T0c, T0s, R1, nu, R3"
            )
        bad = [r.case for r in scene.runs if r.case.membrane != "dynamic" or r.case.fluid != "vortex_lattice"]
        if bad:
            raise ConfigError(
                f"scene {scene.name!r}: the linear stability engine needs "
                "membrane 'dynamic' and fluid 'vortex_lattice'"
            )
    if scene.kind == "stability_boundary":
        if len({getattr(r.case, p["y"]) for r in scene.runs}) < 2:
            raise ConfigError(
                f"scene {scene.name!r}: kind 'stability_boundary' needs at least two "
                f"values of {p['y']!r} (the scan; give them in axes)"
            )
    for key in ("n_snapshots", "n_overlay"):
        if key in p and (not isinstance(p[key], int) or isinstance(p[key], bool) or p[key] < 1):
            raise ConfigError(f"{where}.{key} = {p[key]!r} is invalid: allowed an integer >= 1")
    if "window" in p:
        _check_window(f"{where}.window", p["window"])
    if "colour_windows" in p:
        cw = p["colour_windows"]
        if isinstance(cw, int) and not isinstance(cw, bool):
            if cw < 1:
                raise ConfigError(f"{where}.colour_windows = {cw!r}: allowed an integer >= 1")
        elif isinstance(cw, list) and cw:
            for w in cw:
                _check_window(f"{where}.colour_windows", w, auto=False)
        else:
            raise ConfigError(
                f"{where}.colour_windows = {cw!r} is invalid: allowed an integer (that many windows "
                "spread over the run) or a list of [t0, t1]"
            )
    if "times" in p:
        tv = p["times"]
        ok = (isinstance(tv, int) and not isinstance(tv, bool) and tv >= 1) or (
            isinstance(tv, list) and tv and all(_is_number(x) and x >= 0 for x in tv)
        )
        if not ok:
            raise ConfigError(
                f"{where}.times = {tv!r} is invalid: allowed an integer (that many times spread "
                "over the run) or a list of times >= 0"
            )
    if scene.kind == "attractors":
        _attractors.check_scene(scene)
    if scene.kind == "movie":
        for key, lo in (("fps", 1), ("max_frames", 2)):
            v = p[key]
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise ConfigError(f"{where}.{key} = {v!r} is invalid: allowed an integer >= {lo}")
        tr = p["t_range"]
        if tr is not None and not (
            isinstance(tr, list) and len(tr) == 2 and all(_is_number(x) for x in tr) and tr[0] < tr[1]
        ):
            raise ConfigError(
                f"{where}.t_range = {tr!r} is invalid: allowed null (the whole run) or [t0, t1] with t0 < t1"
            )


def _check_window(where: str, w, auto: bool = True) -> None:
    if auto and w == "auto":
        return
    if isinstance(w, dict) and set(w) == {"last"} and _is_number(w["last"]) and w["last"] > 0:
        return
    if isinstance(w, list) and len(w) == 2 and all(_is_number(x) for x in w) and w[0] < w[1]:
        return
    allowed = "'auto' (between the last two successive extrema of z_center), " if auto else ""
    raise ConfigError(
        f"{where} = {w!r} is invalid: allowed {allowed}[t0, t1] with t0 < t1, or {{last: <time>}}"
    )


# ----- loading and checking --------------------------------------------------------------------


def load_config(path) -> dict:
    import yaml

    with open(path) as fh:
        cfg = yaml.safe_load(fh)
    check_config(cfg)
    return cfg


def check_config(cfg) -> None:
    """Structural check with messages that name the bad key/scene and what is allowed.

    Per-case checks (types, ranges such as a negative mass) run during expansion; ``Sweep(cfg)``
    does both. Raises :class:`ConfigError`.
    """
    if not isinstance(cfg, dict):
        raise ConfigError(f"config: must be a mapping with keys {', '.join(TOP_KEYS)}, got {cfg!r}")
    for k in cfg:
        if k not in TOP_KEYS:
            raise _unknown_key("config", k, TOP_KEYS)
    _overrides("defaults", cfg.get("defaults"))
    scenes = cfg.get("scenes")
    if not isinstance(scenes, dict) or not scenes:
        raise ConfigError("config: 'scenes' is required: a non-empty mapping of scene names to scenes")
    for name, sc in scenes.items():
        if not isinstance(name, str) or not name or not set(name) <= SCENE_NAME_CHARS:
            raise ConfigError(f"scene name {name!r} is invalid: allowed letters, digits, '_' and '-'")
        if name in RESERVED_SCENE_NAMES:
            raise ConfigError(
                f"scene name {name!r} is reserved (results/tables/{name}.csv); choose another name"
            )
        where = f"scene {name!r}"
        if not isinstance(sc, dict):
            raise ConfigError(f"{where}: must be a mapping with keys {', '.join(SCENE_KEYS)}")
        for k in sc:
            if k not in SCENE_KEYS:
                raise _unknown_key(where, k, SCENE_KEYS)
        if "kind" not in sc:
            raise ConfigError(f"{where}: 'kind' is required; allowed kinds: {', '.join(KINDS)}")
        if sc["kind"] not in KINDS:
            raise ConfigError(f"{where}: kind {sc['kind']!r} is unknown; allowed kinds: {', '.join(KINDS)}")
        plot = sc.get("plot") or {}
        if not isinstance(plot, dict):
            raise ConfigError(f"{where}: plot must be a mapping of options of kind {sc['kind']!r}")
        for k in plot:
            if k not in KINDS[sc["kind"]]:
                raise _unknown_key(f"{where}: plot (kind {sc['kind']})", k, KINDS[sc["kind"]])
        sel = plot.get("select")
        if sel is not None:
            if not isinstance(sel, dict):
                raise ConfigError(f"{where}: plot.select must be a mapping of Case fields to values")
            for k in sel:
                if k not in CASE_FIELDS:
                    raise _unknown_field(f"{where}: plot.select", k)
    cost = cfg.get("cost")
    if cost is not None:
        if not isinstance(cost, dict):
            raise ConfigError("config: cost must be a mapping")
        for k, v in cost.items():
            if k not in COST:
                raise _unknown_key("cost", k, COST)
            if not _is_number(v) or v < 0:
                raise ConfigError(f"cost.{k} = {v!r} is invalid: allowed a number >= 0")
    cl = cfg.get("classify")
    if cl is not None:
        from .outcomes import DEFAULTS

        if not isinstance(cl, dict):
            raise ConfigError("config: classify must be a mapping")
        for k, v in cl.items():
            if k not in DEFAULTS:
                raise _unknown_key("classify", k, DEFAULTS)
            if not _is_number(v) or v < 0:
                raise ConfigError(f"classify.{k} = {v!r} is invalid: allowed a number >= 0")
    sim = cfg.get("simulator")
    if sim is not None and (not isinstance(sim, str) or sim.count(":") != 1):
        raise ConfigError(f"simulator = {sim!r} is invalid: allowed 'module:function'")
    oe = cfg.get("on_error")
    if oe is not None and oe not in ("fail", "record"):
        raise ConfigError(f"on_error = {oe!r} is invalid: allowed 'fail' or 'record'")
    th = cfg.get("threads_per_run")
    if th is not None and (not isinstance(th, int) or isinstance(th, bool) or th < 1):
        raise ConfigError(f"threads_per_run = {th!r} is invalid: allowed an integer >= 1")
