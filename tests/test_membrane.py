"""Tests of solver.membrane: the discrete stretching energy, its force and stiffness.

Run with ``pytest -s`` to see the measured numbers (FD errors, frequency errors, orders).

Where the tolerances come from (measured with this code; u = float64 eps = 2.2e-16):
* The discrete energy is a polynomial of degree 4 in the nodal positions (the force of degree 3),
  so a central difference has the error eps^2 W'''/6 exactly and one Richardson step removes it.
  Done at two step sizes, both estimates are exact up to round-off, so their difference measures
  the round-off floor; the error against force/stiffness must sit at that floor. Measured over
  72 random large-amplitude cases: error / floor = 0.6-2.0; allowed 4. A wrong derivative (a
  factor, a missing term) gives errors of order 1 relative.
* Round-off comparisons (tensions, equilibrium, reflection symmetry, rigid motions) use 32 u to
  256 u times the size of the terms summed; measured 0.6 u to 11 u.
* In-vacuo frequencies: the Q1 / lumped-mass error is second order and negative; at 48 x 48 chi
  panels the largest measured error of the 6 lowest modes over all 16 cases is 0.36 %, tolerance
  0.5 %. Observed orders from 16/32/64 panels, each direction on its own: 1.96-2.00; band
  asserted 1.9-2.1. The discrete eigenvectors of this tensor-product discretization are exactly
  the sampled analytic modes (captured fraction measured 1 to round-off); asserted 1 - 1e-8.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from solver.case import Case
from solver.membrane import Membrane

U = np.finfo(float).eps
LAWS = ("green_lagrange", "linearized")
ISO = (10**-0.5, 10**-0.5)
ANISO = (10**-0.3, 10**-0.75)
G = 1.0 / math.sqrt(3.0)


def membrane(strain="green_lagrange", nu=0.3, T=ANISO, R3=1.0, chi=1.3, nc=5, ns=7, bc="FFFF", bending=0.0):
    # uniform nodes (chord_clustering 0): the tensor-product lattice whose discrete modes are
    # the sampled analytic ones and whose Gauss strains the helpers below rebuild with one h1;
    # the same properties on clustered nodes (the Case default) are tests/test_clustering.py's
    case = Case(
        bc=bc,
        R1=1.0,
        R3=R3,
        T0c=T[0],
        T0s=T[1],
        nu=nu,
        chi=chi,
        n_chord=nc,
        n_span=ns,
        strain=strain,
        bending=bending,
        chord_clustering=0.0,
    )
    return Membrane.from_case(case), case


def large_state(mem, seed=0, amp=0.3):
    """A large-amplitude state: smooth out-of-plane bulge, in-plane shear and nodal noise."""
    rng = np.random.default_rng(seed)
    r = mem.reference()
    a1, a2 = np.meshgrid(mem.alpha1, mem.alpha2, indexing="ij")
    r[:, :, 2] += 0.8 * np.cos(np.pi * a1 / 2) * np.cos(np.pi * a2 / (2 * mem.chi))
    r[:, :, 0] += 0.2 * a2
    return r + amp * mem.h1.min() * rng.standard_normal(r.shape)


def gauss_strains(mem, r):
    """Strains e11, e22, e12 at the 2x2 Gauss points of every cell, written independently of the
    module (bilinear interpolation differentiated by hand), shape (4, n_chord, n_span)."""
    r00, r10, r01, r11 = r[:-1, :-1], r[1:, :-1], r[:-1, 1:], r[1:, 1:]
    h1, h2 = 2.0 / mem.n_chord, 2.0 * mem.chi / mem.n_span
    if mem.strain == "green_lagrange":
        ab1, ab2 = (1 + mem.e_c) ** -2, (1 + mem.e_s) ** -2
    else:
        ab1, ab2 = 1 - 2 * mem.e_c, 1 - 2 * mem.e_s
    out = []
    for xi in (-G, G):
        for eta in (-G, G):
            g1 = ((1 - eta) / 2 * (r10 - r00) + (1 + eta) / 2 * (r11 - r01)) / h1
            g2 = ((1 - xi) / 2 * (r01 - r00) + (1 + xi) / 2 * (r11 - r10)) / h2
            out.append(
                (0.5 * ((g1 * g1).sum(-1) - ab1), 0.5 * ((g2 * g2).sum(-1) - ab2), 0.5 * (g1 * g2).sum(-1))
            )
    e = np.array(out)  # (4 gauss points, 3 components, cells...)
    return e[:, 0], e[:, 1], e[:, 2], h1 * h2 / 4


def material(mem):
    if mem.strain == "green_lagrange":
        A, B = (1 + mem.e_c) ** 4, (1 + mem.e_s) ** 4
        C = (1 + mem.e_c) ** 2 * (1 + mem.e_s) ** 2
    else:
        A = B = C = 1.0
    return A, B, C


def reflect(a):
    """Mirror a nodal field under alpha2 -> -alpha2 (j -> n_span - j, y -> -y)."""
    b = a[:, ::-1].copy()
    b[..., 1] *= -1
    return b


# ----- 0. the energy is the paper's energy -----------------------------------------------------


@pytest.mark.parametrize("strain", LAWS)
def test_energy_matches_paper_formula(strain):
    """W equals the quadrature of eq. (ws) in the paper's own form, with E h = R3 (not Ks)."""
    mem, case = membrane(strain)
    r = large_state(mem)
    e11, e22, e12, wq = gauss_strains(mem, r)
    A, B, C = material(mem)
    nu, Eh = case.nu, case.R3
    ws = (
        Eh
        / (2 * (1 + nu))
        * (1 / (1 - nu) * (A * e11**2 + B * e22**2) + C * (2 * nu / (1 - nu) * e11 * e22 + 2 * e12**2))
    )
    W = wq * ws.sum()
    assert abs(mem.energy(r) - W) <= 64 * U * wq * np.abs(ws).sum()


# ----- 1. force = -grad W, stiffness = d force / dr ---------------------------------------------


def richardson(fun, eps):
    """Derivative at 0 of fun(t): central differences at eps and eps/2, one Richardson step
    (exact up to round-off for polynomials of degree <= 4)."""
    d1 = (fun(eps) - fun(-eps)) / (2 * eps)
    d2 = (fun(eps / 2) - fun(-eps / 2)) / eps
    return (4 * d2 - d1) / 3


def fd_columns(fun, x, eps):
    """Richardson-extrapolated central differences of fun along every unit vector, as columns."""
    cols = []
    for n in range(x.size):
        e = np.zeros_like(x)
        e[n] = 1.0
        cols.append(richardson(lambda t, e=e: fun(x + t * e), eps))
    return np.array(cols).T


def check_against_fd(fun, x, exact, label):
    """Compare `exact` with the extrapolated differences at two step sizes. Both are exact in
    exact arithmetic, so their difference measures the round-off floor; the error must sit at
    that floor (a wrong derivative, however slightly wrong, does not)."""
    fd1, fd2 = fd_columns(fun, x, 1e-2), fd_columns(fun, x, 0.6e-2)
    floor = np.abs(fd1 - fd2).max()
    err = max(np.abs(fd1 - exact).max(), np.abs(fd2 - exact).max())
    print(
        f"\n{label}: max|FD - exact| = {err:.2e}, round-off floor {floor:.2e}, "
        f"max|exact| = {np.abs(exact).max():.2e}"
    )
    assert err <= 4 * floor
    assert floor <= 1e-11 * np.abs(exact).max()  # the floor itself is round-off sized
    return fd1


@pytest.mark.parametrize("strain", LAWS)
@pytest.mark.parametrize("nu", [0.0, 0.5])
def test_force_is_minus_energy_gradient(strain, nu):
    mem, _ = membrane(strain, nu=nu)
    r = large_state(mem, seed=1)
    f = mem.force(r).reshape(-1)
    check_against_fd(mem.energy, r.reshape(-1), -f, f"{strain} nu={nu} gradient")


@pytest.mark.parametrize("strain", LAWS)
@pytest.mark.parametrize("nu", [0.0, 0.5])
def test_stiffness_is_force_jacobian_and_symmetric(strain, nu):
    mem, _ = membrane(strain, nu=nu)
    r = large_state(mem, seed=2)
    f, K = mem.force_and_stiffness(r)
    # the one-pass routine agrees bitwise with the separate ones
    assert np.array_equal(f, mem.force(r))
    assert np.array_equal(K.toarray(), mem.stiffness(r).toarray())
    Kd = K.toarray()
    assert np.array_equal(Kd, Kd.T)  # exactly symmetric by construction
    J = check_against_fd(lambda x: -mem.force(x).reshape(-1), r.reshape(-1), Kd, f"{strain} nu={nu} Jacobian")
    # entries outside the sparsity pattern are zero (to the same floor)
    assert np.abs(J[Kd == 0]).max() <= 1e-11 * np.abs(Kd).max()


# ----- 2. flat pre-strained state: equilibrium and pretension ------------------------------------


@pytest.mark.parametrize("strain", LAWS)
@pytest.mark.parametrize("nu", [0.0, 0.5])
@pytest.mark.parametrize("T", [ISO, ANISO, (2.0, 0.7)], ids=["iso", "aniso", "large"])
def test_flat_state_is_equilibrium_with_the_pretension(strain, nu, T):
    chi = 1.7
    mem, case = membrane(strain, nu=nu, T=T, chi=chi, nc=6, ns=9)
    T0c, T0s = case.tensions
    f = mem.force(mem.reference())
    scale = max(T0c, T0s) * max(mem.h1.max(), mem.h2)  # size of one nodal force term
    tol = 64 * U * scale
    # every free DOF of either BC (interior x, y, z; side-edge z) is in equilibrium
    assert np.abs(f[mem.free_mask("FFFF")]).max() <= tol
    assert np.abs(f[mem.free_mask("FRFR")]).max() <= tol
    assert np.abs(f[..., 2]).max() == 0.0
    # reactions: the trailing edge is pulled upstream by T0c per unit span, etc.
    assert abs(f[-1, :, 0].sum() + T0c * 2 * chi) <= tol * mem.n_span
    assert abs(f[0, :, 0].sum() - T0c * 2 * chi) <= tol * mem.n_span
    assert abs(f[:, -1, 1].sum() + T0s * 2) <= tol * mem.n_chord
    assert abs(f[:, 0, 1].sum() - T0s * 2) <= tol * mem.n_chord
    # the edges carry no shear traction in the flat state
    assert abs(f[-1, :, 1].sum()) <= tol * mem.n_span and abs(f[:, -1, 0].sum()) <= tol * mem.n_chord
    assert mem.T0c == pytest.approx(T0c, rel=64 * U) and mem.T0s == pytest.approx(T0s, rel=64 * U)


def test_lumped_area_and_masks():
    mem, _ = membrane(nc=4, ns=6, chi=2.0)
    assert mem.lumped_area.sum() == pytest.approx(4 * 2.0, rel=8 * U)
    assert mem.lumped_area[0, 0] == pytest.approx(mem.h1[0] * mem.h2 / 4)
    assert mem.lumped_area[1, 1] == pytest.approx(mem.h1[0] * mem.h2)
    ffff, frfr = mem.free_mask("FFFF"), mem.free_mask("FRFR")
    assert ffff.sum() == 3 * 3 * 5 and frfr.sum() == 3 * 3 * 5 + 2 * 3
    assert not frfr[1:-1, [0, -1], :2].any() and frfr[1:-1, [0, -1], 2].all()
    assert not frfr[[0, -1]].any()
    assert mem.free_mask("FFFF", inplane=False).sum() == 15
    assert mem.free_mask("FRFR", inplane=False).sum() == 15 + 6
    assert not mem.free_mask("FRFR", inplane=False)[..., :2].any()
    with pytest.raises(ValueError):
        mem.free_mask("FRRR")


# ----- 3. in-vacuo small-amplitude frequencies ----------------------------------------------------


def numerical_modes(mem, bc, R1, k):
    """Lowest k eigenpairs of the z-z block of K at the flat state against R1 * lumped area;
    eigenvectors M-orthonormal, on the free z DOFs."""
    z = mem.free_mask(bc, inplane=False).reshape(-1)
    K = mem.stiffness(mem.reference())[z][:, z]
    M = R1 * np.repeat(mem.lumped_area.reshape(-1), 3)[z]
    s = 1.0 / np.sqrt(M)
    A = K.multiply(s[:, None]).multiply(s[None, :]).tocsc()
    lam, V = sla.eigsh(A, k=k, sigma=0.0, which="LM")
    return lam, V * s[:, None], z, M


def analytic_modes(bc, chi, T0c, T0s, R1, count, D=0.0):
    """Lowest `count` (omega^2, m, n) of R1 z_tt = T0c z_11 + T0s z_22 - D lap^2 z on
    [-1,1] x [-chi,chi] (D > 0: hinged edges, FFFF)."""
    n0 = 0 if bc == "FRFR" else 1
    modes = []
    for m in range(1, 10):
        for n in range(n0, 16):
            k1, k2 = m * np.pi / 2, n * np.pi / (2 * chi)
            modes.append(((T0c * k1**2 + T0s * k2**2 + D * (k1**2 + k2**2) ** 2) / R1, m, n))
    return sorted(modes)[:count]


def analytic_shape(mem, bc, m, n):
    a1, a2, chi = mem.alpha1[:, None], mem.alpha2[None, :], mem.chi
    span = np.sin if bc == "FFFF" else np.cos
    r = np.zeros(mem.shape)
    r[:, :, 2] = np.sin(m * np.pi * (a1 + 1) / 2) * span(n * np.pi * (a2 + chi) / (2 * chi))
    return r.reshape(-1)


def matched_eigenvalues(mem, bc, R1, modes, k):
    """The eigenvalue matched to each analytic mode by shape, and the fraction of the mode's
    M-norm captured by the numerical eigenspace of that eigenvalue (degenerate ones grouped)."""
    lam, V, z, M = numerical_modes(mem, bc, R1, k)
    out = []
    for _, m, n in modes:
        phi = analytic_shape(mem, bc, m, n)[z]
        c = V.T @ (M * phi)
        best = np.argmax(np.abs(c))
        group = np.abs(lam - lam[best]) <= 1e-6 * lam[best]
        out.append((lam[best], np.sum(c[group] ** 2) / (phi @ (M * phi))))
    return np.array(out)


CASES = [(bc, chi, T) for bc in ("FFFF", "FRFR") for chi in (1.0, 2.0) for T in (ISO, ANISO)]
CASE_IDS = [f"{bc}-chi{chi:g}-{'iso' if T == ISO else 'aniso'}" for bc, chi, T in CASES]


@pytest.mark.parametrize("strain", LAWS)
@pytest.mark.parametrize("bc,chi,T", CASES, ids=CASE_IDS)
def test_invacuo_frequencies(bc, chi, T, strain):
    R1, count, N = 0.7, 6, 48
    mem, case = membrane(strain, nu=0.3, T=T, chi=chi, nc=N, ns=int(N * chi), bc=bc)
    modes = analytic_modes(bc, chi, *T, R1, count)
    got = matched_eigenvalues(mem, bc, R1, modes, count + 4)
    err = np.sqrt(got[:, 0] / np.array([w2 for w2, _, _ in modes])) - 1
    print("\n" + ", ".join(f"({m},{n}): {e:+.2e}" for (_, m, n), e in zip(modes, err)))
    # the discrete modes of this tensor-product discretization are the sampled analytic ones
    assert np.all(got[:, 1] >= 1 - 1e-8)
    assert np.all(np.abs(err) <= 5e-3)


@pytest.mark.parametrize("bc,chi,T", CASES, ids=CASE_IDS)
def test_invacuo_convergence_order(bc, chi, T):
    """Observed order p = log2(|l_N - l_2N| / |l_2N - l_4N|), N = 16, refining one direction
    at a time (the other at 16 panels per unit alpha). The three-level form cancels the fixed
    error of the unrefined direction; spanwise-uniform FRFR modes (n = 0), exact in alpha2, are
    left out of the spanwise study."""
    R1, count = 0.7, 6
    modes = analytic_modes(bc, chi, *T, R1, count)
    mem0, case = membrane("green_lagrange", nu=0.3, T=T, chi=chi, nc=16, ns=int(16 * chi), bc=bc)
    orders = {}
    for direction in ("chord", "span"):
        lams = []
        for N in (16, 32, 64):
            nc, ns = (N, int(16 * chi)) if direction == "chord" else (16, int(N * chi))
            mem = Membrane.from_case(case.replace(n_chord=nc, n_span=ns))
            got = matched_eigenvalues(mem, bc, R1, modes, count + 4)
            assert np.all(got[:, 1] >= 1 - 1e-8)
            lams.append(got[:, 0])
        keep = [i for i, (_, m, n) in enumerate(modes) if direction == "chord" or n > 0]
        d1, d2 = np.abs(lams[0] - lams[1])[keep], np.abs(lams[1] - lams[2])[keep]
        orders[direction] = np.log2(d1 / d2)
        print(
            f"\n{bc} chi={chi} T={T} {direction}: modes "
            f"{[modes[i][1:] for i in keep]} orders {np.round(orders[direction], 3)}"
        )
    for p in orders.values():
        assert np.all((1.9 <= p) & (p <= 2.1))


@pytest.mark.parametrize("chi", [1.0, 2.0])
@pytest.mark.parametrize("D", [1e-3, 3e-2])
def test_bending_invacuo_frequencies_of_the_hinged_plate(chi, D):
    """With bending, FFFF: the discrete modes are still the sampled sine modes, and the
    frequencies converge to those of the pre-tensioned hinged plate at second order."""
    R1, count, T = 0.7, 6, ANISO
    modes = analytic_modes("FFFF", chi, *T, R1, count, D=D)
    errs = []
    for N in (16, 32, 64):
        mem, _ = membrane(nu=0.3, T=T, chi=chi, nc=N, ns=int(N * chi), bending=D)
        got = matched_eigenvalues(mem, "FFFF", R1, modes, count + 4)
        assert np.all(got[:, 1] >= 1 - 1e-8)
        errs.append(np.abs(got[:, 0] / np.array([w2 for w2, _, _ in modes]) - 1))
    orders = np.log2(errs[1] / errs[2])
    print(f"\nchi={chi} D={D}: errors at 64 {np.round(errs[2], 6)} orders {np.round(orders, 3)}")
    assert np.all((1.9 <= orders) & (orders <= 2.1))


def test_bending_force_and_stiffness_are_the_energy_derivatives():
    mem, _ = membrane(bending=0.05)
    r = large_state(mem, seed=3)
    f, K = mem.force_and_stiffness(r)
    check_against_fd(mem.energy, r.reshape(-1), -f.reshape(-1), "bending gradient")
    Kd = K.toarray()
    assert np.array_equal(Kd, Kd.T)
    check_against_fd(lambda x: -mem.force(x).reshape(-1), r.reshape(-1), Kd, "bending Jacobian")
    # bending acts on z alone, and a zero rigidity is the plain membrane bit for bit
    plain, _ = membrane()
    r = large_state(plain, seed=3)
    bent, _ = membrane(bending=0.05)
    d = bent.force(r) - plain.force(r)
    assert np.all(d[..., :2] == 0) and np.abs(d[..., 2]).max() > 0
    assert np.array_equal(membrane(bending=0.0)[0].force(r), plain.force(r))
    with pytest.raises(ValueError, match="bending"):
        Case(R1=1.0, T0=0.3, bending=-1.0)


# ----- 4. spanwise reflection symmetry -------------------------------------------------------------


@pytest.mark.parametrize("strain", LAWS)
def test_spanwise_symmetric_state_gives_symmetric_force(strain):
    mem, _ = membrane(strain, nc=6, ns=8, chi=1.5)
    r = large_state(mem, seed=3)
    r = 0.5 * (r + reflect(r))  # x, z even and y odd in alpha2, exactly
    assert np.array_equal(r, reflect(r))
    f, K = mem.force_and_stiffness(r)
    scale = np.abs(f).max()
    asym = np.abs(f - reflect(f)).max()
    print(f"\n{strain}: max|f - reflected f| / max|f| = {asym / scale:.1e}")
    assert asym <= 64 * U * scale
    # and the stiffness commutes with the reflection P: P K P = K
    n = mem.n_dof
    idx = np.arange(n).reshape(mem.shape)[:, ::-1].reshape(-1)
    sign = np.tile([1.0, -1.0, 1.0], n // 3)
    Kd = K.toarray()
    PKP = sign[:, None] * Kd[np.ix_(idx, idx)] * sign[None, :]
    assert np.abs(PKP - Kd).max() <= 64 * U * np.abs(Kd).max()


# ----- 5. large-amplitude sanity -------------------------------------------------------------------


def zero_strain_state(mem):
    """The flat state with the pre-strain removed: the zero-energy reference of the paper."""
    r = mem.reference()
    if mem.strain == "green_lagrange":
        r[..., 0] /= 1 + mem.e_c
        r[..., 1] /= 1 + mem.e_s
    else:  # e11 = (g1.g1 - 1)/2 + e_c = 0
        r[..., 0] *= math.sqrt(1 - 2 * mem.e_c)
        r[..., 1] *= math.sqrt(1 - 2 * mem.e_s)
    return r


def rotation(seed):
    q, rr = np.linalg.qr(np.random.default_rng(seed).standard_normal((3, 3)))
    q = q * np.sign(np.diag(rr))
    return q if np.linalg.det(q) > 0 else -q


@pytest.mark.parametrize("strain", LAWS)
@pytest.mark.parametrize("nu", [0.0, 0.5])
def test_energy_nonnegative_and_zero_only_without_strain(strain, nu):
    mem, _ = membrane(strain, nu=nu, T=ANISO, R3=10.0, nc=6, ns=8)  # a zero-strain state exists
    A, B, C = material(mem)
    # w = Ks/2 e'Qe with e = (e11, e22, sqrt2 e12): W >= Ks/2 lmin(Q) sum wq |e|^2
    Q = np.array([[A, nu * C, 0], [nu * C, B, 0], [0, 0, (1 - nu) * C]])
    lmin = np.linalg.eigvalsh(Q)[0]
    assert lmin > 0
    r0 = zero_strain_state(mem)
    # zero at the zero-strain state, its rigid motions, and an isometric fold along a grid line
    fold = r0.copy()
    ic, th = mem.n_chord // 2, 1.1
    x0 = fold[ic, 0, 0]
    dx = fold[ic:, :, 0] - x0
    fold[ic:, :, 0], fold[ic:, :, 2] = x0 + dx * math.cos(th), dx * math.sin(th)
    emax = 32 * U  # strains of these states are round-off (measured <= 6.5 u)
    W_bound = 0.5 * mem.Ks * (A + B + 3 * C) * emax**2 * 4 * mem.chi  # w <= Ks/2 (A+B+3C) emax^2
    assert mem.energy(mem.reference()) > 1e20 * W_bound
    for s in (r0, r0 @ rotation(4).T + [0.3, -2.0, 1.0], fold):
        e11, e22, e12, _ = gauss_strains(mem, s)
        assert np.abs([e11, e22, e12]).max() <= emax
        assert 0.0 <= mem.energy(s) <= W_bound
    rng = np.random.default_rng(5)
    for _ in range(20):
        amp = 10.0 ** rng.uniform(-4, 0)
        s = r0 + amp * mem.h1.min() * rng.standard_normal(r0.shape)
        e11, e22, e12, wq = gauss_strains(mem, s)
        lower = 0.5 * mem.Ks * lmin * wq * np.sum(e11**2 + e22**2 + 2 * e12**2)
        W = mem.energy(s)
        assert lower > 0 and W >= lower * (1 - 1e-12)


@pytest.mark.parametrize("strain", LAWS)
def test_rigid_motion_invariance(strain):
    mem, _ = membrane(strain)
    r = large_state(mem, seed=6)
    W, f = mem.energy(r), mem.force(r)
    Kd = mem.stiffness(r).toarray()
    for seed in (7, 8):
        R = rotation(seed)
        t = np.array([1.5, -0.7, 2.0])
        s = r @ R.T + t
        assert abs(mem.energy(s) - W) <= 256 * U * W
        assert np.abs(mem.force(s) - f @ R.T).max() <= 256 * U * np.abs(f).max()
        # K transforms as R K R' blockwise
        P = np.kron(np.eye(mem.n_dof // 3), R)
        assert np.abs(mem.stiffness(s).toarray() - P @ Kd @ P.T).max() <= 256 * U * np.abs(Kd).max()
    # a translation alone changes nothing at all beyond round-off in the differences
    assert abs(mem.energy(r + [3.0, 0.0, -1.0]) - W) <= 64 * U * W


def test_reference_state_and_constructor():
    mem, case = membrane(nc=4, ns=6, chi=1.5)
    r = mem.reference()
    assert r.shape == (5, 7, 3)
    assert np.array_equal(r[:, 0, 1], np.full(5, -1.5)) and np.array_equal(r[-1, :, 0], np.ones(7))
    assert np.array_equal(mem.alpha2, -mem.alpha2[::-1])
    e_c, e_s = case.prestrain
    same = Membrane(4, 6, 1.5, e_c, e_s, case.nu, case.Ks, case.strain)
    assert same.energy(r) == mem.energy(r)
    # DOF flattening (i*(n_span+1) + j)*3 + k
    x = r.reshape(-1)
    assert x[(3 * 7 + 2) * 3 + 0] == r[3, 2, 0] and x[(3 * 7 + 2) * 3 + 1] == r[3, 2, 1]
    with pytest.raises(ValueError):
        Membrane(4, 6, 1.5, e_c, e_s, case.nu, case.Ks, "hookean")
