"""Attractors of a cell: what its dynamics settle to, as a set, with the basin fraction of each.

A *cell* is one parameter point (the physics and numerics of a Case without its start). One
trajectory from one start is a sample of the cell's dynamics, not its verdict (issue 37): a cell
may have several attractors (e.g. fig. 2's cell, where the steady hump is a stable steady state
while the run from the symmetric start swings up and down). A scene of kind ``attractors`` runs
an *ensemble* of starts per cell, classifies every run as any run is classified
(:func:`solver.study.outcomes.classify`), finds the cell's steady deflected states by Newton's
method from the hump guesses and from the runs' late states, with the linear stability of each
(:func:`solver.steady.steady_states`, :func:`solver.stability.modes` ``about=`` the state), and
groups all of them into attractors by the rule below.

Config (a scene of kind ``attractors``)::

    scenes:
      fig02_attractors:
        kind: attractors
        description: fig. 2's cell, FFFF, R1 = T0 = 10^-0.5
        fixed: {bc: FFFF, nu: 0.0, chi: 1.0, t_end: 300.0}
        points:                        # the cells: one point, a list, or
          - {R1: {log10: -0.5}, T0: {log10: -0.5}}
        # axes: {T0: {log10: [-0.75, -0.5, -0.3]}}   # ... a line (one axis) in R1 or T0
        ensemble:                      # the starts of every cell (all optional)
          ics: [skewed, symmetric]     #   the paper's two starts (default: both)
          asymmetry_seeds: [1.0e-3]    #   seeded starts: each amplitude with + and - ...
          seed_ics: [symmetric]        #   ... on each of these ics (default [skewed])
          perturbations: 2             #   ic flat + perturbation_seed 1 .. n (default 0)
          perturbation_amplitude: 1.0e-3   # their max |z| (default: Case's, 1e-3)
        variants: [{ic: symmetric, sigma: 1.0e-2}]   # optional: more starts, appended
        plot: {z_tol: 0.02, rel_tol: 0.1, freq_rtol: 0.05, newton: true, newton_from: all}
        # plot: {continuation: true, continuation_points: 20}   # a line: its steady branch too

The starts are the scene's ``variants`` (so each is an ordinary run with its own run id,
simulated and classified by the ordinary rules, fanned out by the SLURM profile; a start's
label, e.g. ``ic=symmetric, asymmetry_seed=-0.001``, is its coordinate ``variant`` and appears
in the table's ``starts``); the cells are the scene's points x axis values, as in any
scene. Start fields (ic, asymmetry_seed, perturbation_seed, ...) may not also be point or axis
fields. ``plot`` options (:data:`PLOT_OPTIONS`): the grouping tolerances ``z_tol``, ``rel_tol``,
``freq_rtol`` (below); ``newton`` (true: the cell's steady states by the engine; false: the
ensemble only), ``newton_from`` (which runs' late states Newton also starts from: ``all``,
``steady`` (the runs classified steady) or ``none``: the hump guesses only), ``modes`` (modes
computed about each steady state), ``engine`` (null: :mod:`solver.steady` and
:mod:`solver.stability`; or the name of a module with ``steady_states`` and ``modes`` of the
same signatures: a stand-in for tests; with ``continuation``, also ``continue_branch`` and
``stability_along`` of :mod:`solver.continuation`'s signatures), ``along`` (the line's parameter
in the scene figure; default the one coordinate that varies across the cells),
``continuation`` (false; true: the steady branch along the line, below) and
``continuation_points`` (20: the most points of the branch in each direction),
``max_attractors`` (columns of a cell figure), ``title``, ``select``.

Files. Per cell one engine job (rule ``steady_cell``): ``results/attractors/<cell_id>.json``
(:func:`compute_cell`: the converged steady states with their features, z field and leading
modes; the cell id hashes the cell's case, its runs and the engine options), so the engine's
cost is a separate, cached job; with ``continuation``, per scene one branch job (rule
``attractor_branch``): ``results/attractors/<scene>_branch.csv`` (below). Rule
``attractor_table``: ``results/tables/attractors.csv`` (:func:`attractor_table`, every
attractors scene of the config). Rule ``figure``: ``results/figures/<scene>.png`` (one cell:
its figure; a line: the attractors' features against the line's parameter with the steady
states, and the branch with ``continuation``, drawn over them; other lists of cells: the basin
fractions per cell), rule ``attractor_figure``: ``results/figures/<scene>/<cell_id>.png`` (one
per cell: per attractor a snapshot and a z_center(t) trace, and the basin fractions as bars;
:mod:`solver.study.attractor_figures`).

The grouping rule (:func:`same_attractor`, :func:`cell_attractors`). Every start is a *member*
with the classifier's features of its run: late class ``long_time``, ``sidedness``,
``symmetry``, ``frequency``, ``z_center_mean``, ``amplitude`` (max |z| over the late window).
A run that did not finish (status other than ``ok``) or did not settle (``long_time`` growing,
undetermined or empty) reaches no attractor: it counts in the row ``unresolved``. With
close(x, y; a, r) meaning |x - y| <= a + r max(|x|, |y|), two members belong to one attractor
when

1. their ``long_time`` is the same (flat, steady, periodic or nonperiodic); two flat members
   always do (the flat state is one attractor);
2. their ``symmetry`` is the same, and, for periodic and nonperiodic members, their
   ``sidedness`` (a steady member's is the sign of its z_center_mean, compared in 3; for a
   centred steady state, |z_center_mean| <= z_tol, that sign is round-off, and the attractor's
   sidedness is left empty);
3. close(z_center_mean; z_tol, rel_tol) and close(amplitude; z_tol, rel_tol);
4. periodic members: close(frequency; 0, freq_rtol). (A nonperiodic member's frequency is not
   compared: its peak moves between runs of one chaotic attractor.)

Attractors are the connected components of this relation (single linkage: order-independent;
with the default tolerances, z_tol = 0.02 half-chords, rel_tol = 0.1, freq_rtol = 0.05, well
below the differences between the paper's states). Newton's steady states are members too, of
class steady with the features of the state itself (z_center, max |z|, z_asymm against the
classifier's symmetric_tol; sidedness from the sign of z_center). They are grouped among
themselves by the same rule, and two of different linear stability are never one attractor.
An ensemble attractor of class steady then joins the nearest (in z_center) Newton group that
the rule accepts and that is not linearly unstable (a run cannot settle on an unstable state);
one that lies within the tolerances of an unstable state only stays apart and says so in
``note`` (a slow drift past a saddle can look steady over a late window). A Newton state that no
run reached is an attractor row with basin fraction 0 when it is stable (an attractor that the
ensemble missed) and a row of the steady branch when it is unstable (not an attractor: shown for
the bifurcation picture, stability ``unstable``).

Starts from a stored state (``ic: state``: e.g. on another lattice's attractor, the cell's
``transfers``) are members like any start, but they are placed on purpose: an attractor that
one reaches has ``transfer`` in ``found_by`` and its run in ``transfers``, and it is not counted
in ``n_runs``, ``n_starts`` or the basin fractions, which stay those of the ensemble.

Symmetry partners. The model is symmetric under z -> -z (flat wake, no incidence) and under the
spanwise mirror alpha2 -> -alpha2. The features cannot tell spanwise mirror images apart (the
same z_center, amplitude, z_asymm), so an asymmetric state and its spanwise mirror image are one
attractor. Up-down mirror images (z_center_mean of opposite sign, the other features equal)
*are* two attractors with their own basin fractions (which side a start reaches is part of its
outcome: the skewed start picks one); column ``mirror`` names the partner's id, so that
side-blind comparisons (the paper often leaves the sign open) merge them.

The table ``results/tables/attractors.csv`` (:data:`TABLE_COLUMNS`), one row per attractor:
``scene``, ``cell_id``, ``cell`` (the cell's coordinates as text), the cell's coordinates, the
parameters (:data:`CELL_PARAMS`), ``cell_key`` (:func:`cell_key`: the cell's physics and
numerics without its starts, by which the paper check finds a claim's cell), ``lattice_key``
(:func:`lattice_key`: the same without the lattice, by which :mod:`solver.study.attractor_sets`
compares one cell's attractors across panel schemes and resolutions), then ``attractor``
(A1, A2, ...: the attractors, by basin fraction, then stable before untested, then
z_center_mean descending; U1, U2, ...: unstable steady states that no run reached;
``unresolved``: the starts that reached none, with their statuses or late classes in
``long_time``), ``long_time``, ``sidedness``, ``symmetry``,
``z_center_mean``, ``z_center_amp``, ``amplitude``, ``frequency`` (cycles per unit time),
``z_asymm`` (the median over the members), ``mirror``, ``found_by`` (``ensemble``, ``newton``
or ``ensemble+newton``), ``n_runs`` (starts that reached it), ``basin_fraction`` (n_runs /
n_starts; the rows of a cell sum to 1), ``n_starts``, ``runs`` and ``starts`` (the run ids and
the start labels, ``;``-separated, in start order), ``newton`` (the Newton starts that found
the state: a hump guess's name or a run id), ``newton_z_center``, ``newton_residual``,
``stability`` of a steady attractor (``stable`` / ``unstable``: the leading growth rate of the
modes about the Newton state < 0 / >= 0; ``untested``: no Newton state matched or its modes
failed), ``leading_growth_rate`` (1/time), ``leading_frequency`` (cycles per unit time),
``leading_symmetric`` (the leading mode's spanwise parity), ``note``. Numbers are those of the
ensemble's members (medians) where it has any, else the Newton state's.

Along a line, the scene figure draws the steady states found at each cell (stable filled,
unstable open). With ``plot: {continuation: true}`` (default false) on a scene whose cells form
a line in one parameter (exactly one coordinate varies across the cells: T0, T0c, T0s, nu, R3 or
R1; :func:`line_parameter`) one more job per scene (rule ``attractor_branch``,
:func:`compute_branch`, planned by :func:`branch_plan`) continues the steady branch between the
cells and writes ``results/attractors/<scene>_branch.csv`` (:data:`BRANCH_COLUMNS`): from the
Newton state of the line's first cell (its JSON; the stable converged state of the largest max
|z|, then the largest z_center: the up hump of fig. 2's cell; the branch's column ``start``),
pseudo-arclength continuation (:func:`solver.continuation.continue_branch`, in log10 of the
parameter, in nu itself) from the first cell's value towards each end of the line's range (both
ways when the first cell is inside it), at most ``continuation_points`` points each way (first
step the direction's span / (points - 1), at most 0.1, growing to twice that), stopping where
the parameter leaves the range (the last point just past it), the branch reaches the flat state
(its pitchfork: column ``pitchfork``) or the points run out; then the stability of every point
(:func:`solver.continuation.stability_along` at the point's value: Newton again from the point,
one iteration, and the leading ``modes`` modes about it, :mod:`solver.deflected`; the flat
state's by :mod:`solver.stability`). Along R1, which the steady problem does not depend on, the
state stays and only its stability changes: ``continuation_points`` values spread in log10
over the line's range, each by stability_along. A point's stability that fails is data
(``stability_status``), as a missing start state is (no rows; the job's log says why). The scene
figure then draws the branch's z_center under the attractors: solid where stable, dashed where
unstable, its up-down mirror image (z -> -z, a state of the same stability by the model's
symmetry) faint, folds and stability changes marked.

Cost (:func:`scene_cost`, the cost model's estimate of a scene): its runs by
:func:`solver.study.cost.estimate_runtime_minutes`, plus per cell
:func:`solver.study.cost.estimate_steady_minutes` (Newton from the hump guesses and from every
run it may start from, and the modes about half the expected steady states, the mirror images
taking their partner's: ~6.4 CPU minutes a state at 20 x 40 by
:func:`solver.study.cost.deflected_modes_minutes`), plus with
``continuation`` the branch job (:func:`branch_minutes`: its points, ``continuation_points`` per
direction, each a corrector and a stability test, by
:func:`solver.study.cost.estimate_continuation_minutes`; ~6.5 CPU minutes a point at 20 x 40, the
stability test nearly all of it). A config states it in its header (tests/test_attractors.py
checks config/attractors.yaml's).
"""

from __future__ import annotations

import hashlib
import json
import math

from ..case import Case
from .config_errors import ConfigError
from .cost import COST, estimate_runtime_minutes, estimate_steady_minutes

__all__ = [
    "TOLERANCES",
    "PLOT_OPTIONS",
    "ENSEMBLE_KEYS",
    "ATTRACTOR_COLUMNS",
    "TABLE_COLUMNS",
    "KEY_COLUMNS",
    "table_columns",
    "ensemble_starts",
    "check_scene",
    "scene_cells",
    "close",
    "same_attractor",
    "mirror_images",
    "run_member",
    "steady_member",
    "cell_attractors",
    "compute_cell",
    "attractor_table",
    "scene_cost",
    "CELL_KEY_EXCLUDED",
    "cell_key",
    "LATTICE_FIELDS",
    "lattice_key",
    "BRANCH_AXES",
    "BRANCH_COLUMNS",
    "line_parameter",
    "branch_plan",
    "branch_start",
    "compute_branch",
    "branch_minutes",
]

#: the grouping rule's tolerances (module doc): absolute (half-chords) and relative on
#: z_center_mean and amplitude, relative on the frequency of periodic members
TOLERANCES = {"z_tol": 0.02, "rel_tol": 0.1, "freq_rtol": 0.05}
#: ``plot:`` options of a scene of kind attractors (module doc)
PLOT_OPTIONS = {
    "title": None,
    "select": None,
    **TOLERANCES,
    "newton": True,
    "newton_from": "all",
    "modes": 4,
    "engine": None,
    "along": None,
    "continuation": False,
    "continuation_points": 20,
    "max_attractors": 6,
}
NEWTON_FROM = ("all", "steady", "none")
#: keys of a scene's ``ensemble:`` and their defaults
ENSEMBLE_KEYS = {
    "ics": ["skewed", "symmetric"],
    "asymmetry_seeds": [],
    "seed_ics": ["skewed"],
    "perturbations": 0,
    "perturbation_amplitude": None,
}
#: late classes that are an attractor; a finished run of another class reached none (yet)
SETTLED = ("flat", "steady", "periodic", "nonperiodic")
#: the case fields of a cell shown in the table (after the cell's coordinates)
CELL_PARAMS = (
    "bc",
    "R1",
    "T0",
    "T0c",
    "T0s",
    "nu",
    "chi",
    "panel_scheme",
    "n_chord",
    "n_span",
    "dt",
    "t_end",
)
#: Case fields that do not identify a cell (:func:`cell_key`): the start, which the census varies
#: (ic and its amplitudes, seeds and modes), and how long a run goes, when it stops and what it
#: stores (t_end, the stop rules, output and checkpoints, the compression record and its stop)
CELL_KEY_EXCLUDED = (
    "ic",
    "sigma",
    "eta",
    "skew",
    "mode",
    "mode_amplitude",
    "asymmetry_seed",
    "perturbation_seed",
    "perturbation_amplitude",
    "start_run",
    "start_t",
    "t_end",
    "stop",
    "stop_growth",
    "settle_every",
    "settle_tol",
    "output_every",
    "checkpoint_every",
    "compression_limit",
    "on_compression",
)
#: the Case fields that make a cell's lattice (:func:`lattice_key`: one cell on several lattices)
LATTICE_FIELDS = ("panel_scheme", "n_chord", "n_span", "chord_clustering")
#: the columns of one attractor (module doc)
ATTRACTOR_COLUMNS = [
    "attractor",
    "long_time",
    "sidedness",
    "symmetry",
    "z_center_mean",
    "z_center_amp",
    "amplitude",
    "frequency",
    "z_asymm",
    "mirror",
    "found_by",
    "n_runs",
    "basin_fraction",
    "n_starts",
    "runs",
    "starts",
    "transfers",
    "newton",
    "newton_z_center",
    "newton_residual",
    "stability",
    "leading_growth_rate",
    "leading_frequency",
    "leading_symmetric",
    "note",
]
#: leading columns of results/tables/attractors.csv; the cells' coordinates, CELL_PARAMS,
#: KEY_COLUMNS and ATTRACTOR_COLUMNS follow
TABLE_COLUMNS = ["scene", "cell_id", "cell"]
#: the cell's identities in results/tables/attractors.csv (:func:`cell_key`, :func:`lattice_key`)
KEY_COLUMNS = ["cell_key", "lattice_key"]
_FEATURES = ("z_center_mean", "z_center_amp", "amplitude", "frequency", "z_asymm")


# ----- config -----------------------------------------------------------------------------------


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def ensemble_starts(where: str, spec, variants=None) -> list[dict]:
    """The starts of a scene of kind attractors, as its variants (Case overrides): the unseeded
    ``ics``, then each of ``asymmetry_seeds`` with + and - on each of ``seed_ics``, then
    ``perturbations`` flat starts with perturbation_seed 1 .. n, then the explicit ``variants``.
    Raises :class:`ConfigError` naming the key."""
    from .. import case as _case
    from .config_errors import close_hint

    spec = {} if spec is None else spec
    w = f"{where}: ensemble"
    if not isinstance(spec, dict):
        raise ConfigError(f"{w}: must be a mapping with keys {', '.join(ENSEMBLE_KEYS)}, got {spec!r}")
    for k in spec:
        if k not in ENSEMBLE_KEYS:
            raise ConfigError(
                f"{w}: unknown key {k!r}{close_hint(k, ENSEMBLE_KEYS)}; allowed keys are: "
                + ", ".join(ENSEMBLE_KEYS)
            )
    e = {**ENSEMBLE_KEYS, **spec}
    for k in ("ics", "seed_ics"):
        v = e[k]
        if not isinstance(v, list) or not all(isinstance(x, str) and x in _case.ICS for x in v):
            raise ConfigError(f"{w}.{k} = {v!r} is invalid: allowed a list of ics ({', '.join(_case.ICS)})")
    seeds = e["asymmetry_seeds"]
    if not isinstance(seeds, list) or not all(_is_number(a) and a > 0 for a in seeds):
        raise ConfigError(
            f"{w}.asymmetry_seeds = {seeds!r} is invalid: allowed a list of amplitudes > 0 "
            "(each is run with both signs)"
        )
    n = e["perturbations"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise ConfigError(f"{w}.perturbations = {n!r} is invalid: allowed an integer >= 0")
    amp = e["perturbation_amplitude"]
    if amp is not None and not (_is_number(amp) and amp > 0):
        raise ConfigError(f"{w}.perturbation_amplitude = {amp!r} is invalid: allowed a number > 0")
    starts = [{"ic": ic} for ic in e["ics"]]
    for ic in e["seed_ics"] if seeds else []:
        for a in seeds:
            starts += [{"ic": ic, "asymmetry_seed": float(a)}, {"ic": ic, "asymmetry_seed": -float(a)}]
    for k in range(1, n + 1):
        s = {"ic": "flat", "perturbation_seed": k}
        if amp is not None:
            s["perturbation_amplitude"] = float(amp)
        starts.append(s)
    if variants is not None:
        if not isinstance(variants, list):
            raise ConfigError(f"{where}: variants must be a list of mappings of Case fields (more starts)")
        starts += variants
    if not starts:
        raise ConfigError(f"{w}: no starts; give ics, asymmetry_seeds, perturbations or variants")
    return starts


def _fail(scene, msg):
    raise ConfigError(f"scene {scene.name!r}: {msg}")


def check_scene(scene) -> None:
    """The plot options and cases of an attractors scene (a :class:`solver.study.scenes.Scene`)."""
    p = scene.plot
    where = "plot"
    for k in TOLERANCES:
        if not _is_number(p[k]) or p[k] < 0:
            _fail(scene, f"{where}.{k} = {p[k]!r} is invalid: allowed a number >= 0")
    if not isinstance(p["newton"], bool):
        _fail(scene, f"{where}.newton = {p['newton']!r} is invalid: allowed true or false")
    if p["newton_from"] not in NEWTON_FROM:
        _fail(
            scene, f"{where}.newton_from = {p['newton_from']!r} is invalid: allowed {', '.join(NEWTON_FROM)}"
        )
    for k in ("modes", "max_attractors"):
        v = p[k]
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            _fail(scene, f"{where}.{k} = {v!r} is invalid: allowed an integer >= 1")
    if p["engine"] is not None and not (isinstance(p["engine"], str) and p["engine"]):
        _fail(scene, f"{where}.engine = {p['engine']!r} is invalid: allowed null or a module name")
    coords = [c for c in scene.coord_names if c != "variant"]
    if p["along"] is not None and p["along"] not in coords:
        _fail(
            scene,
            f"{where}.along = {p['along']!r} is not a point or axis field of the scene; "
            f"allowed: {', '.join(coords) or '(the scene has one cell)'}",
        )
    if p["newton"]:
        for r in scene.runs:
            if r.case.membrane != "dynamic" or r.case.fluid != "vortex_lattice":
                _fail(
                    scene,
                    "Newton's steady states need membrane 'dynamic' and fluid 'vortex_lattice' "
                    "(or plot.newton: false)",
                )
    starts = {"ic", "asymmetry_seed", "perturbation_seed", "perturbation_amplitude", "start_run", "start_t"}
    clash = sorted(starts & set(coords))
    if clash:
        _fail(scene, f"{clash[0]!r} is a start field: give it in ensemble or variants, not in points or axes")
    _check_continuation(scene)


def _check_continuation(scene) -> None:
    """plot.continuation and plot.continuation_points: a line in one parameter of BRANCH_AXES,
    from a Newton state."""
    p, where = scene.plot, "plot"
    if not isinstance(p["continuation"], bool):
        _fail(scene, f"{where}.continuation = {p['continuation']!r} is invalid: allowed true or false")
    n = p["continuation_points"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        _fail(scene, f"{where}.continuation_points = {n!r} is invalid: allowed an integer >= 2")
    if not p["continuation"]:
        return
    allowed = ", ".join(BRANCH_AXES)
    cells = scene_cells(scene)
    varying = _varying(cells)
    if len(cells) < 2 or len(varying) != 1:
        what = (
            "one cell" if len(cells) < 2 else f"{len(cells)} cells, across which {' and '.join(varying)} vary"
        )
        _fail(
            scene,
            f"{where}.continuation: true needs cells that form a line in one parameter ({allowed}); "
            f"this scene has {what} (or set plot.continuation: false)",
        )
    axis = varying[0]
    if p["along"] is not None and p["along"] != axis:
        _fail(
            scene,
            f"{where}.continuation: true follows the line's parameter {axis!r}, not plot.along = {p['along']!r}",
        )
    if axis not in BRANCH_AXES:
        _fail(
            scene,
            f"{where}.continuation: true follows one of {allowed}; this scene's line is in {axis!r}",
        )
    if not p["newton"]:
        _fail(
            scene,
            f"{where}.continuation: true starts from the Newton state of the line's first cell: "
            "it needs plot.newton: true",
        )
    if axis != "nu" and any(not (_is_number(c["coords"][axis]) and c["coords"][axis] > 0) for c in cells):
        _fail(scene, f"{where}.continuation: true follows log10 {axis}: its values must be numbers > 0")


def scene_cells(scene) -> list[dict]:
    """The cells of an attractors scene: its runs grouped by their coordinates other than
    ``variant``, in scene order; each {id, coords, label, case (the cell's case without its
    start: the fields that differ across its runs at Case's defaults), runs: [[run_id, start
    label]], newton: the engine options, transfers (only when there are any): the run ids of
    its starts from a stored state (``ic: state``)}. ``id`` hashes the case, the runs and the
    options."""
    groups: dict = {}
    for r in scene.runs:
        coords = {k: v for k, v in r.coords.items() if k != "variant"}
        key = json.dumps(coords, sort_keys=True, default=str)
        groups.setdefault(key, (coords, []))[1].append(r)
    p = scene.plot
    newton = {
        "enabled": bool(p["newton"]),
        "from": p["newton_from"],
        "modes": int(p["modes"]),
        "engine": p["engine"],
    }
    out = []
    for coords, runs in groups.values():
        dicts = [r.case.to_dict() for r in runs]
        varied = [k for k in dicts[0] if any(d[k] != dicts[0][k] for d in dicts)]
        defaults = {f: Case.__dataclass_fields__[f].default for f in varied}
        base = runs[0].case.replace(**defaults)
        body = {
            "case": base.to_dict(drop_defaults=True),
            "runs": [[r.run_id, r.coords.get("variant", "base")] for r in runs],
            "newton": newton,
        }
        cid = hashlib.sha1(json.dumps(body, sort_keys=True, default=str).encode()).hexdigest()[:16]
        out.append({"id": cid, "coords": coords, "label": format_coords(coords) or "cell", **body})
        transfers = [r.run_id for r in runs if r.case.ic == "state"]
        if transfers:  # (outside the id: a cell without them keeps its id)
            out[-1]["transfers"] = transfers
    return out


def _key(case, excluded: tuple, prefix: str) -> str:
    from ..case import DEFAULTS_REVISION, _sig

    t0c, t0s = case.tensions
    d = case.replace(T0=None, T0c=t0c, T0s=t0s).to_dict(drop_defaults=True)
    canon = {k: (_sig(v) if isinstance(v, float) else v) for k, v in d.items() if k not in excluded}
    blob = f"{prefix}-{DEFAULTS_REVISION}:" + json.dumps(canon, sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def cell_key(case) -> str:
    """The identity of a case's cell, the same for every start and run length: a hash of the
    Case's fields other than :data:`CELL_KEY_EXCLUDED` (the physics: bc, R1, R3, the pretensions,
    nu, chi, ...; the numerics: n_chord, n_span, dt, panel_scheme, tol, the fluid's options, ...)
    that differ from their defaults, floats to 12 significant digits as in a run id, the
    pretension as the pair (T0c, T0s) (an isotropic T0 is the pair (T0, T0)), and the defaults'
    revision. Column ``cell_key`` of results/tables/attractors.csv; the paper check matches a
    claim's case to its cell's attractors by it (:mod:`solver.study.paper_check`). ``cell_id``
    is not that: it also hashes the starts and the engine options."""
    return _key(case, CELL_KEY_EXCLUDED, "cell")


def lattice_key(case) -> str:
    """The identity of a cell across lattices: :func:`cell_key` without the lattice's fields
    (:data:`LATTICE_FIELDS`: panel scheme, panel counts, chordwise clustering), so one cell's
    censuses on two lattices share it (the time step, tolerances and fluid options still count).
    Column ``lattice_key`` of results/tables/attractors.csv; :mod:`solver.study.attractor_sets`
    compares the sets of attractors by it."""
    return _key(case, CELL_KEY_EXCLUDED + LATTICE_FIELDS, "lattice")


def _format_value(name: str, v) -> str:
    """'R1=10^-0.5' for a power of ten (up to 3 decimals in the exponent), else 'R1=0.3'."""
    if isinstance(v, float) and v > 0 and name not in ("nu", "t_end", "dt"):
        k = math.log10(v)
        if abs(k * 1000 - round(k * 1000)) < 1e-6:
            ks = f"{round(k, 3):g}"
            return f"{name}=1" if ks in ("0", "-0") else f"{name}=10^{ks}"
        return f"{name}={v:.4g}"
    return f"{name}={v}"


def format_coords(coords: dict) -> str:
    """A cell's coordinates as text, e.g. 'R1=10^-0.5, T0=10^-0.5'."""
    return ", ".join(_format_value(k, v) for k, v in coords.items())


# ----- the grouping rule ------------------------------------------------------------------------


def _num(x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def _text(x):
    if x is None or (isinstance(x, float) and math.isnan(x)) or x == "":
        return None
    return str(x)


def close(a, b, abs_tol: float, rel_tol: float) -> bool:
    """|a - b| <= abs_tol + rel_tol max(|a|, |b|); two missing values are close, one is not."""
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= abs_tol + rel_tol * max(abs(a), abs(b))


def same_attractor(a: dict, b: dict, tol: dict | None = None) -> bool:
    """Whether members ``a`` and ``b`` (feature dicts: :func:`run_member`,
    :func:`steady_member`) belong to one attractor by the rule of the module doc."""
    t = {**TOLERANCES, **(tol or {})}
    lt = a["long_time"]
    if lt != b["long_time"]:
        return False
    if lt == "flat":
        return True
    if a["symmetry"] != b["symmetry"]:
        return False
    if lt != "steady" and a["sidedness"] != b["sidedness"]:
        return False
    for k in ("z_center_mean", "amplitude"):
        if not close(a[k], b[k], t["z_tol"], t["rel_tol"]):
            return False
    if lt == "periodic" and not close(a["frequency"], b["frequency"], 0.0, t["freq_rtol"]):
        return False
    return True


_SWAP = {"one_sided_up": "one_sided_down", "one_sided_down": "one_sided_up"}


def mirror_images(a: dict, b: dict, tol: dict | None = None) -> bool:
    """Whether ``a`` and ``b`` are up-down mirror images (z -> -z): ``b`` mirrored is the same
    attractor as ``a``, and they are not both centred (|z_center_mean| <= z_tol: such a state is
    its own mirror image, up to the spanwise mirror)."""
    t = {**TOLERANCES, **(tol or {})}
    za, zb = a["z_center_mean"], b["z_center_mean"]
    if a["long_time"] == "flat" or za is None or zb is None:
        return False
    if abs(za) <= t["z_tol"] and abs(zb) <= t["z_tol"]:
        return False
    m = dict(b, z_center_mean=-zb, sidedness=_SWAP.get(b["sidedness"], b["sidedness"]))
    return same_attractor(a, m, t)


def run_member(row: dict, start: str | None = None) -> dict:
    """A start's member (features of its run's outcome row); ``settled`` False for a run that
    did not finish or did not settle (it reaches no attractor)."""
    status = _text(row.get("status")) or "missing"
    lt = _text(row.get("long_time"))
    m = {
        "source": "run",
        "id": str(row.get("run_id")),
        "start": start or "",
        "status": status,
        "long_time": lt,
        "sidedness": _text(row.get("sidedness")),
        "symmetry": _text(row.get("symmetry")),
        "z_center_mean": _num(row.get("z_center_mean")),
        "z_center_amp": _num(row.get("z_center_amp")),
        "amplitude": _num(row.get("amplitude")),
        "frequency": _num(row.get("frequency")),
        "z_asymm": _num(row.get("z_asymm_late")),
    }
    m["settled"] = status == "ok" and lt in SETTLED
    if lt == "flat":
        m.update(sidedness=None, symmetry=None)
    if lt == "steady":  # a steady member has no oscillation frequency (the periodogram's peak is noise)
        m["frequency"] = None
    return m


def steady_member(state: dict, params: dict | None = None) -> dict:
    """A Newton steady state's member (a state record of :func:`compute_cell`): class steady,
    sidedness from the sign of z_center, symmetry from z_asymm against symmetric_tol."""
    from .outcomes import DEFAULTS

    p = {**DEFAULTS, **(params or {})}
    zc, za = _num(state.get("z_center")), _num(state.get("z_asymm"))
    return {
        "source": "newton",
        "id": str(state.get("label", "")),
        "start": "",
        "status": "ok",
        "long_time": "steady",
        "sidedness": None if zc is None else ("one_sided_up" if zc > 0 else "one_sided_down"),
        "symmetry": None if za is None else ("symmetric" if za < p["symmetric_tol"] else "asymmetric"),
        "z_center_mean": zc,
        "z_center_amp": 0.0,
        "amplitude": _num(state.get("amplitude")),
        "frequency": None,
        "z_asymm": za,
        "settled": True,
        "stability": state.get("stability") or "untested",
        "leading_growth_rate": _num(state.get("growth_rate")),
        "leading_frequency": _num(state.get("frequency_cycles")),
        "leading_symmetric": state.get("mode_symmetric"),
        "residual": _num(state.get("residual")),
    }


def _components(members: list[dict], joined) -> list[list[int]]:
    """Connected components (single linkage) of ``joined(a, b)`` over members, each sorted,
    in the order of their first member."""
    parent = list(range(len(members)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(len(members)):
        for j in range(i + 1, len(members)):
            if joined(members[i], members[j]):
                parent[find(j)] = find(i)
    groups: dict = {}
    for i in range(len(members)):
        groups.setdefault(find(i), []).append(i)
    return sorted(groups.values(), key=lambda g: g[0])


def _median(values):
    v = sorted(x for x in values if x is not None)
    if not v:
        return None
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def _representative(members: list[dict], z_tol: float = TOLERANCES["z_tol"]) -> dict:
    """The features of a group: its categorical classes (equal by the rule; sidedness of a
    steady group from the sign of the median z_center_mean, none where |z_center_mean| <=
    z_tol: a centred state) and the medians of the numbers."""
    rep = {k: members[0][k] for k in ("long_time", "symmetry", "sidedness")}
    for k in _FEATURES:
        rep[k] = _median(m[k] for m in members)
    zc = rep["z_center_mean"]
    if rep["long_time"] == "steady" and zc is not None:
        rep["sidedness"] = None if abs(zc) <= z_tol else ("one_sided_up" if zc > 0 else "one_sided_down")
    return rep


def cell_attractors(
    rows,
    states=(),
    tol: dict | None = None,
    starts: dict | None = None,
    params: dict | None = None,
    transfers=(),
) -> list[dict]:
    """The attractors of one cell by the rule of the module doc: one dict per attractor with
    :data:`ATTRACTOR_COLUMNS`, ``A1, A2, ...`` in order of basin fraction (then stable before
    unstable, then z_center_mean descending), the row ``unresolved`` last.

    rows: the outcome rows of the cell's runs (dicts with run_id and the outcome columns), one
    per start; states: its Newton steady states (records of :func:`compute_cell`); starts:
    run_id -> start label; params: classifier thresholds (symmetric_tol of the Newton states);
    transfers: the run ids of starts from a stored state (``ic: state``, e.g. another lattice's
    attractor). Such a start is placed on purpose, so it shows whether an attractor exists here
    (``found_by`` transfer, column ``transfers``) but is not one of the ``n_starts`` whose
    basin fractions the rows give."""
    t = {**TOLERANCES, **(tol or {})}
    starts = starts or {}
    transfers = {str(x) for x in transfers}
    runs = [run_member(r, starts.get(str(r.get("run_id")))) for r in rows]
    for m in runs:
        m["transfer"] = m["id"] in transfers
    n_starts = sum(not m["transfer"] for m in runs)
    settled = [m for m in runs if m["settled"]]
    unresolved = [m for m in runs if not m["settled"]]
    newton = [steady_member(s, params) for s in states]

    ens_groups = [[settled[i] for i in g] for g in _components(settled, lambda a, b: same_attractor(a, b, t))]

    def newton_joined(a, b):
        return a["stability"] == b["stability"] and same_attractor(a, b, t)

    new_groups = [[newton[i] for i in g] for g in _components(newton, newton_joined)]
    new_reps = [_representative(g, t["z_tol"]) for g in new_groups]
    # each steady ensemble group joins the nearest acceptable Newton group that is not unstable
    attached: dict[int, list] = {k: [] for k in range(len(new_groups))}
    alone, notes = [], {}
    for gi, g in enumerate(ens_groups):
        rep = _representative(g, t["z_tol"])
        best, near_unstable = None, []
        if rep["long_time"] == "steady":
            for k, (ng, nrep) in enumerate(zip(new_groups, new_reps)):
                if not same_attractor(rep, nrep, t):
                    continue
                if ng[0]["stability"] == "unstable":
                    near_unstable.append(ng[0]["id"])
                    continue
                d = abs((rep["z_center_mean"] or 0.0) - (nrep["z_center_mean"] or 0.0))
                if best is None or d < best[0]:
                    best = (d, k)
        if best is not None:
            attached[best[1]].append(gi)
        else:
            alone.append(gi)
            if near_unstable:
                notes[gi] = (
                    "within the tolerances of an unstable steady state only (Newton: "
                    + ", ".join(near_unstable)
                    + "): a slow drift past it?"
                )
    groups = []  # (ensemble members, newton members, note)
    for k, ng in enumerate(new_groups):
        ens = [m for gi in attached[k] for m in ens_groups[gi]]
        groups.append((ens, ng, ""))
    for gi in alone:
        groups.append((ens_groups[gi], [], notes.get(gi, "")))

    out = []
    for ens, ng, note in groups:
        rep = _representative(ens if ens else ng, t["z_tol"])
        row = {c: None for c in ATTRACTOR_COLUMNS}
        row.update({k: rep[k] for k in ("long_time", "sidedness", "symmetry", *_FEATURES)})
        ens = sorted(ens, key=lambda m: runs.index(m))
        moved = [m for m in ens if m["transfer"]]
        ens = [m for m in ens if not m["transfer"]]
        row["found_by"] = "+".join(
            x for x, ms in (("ensemble", ens), ("transfer", moved), ("newton", ng)) if ms
        )
        row["n_runs"] = len(ens)
        row["n_starts"] = n_starts
        row["basin_fraction"] = len(ens) / n_starts if n_starts else None
        row["runs"] = ";".join(m["id"] for m in ens)
        row["starts"] = ";".join(m["start"] for m in ens)
        row["transfers"] = ";".join(m["id"] for m in moved) or None
        if ng:
            lead = min(ng, key=lambda m: m["residual"] if m["residual"] is not None else math.inf)
            row["newton"] = ";".join(m["id"] for m in ng)
            row["newton_z_center"] = lead["z_center_mean"]
            row["newton_residual"] = lead["residual"]
            for k in ("stability", "leading_growth_rate", "leading_frequency", "leading_symmetric"):
                row[k] = lead[k]
            if len(ng) > 1:
                note = (note + "; " if note else "") + (
                    f"{len(ng)} Newton states with these features (spanwise mirror images?)"
                )
        elif rep["long_time"] == "steady":
            row["stability"] = "untested"
        if not ens and ng and ng[0]["stability"] == "unstable":
            note = (note + "; " if note else "") + "unstable steady state: on the branch, not an attractor"
        row["note"] = note
        out.append(row)
    stab_order = {"stable": 0, "untested": 1, None: 1, "unstable": 2}
    out.sort(
        key=lambda r: (
            -r["n_runs"],
            not r["transfers"],
            stab_order.get(r["stability"], 1),
            -(r["z_center_mean"] or 0.0),
        )
    )
    n_att = n_uns = 0
    for r in out:  # A1, A2, ...: attractors; U1, ...: unstable steady states that no run reached
        if r["n_runs"] == 0 and not r["transfers"] and r["stability"] == "unstable":
            n_uns += 1
            r["attractor"] = f"U{n_uns}"
        else:
            n_att += 1
            r["attractor"] = f"A{n_att}"
    for a in out:
        partners = [b["attractor"] for b in out if b is not a and mirror_images(a, b, t)]
        a["mirror"] = ";".join(partners) or None
    moved = [m for m in unresolved if m["transfer"]]
    unresolved = [m for m in unresolved if not m["transfer"]]
    if unresolved or moved:
        row = {c: None for c in ATTRACTOR_COLUMNS}
        classes = sorted(
            {m["long_time"] or "none" if m["status"] == "ok" else m["status"] for m in unresolved + moved}
        )
        row.update(
            attractor="unresolved",
            long_time=";".join(classes),
            found_by="+".join(x for x, ms in (("ensemble", unresolved), ("transfer", moved)) if ms),
            n_runs=len(unresolved),
            n_starts=n_starts,
            basin_fraction=len(unresolved) / n_starts if n_starts else None,
            runs=";".join(m["id"] for m in unresolved),
            starts=";".join(m["start"] for m in unresolved),
            transfers=";".join(m["id"] for m in moved) or None,
            note="runs that did not finish (status) or did not settle (long_time) by t_end",
        )
        out.append(row)
    return out


# ----- the engine job (rule steady_cell) --------------------------------------------------------


def _functions(name, defaults: dict):
    """The functions named by ``defaults`` (function name -> its module), from the module
    ``name`` instead when given (a stand-in for tests)."""
    import importlib

    return tuple(getattr(importlib.import_module(name or mod), f) for f, mod in defaults.items())


def _engine(name):
    """(steady_states, modes) of the engine: solver.steady / solver.stability, or a stand-in."""
    return _functions(name, {"steady_states": "solver.steady", "modes": "solver.stability"})


def _leading(df) -> dict:
    if df is None or len(df) == 0:
        return {}
    lead = df.iloc[0]
    g = float(lead["growth_rate"])
    if "frequency_cycles" in df.columns:
        fc = float(lead["frequency_cycles"])
    else:
        fc = float(lead["frequency"]) / (2 * math.pi)
    return {
        "stability": "stable" if g < 0 else "unstable",
        "growth_rate": g,
        "frequency": float(lead["frequency"]),
        "frequency_cycles": fc,
        "mode_symmetric": bool(lead["symmetric"]) if "symmetric" in df.columns else None,
        "modes": [
            {
                k: (bool(v) if isinstance(v, (bool,)) or k == "symmetric" else float(v))
                for k, v in r.items()
                if k in ("growth_rate", "frequency", "frequency_cycles", "symmetric")
            }
            for _, r in df.iterrows()
        ],
    }


#: two steady states are mirror images when u_b is a mirror image of u_a (:func:`mirror_images_of`)
#: within this (max |du|, half-chords; solver.steady.steady_states's own "same state" tolerance)
MIRROR_SAME = 1e-6
#: the fields of a state's record that its mirror image takes over from it
MIRROR_FIELDS = (
    "stability",
    "growth_rate",
    "frequency",
    "frequency_cycles",
    "mode_symmetric",
    "modes",
    "modes_status",
)


def mirror_images_of(u):
    """The three mirror images of a displacement field u (nc+1, ns+1, 3) (x, y, z components on
    the nodes, alpha2 the second index, spanwise nodes symmetric about alpha2 = 0): up-down
    (z -> -z), spanwise (alpha2 -> -alpha2, y -> -y) and both. The coupled map is equivariant
    under each (tests/test_stability.py: the linearized map about a state and about its mirror
    image agree to 1e-9 relative under the mirror's permutation), so a state's mirror images
    have its spectrum."""
    import numpy as np

    u = np.asarray(u, float)
    updown = u * np.array([1.0, 1.0, -1.0])
    span = u[:, ::-1, :] * np.array([1.0, -1.0, 1.0])
    return [updown, span, span * np.array([1.0, 1.0, -1.0])]


def compute_cell(cell: dict, store_of, outcome_of=None, progress=print) -> dict:
    """The steady states of one cell (a dict of :func:`scene_cells`) and their stability: Newton
    (:func:`solver.steady.steady_states`) from the hump guesses and from the late states (the
    last stored r minus the flat pre-strained reference) of the cell's runs (all, those
    classified steady, or none: ``newton.from``), then :func:`solver.stability.modes` about each
    converged state; a state that is a mirror image (:func:`mirror_images_of`: up-down z -> -z,
    spanwise alpha2 -> -alpha2, or both; within :data:`MIRROR_SAME`) of one already tested takes
    its modes (``stability_of`` names it: the coupled map is symmetric under each, so the two have
    the same spectrum; this halves the engine's cost, since Newton finds the humps up and down,
    and an asymmetric state's spanwise mirror image from a run seeded the other way). Returns
    {cell_id, status (ok, skipped, failed), reason, alpha1, alpha2, from_runs, states: [{label, converged, residual, z_center,
    z_asymm, amplitude, z (the z field), stability, growth_rate, frequency (angular),
    frequency_cycles, mode_symmetric, modes, modes_status, stability_of (optional), wall_s}],
    wall_s}. An engine failure is data (status failed with the
    error in reason), as a run's numerical failure is.

    store_of: run_id -> path of its store; outcome_of: run_id -> outcome row (for ``steady``)."""
    import time

    import numpy as np

    from ..diagnostics import node_weights, z_asymm, z_center
    from .outcomes import open_run

    t0 = time.perf_counter()
    opts = cell["newton"]
    out = {"cell_id": cell["id"], "status": "ok", "reason": "", "states": [], "from_runs": []}
    if not opts["enabled"]:
        out.update(status="skipped", reason="plot.newton is false", wall_s=0.0)
        return out
    case = Case.from_dict(cell["case"])
    try:
        from ..membrane import Membrane

        mem = Membrane.from_case(case)
        ref = mem.reference()
        a1, a2 = np.asarray(mem.alpha1, float), np.asarray(mem.alpha2, float)
        out.update(alpha1=a1.tolist(), alpha2=a2.tolist())
        steady_states, modes = _engine(opts["engine"])
    except Exception as err:  # an engine that is missing or cannot start: recorded, not raised
        out.update(status="failed", reason=f"{type(err).__name__}: {err}", wall_s=time.perf_counter() - t0)
        return out
    from_states = []
    for rid, _start in cell["runs"] if opts["from"] != "none" else []:
        if opts["from"] == "steady":
            row = outcome_of(rid) if outcome_of is not None else None
            if not row or row.get("long_time") != "steady":
                continue
        path = store_of(rid)
        if path is None:
            continue
        ds = open_run(path)
        if "r" not in ds or ds.sizes.get("t", 0) == 0:
            continue
        r = np.asarray(ds["r"].isel(t=-1).values, float)
        if r.shape != ref.shape or not np.isfinite(r).all():
            continue
        from_states.append((rid, r - ref))
        out["from_runs"].append(rid)
    progress(f"Newton from the hump guesses and {len(from_states)} late states")
    try:
        states = steady_states(case, from_states=tuple(from_states))
    except Exception as err:
        out.update(status="failed", reason=f"{type(err).__name__}: {err}", wall_s=time.perf_counter() - t0)
        return out
    w1, w2 = node_weights(a1), node_weights(a2)
    tested = []  # (mirror image of u, record) of the states whose modes were computed
    for st in states:
        if not getattr(st, "converged", True):
            continue
        t1 = time.perf_counter()
        z = np.asarray(st.r, float)[..., 2]
        rec = {
            "label": str(getattr(st, "label", "")),
            "converged": bool(getattr(st, "converged", True)),
            "residual": float(getattr(st, "residual", math.nan)),
            "z_center": float(z_center(z)),
            "z_asymm": float(z_asymm(z, w1, w2)),
            "amplitude": float(np.abs(z).max()),
            "z": z.tolist(),
            "stability": "untested",
            "modes_status": "ok",
        }
        u = np.asarray(st.r, float) - ref.reshape(np.shape(st.r))
        partner = next((r for v, r in tested if np.max(np.abs(u - v)) <= MIRROR_SAME), None)
        if partner is not None and partner["modes_status"] == "ok":
            # a mirror image of a tested state (z -> -z, alpha2 -> -alpha2, or both): the
            # model's map is symmetric under each, so its spectrum is the partner's
            rec.update({k: partner[k] for k in MIRROR_FIELDS if k in partner}, stability_of=partner["label"])
        else:
            try:
                rec.update(_leading(modes(case, k=opts["modes"], about=st)))
            except Exception as err:
                rec["modes_status"] = f"failed: {type(err).__name__}: {err}"
            tested += [(v, rec) for v in mirror_images_of(u)]
        rec["wall_s"] = time.perf_counter() - t1
        progress(
            f"state {rec['label']}: z_center {rec['z_center']:+.4f}, {rec['stability']}"
            + (f" (leading growth rate {rec['growth_rate']:+.4g})" if "growth_rate" in rec else "")
        )
        out["states"].append(rec)
    out["wall_s"] = time.perf_counter() - t0
    return out


# ----- the table (rule attractor_table) ---------------------------------------------------------


def _records(table) -> dict:
    """run_id -> outcome row (dict) of a scene table (a DataFrame or a CSV path)."""
    import pandas as pd

    df = table if isinstance(table, pd.DataFrame) else pd.read_csv(table, dtype={"run_id": str})
    return {str(r["run_id"]): r for r in df.to_dict("records")}


def cell_rows(spec: dict, cell: dict, table, result: dict | None, params: dict | None = None) -> list[dict]:
    """The attractor rows of one cell of a scene (``spec``: :meth:`Scene.spec`): the cell's
    columns, then :data:`ATTRACTOR_COLUMNS`. ``result``: the cell's :func:`compute_cell` record
    (None or status other than ok: no Newton states)."""
    recs = table if isinstance(table, dict) else _records(table)
    starts = {rid: label for rid, label in cell["runs"]}
    rows = [recs.get(rid, {"run_id": rid, "status": "missing"}) for rid, _ in cell["runs"]]
    states = result.get("states", []) if result and result.get("status") == "ok" else []
    tol = {k: spec["plot"][k] for k in TOLERANCES}
    case = Case.from_dict(cell["case"])
    head = {"scene": spec["name"], "cell_id": cell["id"], "cell": cell["label"], **cell["coords"]}
    head.update({k: getattr(case, k) for k in CELL_PARAMS})
    head["cell_key"] = cell_key(case)
    head["lattice_key"] = lattice_key(case)
    out = []
    transfers = cell.get("transfers", ())
    for a in cell_attractors(rows, states, tol=tol, starts=starts, params=params, transfers=transfers):
        if result is not None and result.get("status") not in ("ok", None):
            extra = f"Newton {result['status']}: {result.get('reason', '')}"
            a["note"] = f"{a['note']}; {extra}" if a.get("note") else extra
        out.append({**head, **a})
    return out


def attractor_table(specs, tables: dict, results: dict, params: dict | None = None):
    """``results/tables/attractors.csv``: one row per attractor of every cell of the attractors
    scenes ``specs``; tables: scene -> its outcome table (path or DataFrame); results: cell id ->
    :func:`compute_cell` record (or a path to its JSON)."""
    import pandas as pd

    rows, coord_cols = [], []
    for spec in specs:
        recs = _records(tables[spec["name"]])
        for cell in spec["cells"]:
            res = results.get(cell["id"])
            if isinstance(res, (str, bytes)) or hasattr(res, "__fspath__"):
                with open(res) as fh:
                    res = json.load(fh)
            coord_cols += [c for c in cell["coords"] if c not in coord_cols and c not in CELL_PARAMS]
            rows += cell_rows(spec, cell, recs, res, params)
    return pd.DataFrame(rows, columns=table_columns(coord_cols))


def table_columns(coord_cols=()) -> list[str]:
    """The columns of results/tables/attractors.csv, the cells' coordinates ``coord_cols`` after
    :data:`TABLE_COLUMNS` (rule attractor_table reruns when this list changes)."""
    return TABLE_COLUMNS + list(coord_cols) + list(CELL_PARAMS) + KEY_COLUMNS + ATTRACTOR_COLUMNS


def load_results(paths) -> dict:
    """cell id -> :func:`compute_cell` record of the JSON files ``paths``."""
    out = {}
    for p in paths:
        with open(p) as fh:
            d = json.load(fh)
        out[d["cell_id"]] = d
    return out


# ----- the branch along a line (rule attractor_branch) ------------------------------------------

#: parameters a scene's branch may follow: those of the steady problem
#: (:data:`solver.continuation.AXES`), continued, and R1, which it does not depend on (only the
#: stability changes: :func:`solver.continuation.stability_along`)
BRANCH_AXES = ("T0", "T0c", "T0s", "nu", "R3", "R1")
#: parameters continued in their value, not in its log10 (nu may be 0)
LINEAR_AXES = ("nu",)
#: the first arclength step's cap (decades, or units of nu): continue_branch's corrector from the
#: first cell's state converges in a few iterations within it
BRANCH_DS_MAX = 0.1
#: columns of results/attractors/<scene>_branch.csv, one row per point along the branch (the
#: lowest value first where the branch goes both ways from the first cell): ``parameter`` (the
#: line's), ``value``, ``lambda`` (log10 value, or the value for nu), ``direction`` (-1 / +1 from
#: the start; 0 the start itself and every point along R1), ``z_center``, ``max_abs_z``, the
#: leading mode about the point: ``growth_rate`` (1/time), ``frequency`` (angular) and
#: ``frequency_cycles``, ``symmetric`` (its spanwise parity), ``stable`` (growth_rate < 0; empty
#: when the stability failed), ``stability_change`` (``stable`` differs from the previous
#: point's), ``fold`` (a limit point between this point and the previous one),
#: ``pitchfork`` (where the branch reached the flat state, the parameter's value; empty if it did
#: not), ``iterations``, ``residual`` (rms), ``n_fluid_solves`` of the point's corrector,
#: ``stability_status`` (ok, or failed: the error), ``start`` (the cell state the branch started
#: from)
BRANCH_COLUMNS = [
    "parameter",
    "value",
    "lambda",
    "direction",
    "z_center",
    "max_abs_z",
    "growth_rate",
    "frequency",
    "frequency_cycles",
    "symmetric",
    "stable",
    "stability_change",
    "fold",
    "pitchfork",
    "iterations",
    "residual",
    "n_fluid_solves",
    "stability_status",
    "start",
]


def _varying(cells) -> list[str]:
    """The coordinates whose values differ across the cells, in order of appearance."""
    names = list(dict.fromkeys(k for c in cells for k in c["coords"]))
    return [
        k
        for k in names
        if len({json.dumps(c["coords"].get(k), sort_keys=True, default=str) for c in cells}) > 1
    ]


def line_parameter(cells, along=None) -> str | None:
    """The line's parameter of a scene's cells: ``along`` (plot.along) when given, else the one
    coordinate that varies across them; None for one cell or where several vary (the rule of the
    scene figure, :func:`solver.study.attractor_figures.draw_attractor_scene`)."""
    if along:
        return along
    varying = _varying(cells)
    return varying[0] if len(cells) > 1 and len(varying) == 1 else None


def _scene_parts(scene):
    """(name, plot, cells) of a Scene or of its spec."""
    if isinstance(scene, dict):
        return scene["name"], scene["plot"], scene["cells"]
    return scene.name, scene.plot, scene_cells(scene)


def branch_plan(scene) -> dict | None:
    """The branch job of an attractors scene (a :class:`~solver.study.scenes.Scene` or its spec)
    with plot.continuation on (None when off): {scene, axis, log, cell (the line's first cell's
    id: its JSON is the job's input), case (that cell's case), start (its value of the axis),
    until ([lo, hi]: the line's range), directions (-1 towards lo, +1 towards hi: those the
    range extends to from the start; empty along R1), points (plot.continuation_points: per
    direction, or the values along R1), values (along R1: the values), k (plot.modes), engine}.
    The job's rule parameters: a change of it (not of the title, say) reruns the job."""
    import numpy as np

    name, p, cells = _scene_parts(scene)
    if not p.get("continuation"):
        return None
    axis = line_parameter(cells)
    if axis is None or axis not in BRANCH_AXES:
        raise ValueError(f"scene {name!r}: plot.continuation needs a line in one of {BRANCH_AXES}")
    first = cells[0]
    vals = [float(c["coords"][axis]) for c in cells]
    v0, lo, hi = vals[0], min(vals), max(vals)
    n = int(p["continuation_points"])
    plan = {
        "scene": name,
        "axis": axis,
        "log": axis not in LINEAR_AXES,
        "cell": first["id"],
        "case": first["case"],
        "start": v0,
        "until": [lo, hi],
        "directions": [],
        "points": n,
        "values": [],
        "k": int(p["modes"]),
        "engine": p["engine"],
    }
    if axis == "R1":
        plan["values"] = [float(v) for v in np.geomspace(lo, hi, n)]
    else:
        plan["directions"] = [d for d, end in ((-1, lo), (+1, hi)) if end != v0]
    return plan


def branch_points(plan: dict | None) -> int:
    """The most points of a plan's branch (its cost's count): points per direction, or the
    values along R1; 0 without a plan."""
    if plan is None:
        return 0
    return len(plan["values"]) if plan["axis"] == "R1" else plan["points"] * len(plan["directions"])


def branch_start(result: dict | None):
    """The state of a cell's :func:`compute_cell` record that the branch starts from: among the
    converged states with a z field, the stable one of the largest max |z| (then the largest
    z_center: the up hump, not its mirror image); any converged one when none is stable; None
    when the record has none (Newton off, failed or found nothing)."""
    if not result or result.get("status") not in ("ok", None):
        return None
    states = [s for s in result.get("states", []) if s.get("converged", True) and s.get("z") is not None]
    if not states:
        return None
    return max(
        states,
        key=lambda s: (
            s.get("stability") == "stable",
            _num(s.get("amplitude")) or 0.0,
            _num(s.get("z_center")) or 0.0,
        ),
    )


def _branch_engine(name):
    """(continue_branch, stability_along) of the engine: solver.continuation, or a stand-in."""
    return _functions(
        name, {"continue_branch": "solver.continuation", "stability_along": "solver.continuation"}
    )


def _point_stability(stability_along, case, u, axis, value, k) -> dict:
    """The leading mode about one branch point (stability_along at its value, from the point);
    a failure is data."""
    try:
        df = stability_along(case, u, axis, [value], k=k)
        lead = df.iloc[0]
        g, w = float(lead["growth_rate"]), float(lead["frequency"])
        return {
            "z_center_again": float(lead["z_center"]),
            "growth_rate": g,
            "frequency": w,
            "frequency_cycles": w / (2 * math.pi),
            "symmetric": bool(lead["symmetric"]),
            "stable": bool(g < 0),
            "stability_status": "ok",
        }
    except Exception as err:
        return {"stability_status": f"failed: {type(err).__name__}: {err}"}


def compute_branch(plan: dict, result: dict | None, progress=print):
    """The branch of an attractors scene (:func:`branch_plan`) from the line's first cell's
    :func:`compute_cell` record ``result`` (its state :func:`branch_start`): a pandas DataFrame
    of :data:`BRANCH_COLUMNS` (the module doc), ``attrs`` status (ok, or failed: no start state,
    or the continuation failed in every direction), reason, start (the state's label), wall_s.
    A direction whose continuation fails is left out and named in reason."""
    import time

    import numpy as np
    import pandas as pd

    t0 = time.perf_counter()
    axis, k = plan["axis"], plan["k"]
    info = {"status": "ok", "reason": "", "start": "", "wall_s": 0.0}

    def done(rows):
        for i, r in enumerate(rows):
            a, b = r.get("stable"), rows[i - 1].get("stable") if i else None
            r["stability_change"] = a is not None and b is not None and a != b
        df = pd.DataFrame(rows, columns=BRANCH_COLUMNS)
        info["wall_s"] = time.perf_counter() - t0
        df.attrs.update(info)
        return df

    state = branch_start(result)
    if state is None:
        info.update(status="failed", reason="the line's first cell has no converged Newton state")
        return done([])
    info["start"] = str(state.get("label", ""))
    case = Case.from_dict(plan["case"])
    z = np.asarray(state["z"], dtype=float)
    if z.shape != (case.n_chord + 1, case.n_span + 1):
        info.update(status="failed", reason=f"the start state's z field has shape {z.shape}")
        return done([])
    u0 = np.zeros(z.shape + (3,))
    u0[..., 2] = z  # the in-plane displacements: the first Newton finds them
    try:
        continue_branch, stability_along = _branch_engine(plan["engine"])
    except Exception as err:
        info.update(status="failed", reason=f"{type(err).__name__}: {err}")
        return done([])
    base = {"parameter": axis, "start": info["start"]}
    rows = []
    if axis == "R1":  # the state stays (R1 does not enter the steady problem)
        for v in plan["values"]:
            s = _point_stability(stability_along, case, u0, axis, v, k)
            zc = s.pop("z_center_again", _num(state.get("z_center")))
            rows.append(
                {
                    **base,
                    "value": v,
                    "lambda": math.log10(v),
                    "direction": 0,
                    "z_center": zc,
                    "max_abs_z": float(np.abs(z).max()),
                    "fold": False,
                    **s,
                }
            )
            progress(f"{axis} = {v:.4g}: z_center {zc:+.4f}, {_stab_text(s)}")
        return done(rows)
    lo, hi = plan["until"]
    lam = (lambda v: math.log10(v)) if plan["log"] else float
    lam0, n = lam(plan["start"]), plan["points"]
    segments, failed = {}, []
    for d in plan["directions"]:
        span = abs(lam(lo if d < 0 else hi) - lam0)
        ds = min(BRANCH_DS_MAX, span / (n - 1))
        try:
            seg = continue_branch(
                case,
                u0,
                axis=axis,
                until=(lo, hi),
                ds=ds,
                ds_min=ds / 64,
                ds_max=2 * ds,
                direction=d,
                max_points=n,
                log=plan["log"],
                stability=False,
            )
        except Exception as err:
            failed.append(f"direction {d:+d}: {type(err).__name__}: {err}")
            progress(f"continuation towards {d:+d} failed: {err}")
            continue
        progress(
            f"continuation towards {d:+d}: {len(seg)} points, {axis} {seg[axis].iloc[0]:.4g} .. {seg[axis].iloc[-1]:.4g}"
        )
        segments[d] = seg
    if not segments:
        info.update(status="failed", reason="; ".join(failed))
        return done([])
    info["reason"] = "; ".join(failed)
    pitchfork = next(
        (v for v in (_num(seg.attrs.get("pitchfork")) for seg in segments.values()) if v is not None),
        math.nan,
    )
    order = []  # (segment, index in it, direction, fold between it and the previous row)
    if -1 in segments:
        seg = segments[-1]
        folds = np.append(seg["fold"].to_numpy()[1:], False)  # a fold between j and j + 1 ...
        order += [(seg, j, -1 if j else 0, bool(folds[j])) for j in range(len(seg) - 1, -1, -1)]
    if +1 in segments:
        seg = segments[+1]
        order += [
            (seg, j, +1 if j else 0, bool(seg["fold"].iloc[j]))
            for j in range(0 if -1 not in segments else 1, len(seg))
        ]
    for seg, j, d, fold in order:
        r = seg.iloc[j]
        v = float(r[axis])
        u = seg.attrs["states"][j]
        s = _point_stability(stability_along, case, u, axis, v, k)
        s.pop("z_center_again", None)
        rows.append(
            {
                **base,
                "value": v,
                "lambda": float(r["lambda"]),
                "direction": d,
                "z_center": float(r["z_center"]),
                "max_abs_z": float(r["max_abs_z"]),
                "fold": fold,
                "pitchfork": pitchfork,
                "iterations": int(r["iterations"]),
                "residual": float(r["residual"]),
                "n_fluid_solves": int(r["n_fluid_solves"]),
                **s,
            }
        )
        progress(f"{axis} = {v:.4g}: z_center {float(r['z_center']):+.4f}, {_stab_text(s)}")
    return done(rows)


def _stab_text(s: dict) -> str:
    if s.get("stability_status") != "ok":
        return f"stability {s.get('stability_status')}"
    return f"{'stable' if s['stable'] else 'unstable'} (leading growth rate {s['growth_rate']:+.4g})"


# ----- cost -------------------------------------------------------------------------------------


def scene_cost(scene, cost: dict | None = None) -> dict:
    """The cost-model estimate of an attractors scene (a :class:`Scene`): CPU minutes of its
    runs (distinct run ids), of its cells' engine jobs (:func:`estimate_steady_minutes`), of its
    branch job with plot.continuation (:func:`branch_minutes`; 0 without), and in all."""
    c = {**COST, **(cost or {})}
    runs = {r.run_id: r.case for r in scene.runs}
    run_min = sum(estimate_runtime_minutes(case, c) for case in runs.values())
    cells = scene_cells(scene)
    steady_min = sum(cell_minutes(cell, c) for cell in cells)
    plan = branch_plan(scene)
    branch_min = branch_minutes(plan, c)
    return {
        "runs": len(runs),
        "cells": len(cells),
        "run_minutes": run_min,
        "steady_minutes": steady_min,
        "branch_points": branch_points(plan),
        "branch_minutes": branch_min,
        "total_minutes": run_min + steady_min + branch_min,
    }


def branch_minutes(plan: dict | None, cost: dict | None = None) -> float:
    """Estimated wall minutes of a scene's branch job (a :func:`branch_plan`; 0 without one):
    :func:`solver.study.cost.estimate_continuation_minutes` of its most points
    (:func:`branch_points`), each a corrector and a stability test, at the first cell's case.
    Along R1 a point's corrector is Newton again from the state (fewer solves: an upper bound)."""
    if plan is None:
        return 0.0
    from .cost import estimate_continuation_minutes

    return estimate_continuation_minutes(Case.from_dict(plan["case"]), branch_points(plan), cost)


def branch_runtime_minutes(plan: dict | None, cost: dict | None = None, attempt: int = 1) -> int:
    """Scheduler time limit of a scene's branch job (as :func:`cell_runtime_minutes`)."""
    c = {**COST, **(cost or {})}
    m = max(c["min_runtime_minutes"], math.ceil(attempt * c["safety_factor"] * branch_minutes(plan, c)))
    return int(min(m, c["max_runtime_minutes"]))


def cell_minutes(cell: dict, cost: dict | None = None) -> float:
    """Estimated wall minutes of one cell's engine job (0 when Newton is off)."""
    opts = cell["newton"]
    if not opts["enabled"]:
        return 0.0
    n_from = 0 if opts["from"] == "none" else len(cell["runs"])
    return estimate_steady_minutes(Case.from_dict(cell["case"]), n_from, cost)


def cell_runtime_minutes(cell: dict, cost: dict | None = None, attempt: int = 1) -> int:
    """Scheduler time limit of a cell's engine job (as Sweep.runtime_minutes for a run)."""
    c = {**COST, **(cost or {})}
    m = max(c["min_runtime_minutes"], math.ceil(attempt * c["safety_factor"] * cell_minutes(cell, c)))
    return int(min(m, c["max_runtime_minutes"]))
