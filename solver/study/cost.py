"""The cost model of one run: estimated wall time and memory from its panel counts, wake and span.

Per step the cost is roughly (body points) x (body + wake vortex segments) for the Biot-Savart
sums plus, per nonlinear iteration, (points)^2 for the dense solves; the constants are fitted
by benchmarks/fit_cost.py and used by the workflow for the scheduler's ``runtime`` and
``mem_mb`` requests (``Sweep.runtime_minutes``, ``Sweep.mem_mb``).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..case import Case

__all__ = [
    "COST",
    "wake_rows",
    "work_estimate",
    "iterations_per_step",
    "estimate_runtime_minutes",
    "estimate_mem_mb",
    "estimate_eigen_minutes",
    "estimate_steady_minutes",
    "deflected_modes_minutes",
]

#: the adaptive step's accepted steps per unit time by phase and its cost per step relative to
#: a fixed step (COST, "adaptive_steps_per_time" and "adaptive_step_cost")
ADAPTIVE_STARTUP, ADAPTIVE_GROWTH, ADAPTIVE_LATE, ADAPTIVE_STEP_COST = 39.8, 17.8, 11.8, 1.18

#: constants of the cost model (see :func:`estimate_runtime_minutes`); override under ``cost:``
COST = {
    # per time step: seconds per (body point x vortex segment) interaction -- the body influence
    # and the wake velocity are summed once per step (fluid_update="per_step") -- plus, per
    # nonlinear iteration, seconds per point^2 (the fluid evaluate's dense products and solves
    # and the quasi-Newton LU solves on ~3 x points DOFs) and a fixed seconds per iteration
    # (Python overhead), plus the refactorizations. Refitted on whole real runs measured two at a
    # time on this project's 2-core machine, i.e. as ``snakemake --cores 2`` runs them (the
    # memory bus shared: an iteration costs ~3x its single-process time), on the default
    # split_te (solver 0.2): ``python benchmarks/real_runs.py --fit split_te_default
    # cubic_te_same_sitting`` over the time windows of the six runs of benchmarks/real_runs.jsonl
    # (solver 0.2, 20 x 40 to t = 200): 19.8 ms per step, 20.4 ms per iteration, 0.34 s per
    # refactorization, window means within -10 % .. +12 %; whole split_te runs predicted at
    # 0.83 .. 1.10 of their wall time (cubic_te runs, which iterate less: 1.18, 1.42). (The
    # solver-0.1 fit on cubic_te runs of another session: 2.49e-9, 2.19e-8, 5.89e-10; the
    # synthetic-step fit of benchmarks/fit_cost.py, one process alone: 3.79e-9, 8.0e-9, 0.99e-3.)
    # seconds_per_point2 rescaled after the influence matrix's normal projection became a numba
    # kernel (studies/time-stepping/README.md, "The flow"; 2.62e-8 before): the four split_te runs
    # of label normal_component (20 x 40 to t = 200, two at a time) predicted at 0.94 .. 1.06
    # (the full refit of the three per-step terms on these four runs alone is ill-conditioned:
    # their iteration counts hardly differ). Both rescaled by 0.898 on solver 0.4 (tol 1e-4 by
    # default): eight whole runs to t = 200 at 20 x 40, the four cases at tol 1e-4 and 1e-6 side by
    # side (studies/time-stepping/README.md, "What sets the iteration count"), predicted at 0.92 .. 1.18 of their wall time
    # (1.01 .. 1.29 before the rescale, with the tolerance term below).
    "seconds_per_interaction": 3.00e-9,
    "seconds_per_point2": 1.93e-8,
    "seconds_per_iteration": 1.0e-3,
    # nonlinear (quasi-Newton) iterations per time step at the default tol 1e-4 and predictor
    # order 2, a run's mean: 1-2 at steady states, 3-6 in transients and oscillations; the four
    # real runs to t = 200 of solver 0.4 (order 2): 4.08-4.71 (mean 4.41; at tol 1e-6 4.94-5.34,
    # the solver-0.2 fit's 5.16); 4.07 + 2 x iterations_per_order, the value of solver 0.5-0.7
    # (order 4: the four cases to t = 100 side by side, order 2 -> 4: 4.28 -> 3.42,
    # 4.35 -> 3.69, ...: studies/time-stepping/README.md, "The predictor") referred back to order 2
    "iterations_per_step": 4.41,
    # ... more for each decade of a tighter tol than the default 1e-4 (see iterations_per_step):
    # the four runs' (iterations at 1e-6 - at 1e-4) / 2 = 0.43, 0.46, 0.31, 0.20
    "iterations_per_decade": 0.35,
    # ... fewer for each order of Case.predictor_order above the default (more below it), up to
    # order 6: the up-down case at 20 x 40, t <= 15, orders 2 / 4 / 6: 4.70 / 4.32 / 4.02
    # iterations a step (studies/time-stepping/README.md, "The predictor")
    "iterations_per_order": 0.17,
    # Jacobian refactorizations of a run (dense LU of ~3 x points DOFs plus the fluid part,
    # ~ points^3): 20-40 in the start-up of a skewed run at 20 x 40 (most for t <= 5), then
    # refactorizations_per_step (steps that needed more than stepper.REFACTOR_ITERS iterations:
    # ~0.005 with cubic_te, 0.01-0.1 per step with split_te in unsteady states after t = 5; the
    # four split_te runs: 34-328 in all, mean 162); 0.34 s each at 20 x 40 with two runs on the
    # machine up to solver 0.5 (5.32e-10 s x points^3); solver 0.6's assembly takes 0.52 of that
    # (side-by-side fits of solver 0.5 and 0.6, benchmarks/README.md: 343 -> 177 ms)
    "refactorizations": 30,
    "refactorizations_per_step": 0.033,
    "seconds_per_point3": 2.77e-10,
    # fixed cost of a job outside the time stepping: imports, JIT (numba cache), store I/O (~3-6 s)
    "overhead_minutes": 0.1,
    # the scheduler's time limit is safety_factor x estimate (>= min_runtime_minutes)
    "safety_factor": 2.0,
    "min_runtime_minutes": 5,
    # cap of a job's time limit (a partition's maximum); a longer run is killed there and its
    # retry resumes from the run's checkpoint
    "max_runtime_minutes": 2880,
    # memory request: base + per-run arrays (see estimate_mem_mb)
    "mem_mb_base": 1000,
    # linear stability engine (solver.stability, one point of an eigen scene): seconds per point
    # at 20 x 40 panels (studies/stability-engine-validation/README.md: 1.6-20 s, crowded heavy-membrane spectra up to
    # ~60 s), scaled by (panels / 800)^1.5 (the dense reduced solves and the wake matrix)
    "eigen_seconds_per_point": 20.0,
    # steady states (solver.steady.steady_states, one cell of an attractors scene): seconds per
    # Newton start at 20 x 40 panels, scaled by (panels / 800)^2. Measured: fig. 2's hump by
    # Newton-Krylov from the cosine guess, 7 iterations, 65 steady solves, 11 s on one core of a
    # loaded machine (solver.steady.steady_state); 15 s allows for starts farther off
    "newton_seconds_per_start": 15.0,
    # modes about a deflected steady state (solver.deflected, matrix free): applications of the
    # stepper's map by the Arnoldi iteration (k = 4: 117 at 8 x 8, 133 at 20 x 40 about fig. 2's
    # hump; 77-89 for k = 1-4 at 6 x 6), each HORIZON / dt steps (one-sided differences),
    # costed as a run's steps (with a saturated wake) at deflected_iterations_per_step
    # quasi-Newton iterations a step (every step iterates with the finite-difference Jacobian
    # at the base, Integrator.factor_exact: 2.75 at 8 x 8, 3.0 at 20 x 40; the
    # stepper's own approximate Jacobian took 14.9 and 15.5), plus that Jacobian's
    # factorization, deflected_jacobian_seconds at 20 x 40 scaled by (panels / 800)^2 (0.08 s at
    # 8 x 8); benchmarks/deflected_cost.py, benchmarks/deflected_cost.jsonl. And the distinct
    # steady states a cell is expected to have (the hump guesses' up and down, spanwise
    # symmetric and antisymmetric), of which the up-down mirror images take their partner's
    # modes (solver.study.attractors.compute_cell): modes are computed about half of them
    "deflected_applications": 133,
    "deflected_iterations_per_step": 3.0,
    "deflected_jacobian_seconds": 8.0,
    "steady_states_per_cell": 4,
    # the adaptive step (Case.step_control="adaptive", at the default rtol 1e-3): accepted steps
    # per unit of simulated time in the start-up (t <= 10), growth (10 < t <= 50) and late
    # (t > 50) phases of a run, and the cost of an adaptive step relative to a fixed one (its
    # share of the rejected steps and of the refactorizations after a change of step).
    # Measured on whole fig. 5 runs at 20 x 40 to t = 100, side by side with the fixed step
    # (benchmarks/adaptive_step.py --fit rtol1e-3: the seven of ten cells where both runs ended
    # ok; steps per unit time 16.5-54.2, 13.0-24.1 and 8.9-26.5 by phase, the fixed step's 20;
    # the cost of a step 0.57-2.02x; studies/adaptive-step/README.md); another rtol scales the
    # steps by (rtol / 1e-3)^(-1/4), the local error being ~ h^4 (in vacuo, rtol 1e-2 ... 1e-5:
    # 1.55, 1.75, 1.8x the steps a decade, against 10^0.25 = 1.78; tests/test_adaptive.py)
    "adaptive_steps_per_time": (ADAPTIVE_STARTUP, ADAPTIVE_GROWTH, ADAPTIVE_LATE),
    "adaptive_step_cost": ADAPTIVE_STEP_COST,
}

#: Newton's own starts per cell: solver.steady.hump_guesses (up and down, spanwise symmetric
#: and antisymmetric)
STEADY_GUESSES = 4


def wake_rows(length: float, case: Case) -> float:
    """Wake rings per strip summed at evaluation for a wake ``length`` half-chords long (U = 1):
    every ring up to ``wake_near``, then blocks growing by (1 + wake_coarsening) (see
    solver.fluid.wake.coarsen_wake), plus the lumped far ring."""
    dt, near, ratio = case.dt, case.wake_near, case.wake_coarsening
    if ratio <= 0 or length <= near:
        return length / dt + 1.0
    start = max(near, dt / ratio)  # below dt / ratio a block is a single ring
    rows = min(start, length) / dt
    if length > start:
        rows += math.log(length / start) / math.log1p(ratio)
    return rows + 1.0


#: the phases of a run for the adaptive step's cost (start-up, growth, late): their end times
PHASE_ENDS = (10.0, 50.0, math.inf)
#: the rtol at which COST's adaptive_steps_per_time were measured
ADAPTIVE_RTOL = 1e-3


def steps_estimate(case: Case, cost: dict | None = None) -> float:
    """Accepted steps of a run: t_end / dt with the fixed step; with the adaptive step the
    measured steps per unit time of each phase (COST ``adaptive_steps_per_time``) over the
    run's span in it, scaled by (rtol / 1e-3)^(-1/4)."""
    if case.step_control != "adaptive":
        return case.n_steps
    c = {**COST, **(cost or {})}
    scale = (case.rtol / ADAPTIVE_RTOL) ** -0.25
    steps, lo = 0.0, 0.0
    for end, rate in zip(PHASE_ENDS, c["adaptive_steps_per_time"]):
        steps += max(0.0, min(case.t_end, end) - lo) * rate * scale
        lo = end
    return steps


def work_estimate(case: Case, cost: dict | None = None) -> dict:
    """Counts behind the cost model: steps, body points, body and (time-averaged) wake segments."""
    steps = steps_estimate(case, cost)
    points = (case.n_chord + 1) * (case.n_span + 1)
    if case.fluid == "none":
        return {"steps": steps, "points": points, "body_segments": 0, "wake_segments": 0}
    # vortex-ring lattice on the body: shared ring edges
    body_segments = case.n_chord * (case.n_span + 1) + case.n_span * (case.n_chord + 1)
    # one wake row is shed per step and convected by U = 1, kept up to wake_length, far-wake rows
    # merged by the coarsening: rows(min(t, wake_length)), averaged over the run (midpoint rule)
    T = case.t_end
    ts = (np.arange(32) + 0.5) * T / 32
    mean_rows = float(np.mean([wake_rows(min(t, case.wake_length), case) for t in ts]))
    wake_segments = mean_rows * (2 * case.n_span + 1)
    return {"steps": steps, "points": points, "body_segments": body_segments, "wake_segments": wake_segments}


#: the Case default tolerance, at which ``iterations_per_step`` was measured
DEFAULT_TOL = next(f.default for f in dataclasses.fields(Case) if f.name == "tol")
#: the Case default predictor order, at which ``iterations_per_step`` was measured
DEFAULT_ORDER = next(f.default for f in dataclasses.fields(Case) if f.name == "predictor_order")


def iterations_per_step(case: Case, cost: dict | None = None) -> float:
    """The run's mean quasi-Newton iterations a step: ``iterations_per_step`` at the default
    tolerance (:data:`DEFAULT_TOL`) and predictor order (:data:`DEFAULT_ORDER`), plus
    ``iterations_per_decade`` for each decade the case's tol is tighter, minus as much for each
    looser one (the predictor's residual is a fixed multiple of the tolerance scale and each
    iteration reduces it by a roughly fixed factor; studies/time-stepping/README.md, "What sets the iteration count"), plus
    ``iterations_per_order`` for each predictor order below the default, minus as much for each
    above it up to 6 ("The predictor"); at least one."""
    c = {**COST, **(cost or {})}
    extra = c["iterations_per_decade"] * math.log10(DEFAULT_TOL / case.tol)
    extra += c["iterations_per_order"] * (DEFAULT_ORDER - min(case.predictor_order, 6))
    return max(1.0, c["iterations_per_step"] + extra)


def estimate_runtime_minutes(case: Case, cost: dict | None = None) -> float:
    """Estimated wall time of one run in minutes (single thread).

    minutes = overhead + {steps x [points x (body + wake segments) x seconds_per_interaction
                                   + iterations(case) x (points^2 x seconds_per_point2
                                                            + seconds_per_iteration)]
                          + min(refactorizations + refactorizations_per_step x steps, steps)
                            x points^3 x seconds_per_point3} / 60

    with points = (n_chord+1)(n_span+1), iterations(case) = :func:`iterations_per_step` (the
    case's tolerance), body segments of the ring lattice, wake segments averaged over the run
    (:func:`wake_rows`); with ``fluid_update`` "wake_per_step" the body sum, with "iterate"
    both sums count (iterations + 1) times. In vacuo (``fluid="none"``) the fluid terms vanish and the
    elastic work (~ 30 interactions per point) remains. ``stop="growth_measured"`` runs are costed
    at their cap ``t_end`` (an upper bound). Constants: :data:`COST`, fitted by
    benchmarks/fit_cost.py from 8 x 8 to 20 x 40 panels, the per-iteration and refactorization
    terms from whole real runs (benchmarks/real_runs.py; override with the config key ``cost:``).
    """
    c = {**COST, **(cost or {})}
    w = work_estimate(case, c)
    its = iterations_per_step(case, c)
    if case.fluid == "none":
        segments = 30.0  # elastic work only
    else:
        # the Biot-Savart sums are done once per step, or at every evaluate (iterations + 1)
        # for the parts that fluid_update recomputes
        body = w["body_segments"] * (1.0 if case.fluid_update == "per_step" else its + 1.0)
        wake = w["wake_segments"] * (its + 1.0 if case.fluid_update == "iterate" else 1.0)
        segments = body + wake
    per_step = w["points"] * segments * c["seconds_per_interaction"] + its * (
        w["points"] ** 2 * c["seconds_per_point2"] + c["seconds_per_iteration"]
    )
    if case.step_control == "adaptive":  # its rejected steps and refactorizations
        per_step *= c["adaptive_step_cost"]
    refactor = (
        0.0
        if case.fluid == "none"
        else (
            min(c["refactorizations"] + c["refactorizations_per_step"] * w["steps"], w["steps"])
            * w["points"] ** 3
            * c["seconds_per_point3"]
        )
    )
    return c["overhead_minutes"] + (w["steps"] * per_step + refactor) / 60.0


def estimate_mem_mb(case: Case, cost: dict | None = None) -> int:
    """Memory request: base + stored trajectory + body influence matrices + wake, times 2."""
    c = {**COST, **(cost or {})}
    w = work_estimate(case)
    n_out = int(round(case.t_end / case.dt)) // case.output_every + 2
    traj = n_out * w["points"] * 3 * 8
    panels = case.n_chord * case.n_span
    matrices = 4 * panels * panels * 8 if case.fluid != "none" else 0
    wake = (case.wake_length / case.dt + 1) * (case.n_span + 1) * 3 * 8 * 4
    return int(c["mem_mb_base"] + math.ceil(2 * (traj + matrices + wake) / 1e6))


def estimate_eigen_minutes(case: Case, n_points: int, cost: dict | None = None) -> float:
    """Estimated wall minutes of one line of ``n_points`` points of an eigen scene (one thread)."""
    c = {**COST, **(cost or {})}
    panels = case.n_chord * case.n_span
    return c["overhead_minutes"] + n_points * c["eigen_seconds_per_point"] * (panels / 800.0) ** 1.5 / 60.0


def deflected_modes_minutes(case: Case, cost: dict | None = None) -> float:
    """Estimated wall minutes of the leading modes about one deflected steady state of ``case``
    (:func:`solver.stability.modes` ``about=``): ``deflected_applications`` x HORIZON / dt
    steps of the time stepper by :func:`estimate_runtime_minutes` at
    ``deflected_iterations_per_step`` iterations a step, plus the factorization of the
    finite-difference Jacobian, ``deflected_jacobian_seconds`` x (panels / 800)^2."""
    from ..deflected import HORIZON, TOL

    c = {**COST, **(cost or {})}
    steps = c["deflected_applications"] * round(HORIZON / case.dt)
    proxy = case.replace(t_end=steps * case.dt, tol=TOL, stop="t_end")
    its = {"iterations_per_step": c["deflected_iterations_per_step"], "iterations_per_decade": 0.0}
    stepping = estimate_runtime_minutes(proxy, {**c, **its}) - c["overhead_minutes"]
    jacobian = c["deflected_jacobian_seconds"] * (case.n_chord * case.n_span / 800.0) ** 2 / 60.0
    return stepping + jacobian


def estimate_steady_minutes(case: Case, n_from: int, cost: dict | None = None) -> float:
    """Estimated wall minutes of one cell's engine job of an attractors scene (one thread):
    Newton from the :data:`STEADY_GUESSES` hump guesses and ``n_from`` run states, each
    ``newton_seconds_per_start`` x (panels / 800)^2, and the leading modes about half of the
    ``steady_states_per_cell`` states, rounded up (:func:`deflected_modes_minutes` each; the
    up-down mirror images take their partner's modes; a cell with more distinct states costs
    more)."""
    c = {**COST, **(cost or {})}
    scale = case.n_chord * case.n_span / 800.0
    starts = STEADY_GUESSES + n_from
    newton = starts * c["newton_seconds_per_start"] * scale**2 / 60.0
    tested = math.ceil(min(starts, c["steady_states_per_cell"]) / 2)
    return c["overhead_minutes"] + newton + tested * deflected_modes_minutes(case, c)


# ----- continuation of a steady branch (an attractors scene's branch job) -----------------------

__all__ += ["CONTINUATION_COST", "estimate_continuation_minutes"]

#: constants of :func:`estimate_continuation_minutes` (kept apart from COST, which a config's
#: ``cost:`` key overrides, so they are not overridable there). ``continuation_seconds_per_point``:
#: one point's corrector (Newton on the bordered system, solver.continuation.continue_branch) at
#: 20 x 40 panels, scaled by (panels / 800)^2 as newton_seconds_per_start: fig. 2's branch at
#: 20 x 40 (studies/fig2-two-attractors/bifurcation_20x40.csv) spent 48.5 steady solves a
#: corrected point, and Newton spends 65 solves in 11 s there (newton_seconds_per_start's
#: measurement), i.e. 8 s a point; continue_branch's docstring states 20-40 s for 10 points on one
#: core (2-4 s a point), 8 s allows for a loaded machine. Measured at 6 x 6 and 8 x 8 (this
#: project's 2-core machine, loaded): 0.03 and 0.12 s a point (the model: 0.016 and 0.05). Either
#: way the stability test dominates (deflected_modes_minutes at 20 x 40).
CONTINUATION_COST = {"continuation_seconds_per_point": 8.0}


def estimate_continuation_minutes(
    case: Case, n_points: int, cost: dict | None = None, stability: bool = True
) -> float:
    """Estimated wall minutes of a continuation of ``n_points`` points of ``case``'s steady branch
    (one thread): per point its corrector, ``continuation_seconds_per_point`` x (panels / 800)^2,
    and with ``stability`` the leading modes about it (:func:`deflected_modes_minutes`; a point on
    the flat state, costed alike, is cheaper), plus the job's overhead."""
    c = {**COST, **CONTINUATION_COST, **(cost or {})}
    scale = case.n_chord * case.n_span / 800.0
    corrector = n_points * c["continuation_seconds_per_point"] * scale**2 / 60.0
    modes = n_points * deflected_modes_minutes(case, c) if stability else 0.0
    return c["overhead_minutes"] + corrector + modes
