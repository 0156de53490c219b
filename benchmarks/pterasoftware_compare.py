"""Side-by-side step cost and lift history: our vortex lattice vs PteraSoftware 5.1.0.

    NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \\
        .venv/bin/python benchmarks/pterasoftware_compare.py [--steps 220] [--no-core-variant]

Run from the repository root. PteraSoftware lives in its own virtual environment
(``python3 -m venv /work/ptera-venv && /work/ptera-venv/bin/pip install pterasoftware==5.1.0``);
this script re-invokes itself under that interpreter with ``--ptera`` (which prints one JSON
object) and runs our solver in this process. Both codes solve the same problem:

  * rigid flat plate, chord c = 2, span 2 (aspect ratio 1, a square), 5 deg incidence, 20 chordwise
    x 40 spanwise uniform panels, impulsive start U = 1, prescribed flat wake;
  * ours: lengths in half-chords, dt = 0.05 (U dt / c = 0.025), wake_length = 10 -> 200 rows,
    ``wake_mode="truncate"`` (no lumped far ring), ``wake_coarsening=0`` (every row explicit)
    and ``update="iterate"`` (a fresh LU every step), i.e. a plain 200-row lattice like
    PteraSoftware's (``OURS_PLAIN``); a second timed run uses the Case defaults for
    wake_coarsening / fluid_update instead (``OURS_DEFAULTS``, reported separately);
  * PteraSoftware: SI units with c = 2 m, span 2 m, |V| = 1 m/s, delta_time = 0.05 s, so its wake
    rows (convected by V delta_time) are also 0.025 c long; ``max_wake_rows=200``; the unsteady
    ring VLM with ``prescribed_wake=True``; plate = NACA 0012 (the VLM keeps only its mean camber
    line, which is flat), untwisted, alpha = 5 deg in the operating point.

Timing (single thread): the per-step wall time of the solver loop, from timestamps taken at the
start of every step (PteraSoftware: its ``_initialize_step_vortices`` hook; ours: after every
``commit``). Excluded: problem/solver construction, JIT compilation (ours: a first full run,
then the timed second run; PteraSoftware: a 4 x 8 panel, 6-step warm-up run in the same process
before the timed run, its numba kernels are ``cache=True``), and PteraSoftware's step 0, which
also builds the bound ring vortices of ALL steps. Reported: the median over all steps >= 1 and
the median over the steps whose wake holds the full 200 rows.

Lift: cl = lift / (U^2/2 * planform area 4) for both (PteraSoftware: -forceCoefficients_W[2]
of each step's airplane; its reference area is the 4 m^2 planform). Steady references: our
``solve_steady`` (one 1e5-long wake ring per strip) and PteraSoftware's steady horseshoe and
ring VLM solvers on the same plate (both run with zero vortex core).

Core-radius variant (skip with ``--no-core-variant``): PteraSoftware's unsteady solver gives every
bound and wake filament an initial core radius r_c0 = 0.03 x (standard mean chord)
(``UnsteadyRingVortexLatticeMethodSolver._collapse_geometry``), growing with wake age as
r_c^2 = r_c0^2 + 4 * 1.25643 * (nu + 1e-4 |Gamma|) * age (``_aerodynamics_functions``). The
variant reruns it with r_c0 scaled to 1e-3 half-chords (= our core; age growth kept) to
isolate the effect of the core on CL.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time

for _v in ("NUMBA_NUM_THREADS", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402

PTERA_PYTHON = "/work/ptera-venv/bin/python"

# The problem, in our half-chord units (PteraSoftware: metres and seconds with U = 1 m/s, so
# c = 2 m and every time and length below carries over with the same number).
ALPHA_DEG = 5.0
N_CHORD, N_SPAN = 20, 40
CHORD, SPAN = 2.0, 2.0  # chi = SPAN / CHORD = 1
DT = 0.05
WAKE_ROWS = 200
OUR_CORE = 1e-3  # our default Rankine core, half-chords


# --------------------------------------------------------------------------------------------
# PteraSoftware (runs under PTERA_PYTHON)
# --------------------------------------------------------------------------------------------


def _ptera_plate(ps, n_chord, n_span):
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=ps.geometry.airfoil.Airfoil(name="naca0012"),
        num_spanwise_panels=n_span,
        chord=CHORD,
        spanwise_spacing="uniform",
    )
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=ps.geometry.airfoil.Airfoil(name="naca0012"),
        num_spanwise_panels=None,
        chord=CHORD,
        Lp_Wcsp_Lpp=(0.0, SPAN, 0.0),
    )
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[root, tip], num_chordwise_panels=n_chord, chordwise_spacing="uniform"
    )
    return ps.geometry.airplane.Airplane(wings=[wing])


def _ptera_operating_point(ps):
    return ps.operating_point.OperatingPoint(vCg__E=1.0, alpha=ALPHA_DEG)


def _ptera_unsteady_problem(ps, n_chord, n_span, steps, rows):
    plane = _ptera_plate(ps, n_chord, n_span)
    wing = plane.wings[0]
    wm = ps.movements.wing_movement.WingMovement(
        base_wing=wing,
        wing_cross_section_movements=[
            ps.movements.wing_cross_section_movement.WingCrossSectionMovement(base_wing_cross_section=x)
            for x in wing.wing_cross_sections
        ],
    )
    am = ps.movements.airplane_movement.AirplaneMovement(base_airplane=plane, wing_movements=[wm])
    om = ps.movements.operating_point_movement.OperatingPointMovement(
        base_operating_point=_ptera_operating_point(ps)
    )
    mv = ps.movements.movement.Movement(
        airplane_movements=[am],
        operating_point_movement=om,
        delta_time=DT,
        num_steps=steps,
        max_wake_rows=rows,
    )
    return ps.problems.UnsteadyProblem(movement=mv)


PTERA_PHASES = (
    "_collapse_geometry",
    "_calculate_wing_wing_influences",
    "_calculate_wake_wing_influences",
    "_calculate_vortex_strengths",
    "_calculate_loads",
    "_populate_next_airplanes_wake",
)


def _timed_solver_class(ps):
    """A subclass of the unsteady solver that timestamps every step and times its phases, and
    can scale the initial core radius r_c0 of every filament (``core_scale``)."""
    base = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver

    class Timed(base):
        def __init__(self, problem, core_scale=1.0):
            super().__init__(problem)
            self.core_scale = core_scale
            self.step_starts = []
            self.phase_s = {k: [] for k in PTERA_PHASES}  # one entry per step
            self.r_c0_used = None

        def _initialize_step_vortices(self, step):
            self.step_starts.append(time.perf_counter())
            super()._initialize_step_vortices(step)

        def _finalize_loads(self):
            self.step_starts.append(time.perf_counter())
            super()._finalize_loads()

    def wrap(name):
        parent = getattr(base, name)

        def method(self, *a, **k):
            t0 = time.perf_counter()
            out = parent(self, *a, **k)
            if name == "_collapse_geometry":
                self._currentStackBoundRc0s *= self.core_scale
                self._currentStackWakeRc0s *= self.core_scale
                self.r_c0_used = float(self._currentStackBoundRc0s[0])
            self.phase_s[name].append(time.perf_counter() - t0)
            return out

        method.__name__ = name
        return method

    for name in PTERA_PHASES:
        setattr(Timed, name, wrap(name))
    return Timed


def _ptera_unsteady(ps, steps, core_scale=1.0):
    Timed = _timed_solver_class(ps)
    t0 = time.perf_counter()
    problem = _ptera_unsteady_problem(ps, N_CHORD, N_SPAN, steps, WAKE_ROWS)
    t1 = time.perf_counter()
    solver = Timed(problem, core_scale=core_scale)
    t2 = time.perf_counter()
    solver.run(prescribed_wake=True, calculate_streamlines=False, show_progress=False)
    t3 = time.perf_counter()
    step_s = np.diff(solver.step_starts)  # step k: start of k -> start of k+1 (or the end)
    cl = [-float(sp.airplanes[0].forceCoefficients_W[2]) for sp in solver.steady_problems]
    rows = np.minimum(np.arange(steps), WAKE_ROWS)  # wake rows seen by step k (0-based)
    full = step_s[rows == WAKE_ROWS]
    return {
        "steps": steps,
        "core_scale": core_scale,
        "r_c0_bound_m": solver.r_c0_used,
        "standard_mean_chord_m": float(problem.steady_problems[0].airplanes[0].wings[0].standard_mean_chord),
        "s_ref_m2": float(problem.steady_problems[0].airplanes[0].s_ref),
        "nu_m2_s": float(problem.steady_problems[0].operating_point.nu),
        "problem_build_s": t1 - t0,
        "solver_init_s": t2 - t1,
        "run_s": t3 - t2,
        "step0_s": float(step_s[0]),
        "step_s": step_s.tolist(),
        "median_step_s": float(np.median(step_s[1:])),
        "median_full_wake_step_s": float(np.median(full)) if full.size else None,
        "n_full_wake_steps": int(full.size),
        "phase_s_per_step": {k: sum(v) / steps for k, v in solver.phase_s.items()},
        "phase_median_full_wake_s": {
            k: float(np.median(np.asarray(v)[rows == WAKE_ROWS]))
            for k, v in solver.phase_s.items()
            if len(v) == steps
        },
        "t": ((np.arange(steps) + 1) * DT).tolist(),  # step k sees the wake shed by k steps
        "cl": cl,
    }


def run_ptera(steps, core_variant):
    from importlib.metadata import version

    import numba
    import pterasoftware as ps

    out = {
        "pterasoftware": version("pterasoftware"),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "python": platform.python_version(),
        "numba_threads": numba.get_num_threads(),
    }
    # warm-up: compile / load the numba cache of every kernel the timed run uses
    t0 = time.perf_counter()
    warm = _ptera_unsteady_problem(ps, 4, 8, 6, 4)
    _timed_solver_class(ps)(warm).run(prescribed_wake=True, calculate_streamlines=False, show_progress=False)
    out["warmup_s"] = time.perf_counter() - t0
    # steady references (zero core)
    for key, mod, cls in (
        (
            "steady_horseshoe",
            "steady_horseshoe_vortex_lattice_method",
            "SteadyHorseshoeVortexLatticeMethodSolver",
        ),
        ("steady_ring", "steady_ring_vortex_lattice_method", "SteadyRingVortexLatticeMethodSolver"),
    ):
        solver = getattr(getattr(ps, mod), cls)(
            ps.problems.SteadyProblem(
                airplanes=[_ptera_plate(ps, N_CHORD, N_SPAN)], operating_point=_ptera_operating_point(ps)
            )
        )
        t0 = time.perf_counter()
        solver.run()
        out[key] = {
            "cl": -float(solver.airplanes[0].forceCoefficients_W[2]),
            "run_s": time.perf_counter() - t0,
        }
    out["unsteady"] = _ptera_unsteady(ps, steps)
    if core_variant:
        # r_c0 = 0.03 c = 0.06 m -> OUR_CORE half-chords (= metres here)
        out["unsteady_small_core"] = _ptera_unsteady(ps, steps, core_scale=OUR_CORE / 0.06)
    return out


# --------------------------------------------------------------------------------------------
# ours (runs under /work/main/.venv)
# --------------------------------------------------------------------------------------------

#: the plain lattice the comparison uses: every wake row explicit (no far-wake coarsening), a
#: fresh LU of the influence matrix at every step (no LU carried across steps). Given
#: explicitly because the Case defaults (wake_coarsening, fluid_update) may differ.
OURS_PLAIN = {"wake_mode": "truncate", "wake_coarsening": 0.0, "update": "iterate"}
#: the same run with the Case's own defaults for those options (wake_mode still "truncate")
OURS_DEFAULTS = {"wake_mode": "truncate"}


def _ours_case(steps):
    from solver import Case

    case = Case(
        membrane="prescribed",
        kinematics="flat_plate",
        alpha_deg=ALPHA_DEG,
        chi=SPAN / CHORD,
        n_chord=N_CHORD,
        n_span=N_SPAN,
        dt=DT,
        t_end=steps * DT,
        wake_length=WAKE_ROWS * DT,
    )
    assert case.n_steps == steps
    return case


def _ours_timed_run(case, fluid_kw):
    """run_prescribed with a timestamp (and a snapshot of the fluid's phase timers) after
    every commit."""
    from solver.fluid.lattice import VortexLattice
    from solver.fluid.prescribed import run_prescribed

    fluid = VortexLattice.from_case(case, U0=1.0, **fluid_kw)
    stamps, phases = [], []
    commit = fluid.commit

    def timed_commit(*a, **k):
        commit(*a, **k)
        stamps.append(time.perf_counter())
        phases.append(dict(fluid.timings))

    fluid.commit = timed_commit
    stamps.append(time.perf_counter())
    ds = run_prescribed(case, fluid=fluid)
    step_s = np.diff(stamps)
    phase_steps = {k: np.diff([0.0] + [p[k] for p in phases]) for k in fluid.timings}
    # wake rows committed before step k (1-based) = min(k - 1, WAKE_ROWS)
    full = np.minimum(np.arange(case.n_steps), WAKE_ROWS) == WAKE_ROWS
    nan = float("nan")
    return {
        "fluid": {
            "wake_mode": fluid.wake_mode,
            "wake_coarsening": fluid.wake_coarsening,
            "wake_near": fluid.wake_near,
            "update": fluid.update,
            "core": fluid.core,
            "shed": fluid.shed,
        },
        "run_s": float(ds.attrs["wall_time_s"]),
        "step_s": step_s.tolist(),
        "median_step_s": float(np.median(step_s[1:])),
        "median_full_wake_step_s": float(np.median(step_s[full])) if full.any() else None,
        "n_full_wake_steps": int(full.sum()),
        "final_wake_rows": fluid.n_wake_rows,
        "n_factorizations": getattr(fluid, "n_factorizations", None),
        "phase_s_per_step": {k: float(v.sum()) / case.n_steps for k, v in phase_steps.items()},
        "phase_median_full_wake_s": {
            k: float(np.median(v[full])) if full.any() else nan for k, v in phase_steps.items()
        },
        "t": ds.t.values.tolist(),
        "cl": ds.cl.values.tolist(),
    }


def run_ours(steps):
    import numba
    import scipy
    from threadpoolctl import threadpool_limits

    from solver.fluid.lattice import VortexLattice
    from solver.fluid.prescribed import flat_plate

    case = _ours_case(steps)
    with threadpool_limits(1):
        t0 = time.perf_counter()
        _ours_timed_run(case, OURS_PLAIN)  # JIT compile / numba cache load
        first_s = time.perf_counter() - t0
        out = _ours_timed_run(case, OURS_PLAIN)
        out["defaults"] = _ours_timed_run(case, OURS_DEFAULTS)
        r = flat_plate(case).r(0.0)
        t0 = time.perf_counter()
        steady = VortexLattice.from_case(case).solve_steady(r, U=1.0)
        steady_s = time.perf_counter() - t0
    out.update(
        {
            "numpy": np.__version__,
            "numba": numba.__version__,
            "scipy": scipy.__version__,
            "python": platform.python_version(),
            "numba_threads": numba.get_num_threads(),
            "steps": steps,
            "first_run_s": first_s,
            "steady": {"cl": float(steady.cl), "run_s": steady_s},
        }
    )
    return out


# --------------------------------------------------------------------------------------------
# driver
# --------------------------------------------------------------------------------------------


def _report(ours, pt):
    ref = ours["steady"]["cl"]
    pu = pt["unsteady"]
    lines = [
        f"machine: {platform.processor() or platform.machine()}, threads: ours "
        f"{ours['numba_threads']}, ptera {pt['numba_threads']}",
        f"versions: pterasoftware {pt['pterasoftware']} (numpy {pt['numpy']}, numba "
        f"{pt['numba']}); ours: numpy {ours['numpy']}, numba {ours['numba']}",
        "",
        f"{'':34s}{'ours':>12s}{'ptera':>12s}{'ratio':>9s}",
    ]
    for key, label in (
        ("median_step_s", "median step, steps >= 1 [ms]"),
        ("median_full_wake_step_s", "median step, 200-row wake [ms]"),
    ):
        a, b = (float("nan") if v is None else v for v in (ours[key], pu[key]))
        lines.append(f"{label:34s}{1e3 * a:12.1f}{1e3 * b:12.1f}{b / a:9.1f}")
    lines.append(
        f"{'solver loop total [s]':34s}{ours['run_s']:12.2f}{pu['run_s']:12.2f}"
        f"{pu['run_s'] / ours['run_s']:9.1f}"
    )
    od = ours["defaults"]
    nan = float("nan")
    od_full = od["median_full_wake_step_s"] or nan
    pu_full = pu["median_full_wake_step_s"] or nan
    lines.append(f"ours = plain lattice {ours['fluid']}")
    lines.append(f"ours with the Case defaults {od['fluid']}:")
    lines.append(
        f"  median step {1e3 * od['median_step_s']:.1f} ms, 200-row wake "
        f"{1e3 * od_full:.1f} ms (ratio {pu_full / od_full:.1f}), "
        f"{od['n_factorizations']} LU factorizations, last CL {od['cl'][-1]:.5f}"
    )
    lines.append(
        f"ptera setup: problem {pu['problem_build_s']:.2f} s, solver init "
        f"{pu['solver_init_s']:.2f} s, step 0 {pu['step0_s']:.2f} s; warm-up "
        f"{pt['warmup_s']:.1f} s; ours first (JIT) run {ours['first_run_s']:.1f} s"
    )
    lines.append("")
    lines.append(f"steady reference (ours, solve_steady): CL = {ref:.5f}")
    rows = [
        ("ours, unsteady last step", ours["cl"][-1]),
        ("ours with the Case defaults, last step", ours["defaults"]["cl"][-1]),
        ("ptera unsteady last step (r_c0 = 0.03 c)", pu["cl"][-1]),
    ]
    if "unsteady_small_core" in pt:
        rows.append((f"ptera unsteady last step (r_c0 = {OUR_CORE:g})", pt["unsteady_small_core"]["cl"][-1]))
    rows += [
        ("ptera steady ring VLM", pt["steady_ring"]["cl"]),
        ("ptera steady horseshoe VLM", pt["steady_horseshoe"]["cl"]),
    ]
    for label, v in rows:
        lines.append(f"  {label:44s} CL = {v:.5f}  ({100 * (v / ref - 1):+.2f} % vs steady ref)")
    lines.append("")
    lines.append(
        "CL history (t = k dt):  t     ours      ptera"
        + ("     ptera(small core)" if "unsteady_small_core" in pt else "")
    )
    for k in (0, 1, 2, 4, 9, 19, 39, 79, 119, 159, 199, ours["steps"] - 1):
        if k < ours["steps"]:
            s = f"{ours['t'][k]:28.2f}{ours['cl'][k]:10.5f}{pu['cl'][k]:10.5f}"
            if "unsteady_small_core" in pt:
                s += f"{pt['unsteady_small_core']['cl'][k]:10.5f}"
            lines.append(s)
    lines.append("")
    for key, label in (
        ("phase_s_per_step", "mean over all steps"),
        ("phase_median_full_wake_s", "median, 200-row wake"),
    ):
        lines.append(f"per-step phases [ms], {label}:")
        lines.append("  ours:  " + ", ".join(f"{k} {1e3 * v:.1f}" for k, v in ours[key].items()))
        lines.append("  ptera: " + ", ".join(f"{k.strip('_')} {1e3 * v:.1f}" for k, v in pu[key].items()))
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument(
        "--steps", type=int, default=220, help="time steps (>= 201 fills the 200 wake rows); default 220"
    )
    p.add_argument(
        "--no-core-variant", action="store_true", help="skip the PteraSoftware rerun with a small core radius"
    )
    p.add_argument("--ptera", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--json", help="also write all results (histories included) to this file")
    a = p.parse_args()
    if a.ptera:
        print(json.dumps(run_ptera(a.steps, not a.no_core_variant)))
        return
    ours = run_ours(a.steps)
    cmd = [PTERA_PYTHON, os.path.abspath(__file__), "--ptera", "--steps", str(a.steps)]
    if a.no_core_variant:
        cmd.append("--no-core-variant")
    proc = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ))
    if proc.returncode != 0:
        sys.exit(f"PteraSoftware run failed:\n{proc.stderr[-4000:]}")
    pt = json.loads(proc.stdout.strip().splitlines()[-1])
    print(_report(ours, pt))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"ours": ours, "ptera": pt}, f)


if __name__ == "__main__":
    main()
