"""The fluid: an unsteady vortex lattice on the deformed membrane with a flat trailing wake.

Modules: :mod:`.biot_savart` (numba kernels of segments and ring lattices), :mod:`.geometry`
(rings, collocation points, normals, load transfer), :mod:`.wake` (the committed wake sheet),
:mod:`.lattice` (:class:`VortexLattice`: solve, pressure jump, loads, commit),
:mod:`.jacobians` (linearizations of the loads), :mod:`.prescribed` (fluid loads on a given
motion).
"""

from .lattice import Evaluation, VortexLattice

__all__ = ["Evaluation", "VortexLattice"]
