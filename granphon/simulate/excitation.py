"""The excitation vocabulary and the initial state of a wave-propagation run.

One table, :data:`EXCITATIONS`, names the kicks that granphon's simulation
(:func:`granphon.simulate.wave_propagation`) and the LAMMPS export
(:mod:`granphon.lammps`) understand.  Each name is a velocity (``kind =
"translation"``) or an angular velocity (``kind = "rotation"``) given to every bead
of one layer, along one axis of the propagation frame: ``"l"`` the propagation
direction, ``"t1"`` and ``"t2"`` the first and second transverse axes
(:attr:`LayeredSupercell.transverse`; ``y`` and ``z`` for propagation along ``x``):

======  ===========  =====  ============================================  ===========
name    kind         axis   meaning                                       along x
======  ===========  =====  ============================================  ===========
``L``   translation  l      velocity along the propagation direction      ``vx``
``T``   translation  t1     velocity along the first transverse axis      ``vy``
``T2``  translation  t2     velocity along the second transverse axis     ``vz``
``R``   rotation     l      angular velocity about the propagation axis   ``wx``
``RT``  rotation     t2     angular velocity about the second transverse  ``wz``
======  ===========  =====  ============================================  ===========

API (small and stable):

- :data:`EXCITATIONS`: ``dict`` name -> :class:`Excitation`;
- :func:`resolve_excitation` ``(name) -> Excitation``: validates a name
  (case-insensitive) and raises :class:`~granphon.errors.GranphonError` naming the
  valid ones otherwise;
- :meth:`Excitation.index`: position ``0..5`` of the kicked component in
  ``(v_l, v_t1, v_t2, w_l, w_t1, w_t2)`` (LAMMPS along ``x``:
  ``("vx", "vy", "vz", "wx", "wy", "wz")[exc.index]``);
- :meth:`Excitation.vector` ``(frame) -> ndarray (6,)``: the unit kick in Cartesian
  ``(v_x, v_y, v_z, w_x, w_y, w_z)`` for a frame ``(l, t1, t2)``.

The simulation also takes an :class:`InitialState` (any displacements and
velocities); :func:`initial_state` turns either into per-bead arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GranphonError
from .timestep import supercell_omega_max

if TYPE_CHECKING:
    from .supercell import LayeredSupercell

__all__ = ["Excitation", "EXCITATIONS", "resolve_excitation", "InitialState", "initial_state"]

_AXES = ("l", "t1", "t2")


@dataclass(frozen=True)
class Excitation:
    """One kick of the vocabulary :data:`EXCITATIONS`.

    Attributes
    ----------
    name : str
        ``"L"``, ``"T"``, ``"T2"``, ``"R"`` or ``"RT"``.
    kind : {"translation", "rotation"}
        A velocity (m/s) or an angular velocity (rad/s).
    axis : {"l", "t1", "t2"}
        Along the propagation direction or the first/second transverse axis.
    meaning : str
        One line for messages and help texts.
    """

    name: str
    kind: str
    axis: str
    meaning: str

    @property
    def rotational(self) -> bool:
        """True for an angular-velocity kick."""
        return self.kind == "rotation"

    @property
    def index(self) -> int:
        """Position 0..5 of the kicked component in ``(v_l, v_t1, v_t2, w_l, w_t1, w_t2)``."""
        return 3 * self.rotational + _AXES.index(self.axis)

    def vector(self, frame: ArrayLike) -> np.ndarray:
        """The unit kick in Cartesian ``(v_x, v_y, v_z, w_x, w_y, w_z)``, shape (6,).

        Parameters
        ----------
        frame : array (3, 3)
            Unit rows ``l``, ``t1``, ``t2`` (propagation direction, transverse axes).
        """
        out = np.zeros(6)
        i = 3 * self.rotational
        out[i : i + 3] = np.asarray(frame, float).reshape(3, 3)[_AXES.index(self.axis)]
        return out


#: The kicks granphon's simulation and its LAMMPS export understand (module docstring).
EXCITATIONS: dict[str, Excitation] = {
    e.name: e
    for e in (
        Excitation("L", "translation", "l", "velocity along the propagation direction"),
        Excitation("T", "translation", "t1", "velocity along the first transverse axis"),
        Excitation("T2", "translation", "t2", "velocity along the second transverse axis"),
        Excitation("R", "rotation", "l", "angular velocity about the propagation direction"),
        Excitation("RT", "rotation", "t2", "angular velocity about the second transverse axis"),
    )
}


def resolve_excitation(name: str) -> Excitation:
    """The :class:`Excitation` called ``name`` (case-insensitive), or a GranphonError.

    Raises
    ------
    GranphonError
        ``name`` is not a string of :data:`EXCITATIONS`; the message lists them.
    """
    exc = EXCITATIONS.get(name.upper()) if isinstance(name, str) else None
    if exc is None:
        valid = ", ".join(f"{e.name!r} ({e.meaning})" for e in EXCITATIONS.values())
        raise GranphonError(f"unknown excitation {name!r}: use one of {valid}")
    return exc


@dataclass(frozen=True)
class InitialState:
    """A user-given initial state of the supercell.

    Attributes
    ----------
    displacement : array (N, 6) or (n_layers, 6), optional
        ``(u_x, u_y, u_z, w_x, w_y, w_z)`` per bead (m, rad), or per layer (applied to
        every bead of the layer).  Bead order and layers: :func:`layered_supercell`.
    velocity : array (N, 6) or (n_layers, 6), optional
        Velocities and angular velocities (m/s, rad/s), same layouts.
    """

    displacement: np.ndarray | None = None
    velocity: np.ndarray | None = None


def check_excitation(excitation: str | InitialState) -> Excitation | InitialState:
    """``excitation`` as an :class:`Excitation` or the :class:`InitialState` itself."""
    if isinstance(excitation, InitialState):
        return excitation
    try:
        return resolve_excitation(excitation)
    except GranphonError as err:
        raise GranphonError(f"{err}, or a granphon.simulate.InitialState") from None


def _per_bead(arr: ArrayLike | None, sc: LayeredSupercell, name: str) -> np.ndarray:
    if arr is None:
        return np.zeros((sc.n_beads, 6))
    a = np.asarray(arr, float)
    if a.shape == (sc.n_layers, 6):
        a = a[sc.layer]
    if a.shape != (sc.n_beads, 6):
        raise GranphonError(
            f"initial {name} must have shape (n_beads, 6) = {(sc.n_beads, 6)} or (n_layers, 6) "
            f"= {(sc.n_layers, 6)} (SI: m and rad, or m/s and rad/s), got {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise GranphonError(f"initial {name} contains NaN or infinite values")
    return np.ascontiguousarray(a)


def _frame(sc: LayeredSupercell, polarization: ArrayLike | None) -> np.ndarray:
    """Rows ``l``, ``t1``, ``t2``; ``t1`` replaced by ``polarization`` (projected)."""
    d = sc.direction
    if polarization is None:
        return np.array([d, *sc.transverse])
    t = np.asarray(polarization, float)
    if t.shape != (3,) or not np.all(np.isfinite(t)) or np.linalg.norm(t) == 0:
        raise GranphonError(f"polarization must be a non-zero 3-vector, got {polarization!r}")
    t = t - (t @ d) * d
    if np.linalg.norm(t) < 1e-9:
        raise GranphonError(
            "polarization is parallel to the propagation direction: a T excitation needs "
            "a transverse vector (or use excitation='L')"
        )
    t = t / np.linalg.norm(t)
    return np.array([d, t, np.cross(d, t)])


def initial_state(
    excitation: str | InitialState,
    sc: LayeredSupercell,
    amplitude: float = 1e-5,
    polarization: ArrayLike | None = None,
    omega_max: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Initial displacements and velocities of every bead for an excitation.

    The second layer (``sc.layer == 1``, the paper's) gets the kick: a translation
    (``"L"``, ``"T"``, ``"T2"``) the velocity ``amplitude`` (m/s) along its axis; a
    rotation (``"R"``, ``"RT"``) the angular velocity ``amplitude / r`` (rad/s, ``r``
    the bead radius: the contact-point speed equals ``amplitude``) and the rotation
    angle ``amplitude / (r omega_max)`` (rad, a comparable spectral weight) about it.

    Parameters
    ----------
    excitation : str or InitialState
        A name of :data:`EXCITATIONS` or the full initial state.
    sc : LayeredSupercell
        The supercell.
    amplitude : float
        Kick velocity, m/s.
    polarization : array (3,), optional
        Replaces the first transverse axis ``t1`` (projected perpendicular to the
        propagation direction; ``t2 = l x t1`` follows): the direction of ``"T"``.
    omega_max : float, optional
        Highest angular frequency, rad/s (rotations); default the supercell's.

    Returns
    -------
    q0 : ndarray (N, 6)
        Displacements and rotations, m and rad.
    v0 : ndarray (N, 6)
        Velocities and angular velocities, m/s and rad/s.
    """
    exc = check_excitation(excitation)
    if isinstance(exc, InitialState):
        return (
            _per_bead(exc.displacement, sc, "displacement"),
            _per_bead(exc.velocity, sc, "velocity"),
        )
    q0 = np.zeros((sc.n_beads, 6))
    v0 = np.zeros((sc.n_beads, 6))
    excited = sc.layer == 1  # the paper's "second layer"
    kick = exc.vector(_frame(sc, polarization if exc.name == "T" else None))
    if not exc.rotational:
        v0[excited] = amplitude * kick
        return q0, v0
    if omega_max is None:
        omega_max = supercell_omega_max(sc)
    radius = sc.crystal.diameter[sc.basis[excited]][:, None] / 2
    spin = amplitude / radius  # rad/s, the contact-point speed equals the amplitude
    v0[excited] = spin * kick
    q0[excited] = spin / omega_max * kick  # rad; comparable spectral weight
    return q0, v0
