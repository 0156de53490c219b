"""One fully specified simulation: the frozen, validated :class:`Case`.

Nondimensionalization (paper §2): lengths by the half-chord L, so the material coordinates are
alpha1 in [-1, 1] (chordwise, downstream positive) and alpha2 in [-chi, chi] (spanwise); time by
L/U; pressure and pretension by rho_f U^2 (pretension per unit length by rho_f U^2 L).

Pretension and pre-strain. A case gives either the isotropic pretension ``T0`` or the pair
``T0c``/``T0s``. They are converted to the pre-strains (e_c, e_s) of the reference metric through
the paper's formulas (eqs. T0c/T0s formula) for the Green-Lagrange law,

    T0c = Ks/2 (1+e_c)^2 [((1+e_c)^2 - 1) + nu ((1+e_s)^2 - 1)],   (and c <-> s for T0s)

and through T0c = Ks (e_c + nu e_s) for the linearized law, with Ks = R3 / (1 - nu^2).

Run identity. :attr:`Case.run_id` hashes only the fields that differ from their defaults (floats
rounded to 12 significant digits), so adding a new field, or a sweep axis at its default value,
keeps every existing id. It also hashes :data:`DEFAULTS_REVISION`, which is raised whenever a
default changes what a run computes, so that a store computed under older defaults is never
taken for a current one (a workflow then simply computes the new id).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import re
from dataclasses import dataclass, fields

from .fluid.geometry import SCHEMES as PANEL_SCHEMES
from .fluid.geometry import SPLIT_SCHEMES
from .membrane import WRINKLING as WRINKLINGS

BCS = ("FFFF", "FRFR")
ICS = ("skewed", "symmetric", "flat", "state")
FLUIDS = ("vortex_lattice", "none")
MEMBRANES = ("dynamic", "prescribed")
STRAINS = ("green_lagrange", "linearized")
STOPS = ("t_end", "growth_measured", "settled")
SOLVERS = ("broyden", "newton")
ON_COMPRESSION = ("record", "stop")
FLUID_UPDATES = ("per_step", "wake_per_step", "iterate")
PRESSURE_FORMS = ("bernoulli", "te_zero")
STEP_CONTROLS = ("fixed", "adaptive")

#: revision of the result-changing defaults, part of every run id: 1 = up to solver 0.1
#: (panel_scheme "cubic_te"), 2 = panel_scheme "split_te" (solver 0.2, docs/changelog.md),
#: 3 = chord_clustering 0.5, half-cosine chordwise nodes (solver 0.3, docs/changelog.md),
#: 4 = tol 1e-4 instead of 1e-6 (solver 0.4, docs/accuracy-cost.md), 5 = predictor_order 4
#: instead of 2 (solver 0.5, studies/time-stepping/README.md "The predictor"), 6 = the refactorization
#: rules of solver 0.6 (a U change of 10 %, not 0.1 %; no refactorization where the factor's own
#: step needed as many iterations) and its single-precision Jacobian assembled in another order
#: (answers move within the iteration tolerance; studies/time-stepping/README.md "When to refactor"), 7 =
#: panel_scheme "split_ring" (solver 0.7: the unsteady load on the rings' areas,
#: docs/model/numerics.md "Panel schemes"), 8 = predictor_order 2 again
#: (solver 0.8: with the per-step flow frozen at the predictor, orders 3 and 4 make light
#: membranes numerically unstable at large deflection; docs/findings/predictor-instability.md)
DEFAULTS_REVISION = 8
#: highest Case.predictor_order: the extrapolation's weights grow like 2^order, and from order 7
#: on it gains no iterations (studies/time-stepping/README.md, "The predictor")
MAX_PREDICTOR_ORDER = 8
#: default upper bound of the adaptive step, in units of Case.dt (Case.dt_max = None)
ADAPTIVE_DT_MAX = 8.0


def _sig(x: float) -> float:
    """Round a float to 12 significant digits (stable hashing of 10**k style values)."""
    return float(f"{x:.12g}")


@dataclass(frozen=True)
class Case:
    """A single membrane-flutter simulation (all quantities nondimensional, see module doc).

    Physical parameters:
        bc: ``"FFFF"`` all edges fixed, ``"FRFR"`` side edges (alpha2 = +-chi) free in z.
        ic: ``"skewed"`` (edge transient of amplitude ``skew`` over time ``eta`` with the ramped
            free stream U(1 - exp(-(t/eta)^3))), ``"symmetric"`` (z = sigma*alpha1 at t = 0 with
            U = 1), ``"flat"`` (no perturbation; used with ``mode`` for in-vacuo checks), or
            ``"state"`` (a stored run's state: the displacements (x, y, z) of the run
            ``start_run`` at its stored time ``start_t`` (None: its last), resampled to this
            lattice by bicubic splines and set to 0 on the fixed DOFs, at rest on the steady
            wake of that shape (the flow past it held since t = -wake_length - 4 dt), U = 1;
            :func:`solver.steady.stored_state`. A start on another lattice's attractor, or a
            run continued with other parameters: the velocities are not carried over).
        R1: membrane mass density rho_s h / (rho_f L), > 0.
        R3: stretching rigidity E h / (rho_f U^2 L), > 0.
        bending: bending rigidity D / (rho_f U^2 L^3) >= 0 (default 0: the paper's bending-free
            membrane). A regularization study of the model, not in the paper: linear Kirchhoff
            bending of the deflection z (small slopes), hinged at the fixed edges
            (:class:`solver.membrane.Membrane`, docs/findings/trailing-edge-mode.md).
        wrinkling: ``"none"`` (default: the paper's law, also under compression, where the
            bending-free membrane is ill-posed) or ``"tension_field"`` (compressive principal
            stresses relaxed at each quadrature point, tension-field theory: the membrane
            wrinkles below the grid scale instead of buckling at it; identical while it is in
            tension. An extension of the model, not in the paper: solver.membrane,
            docs/findings/compression-and-wrinkling.md).
        T0 or (T0c, T0s): pretension(s), > 0.
        nu: Poisson ratio in [0, 0.5].  chi: aspect ratio W/(2L), > 0.
        asymmetry_seed: amplitude (half-chords) of a fixed smooth perturbation added to the
            initial shape that breaks both the spanwise mirror symmetry of the symmetric start
            and the (y, z) -> (-y, -z) rotation symmetry of the skewed one (see
            :func:`solver.initial.asymmetry_seed`); 0 (default) keeps them exact, so a
            symmetry is then broken by round-off only. A modelling choice for the paper's
            symmetry-breaking transitions, not a numerical parameter. Either sign: a negative
            seed is the mirror image in z of the positive one.
        perturbation_seed, perturbation_amplitude: a seeded random smooth shape of max |z| =
            perturbation_amplitude (half-chords; default 1e-3) added to the initial shape like
            asymmetry_seed (:func:`solver.initial.random_perturbation`: a combination of the
            lowest in-vacuo modes with random coefficients, zero on the fixed edges, with equal
            spanwise-symmetric and -antisymmetric parts); perturbation_seed 0 (default) adds
            none (the amplitude is then ignored and reset to its default, so that it does not
            change the run id). The starts of an attractor census (``ic="flat"`` with seeds
            1, 2, ...: small random perturbations of the flat state; solver.study.attractors).
        start_run, start_t: the stored run and its stored time (None: the last) of
            ``ic="state"``; reset to "" and None with another ic. The run id names the start,
            so that the same state is the same case; the store itself is found by the caller
            (``simulate(start=...)``; the workflow: results/runs/<start_run>.zarr).
    Numerics:
        n_chord, n_span: panel counts (>= 2); the node lattice is (n_chord+1) x (n_span+1).
        dt: time step; t_end: final time (the cap when ``stop="growth_measured"``). ``dt:
            adaptive`` (config or constructor) is short for ``step_control="adaptive"`` with the
            default dt.
        step_control: ``"fixed"`` (default, the paper's: every step dt, halved only when a step
            fails) or ``"adaptive"`` (error-controlled, solver.stepper: the local error of the
            membrane displacements, estimated from the corrector's difference to the cubic
            extrapolation of the last four states, is kept below ``atol + rtol x max|z|``
            (max over the nodes) by a PI step-size controller between ``dt_min`` and
            ``dt_max``; dt is then the step of the prescribed start and the unit of
            output_every and checkpoint_every, and snapshots are interpolated to that grid).
        rtol, atol: the adaptive step's tolerances on the local error of the displacements
            (relative to the largest deflection, absolute in half-chords).
        dt_min, dt_max: the adaptive step's bounds (None: dt / 2**max_halvings and
            :data:`ADAPTIVE_DT_MAX` x dt). rtol, atol, dt_min and dt_max are reset to their
            defaults with step_control="fixed", where they mean nothing.
        wake_length: length of wake kept behind the trailing edge, in half-chords (units of L).
        wake_coarsening, wake_near: far-wake coarsening when the flow is evaluated: behind
            wake_near half-chords, wake rings are merged into blocks at least wake_coarsening x
            their distance from the trailing edge long (0 = every ring; see
            solver.fluid.lattice.VortexLattice and studies/time-stepping/README.md for its cost/accuracy).
        fluid_update: what the quasi-Newton iterations of one step recompute: ``"per_step"``
            (wake velocity and body influence at the step's predictor, the default),
            ``"wake_per_step"`` (wake velocity only) or ``"iterate"`` (everything: the exact
            implicit scheme); see solver.fluid.lattice.VortexLattice(update=...).
        panel_scheme: how the vortex lattice sees the membrane nodes
            (:class:`solver.fluid.geometry.Stencil`; docs/model/numerics.md): ``"split_ring"``
            (default since solver 0.7: as "split_te", with the unsteady and spanwise parts of the
            pressure weighted by the area of the ring they act on, not the panel's: the
            first-order error of the unsteady aerodynamic force on clustered nodes removed,
            growth rates at order ~1.9), ``"split_te"`` (the default of solver 0.2-0.6: cubic
            chordwise interpolation of the nodes to the collocation points for
            positions, slopes and velocities, quadratic at the trailing-edge panel, the two tip
            lines inset by 1/4 panel; the pressure's unsteady part at the collocation point, back
            through the transpose of that interpolation, its chordwise convective part on the
            bound vortex, and the wake's first line on the trailing edge: thresholds within
            0.5 % at 20 x 40, steady humps at order 1.7), ``"cubic_te"`` (the default up to
            solver 0.1: both parts of the pressure at the collocation point, a first-order
            error of the aerodynamic stiffness), ``"cubic"`` (one-sided cubic at the
            trailing-edge panel: blows up in the paper's skewed start at 20 x 40),
            ``"bilinear"`` (the first scheme: bilinear panel-average slopes; the threshold 10 %
            low at 20 x 40) or ``"bound_cubic"`` (all loads at the bound vortex: a spurious
            short-wave flutter in the time domain; for linear thresholds only).
        chord_clustering: chordwise node spacing of membrane and lattice together, 0 (uniform,
            the default up to solver 0.2) to 1 (full cosine, edge panels ~ pi^2/n^2 instead of
            2/n), a blend between (solver.grid.chord_nodes); default 0.5 (edge panels about
            half the uniform ones): docs/model/numerics.md "Chordwise clustering".
        pressure: the pressure jump's discrete form (solver.fluid.lattice): ``"bernoulli"``
            (default: the unsteady Bernoulli expression per panel from ring-strength differences,
            Katz & Plotkin) or ``"te_zero"`` (the paper's form: d[p]/dalpha1 integrated from the
            trailing edge with [p] = 0 there; on the lattice the Bernoulli expression minus its
            value at the trailing edge, extrapolated linearly from the last two load points;
            needs a scheme that applies the whole pressure at one point, e.g. ``"cubic_te"``).
        tol: nonlinear tolerance on the scaled residual (solver.stepper: relative to the elastic
            force of the current deflection; 1e-4 changes answers by < 1e-5 relative against
            1e-8, three orders below the dt error, docs/accuracy-cost.md); max_iter:
            iterations per step; max_halvings: a failed step is retried with dt/2, at most this
            many times.
        predictor_order: polynomial order of the nonlinear iteration's starting guess, the
            extrapolation through the last predictor_order + 1 committed states (used while they
            are equally spaced at the step; after a change of step size the order-2 guess from the
            last three states until enough equal steps exist). With fluid_update "iterate" it
            changes only where the iteration starts; with "per_step" (the default) the body
            influence and wake velocity are frozen at this guess, so it is part of the scheme.
            2 (the default; also up to solver 0.4): stable in every case measured (down to
            R1 = 10^-2 at 20 x 40 and 28 x 56). Orders 3 and 4 (the default of
            solver 0.5-0.7) take 10-20 % fewer iterations a step in heavier cases, but the
            extrapolation amplifies the step-to-step oscillation of the frozen flow by up to
            2^(order+1) - 1 (15, 31 against 7), and light membranes at large deflection go
            numerically unstable: FRFR, R1 = 10^-2 to 10^-1 at 20 x 40, 11-24 rejected steps
            by t = 40 against none, 1.2-2.5x the time (docs/findings/predictor-instability.md).
        compression_limit, on_compression: the membrane counts as compressed while its smallest
            principal tension (checked at every step) is below -compression_limit x
            max(T0c, T0s); the bending-free membrane is ill-posed there. ``"record"`` (default):
            the run goes on and records the episodes (attrs ``compressed_first_t``,
            ``compressed_time``, ``compressed_min``; ``min_tension`` per snapshot); a run that
            then fails within :data:`solver.simulation.COMPRESSION_BLAME` time units of a
            compression ends as "compressed" (the failure's reason kept). Transient compression
            of one trailing-edge cell in the paper's skewed start-up is common at 20 x 40 and
            harmless (docs/findings/compression-and-wrinkling.md). ``"stop"``: the run ends as "compressed" at the first
            compressed step.
    Effects:
        fluid, membrane ("dynamic" | "prescribed"), strain, inplane (False freezes x, y).
    Stop rule:
        stop: ``"t_end"`` (default), ``"growth_measured"`` (once the amplitude has grown or
            decayed by ``stop_growth``: a stability probe) or ``"settled"`` (once the state is
            within ``settle_tol`` of a steady state that the engine finds linearly stable,
            checked every ``settle_every`` time units: solver.simulation._Run.check_settled).
        settle_every: time units between two checks of ``"settled"`` (default 10).
        settle_tol: half-chords: the largest |dz/dt| (per time unit) at which a check runs
            Newton from the current state, and the largest |z - z_steady| at which the run
            counts as on that steady state (default 1e-3). Both are reset to their defaults
            with another stop rule, where they mean nothing.
    Output:
        output_every: steps between stored full-field snapshots; checkpoint_every: steps between
        checkpoints of a stored run.
    """

    # physical parameters
    bc: str = "FFFF"
    ic: str = "skewed"
    R1: float | None = None
    R3: float = 1.0
    bending: float = 0.0
    wrinkling: str = "none"
    T0: float | None = None
    T0c: float | None = None
    T0s: float | None = None
    nu: float = 0.0
    chi: float = 1.0
    sigma: float = 1e-3
    eta: float = 0.2
    skew: float = 0.1
    mode: tuple[int, int] | None = None
    mode_amplitude: float = 1e-4
    asymmetry_seed: float = 0.0
    perturbation_seed: int = 0
    perturbation_amplitude: float = 1e-3
    start_run: str = ""
    start_t: float | None = None
    # numerics
    n_chord: int = 20
    n_span: int = 40
    dt: float = 0.05
    step_control: str = "fixed"
    rtol: float = 1e-3
    atol: float = 1e-9
    dt_min: float | None = None
    dt_max: float | None = None
    t_end: float = 100.0
    wake_length: float = 20.0
    wake_coarsening: float = 0.1
    wake_near: float = 2.0
    fluid_update: str = "per_step"
    panel_scheme: str = "split_ring"
    chord_clustering: float = 0.5
    pressure: str = "bernoulli"
    tol: float = 1e-4
    max_iter: int = 40
    predictor_order: int = 2
    max_halvings: int = 6
    compression_limit: float = 1.0
    on_compression: str = "record"
    solver: str = "broyden"
    # effects
    fluid: str = "vortex_lattice"
    membrane: str = "dynamic"
    strain: str = "green_lagrange"
    inplane: bool = True
    # prescribed kinematics (membrane="prescribed")
    kinematics: str = "flat_plate"
    alpha_deg: float = 5.0
    # stop rule and output
    stop: str = "t_end"
    stop_growth: float = 100.0
    settle_every: float = 10.0
    settle_tol: float = 1e-3
    output_every: int = 10
    checkpoint_every: int = 2000

    def __post_init__(self) -> None:
        if isinstance(self.dt, str) and self.dt.strip().lower() == "adaptive":
            object.__setattr__(self, "dt", _DT_DEFAULT)
            object.__setattr__(self, "step_control", "adaptive")
        _validate(self)
        if self.step_control == "fixed":  # the adaptive step's settings mean nothing: no new id
            for name in ("rtol", "atol", "dt_min", "dt_max"):
                object.__setattr__(self, name, Case.__dataclass_fields__[name].default)
        # normalize the pretension spelling so that equal physics hashes equally
        if self.T0 is None and self.T0c is not None and _sig(self.T0c) == _sig(self.T0s):
            object.__setattr__(self, "T0", self.T0c)
            object.__setattr__(self, "T0c", None)
            object.__setattr__(self, "T0s", None)
        if self.mode is not None:
            object.__setattr__(self, "mode", tuple(int(m) for m in self.mode))
        if self.stop != "settled":  # the settled stop's settings mean nothing: no new id
            for name in ("settle_every", "settle_tol"):
                object.__setattr__(self, name, Case.__dataclass_fields__[name].default)
        if self.ic != "state":  # no stored start: its run and time mean nothing
            object.__setattr__(self, "start_run", "")
            object.__setattr__(self, "start_t", None)
        if self.perturbation_seed == 0:  # no perturbation: its amplitude means nothing
            object.__setattr__(self, "perturbation_amplitude", _PERTURBATION_AMPLITUDE)

    # ----- derived quantities -------------------------------------------------------------
    @property
    def Ks(self) -> float:
        """Stretching stiffness R3 / (1 - nu^2)."""
        return self.R3 / (1.0 - self.nu**2)

    @property
    def tensions(self) -> tuple[float, float]:
        """(T0c, T0s), chordwise and spanwise pretension."""
        if self.T0 is not None:
            return float(self.T0), float(self.T0)
        return float(self.T0c), float(self.T0s)

    @property
    def prestrain(self) -> tuple[float, float]:
        """(e_c, e_s), pre-strains that produce :attr:`tensions` under the chosen strain law."""
        return prestrain_from_tension(*self.tensions, self.nu, self.Ks, self.strain)

    @property
    def n_steps(self) -> int:
        """Nominal steps t_end / dt (the number of steps with step_control="fixed")."""
        return int(round(self.t_end / self.dt))

    @property
    def step_bounds(self) -> tuple[float, float]:
        """(dt_min, dt_max) of the adaptive step, with the defaults filled in."""
        lo = self.dt / 2**self.max_halvings if self.dt_min is None else float(self.dt_min)
        hi = ADAPTIVE_DT_MAX * self.dt if self.dt_max is None else float(self.dt_max)
        return lo, hi

    # ----- identity and serialization ------------------------------------------------------
    def to_dict(self, *, drop_defaults: bool = False) -> dict:
        d = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, tuple):
                v = list(v)
            if drop_defaults and _equal(v, _default(f)):
                continue
            d[f.name] = v
        return d

    @classmethod
    def from_dict(cls, d: dict) -> Case:
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"unknown Case field(s) {unknown}; allowed fields are {sorted(known)}")
        d = dict(d)
        if d.get("mode") is not None:
            d["mode"] = tuple(d["mode"])
        return cls(**d)

    def replace(self, **changes) -> Case:
        return dataclasses.replace(self, **changes)

    @property
    def run_id(self) -> str:
        canon = {
            k: (_sig(v) if isinstance(v, float) else v) for k, v in self.to_dict(drop_defaults=True).items()
        }
        blob = json.dumps(canon, sort_keys=True, separators=(",", ":"))
        blob = f"defaults-{DEFAULTS_REVISION}:{blob}"  # (revision 1 hashed the fields alone)
        return hashlib.sha1(blob.encode()).hexdigest()[:16]


# ----- helpers ------------------------------------------------------------------------------

_PERTURBATION_AMPLITUDE = Case.__dataclass_fields__["perturbation_amplitude"].default
_DT_DEFAULT = Case.__dataclass_fields__["dt"].default


def _default(f: dataclasses.Field):
    if f.default is not dataclasses.MISSING:
        return f.default
    return f.default_factory()  # pragma: no cover - no factories used


def _equal(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return _sig(a) == _sig(b)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return list(a) == list(b)
    return a == b


def _fail(name: str, value, allowed: str) -> None:
    raise ValueError(f"Case field {name!r} = {value!r} is invalid: allowed {allowed}")


def _number(case: Case, name: str, *, lo=None, hi=None, lo_open=False, allow_none=False):
    v = getattr(case, name)
    if v is None:
        if allow_none:
            return
        _fail(name, v, "a number (it is required)")
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        _fail(name, v, "a finite number")
    if lo is not None and (v <= lo if lo_open else v < lo):
        _fail(name, v, f"{'>' if lo_open else '>='} {lo}" + (f" and <= {hi}" if hi is not None else ""))
    if hi is not None and v > hi:
        _fail(name, v, f"<= {hi}" + (f" and >= {lo}" if lo is not None else ""))


def _choice(case: Case, name: str, options) -> None:
    v = getattr(case, name)
    if v not in options:
        _fail(name, v, "one of " + ", ".join(repr(o) for o in options))


def _integer(case: Case, name: str, lo: int) -> None:
    v = getattr(case, name)
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        _fail(name, v, f"an integer >= {lo}")


def _validate(c: Case) -> None:
    _choice(c, "bc", BCS)
    _choice(c, "ic", ICS)
    _choice(c, "fluid", FLUIDS)
    _choice(c, "membrane", MEMBRANES)
    _choice(c, "strain", STRAINS)
    _choice(c, "wrinkling", WRINKLINGS)
    _choice(c, "stop", STOPS)
    _choice(c, "solver", SOLVERS)
    _choice(c, "on_compression", ON_COMPRESSION)
    _choice(c, "fluid_update", FLUID_UPDATES)
    _choice(c, "panel_scheme", PANEL_SCHEMES)
    _choice(c, "pressure", PRESSURE_FORMS)
    if c.pressure == "te_zero" and c.panel_scheme in SPLIT_SCHEMES:
        _fail(
            "pressure",
            c.pressure,
            f"'bernoulli' with panel_scheme {c.panel_scheme!r} (which "
            "applies the pressure's two parts at two points; use e.g. panel_scheme='cubic_te' "
            "for 'te_zero')",
        )
    if not isinstance(c.inplane, bool):
        _fail("inplane", c.inplane, "True or False")
    if c.membrane == "dynamic":
        _number(c, "R1", lo=0.0, lo_open=True)
    else:
        _number(c, "R1", lo=0.0, lo_open=True, allow_none=True)
        if c.fluid == "none":
            _fail("fluid", c.fluid, "'vortex_lattice' when membrane='prescribed' (nothing to solve)")
    _number(c, "R3", lo=0.0, lo_open=True)
    _number(c, "bending", lo=0.0)
    _number(c, "chord_clustering", lo=0.0, hi=1.0)
    _number(c, "nu", lo=0.0, hi=0.5)
    _number(c, "chi", lo=0.0, lo_open=True)
    _number(c, "sigma", lo=0.0)
    _number(c, "eta", lo=0.0, lo_open=True)
    _number(c, "skew", lo=0.0)
    _number(c, "mode_amplitude", lo=0.0)
    _number(c, "asymmetry_seed")
    _integer(c, "perturbation_seed", 0)
    _number(c, "perturbation_amplitude", lo=0.0)
    if c.ic == "state":
        if not isinstance(c.start_run, str) or re.fullmatch(r"[0-9a-f]{16}", c.start_run) is None:
            _fail("start_run", c.start_run, "a run id (16 hex digits) with ic='state'")
        _number(c, "start_t", lo=0.0, allow_none=True)
    _number(c, "dt", lo=0.0, lo_open=True)
    _choice(c, "step_control", STEP_CONTROLS)
    _number(c, "rtol", lo=0.0, lo_open=True)
    _number(c, "atol", lo=0.0, lo_open=True)
    _number(c, "dt_min", lo=0.0, lo_open=True, allow_none=True)
    _number(c, "dt_max", lo=0.0, lo_open=True, allow_none=True)
    if c.step_control == "adaptive":
        lo, hi = c.step_bounds
        if lo > c.dt or hi < c.dt:
            _fail(
                "dt_min/dt_max", (c.dt_min, c.dt_max), f"bounds around dt = {c.dt:g} (dt_min <= dt <= dt_max)"
            )
    _number(c, "t_end", lo=0.0, lo_open=True)
    _number(c, "wake_length", lo=0.0, lo_open=True)
    _number(c, "wake_coarsening", lo=0.0)
    _number(c, "wake_near", lo=0.0)
    _number(c, "tol", lo=0.0, lo_open=True)
    _number(c, "compression_limit", lo=0.0)
    _number(c, "alpha_deg", lo=-30.0, hi=30.0)
    _number(c, "stop_growth", lo=1.0, lo_open=True)
    _number(c, "settle_every", lo=0.0, lo_open=True)
    _number(c, "settle_tol", lo=0.0, lo_open=True)
    _integer(c, "n_chord", 2)
    _integer(c, "n_span", 2)
    _integer(c, "max_iter", 1)
    _integer(c, "predictor_order", 2)
    if c.predictor_order > MAX_PREDICTOR_ORDER:
        _fail("predictor_order", c.predictor_order, f"an integer from 2 to {MAX_PREDICTOR_ORDER}")
    _integer(c, "max_halvings", 0)
    _integer(c, "output_every", 1)
    _integer(c, "checkpoint_every", 1)
    if c.t_end < 4 * c.dt:
        _fail("t_end", c.t_end, f">= 4*dt = {4 * c.dt} (three prescribed start steps plus one)")
    if c.mode is not None:
        if (
            not isinstance(c.mode, (tuple, list))
            or len(c.mode) != 2
            or any(isinstance(m, bool) or not isinstance(m, int) or m < 0 for m in c.mode)
        ):
            _fail("mode", c.mode, "None or a pair of non-negative integers (m, n)")
        if c.mode[0] < 1:
            _fail("mode", c.mode, "a chordwise index m >= 1 (leading and trailing edges are fixed)")
        if c.bc == "FFFF" and c.mode[1] < 1:
            _fail("mode", c.mode, "a spanwise index n >= 1 for FFFF (side edges fixed)")
    # pretension: T0 alone, or T0c and T0s together
    has_pair = (c.T0c is not None, c.T0s is not None)
    if c.T0 is not None:
        _number(c, "T0", lo=0.0, lo_open=True)
        for name in ("T0c", "T0s"):
            v = getattr(c, name)
            if v is not None and _sig(float(v)) != _sig(float(c.T0)):
                raise ValueError(
                    f"Case fields T0 = {c.T0!r} and {name} = {v!r} conflict: give either T0 "
                    "(isotropic) or the pair T0c/T0s, not both"
                )
    elif all(has_pair):
        _number(c, "T0c", lo=0.0, lo_open=True)
        _number(c, "T0s", lo=0.0, lo_open=True)
    elif any(has_pair):
        missing = "T0s" if has_pair[0] else "T0c"
        _fail(missing, None, "a positive number: T0c and T0s must be given together")
    elif c.membrane == "dynamic":
        _fail("T0", None, "a positive number (or the pair T0c/T0s)")
    if c.membrane == "dynamic" and (c.T0 is not None or all(has_pair)):
        Tc, Ts = c.tensions
        try:
            prestrain_from_tension(Tc, Ts, c.nu, c.Ks, c.strain)
        except ValueError as err:
            raise ValueError(f"Case pretension (T0c, T0s) = ({Tc}, {Ts}) is invalid: {err}") from err


def prestrain_from_tension(
    T0c: float, T0s: float, nu: float, Ks: float, strain: str = "green_lagrange"
) -> tuple[float, float]:
    """Pre-strains (e_c, e_s) giving pretensions (T0c, T0s); see the module docstring.

    Green-Lagrange: with s_c = (1+e_c)^2 - 1 and s_s likewise the formulas read
    T0c = Ks/2 (1+s_c)(s_c + nu s_s), T0s = Ks/2 (1+s_s)(s_s + nu s_c), solved by Newton.
    """
    if strain == "linearized":
        # T0c = Ks (e_c + nu e_s), T0s = Ks (e_s + nu e_c)
        det = 1.0 - nu * nu
        e_c = (T0c - nu * T0s) / (Ks * det)
        e_s = (T0s - nu * T0c) / (Ks * det)
        if e_c <= -0.5 or e_s <= -0.5:
            raise ValueError("the linearized law gives a pre-strain <= -0.5")
        return e_c, e_s
    tc, ts = 2.0 * T0c / Ks, 2.0 * T0s / Ks
    sc, ss = tc, ts  # small-strain start
    for _ in range(100):
        f1 = (1 + sc) * (sc + nu * ss) - tc
        f2 = (1 + ss) * (ss + nu * sc) - ts
        j11 = (sc + nu * ss) + (1 + sc)
        j12 = (1 + sc) * nu
        j21 = (1 + ss) * nu
        j22 = (ss + nu * sc) + (1 + ss)
        det = j11 * j22 - j12 * j21
        dsc = (f1 * j22 - f2 * j12) / det
        dss = (j11 * f2 - j21 * f1) / det
        sc, ss = sc - dsc, ss - dss
        if abs(dsc) + abs(dss) < 1e-15:
            break
    if not (sc > -1 and ss > -1) or abs(f1) + abs(f2) > 1e-10:
        raise ValueError("no pre-strain solves the pretension formulas")
    return math.sqrt(1 + sc) - 1, math.sqrt(1 + ss) - 1
