"""What the two stability engines share: how an eigenvalue and its mode become a table row.

The flat state's engine (:mod:`solver.stability`) and the deflected state's
(:mod:`solver.deflected`) report modes alike: a frequency below FREQ_ZERO / dt counts as zero (a
real eigenvalue), and a mode's spanwise parity is that of its z on the nodes.
"""

from __future__ import annotations

import numpy as np

#: a frequency below this times 1/dt (|arg mu| < FREQ_ZERO) counts as zero (a real eigenvalue)
FREQ_ZERO = 1e-9


def symmetric(z: np.ndarray) -> bool:
    """Spanwise symmetry of a mode shape z(alpha1, alpha2) on the nodes (nc+1, ns+1):
    z(a2) = z(-a2) rather than -z(-a2)."""
    f = z[:, ::-1]
    return bool(np.linalg.norm(z - f) <= np.linalg.norm(z + f))
