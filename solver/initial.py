"""Initial perturbations, edge motion and free stream of the paper (§2, eqs. saddleShapePert,
inclinedPlaneIC).

Coordinates: node lattice r[i, j, :] with alpha1 = -1 + 2i/n_chord (uniform; clustered nodes:
solver.grid; leading edge i = 0) and
alpha2 = -chi + 2 chi j/n_span; z is the out-of-plane deflection (half-chords).

* ``skewed``: the membrane starts flat; its fixed edges follow the transient
  z = skew * alpha1 * alpha2 * f(t), f(t) = (t/eta)^3 exp(-(t/eta)^3), which on the edges is the
  paper's z(+-1, alpha2) = +-0.1 alpha2 f and z(alpha1, +-chi) = +-0.1 alpha1 chi f. For FRFR only
  the leading and trailing edges are driven. The prescribed start steps (t = dt, 2dt, 3dt) use the
  saddle z = skew alpha1 alpha2 f(t) everywhere, which matches the edges. Free stream
  U(t) = 1 - exp(-(t/eta)^3).
* ``symmetric``: z = sigma * alpha1 at every node that is not on a fixed edge, at rest, U = 1.
* ``state``: a stored run's displacements (:func:`solver.steady.stored_state`), at rest on the
  steady wake of that shape, U = 1; the shapes below are added to it.
* ``flat``: no perturbation, or an in-vacuo mode shape ``mode_amplitude * phi_mn`` when
  ``case.mode = (m, n)`` (sine modes chordwise; sine (FFFF) or cosine (FRFR) spanwise), at rest.
* ``asymmetry_seed`` (any ic, either sign): :func:`asymmetry_seed` is added to the prescribed
  shapes, the same at every start step (so it adds no velocity).
* ``perturbation_seed`` > 0 (any ic): :func:`random_perturbation`, a seeded random smooth shape of
  max |z| = ``perturbation_amplitude``, is added the same way (the random starts of an attractor
  census: ``ic="flat"`` with seeds 1, 2, ... perturbs the flat state).
"""

from __future__ import annotations

import numpy as np

from .case import Case


def edge_factor(t: float, eta: float) -> float:
    """f(t) = (t/eta)^3 exp(-(t/eta)^3): the skewed edge transient (0 at t = 0 and t -> inf)."""
    s = (max(t, 0.0) / eta) ** 3
    return s * np.exp(-s)


def free_stream(case: Case, t: float) -> float:
    """Free-stream speed U(t) (units of U): ramped for the skewed IC, impulsive otherwise."""
    if case.ic == "skewed":
        return 1.0 - np.exp(-((max(t, 0.0) / case.eta) ** 3))
    return 1.0 if t > 0 else 0.0


def travelled(case: Case, t: float) -> float:
    """D(t) = int_0^t U dt' (exact for both free streams; the ramp by quadrature)."""
    if case.ic != "skewed":
        return max(t, 0.0)
    if t <= 0:
        return 0.0
    s = np.linspace(0.0, t, 2001)
    u = 1.0 - np.exp(-((s / case.eta) ** 3))
    return float(np.trapezoid(u, s))


def mode_shape(case: Case, alpha1: np.ndarray, alpha2: np.ndarray) -> np.ndarray:
    """In-vacuo mode phi_mn(alpha1, alpha2) on the node lattice (max 1 for the sine/cos factors)."""
    m, n = case.mode
    a1 = np.sin(m * np.pi * (alpha1 + 1.0) / 2.0)
    s = (alpha2 + case.chi) / (2.0 * case.chi)
    a2 = np.sin(n * np.pi * s) if case.bc == "FFFF" else np.cos(n * np.pi * s)
    return np.outer(a1, a2)


def asymmetry_seed(case: Case, alpha1: np.ndarray, alpha2: np.ndarray) -> np.ndarray:
    """The symmetry-breaking seed: asymmetry_seed * cos(pi alpha1/2) cos(pi s/2) (1 + s)/2,
    s = alpha2/chi, zero on every edge. Its mirror image in alpha2 differs from it (the (1 + s)
    factor), and so does its rotation (y, z) -> (-y, -z) (it has no sign change), so it breaks
    both symmetries at first order; it is smooth, so it seeds the lowest modes, not the grid."""
    s = alpha2 / case.chi
    z = case.asymmetry_seed * np.outer(
        np.cos(0.5 * np.pi * alpha1), np.cos(0.5 * np.pi * s) * 0.5 * (1.0 + s)
    )
    z[0, :] = z[-1, :] = 0.0
    z[:, 0] = z[:, -1] = 0.0
    return z


#: the in-vacuo modes that :func:`random_perturbation` combines: chordwise m = 1 .. 3, spanwise
#: the three lowest of each BC (FFFF: sin(n pi s), n = 1 .. 3; FRFR: cos(n pi s), n = 0 .. 2)
PERTURBATION_MODES = 3


def random_perturbation(case: Case, alpha1: np.ndarray, alpha2: np.ndarray) -> np.ndarray:
    """The seeded random start: perturbation_amplitude x a smooth shape of max |z| = 1.

    phi_mn = sin(m pi (alpha1 + 1)/2) x (FFFF: sin(n pi s), FRFR: cos((n - 1) pi s)),
    s = (alpha2 + chi)/(2 chi), m, n = 1 .. :data:`PERTURBATION_MODES`, with coefficients
    c_mn / (m n) (smooth: the lowest modes dominate), c_mn standard normal from
    ``numpy.random.default_rng(perturbation_seed)``. The spanwise-symmetric and -antisymmetric
    parts (n odd / even for FFFF, n - 1 even / odd for FRFR) are each scaled to max |z| = 1 before
    they are added, so every seed breaks the spanwise mirror symmetry and the rotation
    (y, z) -> (-y, -z) at first order; their signs are random, so seeds sample both sides.
    Zero on the fixed edges (leading and trailing edges; FFFF also the side edges). Zero for
    perturbation_seed 0."""
    z = np.zeros((alpha1.size, alpha2.size))
    if case.perturbation_seed == 0:
        return z
    rng = np.random.default_rng(case.perturbation_seed)
    c = rng.standard_normal((PERTURBATION_MODES, PERTURBATION_MODES))
    s = (alpha2 + case.chi) / (2.0 * case.chi)
    parts = [np.zeros_like(z), np.zeros_like(z)]  # spanwise symmetric, antisymmetric
    for m in range(1, PERTURBATION_MODES + 1):
        a1 = np.sin(m * np.pi * (alpha1 + 1.0) / 2.0)
        for n in range(1, PERTURBATION_MODES + 1):
            if case.bc == "FFFF":
                a2, odd = np.sin(n * np.pi * s), n % 2 == 0
            else:
                a2, odd = np.cos((n - 1) * np.pi * s), (n - 1) % 2 == 1
            parts[int(odd)] += c[m - 1, n - 1] / (m * n) * np.outer(a1, a2)
    for p in parts:
        p[0, :] = p[-1, :] = 0.0
        if case.bc == "FFFF":
            p[:, 0] = p[:, -1] = 0.0
        if np.abs(p).max() > 0:  # (the antisymmetric part vanishes on a 2-panel FFFF span)
            z += p / np.abs(p).max()
    return case.perturbation_amplitude * z / np.abs(z).max()


def prescribed_z(case: Case, t: float, alpha1: np.ndarray, alpha2: np.ndarray) -> np.ndarray:
    """z on the whole lattice during the prescribed start (t = 0, dt, 2 dt, 3 dt)."""
    z = _start_z(case, t, alpha1, alpha2)
    if case.asymmetry_seed != 0:
        z = z + asymmetry_seed(case, alpha1, alpha2)
    if case.perturbation_seed != 0:
        z = z + random_perturbation(case, alpha1, alpha2)
    return z


def _start_z(case: Case, t: float, alpha1: np.ndarray, alpha2: np.ndarray) -> np.ndarray:
    A1, A2 = np.meshgrid(alpha1, alpha2, indexing="ij")
    if case.ic == "skewed":
        return case.skew * A1 * A2 * edge_factor(t, case.eta)
    if case.ic == "symmetric":
        z = case.sigma * A1
    elif case.ic == "state":  # the stored shape is the Integrator's start_u
        z = np.zeros_like(A1)
    elif case.mode is not None:
        z = case.mode_amplitude * mode_shape(case, alpha1, alpha2)
    else:
        z = np.zeros_like(A1)
    z = z.copy()
    z[0, :] = z[-1, :] = 0.0
    if case.bc == "FFFF":
        z[:, 0] = z[:, -1] = 0.0
    return z


def edge_z(case: Case, t: float, alpha1: np.ndarray, alpha2: np.ndarray) -> np.ndarray:
    """z of the driven (fixed-in-z) edge nodes at time t, on the full lattice (interior = 0)."""
    z = np.zeros((alpha1.size, alpha2.size))
    if case.ic != "skewed":
        return z
    f = case.skew * edge_factor(t, case.eta)
    z[0, :] = f * alpha1[0] * alpha2
    z[-1, :] = f * alpha1[-1] * alpha2
    if case.bc == "FFFF":
        z[:, 0] = f * alpha1 * alpha2[0]
        z[:, -1] = f * alpha1 * alpha2[-1]
    return z
