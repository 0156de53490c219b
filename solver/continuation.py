"""Pseudo-arclength continuation of a steady branch in one parameter, with folds and stability.

The branch is the solution curve of the steady problem g(u; lambda) = 0 (solver.steady:
f_elastic + f_fluid on the free DOFs, u the displacements from the flat pre-strained state) in
the parameter lambda = log10(value) of a Case field (``axis``: a pretension T0, T0c or T0s, the
Poisson ratio nu or the stretching rigidity R3; lambda = value itself with ``log=False``). The
mass ratio R1 does not enter the steady problem: along R1 the state stays, only its stability
changes (use :func:`stability_along`).

Method (Keller's pseudo-arclength, as AUTO and BifurcationKit do): points y = (u, lambda) in
the scaled norm |y|^2 = |u|^2 / n + lambda^2 (n free DOFs, so that a rms displacement and a
decade weigh alike); the tangent t is the secant through the last two points (the first step a
natural-parameter step); the predictor y + ds t; the corrector Newton on the bordered system

    [ g_u   g_lambda ] [du]   = - [ g                    ]
    [ t_u/n t_lambda ] [dl]       [ t . (y - y_pred)     ]

solved by GMRES on exact Jacobian-vector products (forward differences of the residual, one
steady solve each), preconditioned by the quasi-steady Jacobian's LU on the u block
(solver.steady.SteadyProblem). The bordered matrix stays regular at a fold, where g_u is
singular, so the branch turns round it. A fold (limit point) is where t_lambda changes sign; the
step ds grows after an easy correction and halves after a failed one (down to ds_min).

Stability of each point (``stability=True``): the leading modes of the time stepper linearized
about it (:func:`solver.deflected.deflected_modes`): stable when the leading growth rate < 0.
Where it changes sign between two points the branch bifurcates: a real mode (a pitchfork, e.g.
the spanwise symmetry breaking, or a fold) or a complex pair (a Hopf point: an oscillation is
born, where the paper's unsteady states should begin).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .case import Case
from .steady import FD_STEP, SteadyProblem, gmres

#: parameters the continuation may follow (Case fields of the steady problem)
AXES = ("T0", "T0c", "T0s", "nu", "R3")
#: Newton iterations of one corrector, and its tolerance (max |update| in u and lambda)
CORRECTOR_ITER = 8
CORRECTOR_TOL = 1e-9
#: a point whose max |u| falls below this has reached the flat state (the branch's pitchfork)
FLAT = 1e-4


def _at(case: Case, axis: str, lam: float, log: bool) -> Case:
    return dataclasses.replace(case, **{axis: 10.0**lam if log else lam})


def _lam(case: Case, axis: str, log: bool) -> float:
    value = getattr(case, axis)
    if value is None:
        raise ValueError(f"the case has no {axis} (an anisotropic pretension: follow T0c or T0s)")
    return math.log10(value) if log else float(value)


def continue_branch(
    case: Case,
    start,
    axis: str = "T0",
    until: tuple[float, float] = (0.1, 1.0),
    ds: float = 0.05,
    ds_min: float = 1e-3,
    ds_max: float = 0.2,
    direction: int = -1,
    max_points: int = 60,
    log: bool = True,
    stability: bool = False,
    k: int = 2,
    progress=None,
):
    """The steady branch through ``start`` (a :class:`~solver.steady.SteadyState` of ``case``, or
    its displacements (nc+1, ns+1, 3)) in ``axis`` (one of AXES) from the case's value, first
    step towards ``direction`` (-1: decreasing), until the parameter leaves ``until`` (values,
    not logs), the branch reaches the flat state, or ``max_points``. ``ds``: the first arclength
    step (decades, with ``log``). ``stability``: the leading ``k`` modes about every point
    (minutes a point at 20 x 40; see solver.deflected). ``progress(row)``: called per point.

    Returns a pandas DataFrame, one row per point along the branch: ``axis`` (the value),
    lambda, z_center, max_abs_z, fold (a limit point between this point and the previous one),
    iterations (of its corrector), residual (rms), n_fluid_solves, and with ``stability``:
    growth_rate, frequency, symmetric (of the leading mode), stable. ``attrs``: axis, log, the
    case, ``states`` (the displacements of each point, for restarts and figures) and
    ``pitchfork`` (where a branch that reached the flat state left it, :func:`_pitchfork`).

    Fig. 2's cell (FFFF, chi = 1) at 20 x 40 from T0 = 10^-0.5: up to the flat state in 10 points
    (pitchfork 0.526, the flat state's divergence threshold 0.5262), down to 10^-0.76 in 10
    points, no fold, 20-40 s each way on one core without stability."""
    import pandas as pd

    from .steady import steady_state

    if axis not in AXES:
        raise ValueError(f"axis must be one of {AXES} (R1 does not enter the steady state: stability_along)")
    lo, hi = (math.log10(v) if log else v for v in until)
    lam0 = _lam(case, axis, log)
    if not lo <= lam0 <= hi:
        raise ValueError(f"the case's {axis} = {getattr(case, axis)} is outside until = {until}")
    u0 = np.asarray(getattr(start, "u", start), dtype=float)
    base = SteadyProblem(case)
    free, n = base.free, base.free.size
    lattice = base.fl  # the lattice does not depend on the parameter

    def problem(lam):
        return SteadyProblem(_at(case, axis, lam, log), lattice=lattice)

    def residual(P, x):
        full = np.zeros(P.ref.size)
        full[free] = x
        return P.residual(full)[0]

    # the first point: Newton at the case's value; the second: a natural-parameter step
    st0 = steady_state(case, u0, lattice=lattice, method="krylov")
    if not st0.converged:
        raise RuntimeError(f"Newton did not converge at the start ({axis} = {getattr(case, axis)})")
    st1 = steady_state(_at(case, axis, lam0 + direction * ds, log), st0.u, lattice=lattice, method="krylov")
    if not st1.converged:
        raise RuntimeError("Newton did not converge at the first step: try a smaller ds")
    ys = [
        np.append(st0.u.reshape(-1)[free], lam0),
        np.append(st1.u.reshape(-1)[free], lam0 + direction * ds),
    ]
    info = [
        (st0.iterations, st0.residual, st0.n_fluid_solves),
        (st1.iterations, st1.residual, st1.n_fluid_solves),
    ]
    w = np.append(np.full(n, 1.0 / n), 1.0)  # the scaled inner product's weights

    def norm(y):
        return math.sqrt(float(np.sum(w * y * y)))

    tangents = [None, (ys[1] - ys[0]) / norm(ys[1] - ys[0])]
    h = ds
    while len(ys) < max_points:
        y, t = ys[-1], tangents[-1]
        if not lo <= y[-1] <= hi or np.max(np.abs(y[:-1])) < FLAT:
            break
        done = False
        while not done and h >= ds_min:
            pred = y + h * t
            x = pred.copy()
            solves, its, lu = 0, 0, None
            while its < CORRECTOR_ITER:
                its += 1
                P = problem(x[-1])
                g = residual(P, x[:-1])
                c = float(np.sum(w * t * (x - pred)))
                # g_lambda by a forward difference in the parameter
                g_l = (residual(problem(x[-1] + FD_STEP), x[:-1]) - g) / FD_STEP
                full = np.zeros(P.ref.size)
                full[free] = x[:-1]
                jv = P.jv(full, g)

                def matvec(v, jv=jv, g_l=g_l, t=t):
                    return np.append(jv(v[:-1]) + g_l * v[-1], np.sum(w * t * v))

                if lu is None:  # one preconditioner per point: it only speeds GMRES up
                    lu = P.preconditioner(full)
                step = gmres(matvec, -np.append(g, c), lu, extra=1)
                solves += P.n_fluid_solves + 1  # + the parameter difference's solve
                x = x + step
                if not np.all(np.isfinite(x)):
                    break
                if np.max(np.abs(step)) < CORRECTOR_TOL:
                    done = True
                    break
            if not done:
                h /= 2
        if not done:
            break
        P = problem(x[-1])
        g = residual(P, x[:-1])
        info.append((its, float(np.linalg.norm(g) / math.sqrt(n)), solves))
        t_new = (x - y) / norm(x - y)
        ys.append(x)
        tangents.append(t_new)
        h = min(ds_max, h * 1.5) if its <= 3 else h
        if progress is not None:
            progress({axis: 10 ** x[-1] if log else x[-1], "points": len(ys)})

    rows, states = [], []
    for idx, y in enumerate(ys):
        full = np.zeros(base.ref.size)
        full[free] = y[:-1]
        u = full.reshape(base.ref.shape)
        nc, ns = u.shape[0] - 1, u.shape[1] - 1
        fold = idx >= 2 and tangents[idx][-1] * tangents[idx - 1][-1] < 0
        row = {
            axis: 10 ** y[-1] if log else y[-1],
            "lambda": float(y[-1]),
            "z_center": float(u[nc // 2, ns // 2, 2]),
            "max_abs_z": float(np.max(np.abs(u[..., 2]))),
            "fold": bool(fold),
            "iterations": info[idx][0],
            "residual": info[idx][1],
            "n_fluid_solves": info[idx][2],
        }
        if stability:
            row.update(_stability(_at(case, axis, y[-1], log), u, k))
        rows.append(row)
        states.append(u)
    df = pd.DataFrame(rows)
    df.attrs.update(
        axis=axis,
        log=log,
        case=case.to_dict(drop_defaults=True),
        states=states,
        pitchfork=_pitchfork(df, axis),
    )
    return df


def _pitchfork(df, axis: str) -> float:
    """Where a branch that ended on the flat state left it: the parameter value at which the
    last two deflected points' max|z|^2 extrapolates linearly to 0 (the normal form of a
    pitchfork, max|z|^2 ~ (value* - value)); NaN if the branch did not reach the flat state."""
    z = df["max_abs_z"].to_numpy()
    if len(df) < 3 or z[-1] >= FLAT or z[-2] < FLAT or z[-3] < FLAT:
        return math.nan
    (a, za), (b, zb) = (df[axis].iloc[-3], z[-3] ** 2), (df[axis].iloc[-2], z[-2] ** 2)
    return float(b + (b - a) * zb / (za - zb))


def _stability(case: Case, u, k: int) -> dict:
    from .deflected import deflected_modes

    if np.max(np.abs(u)) < FLAT:
        from .stability import modes

        m = modes(case, k=k)
    else:
        m = deflected_modes(case, u, k=k)
    lead = m.iloc[0]
    return {
        "growth_rate": float(lead.growth_rate),
        "frequency": float(lead.frequency),
        "symmetric": bool(lead.symmetric),
        "stable": bool(lead.growth_rate < 0),
    }


def stability_along(case: Case, start, axis: str, values, k: int = 2):
    """The stability of one steady state (``start``, converged again by Newton at each value)
    along a parameter that the steady problem may or may not depend on (e.g. R1, which it does
    not): a pandas DataFrame with ``axis``, z_center and the columns of the stability rows of
    :func:`continue_branch`."""
    import pandas as pd

    from .steady import steady_state

    u = np.asarray(getattr(start, "u", start), dtype=float)
    rows = []
    for v in values:
        c = dataclasses.replace(case, **{axis: float(v)})
        st = steady_state(c, u, method="krylov")
        u = st.u
        nc, ns = u.shape[0] - 1, u.shape[1] - 1
        rows.append({axis: float(v), "z_center": float(u[nc // 2, ns // 2, 2]), **_stability(c, u, k)})
    return pd.DataFrame(rows)
