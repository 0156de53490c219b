"""Panel geometry of the vortex lattice on the deformed membrane: rings, collocation points,
normals and tangents, and the load transfer back to the nodes.

Conventions (owned by this module)
----------------------------------
* Nondimensional: lengths by the half-chord L.
* Membrane nodes ``r[i, j, :]``, shape (nc+1, ns+1, 3): i chordwise (alpha1 = -1 + 2 i/nc,
  leading edge i = 0, trailing edge i = nc at x = 1), j spanwise (alpha2 = -chi + 2 chi j/ns).
  h1 = 2/nc and h2 = 2 chi/ns are the panel sizes in material coordinates. The surface between
  nodes is the bilinear interpolant.
* Panels / vortex rings are indexed (i, j), i < nc, j < ns, flattened p = i*ns + j.
* Ring (i, j): leading spanwise segment on the quarter line alpha1_i + h1/4, trailing segment on
  alpha1_{i+1} + h1/4, both on the bilinear surface; the last row's trailing segment lies on the
  flat wake plane at (x_TE + h1/4, y_TE, z_TE). Side segments lie on the node lines j, j+1.
* Collocation point of panel (i, j): alpha1_i + 3 h1/4, mid-panel spanwise, on the bilinear
  surface; unit normal n = d1 r x d2 r / |.| there (n = +e_z for the flat membrane). The '+'
  side of the membrane is the side n points to.
* Loads: panel force F_ij = -[p]_ij n_ij A_ij, A_ij = |d1 r x d2 r| h1 h2 at the panel centre,
  distributed to the corner nodes with the collocation weights transposed (1/8 leading,
  3/8 trailing corners; energy consistent), :func:`distribute_to_nodes`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PanelGeometry:
    rings: np.ndarray  # (nc+1, ns+1, 3) ring corner nodes (row nc: on the wake plane)
    collocation: np.ndarray  # (nc, ns, 3)
    normal: np.ndarray  # (nc, ns, 3)
    tau1: np.ndarray  # (nc, ns, 3)
    tau2: np.ndarray  # (nc, ns, 3)
    dc: np.ndarray  # (nc, ns) chordwise panel length |d1 r| h1
    db: np.ndarray  # (nc, ns) spanwise panel length |d2 r| h2
    area: np.ndarray  # (nc, ns)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def at_collocation(f):
    """Bilinear interpolation of node data f (nc+1, ns+1, ...) to the collocation points
    (alpha1_i + 3 h1/4, mid-panel spanwise)."""
    return 0.125 * (f[:-1, :-1] + f[:-1, 1:]) + 0.375 * (f[1:, :-1] + f[1:, 1:])


def panel_geometry(r, h1: float, h2: float) -> PanelGeometry:
    """Vortex-ring nodes, collocation points, normals, tangents, lengths and areas of r."""
    r00, r01, r10, r11 = r[:-1, :-1], r[:-1, 1:], r[1:, :-1], r[1:, 1:]
    rings = np.empty_like(r)
    rings[:-1] = 0.75 * r[:-1] + 0.25 * r[1:]
    rings[-1] = r[-1]
    rings[-1, :, 0] += 0.25 * h1
    colloc = at_collocation(r)
    e1 = 0.5 * (r10 + r11 - r00 - r01)  # = d1 r * h1 (independent of alpha1 on a bilinear patch)
    e2c = 0.25 * (r01 - r00) + 0.75 * (r11 - r10)  # d2 r * h2 at the collocation point
    e2m = 0.5 * (r01 - r00 + r11 - r10)  # d2 r * h2 at the panel centre
    cross = np.cross(e1, e2c)
    dc = np.linalg.norm(e1, axis=-1)
    db = np.linalg.norm(e2c, axis=-1)
    return PanelGeometry(
        rings=rings,
        collocation=colloc,
        normal=_unit(cross),
        tau1=e1 / dc[..., None],
        tau2=e2c / db[..., None],
        dc=dc,
        db=db,
        area=np.linalg.norm(np.cross(e1, e2m), axis=-1),
    )


def flat_nodes(n_chord: int, n_span: int, chi: float) -> np.ndarray:
    """The flat reference lattice r = (alpha1, alpha2, 0), shape (nc+1, ns+1, 3)."""
    r = np.zeros((n_chord + 1, n_span + 1, 3))
    r[..., 0] = np.linspace(-1.0, 1.0, n_chord + 1)[:, None]
    r[..., 1] = np.linspace(-chi, chi, n_span + 1)[None, :]
    return r


#: weights of a panel's corners (leading, trailing) in the collocation-point interpolation and,
#: transposed, in the load transfer (per spanwise side; the two sides share equally)
W_LEAD, W_TRAIL = 0.125, 0.375


def distribute_to_nodes(f_panel):
    """Panel loads (nc, ns, ...) -> node loads (nc+1, ns+1, ...): the transpose of
    :func:`at_collocation` (1/8 to each leading corner, 3/8 to each trailing corner).

    The fluid sees the membrane through the collocation points, so the load goes back through the
    same weights: the power F . v of the discrete load equals that of the panel loads at the
    collocation-point velocities (an energy-consistent transfer). An equal 1/4 split instead let
    a chordwise node-to-node sawtooth draw energy from the flow: a spurious grid-scale flutter of
    FFFF membranes above the divergence threshold (8 x 8 panels, R1 = 1, T0 = 1.25 T0*).
    """
    nc, ns = f_panel.shape[:2]
    out = np.zeros((nc + 1, ns + 1) + f_panel.shape[2:])
    lead, trail = W_LEAD * f_panel, W_TRAIL * f_panel
    out[:-1, :-1] += lead
    out[:-1, 1:] += lead
    out[1:, :-1] += trail
    out[1:, 1:] += trail
    return out

