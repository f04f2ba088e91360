"""The per-layer components of a LAMMPS run, and the names that select them.

LAMMPS samples the Cartesian components :data:`COMPONENTS`; kicks and signals may also
be named in the simulation's vocabulary :data:`granphon.simulate.EXCITATIONS`
(``L T T2 R RT``, relative to the propagation axis and the supercell's transverse
axes), which :func:`resolve_component` turns into the Cartesian component.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...errors import GranphonError
from ...simulate import EXCITATIONS, resolve_excitation

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["COMPONENTS", "ALONG_X", "resolve_component"]

#: Per-layer values written by the run, in the order of the samples file: the
#: Cartesian velocity (m/s) and angular velocity (rad/s) components.
COMPONENTS = ("vx", "vy", "vz", "wx", "wy", "wz")

#: The frame ``(l, t1, t2)`` of propagation along x, the default of :func:`resolve_component`.
ALONG_X = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def resolve_component(name: str, frame: ArrayLike = ALONG_X) -> str:
    """The LAMMPS component (one of :data:`COMPONENTS`) a kick or signal name means.

    Parameters
    ----------
    name : str
        A component ``vx vy vz wx wy wz``, or a name of the simulation's vocabulary
        :data:`granphon.simulate.EXCITATIONS` (``L T T2 R RT``, case-insensitive).
    frame : array_like, shape (3, 3)
        Unit rows ``l, t1, t2``: the propagation axis and the supercell's transverse
        axes (:attr:`LammpsJob.frame`); default propagation along x (``L`` = vx,
        ``T`` = vy, ``T2`` = vz, ``R`` = wx, ``RT`` = wz).  A name resolves to the box
        axis its kick lies along, up to sign (a flipped kick has the same spectrum).

    Raises
    ------
    GranphonError
        An unknown name, or a kick that does not lie along a box axis.
    """
    if name in COMPONENTS:
        return name
    try:
        exc = resolve_excitation(name)
    except GranphonError:
        raise GranphonError(
            f"unknown excitation {name!r}: choose one of {', '.join(COMPONENTS)} (velocity or "
            f"angular velocity component of layer 0) or one of {', '.join(EXCITATIONS)} "
            "(granphon.simulate.EXCITATIONS, in the frame of the propagation axis)"
        ) from None
    kick = exc.vector(frame)
    i = int(np.argmax(np.abs(kick)))
    if abs(abs(kick[i]) - 1.0) > 1e-9:
        raise GranphonError(
            f"excitation {exc.name!r} ({exc.meaning}) lies along {np.round(kick, 6).tolist()} "
            f"in this box, not along a box axis: name the component ({', '.join(COMPONENTS)})"
        )
    return COMPONENTS[i]
