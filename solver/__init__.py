"""Membrane flutter in 3-D inviscid flow: an extensible membrane coupled to an unsteady vortex lattice.

Public entry points: :class:`Case` (one simulation) and :func:`simulate` (run it).
"""

from ._version import __version__
from .case import Case
from .simulation import simulate

__all__ = ["Case", "simulate", "__version__"]
