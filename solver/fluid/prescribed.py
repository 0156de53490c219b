"""Prescribed kinematics (``membrane="prescribed"``): fluid loads on a surface whose motion is given.

The surface motion is a callable ``kin(t) -> r`` returning the node positions (nc+1, ns+1, 3) in
the conventions of :mod:`solver.fluid.lattice` (lengths in half-chords, free stream U(t) e_x).
Node velocities come from an optional second callable, or else from a centred difference of
``kin`` with step 1e-3 dt (the callables are smooth functions of t, so this is accurate to
~1e-12). The free-stream speed is a third callable ``U(t)``.

Built-ins (``case.kinematics``):
  ``flat_plate``: rigid flat plate, chord 2 and span 2 chi, at incidence ``case.alpha_deg``
      about midchord, leading edge up for alpha > 0 (x = alpha1 cos a, z = -alpha1 sin a),
      started impulsively: U = 1 for t > 0 (the first wake ring is U dt long).
  ``flat_plate_ramped``: the same plate with the paper's ramped free stream
      U(t) = 1 - exp(-(t/eta)^3), eta = ``case.eta``.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .geometry import flat_nodes
from .lattice import VortexLattice


@dataclass(frozen=True)
class Kinematics:
    """Prescribed motion: positions r(t), optional velocities v(t), free-stream speed U(t)."""

    r: Callable[[float], np.ndarray]
    v: Callable[[float], np.ndarray] | None = None
    U: Callable[[float], float] = lambda t: 1.0


def flat_plate(case) -> Kinematics:
    a = math.radians(case.alpha_deg)
    r = flat_nodes(case.n_chord, case.n_span, case.chi, case.chord_clustering)
    x = r[..., 0].copy()
    r[..., 0] = x * math.cos(a)
    r[..., 2] = -x * math.sin(a)
    r.setflags(write=False)
    zero = np.zeros_like(r)
    zero.setflags(write=False)
    return Kinematics(r=lambda t: r, v=lambda t: zero, U=lambda t: 1.0)


def flat_plate_ramped(case) -> Kinematics:
    k = flat_plate(case)
    eta = case.eta
    return Kinematics(r=k.r, v=k.v, U=lambda t: 1.0 - math.exp(-((t / eta) ** 3)))


BUILTINS: dict[str, Callable] = {"flat_plate": flat_plate, "flat_plate_ramped": flat_plate_ramped}


def kinematics_from(case, kinematics=None) -> Kinematics:
    """A :class:`Kinematics` from None (the case's built-in), a name, a callable or itself."""
    if kinematics is None:
        kinematics = case.kinematics
    if isinstance(kinematics, Kinematics):
        return kinematics
    if isinstance(kinematics, str):
        if kinematics not in BUILTINS:
            raise ValueError(f"unknown kinematics {kinematics!r}: built-ins are {sorted(BUILTINS)}")
        return BUILTINS[kinematics](case)
    if callable(kinematics):
        return Kinematics(r=kinematics)
    raise TypeError("kinematics must be None, a built-in name, a callable kin(t) or Kinematics")


def _velocity(kin: Kinematics, t: float, dt: float) -> np.ndarray:
    if kin.v is not None:
        return np.asarray(kin.v(t), dtype=float)
    d = 1e-3 * dt
    return (np.asarray(kin.r(t + d), dtype=float) - np.asarray(kin.r(t - d), dtype=float)) / (2 * d)


def run_prescribed(case, kinematics=None, progress=False, fluid: VortexLattice | None = None) -> xr.Dataset:
    """Fluid loads on the prescribed motion for steps t = dt, 2 dt, ..., t_end.

    Returns a Dataset with per-step ``t``, ``cl``, ``lift``, ``gamma_total`` (span-integrated
    trailing-edge circulation, see :class:`~solver.fluid.lattice.Evaluation`) and the final
    ``dp(i_panel, j_panel)`` and ``gamma(i_panel, j_panel)``; attrs hold the case (JSON), its
    run id, the wall time and the fluid's timing breakdown.
    """
    kin = kinematics_from(case, kinematics)
    if fluid is None:
        fluid = VortexLattice.from_case(case, U0=float(kin.U(0.0)))
    n = case.n_steps
    t_arr = np.empty(n)
    cl = np.empty(n)
    lift = np.empty(n)
    gtot = np.empty(n)
    wall = time.perf_counter()
    ev = None
    for k in range(n):
        t = (k + 1) * case.dt
        U = float(kin.U(t))
        ev = fluid.evaluate(np.asarray(kin.r(t), dtype=float), _velocity(kin, t, case.dt), t, U)
        fluid.commit(ev, t, U)
        t_arr[k], cl[k], lift[k], gtot[k] = t, ev.cl, ev.lift, ev.gamma_total
        if progress and (k + 1) % max(1, n // 20) == 0:
            print(f"t = {t:8.3f}  cl = {ev.cl: .6f}", flush=True)
    wall = time.perf_counter() - wall
    attrs = {
        "case": json.dumps(case.to_dict()),
        "run_id": case.run_id,
        "wall_time_s": wall,
        "steps": n,
        "fluid_timings_s": json.dumps(fluid.timings),
    }
    return xr.Dataset(
        {
            "cl": ("t", cl),
            "lift": ("t", lift),
            "gamma_total": ("t", gtot),
            "dp": (("i_panel", "j_panel"), ev.dp),
            "gamma": (("i_panel", "j_panel"), ev.gamma),
        },
        coords={"t": t_arr},
        attrs=attrs,
    )
