"""Linear stability of the flat membrane: the divergence (static) threshold from linear theory.

About the flat pre-strained state the z-equation decouples from the in-plane motion:

    R1 M z_tt = -(T0c L_c + T0s L_s) z + F_aero[z],

with L_c, L_s the discrete chordwise/spanwise Laplacian stiffnesses (the z-z block of the
membrane stiffness at the flat state is exactly T0c L_c + T0s L_s, independent of nu and R3) and
F_aero the linear aerodynamic load. A steady (divergence) instability sets in where a static
mode z satisfies (T0 L) z = A_s z, A_s = dF_z/dz of the *steady* flow (long steady wake); so for
isotropic pretension the threshold is

    T0* = largest real eigenvalue lambda of A_s z = lambda L z,   L = L_c + L_s,

the same for every R1 and nu. With a bending rigidity (Case.bending = D) the stiffness is
T0 L + K_b and T0* is the largest real eigenvalue of (A_s - K_b) z = lambda L z. It is computed
here from the same discrete operators the time stepper uses, by finite differences of the
steady solve (the steady problem is linear in z at the flat state), and is an independent check
of the time-domain growth/decay (flutter-type instabilities, which depend on R1, are not
captured by this static criterion).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .case import Case


def steady_aero_stiffness(case: Case, eps: float = 1e-6, far: float = 1e5) -> tuple[np.ndarray, np.ndarray]:
    """A_s restricted to the free z nodes of ``case.bc`` and those node indices (flattened);
    ``far``: length of the steady wake behind the trailing edge (half-chords)."""
    from .fluid.lattice import VortexLattice
    from .membrane import Membrane

    mem = Membrane.from_case(case)
    fluid = VortexLattice(
        case.n_chord,
        case.n_span,
        case.chi,
        case.dt,
        case.wake_length,
        scheme=case.panel_scheme,
        pressure=case.pressure,
        chord_clustering=case.chord_clustering,
    )
    free = np.flatnonzero(mem.free_mask(case.bc, inplane=False)[..., 2].reshape(-1))
    r0 = mem.reference()
    A = np.empty((free.size, free.size))
    for col, k in enumerate(free):
        r = r0.copy()
        r.reshape(-1, 3)[k, 2] = eps
        A[:, col] = fluid.solve_steady(r, far=far).force[..., 2].reshape(-1)[free] / eps
    return A, free


def laplacian_stiffness(case: Case, free: np.ndarray) -> np.ndarray:
    """L = d^2 W/dz^2 of the stretching energy at the flat state divided by T0 (isotropic
    pretension), free z nodes (the bending part, if any, is :func:`bending_stiffness`)."""
    from .membrane import Membrane

    mem = Membrane.from_case(case.replace(bending=0.0))
    K = mem.stiffness(mem.reference())
    zd = 3 * free + 2
    return K[zd][:, zd].toarray() / case.tensions[0]


def bending_stiffness(case: Case, free: np.ndarray) -> np.ndarray:
    """K_b = d^2 W_b/dz^2 (Case.bending; zero without), free z nodes."""
    from .membrane import Membrane

    if case.bending == 0:
        return np.zeros((free.size, free.size))
    return Membrane.from_case(case).Kb_z[free][:, free].toarray()


def divergence_threshold(case: Case, far: float = 1e5) -> tuple[float, np.ndarray]:
    """(T0*, mode) for the bc, chi and resolution of ``case`` (isotropic pretension).

    Below T0* the flat state is statically unstable (divergence); ``mode`` is the critical
    shape on the free z nodes. ``far``: the steady wake's length (default: practically infinite;
    the time stepper's explicit wake is case.wake_length long, see solver.stability).
    """
    A, free = steady_aero_stiffness(case, far=far)
    L = laplacian_stiffness(case, free)
    w, V = sla.eig(A - bending_stiffness(case, free), L)
    real = np.abs(w.imag) < 1e-9 * np.abs(w).max()
    k = np.argmax(np.where(real, w.real, -np.inf))
    return float(w[k].real), np.real(V[:, k])
