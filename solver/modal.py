"""What the two stability engines share: the case they map over, and how an eigenvalue and its
mode become a table row.

The flat state's engine (:mod:`solver.stability`) and the deflected state's
(:mod:`solver.deflected`) step the same case (:func:`map_case`) and report modes alike: a frequency below FREQ_ZERO / dt counts as zero (a
real eigenvalue), and a mode's spanwise parity is that of its z on the nodes.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .case import Case

#: a frequency below this times 1/dt (|arg mu| < FREQ_ZERO) counts as zero (a real eigenvalue)
FREQ_ZERO = 1e-9


def symmetric(z: np.ndarray) -> bool:
    """Spanwise symmetry of a mode shape z(alpha1, alpha2) on the nodes (nc+1, ns+1):
    z(a2) = z(-a2) rather than -z(-a2)."""
    f = z[:, ::-1]
    return bool(np.linalg.norm(z - f) <= np.linalg.norm(z + f))


def map_case(case: Case, tol: float) -> Case:
    """The case whose one-step map an engine linearizes: the stepper's numerics at the
    linearization's tolerance ``tol``, fixed steps of dt, the order-2 predictor (the map's state
    is the BDF's four levels, which that predictor keeps), no stop rule; the symmetric IC (the
    state is written directly, so the IC never enters: it only makes U impulsive, 1 from the
    first step)."""
    return dataclasses.replace(
        case,
        ic="symmetric",
        tol=tol,
        max_iter=max(case.max_iter, 60),
        stop="t_end",
        predictor_order=2,
        step_control="fixed",
    )
