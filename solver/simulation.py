"""Run one :class:`~solver.case.Case` and return (and optionally store) its trajectory.

Numerical failure is data: a step that cannot be solved ends the run with ``status`` (see
:data:`STATUSES`), ``reason`` and ``t_reached`` recorded, and the trajectory up to the last good
step is returned and stored like any other.
"""

from __future__ import annotations

import json
import math
import os
import pickle
import time
from pathlib import Path

import numpy as np
import xarray as xr

from . import diagnostics
from ._version import __version__
from .case import Case
from .membrane import min_principal_tension
from .store import write_store

#: run statuses: ok = reached its stop rule; the others ended early (reason in attrs)
STATUSES = ("ok", "not_converged", "blew_up", "compressed", "error")
#: time after which the stop rule measures growth or decay (the start transient is over)
T_GROWTH_REF = 1.0
#: a run that fails (not converged, blown up) within this many time units after its last
#: compressed step (on_compression="record") is reported as "compressed": measured, the
#: wrinkling of a compressed bending-free membrane ends a run 0.04-4 time units later (cubic
#: trailing-edge panel at 20 x 40: 0.04-0.06; T0 = 10^-0.75 at 10 x 10: a few time units)
COMPRESSION_BLAME = 5.0


def simulate(
    case: Case, store=None, progress: bool = False, kinematics=None, steady_cache=None, start=None
) -> xr.Dataset:
    """Simulate ``case``; with ``store`` a path, write the result there as Zarr (atomically).

    Returns an :class:`xarray.Dataset` following the store contract of DESIGN.md: dims ``t``
    (output times), ``i``/``j`` (nodes, coords ``alpha1``/``alpha2``), ``xyz``, ``step``; variables
    ``r``, ``z_center``, ``z_asymm``, ``zc_mean``, ``zmax``, ``energy_kinetic``,
    ``energy_elastic`` (W - W_flat), ``lift`` (fluid only), ``min_tension`` (smallest principal
    stress; < 0 is compression) and per-step ``t_step``, ``dt_step``, ``iterations``,
    ``residual``, ``wall_step`` (s), and the rejected steps ``rejected_t``, ``rejected_dt`` (dim ``rejection``);
    attrs ``case`` (JSON), ``run_id``, ``status``, ``reason``, ``stop_reason``, ``t_reached``,
    ``wall_time``, ``n_steps``, ``n_iterations``, ``n_rejected``, ``n_fd_jacobians`` (steps
    refactored by finite differences, solver.stepper.FD_JACOBIAN_AFTER), ``rejection_reasons``,
    ``resumed_from`` (JSON list of the checkpoint times the run resumed from; ``[]`` if none),
    ``compressed_first_t``, ``compressed_time``, ``compressed_min`` (compression episodes),
    ``solver_version``. ``kinematics`` is an optional callable t -> r for membrane="prescribed".

    A checkpoint ``<store>.ckpt`` is written every ``case.checkpoint_every`` steps; if one for the
    same case exists, the run resumes from it and ends with the same result, bit for bit.

    ``steady_cache`` (``stop="settled"`` only): a folder shared by the runs of one cell (the same
    physics, lattice and numerics, any start). Each steady state that the settled check tests is
    written there (its z field, its leading growth rate, the run that tested it), and a check
    first takes the rate of a stored state within settle_tol of its Newton state instead of
    running the engine again (attrs ``settle``: ``shared``, the runs whose verdicts it took). The
    engine's rate of one state from two runs differs by its tolerance only, so the stop is the
    same unless the state is within that tolerance of neutral. None: each run tests its own.

    ``start`` (``ic="state"`` only, and required there): the store of the run ``case.start_run``
    (a path or an opened Dataset; :func:`solver.steady.stored_state` takes its field at
    ``case.start_t`` to this lattice), or the start displacements themselves (nc+1, ns+1, 3).
    """
    from threadpoolctl import threadpool_limits

    # one BLAS thread per run: sweeps run many jobs side by side, and multithreaded BLAS on the
    # small dense solves of one case is slower under contention (measured 12x at 10 x 10 panels)
    with threadpool_limits(limits=int(os.environ.get("MEMBRANE_FLUTTER_BLAS_THREADS", "1"))):
        return _simulate(case, store, progress, kinematics, steady_cache, start)


def _start_u(case: Case, start):
    """The Integrator's start displacements of ``case`` (None unless ic="state")."""
    if case.ic != "state":
        if start is not None:
            raise ValueError(f"a start state is ic='state''s, not ic={case.ic!r}'s")
        return None
    if start is None:
        raise ValueError(
            f"ic='state' needs the store of its start run {case.start_run} (simulate(start=...))"
        )
    if isinstance(start, np.ndarray):
        return start
    from .steady import stored_state

    return stored_state(case, start)


def _simulate(case, store, progress, kinematics, steady_cache=None, start=None):
    if case.membrane == "prescribed":
        from .fluid.prescribed import run_prescribed

        ds = run_prescribed(case, kinematics=kinematics, progress=progress)
        ds.attrs.update(_base_attrs(case))
        ds.attrs.setdefault("status", "ok")
        if store is not None:
            write_store(ds, store)
        return ds
    run = _Run(case, store, steady_cache, _start_u(case, start))
    ds = run.execute(progress)
    if store is not None:
        write_store(ds, store)
        run.remove_checkpoint()
    return ds


def _nan(v) -> float:
    return math.nan if v is None else float(v)


def _base_attrs(case: Case) -> dict:
    return {
        "case": json.dumps(case.to_dict()),
        "run_id": case.run_id,
        "solver_version": __version__,
    }


class _Run:
    """Bookkeeping of one dynamic run: stepping, stop rule, output, checkpoints."""

    def __init__(self, case: Case, store, steady_cache=None, start_u=None):
        from .membrane import Membrane

        self.case = case
        self.store = None if store is None else Path(store)
        self.steady_cache = None if steady_cache is None else Path(steady_cache)
        self.mem = Membrane.from_case(case)
        fluid = None
        if case.fluid == "vortex_lattice":
            from .fluid.lattice import VortexLattice

            # the skewed IC ramps U from 0; the others start impulsively (U0 = U at the 1st step)
            # case.fluid_update / wake_coarsening: what each quasi-Newton iteration recomputes
            # and how finely the far wake is summed (costs and accuracy: studies/time-stepping/README.md)
            fluid = VortexLattice.from_case(case, U0=0.0 if case.ic == "skewed" else None)
        from .stepper import Integrator

        self.integ = Integrator(case, self.mem, fluid, start_u=start_u)
        # the trapezoidal weights of the membrane's own (possibly clustered) nodes
        self.w1, self.w2 = self.mem.w1, self.mem.w2
        self.W_flat = self.mem.energy(self.mem.reference())
        self.out = {
            k: []
            for k in (
                "t",
                "r",
                "z_center",
                "z_asymm",
                "zc_mean",
                "zmax",
                "energy_kinetic",
                "energy_elastic",
                "lift",
                "min_tension",
            )
        }
        self.steps = {k: [] for k in ("t_step", "iterations", "residual", "dt", "wall", "error")}
        self.lift_prev = None  # (t, lift) of the step before the latest (adaptive output)
        self.status, self.reason, self.stop_reason = "ok", "", "t_end"
        self.wall_before = 0.0
        self.A_ref = None
        self.resumed_from: list[float] = []  # times of the checkpoints this run resumed from
        # compression episodes (on_compression="record"): first and last compressed step, total
        # compressed time, smallest tension and when
        self.compression = {"first_t": None, "last_t": None, "time": 0.0, "min": None, "min_t": None}
        # stop="settled": the next check's time, the steady states tested so far (z_center,
        # leading growth rate), the checks that ran Newton, their wall time, the settled state
        # (and each tested state's z field and rate, the key of "tested once")
        self.settle = {
            "next": case.settle_every, "tested": [], "newton": 0, "wall": 0.0, "state": None, "z": [], "rates": [],
            "shared": [],
        }  # fmt: skip

    def nominal(self, t: float) -> int:
        """Index of the nominal step (multiple of case.dt) at or just below t."""
        return int(np.floor(t / self.case.dt + 1e-6))

    # ----- checkpoints ---------------------------------------------------------------------
    @property
    def ckpt_path(self):
        return None if self.store is None else self.store.with_name(self.store.name + ".ckpt")

    def save_checkpoint(self, wall: float) -> None:
        if self.ckpt_path is None:
            return
        blob = {
            "run_id": self.case.run_id,
            "integ": self.integ.get_state(),
            "out": self.out,
            "steps": self.steps,
            "A_ref": self.A_ref,
            "wall": wall,
            "resumed_from": self.resumed_from,
            "compression": self.compression,
            "settle": self.settle,
            "lift_prev": self.lift_prev,
        }
        tmp = self.ckpt_path.with_name(self.ckpt_path.name + ".tmp")
        with open(tmp, "wb") as fh:
            pickle.dump(blob, fh, protocol=pickle.HIGHEST_PROTOCOL)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, self.ckpt_path)
        self.integ.force_refactor = True  # resumed and uninterrupted runs refactor here alike
        if self.integ.fluid is not None:
            self.integ.fluid.drop_factorization()

    def load_checkpoint(self) -> bool:
        p = self.ckpt_path
        if p is None or not p.exists():
            return False
        try:
            with open(p, "rb") as fh:
                blob = pickle.load(fh)
        except Exception:  # unreadable checkpoint: start afresh
            return False
        if blob.get("run_id") != self.case.run_id:
            return False
        self.integ.set_state(blob["integ"])
        self.out, self.steps, self.A_ref = blob["out"], blob["steps"], blob["A_ref"]
        self.wall_before = blob["wall"]
        self.resumed_from = list(blob.get("resumed_from", [])) + [float(self.integ.t)]
        self.compression = dict(blob.get("compression", self.compression))  # older checkpoints
        self.settle = dict(blob.get("settle", self.settle))
        self.lift_prev = blob.get("lift_prev")
        self.steps.setdefault("error", [])
        return True

    def remove_checkpoint(self) -> None:
        if self.ckpt_path is not None and self.ckpt_path.exists():
            self.ckpt_path.unlink()

    # ----- output ----------------------------------------------------------------------------
    def record(self, at: float | None = None) -> None:
        """Append a snapshot of the latest committed state, or (``at``, the adaptive step) of
        the state at that output time between the last two steps: displacements and velocity
        from the cubic through the last four states, the lift interpolated linearly."""
        I = self.integ
        if at is None:
            r, v, t = I.r_of(I.u[0]), I.velocity_committed(), I.t
            lift = np.nan if I.last_ev is None else float(I.last_ev.lift)
        else:
            u, v = I.interpolate(at)
            r, t = I.r_of(u), float(at)
            lift = np.nan if I.last_ev is None else float(I.last_ev.lift)
            if self.lift_prev is not None:  # (t_prev, lift_prev) of the previous step
                tp, lp = self.lift_prev
                lift = lp + (lift - lp) * (t - tp) / (I.t - tp)
        z = r[..., 2]
        self.out["t"].append(t)
        self.out["r"].append(r.astype(np.float32))
        self.out["z_center"].append(diagnostics.z_center(z))
        self.out["z_asymm"].append(diagnostics.z_asymm(z, self.w1, self.w2))
        self.out["zc_mean"].append(diagnostics.zc_mean(z, self.w1))
        self.out["zmax"].append(float(np.max(np.abs(z))))
        self.out["energy_kinetic"].append(0.5 * float(np.sum(I.mass * v * v)))
        self.out["energy_elastic"].append(self.mem.energy(r) - self.W_flat)
        self.out["lift"].append(lift)
        self.out["min_tension"].append(min_principal_tension(self.mem, r))

    def check_stop(self) -> bool:
        c, I = self.case, self.integ
        if c.stop == "settled":
            if I.t < self.settle["next"] - 1e-9:
                return False
            self.settle["next"] += c.settle_every
            return self.check_settled()
        if c.stop != "growth_measured" or I.t < T_GROWTH_REF:
            return False
        A = float(np.max(np.abs(I.u[0][I.z_dofs])))
        if self.A_ref is None:
            self.A_ref = max(A, 1e-300)
            return False
        if A >= c.stop_growth * self.A_ref:
            self.stop_reason = "grew"
            return True
        if A <= self.A_ref / c.stop_growth:
            self.stop_reason = "decayed"
            return True
        return False

    def check_settled(self) -> bool:
        """The settled stop (``stop="settled"``): is the run on a linearly stable steady state?

        Cheap first: the membrane must be nearly at rest (max |dz/dt| < settle_tol over the last
        step). Then Newton (solver.steady, from the current displacements) must converge to a
        steady state within settle_tol of the current z (max over the nodes; the run's finite
        wake puts it ~1e-4 off Newton's, whose wake is 1e5 long). Then the engine must find
        its leading growth rate negative: solver.deflected (the stepper's map linearized about
        the state; k = 1, over a horizon of 2 time units, Arnoldi started from the run's own
        deviation plus a seeded random vector, so an exactly symmetric run still sees the
        antisymmetric modes; minutes at 20 x 40) for a deflected state, solver.stability.modes (seconds)
        for the flat one. A steady state
        found unstable, or whose test fails, does not stop the run; each state is tested once
        (the rates are kept, attrs ``settle``)."""
        from .deflected import deflected_modes
        from .stability import modes
        from .steady import steady_state

        c, I = self.case, self.integ
        if I.fluid is None or c.membrane != "dynamic":
            return False
        z0, z1 = I.u[0][I.z_dofs], I.u[1][I.z_dofs]
        if np.max(np.abs(z0 - z1)) > c.settle_tol * (I.ts[0] - I.ts[1]):
            return False
        t0 = time.perf_counter()
        try:
            self.settle["newton"] += 1
            st = steady_state(c, I.u[0].reshape(I.shape), max_iter=10)
            dist = float(np.max(np.abs(st.u[..., 2].reshape(-1) - z0))) if st.converged else math.inf
            if not st.converged or dist > c.settle_tol:
                return False
            # a state is known when its whole z field is within settle_tol of a tested one (not
            # its z_center: the flat state and the antisymmetric ones all have z_center = 0)
            zs = st.u[..., 2]
            known = [
                r
                for z, r in zip(self.settle["z"], self.settle["rates"])
                if np.max(np.abs(zs - z)) < c.settle_tol
            ]
            if known:
                rate = known[0]
            else:
                shared = self.shared_rate(zs)
                if shared is not None:  # another run of the cell tested this state
                    rate, source = shared
                    self.settle.setdefault("shared", []).append(source)  # (older checkpoints)
                elif np.max(np.abs(st.u)) < 1e-6:  # the flat state: the flat-state engine (seconds)
                    rate = float(modes(c, k=1).growth_rate.iloc[0])
                else:  # Arnoldi from the run's own deviation plus a random vector: every parity
                    m = deflected_modes(c, st, k=1, horizon=2.0, tol=1e-4, start=I.get_state())
                    rate = float(m.growth_rate.iloc[0])
                self.settle["z"].append(zs)
                self.settle["rates"].append(rate)
                self.settle["tested"].append((st.z_center, rate))
                if shared is None:
                    self.share_rate(zs, rate)
        except Exception as err:  # an untested state does not stop the run
            self.settle["tested"].append((math.nan, f"{type(err).__name__}: {err}"))
            return False
        finally:
            self.settle["wall"] += time.perf_counter() - t0
        if not rate < 0:
            return False
        self.settle["state"] = {
            "t": float(I.t),
            "z_center": st.z_center,
            "distance": dist,
            "growth_rate": rate,
        }
        self.stop_reason = "settled"
        return True

    def shared_rate(self, z):
        """(rate, run id) of a state in the steady cache within settle_tol of z (max over the
        nodes), or None; unreadable entries are skipped."""
        d = self.steady_cache
        if d is None or not d.is_dir():
            return None
        for f in sorted(d.glob("*.npz")):
            try:
                with np.load(f) as e:
                    if e["z"].shape == z.shape and np.max(np.abs(e["z"] - z)) < self.case.settle_tol:
                        return float(e["rate"]), str(e["run_id"])
            except Exception:
                continue
        return None

    def share_rate(self, z, rate: float) -> None:
        """Write a tested state to the steady cache (atomically: a temporary file, then renamed)."""
        d = self.steady_cache
        if d is None:
            return
        d.mkdir(parents=True, exist_ok=True)
        name = f"{self.case.run_id}-{len(self.settle['z'])}"
        tmp = d / f".{name}.tmp.npz"
        np.savez(tmp, z=z, rate=rate, run_id=self.case.run_id)
        os.replace(tmp, d / f"{name}.npz")

    # ----- main loop -------------------------------------------------------------------------
    def execute(self, progress: bool) -> xr.Dataset:
        from .stepper import StepFailure

        c, I = self.case, self.integ
        t0 = time.perf_counter()
        resumed = self.load_checkpoint()
        if not resumed:
            I.start(on_state=lambda: self.record() if I.n % c.output_every == 0 else None)
        n_total = c.n_steps  # nominal steps
        bar = None
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=n_total, initial=self.nominal(I.t), unit="step", desc=f"run {c.run_id[:8]}")
        try:
            while self.nominal(I.t) < n_total:
                ts = time.perf_counter()
                t_prev, k_prev = I.t, self.nominal(I.t)
                lift_prev = None if I.last_ev is None else (I.t, float(I.last_ev.lift))
                try:
                    st = I.step()
                except StepFailure as fail:
                    self.status, self.reason = fail.status, fail.reason
                    break
                self.steps["t_step"].append(I.t)
                self.steps["iterations"].append(st.iterations)
                self.steps["residual"].append(st.residual)
                self.steps["dt"].append(st.dt)
                self.steps["wall"].append(time.perf_counter() - ts)
                self.steps["error"].append(math.nan if st.error is None else st.error)
                k = self.nominal(I.t)
                on_grid = abs(I.t / c.dt - k) < 1e-6
                stop = self.check_stop()
                if I.adaptive:
                    # the output times passed by this step, interpolated (the step's end itself
                    # when it lands on one)
                    self.lift_prev = lift_prev
                    every = c.output_every
                    for m in range(k_prev // every + 1, k // every + 1):
                        if abs(I.t / c.dt - m * every) < 1e-6:
                            self.record()
                        elif m * every * c.dt > t_prev:
                            self.record(at=m * every * c.dt)
                    recorded = bool(self.out["t"]) and self.out["t"][-1] == I.t
                    if (stop or k >= n_total) and not recorded:
                        self.record()
                        recorded = True
                else:
                    recorded = (on_grid and k % c.output_every == 0) or stop or k >= n_total
                    if recorded:
                        self.record()
                # compression is checked at every step (~0.1 ms), not only at the stored ones:
                # between two outputs a compressed membrane can wrinkle and blow up, and the
                # run would then be reported as blew_up instead of compressed
                T = (
                    self.out["min_tension"][-1]
                    if recorded
                    else min_principal_tension(self.mem, I.r_of(I.u[0]))
                )
                if T < -c.compression_limit * max(c.tensions):
                    self.note_compression(T, I.t, st.dt)
                    if c.on_compression == "stop":
                        self.status = "compressed"
                        self.reason = (
                            f"principal tension {T:.3g} < -{c.compression_limit:g} x "
                            f"pretension at t = {I.t:.4g}: {self.compression_note()}"
                        )
                        break
                if bar is not None and (on_grid or I.adaptive) and k > bar.n:
                    bar.update(k - bar.n)
                    if k % 50 == 0:
                        bar.set_postfix(t=f"{I.t:.2f}", it=st.iterations, zmax=f"{self.out['zmax'][-1]:.2e}")
                if stop:
                    break
                due = (
                    k // c.checkpoint_every > k_prev // c.checkpoint_every
                    if I.adaptive
                    else on_grid and k % c.checkpoint_every == 0
                )
                if self.store is not None and due and k < n_total:
                    self.save_checkpoint(self.wall_before + time.perf_counter() - t0)
        except Exception as err:  # a bug or a linear-algebra breakdown: still data, not a crash
            self.status, self.reason = "error", f"{type(err).__name__}: {err}"
        finally:
            if bar is not None:
                bar.close()
        if self.out["t"][-1] != I.t:
            self.record()
        if self.status != "ok":
            self.stop_reason = "failed"
            self.blame_compression()
        return self.dataset(self.wall_before + time.perf_counter() - t0)

    def note_compression(self, T: float, t: float, dt: float) -> None:
        cp = self.compression
        if cp["first_t"] is None:
            cp["first_t"] = float(t)
        cp["last_t"] = float(t)
        cp["time"] += float(dt)
        if cp["min"] is None or T < cp["min"]:
            cp["min"], cp["min_t"] = float(T), float(t)

    def compression_note(self) -> str:
        if self.case.wrinkling == "tension_field":
            return "the tension-field membrane failed while wrinkled (compressive strain relaxed)"
        if self.case.bending > 0:
            return f"the membrane (bending rigidity {self.case.bending:g}) failed under compression"
        return "the bending-free membrane is ill-posed under compression"

    def blame_compression(self) -> None:
        """A failure soon after a compressed step is the compression's (see COMPRESSION_BLAME)."""
        cp = self.compression
        if self.status in ("compressed", "error") or cp["last_t"] is None:
            return
        ago = float(self.integ.t) - cp["last_t"]
        note = (
            f"the membrane was compressed (principal tension down to {cp['min']:.3g} at "
            f"t = {cp['min_t']:.4g}; last compressed at t = {cp['last_t']:.4g})"
        )
        if ago <= COMPRESSION_BLAME:
            self.reason = f"{self.status} after compression: {self.reason}; {note}: {self.compression_note()}"
            self.status = "compressed"
        else:
            self.reason = f"{self.reason}; earlier {note}"

    def dataset(self, wall: float) -> xr.Dataset:
        c, o, s = self.case, self.out, self.steps
        rej = self.integ.rejections
        ds = xr.Dataset(
            {
                "r": (("t", "i", "j", "xyz"), np.array(o["r"])),
                "z_center": ("t", np.array(o["z_center"])),
                "z_asymm": ("t", np.array(o["z_asymm"])),
                "zc_mean": (("t", "j"), np.array(o["zc_mean"])),
                "zmax": ("t", np.array(o["zmax"])),
                "energy_kinetic": ("t", np.array(o["energy_kinetic"])),
                "energy_elastic": ("t", np.array(o["energy_elastic"])),
                "lift": ("t", np.array(o["lift"])),
                "min_tension": ("t", np.array(o["min_tension"])),
                "t_step": ("step", np.array(s["t_step"], dtype=float)),
                "iterations": ("step", np.array(s["iterations"], dtype=np.int32)),
                "residual": ("step", np.array(s["residual"], dtype=float)),
                "dt_step": ("step", np.array(s["dt"], dtype=float)),
                "wall_step": ("step", np.array(s["wall"], dtype=float)),
                # the adaptive step's scaled local error estimate per step (NaN before the test)
                **(
                    {"error_step": ("step", np.array(s["error"], dtype=float))}
                    if c.step_control == "adaptive"
                    else {}
                ),
                "rejected_t": ("rejection", np.array([r[0] for r in rej], dtype=float)),
                "rejected_dt": ("rejection", np.array([r[1] for r in rej], dtype=float)),
            },
            coords={
                "t": np.array(o["t"]),
                "alpha1": ("i", self.mem.alpha1),
                "alpha2": ("j", self.mem.alpha2),
                "xyz": ["x", "y", "z"],
            },
        )
        ds.attrs.update(_base_attrs(c))
        ds.attrs.update(
            status=self.status,
            reason=self.reason,
            stop_reason=self.stop_reason,
            t_reached=float(self.integ.t),
            wall_time=float(wall),
            n_steps=int(len(s["t_step"])),
            n_iterations=int(np.sum(s["iterations"])) if s["iterations"] else 0,
            n_rejected=len(rej),
            n_fd_jacobians=int(self.integ.n_fd_jacobians),
            resumed_from=json.dumps(self.resumed_from),
            # compression episodes (NaN / 0 when none): see Case.on_compression
            compressed_first_t=_nan(self.compression["first_t"]),
            compressed_time=float(self.compression["time"]),
            compressed_min=_nan(self.compression["min"]),
            rejection_reasons=json.dumps(sorted({r[2].split(" at t =")[0] for r in rej})),
        )
        if c.stop == "settled":  # what the settled checks found (the stop rule's record)
            rec = {k: v for k, v in self.settle.items() if k not in ("wall", "z", "rates")}
            ds.attrs["settle"] = json.dumps(rec)
            ds.attrs["settle_wall"] = float(self.settle["wall"])
        return ds
