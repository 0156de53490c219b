"""Membrane flutter in 3-D inviscid flow: an extensible membrane coupled to an unsteady vortex lattice.

Public entry points: :class:`Case` (one simulation) and :func:`simulate` (run it).
"""

__version__ = "0.8.0"

from .case import Case  # noqa: E402
from .simulation import simulate  # noqa: E402

__all__ = ["Case", "simulate", "__version__"]
