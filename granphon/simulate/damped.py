"""Dashpots in the time domain: the leapfrog with velocity-dependent contact forces.

With damped contacts (:mod:`granphon.damping`) the equations of motion are
``M q'' = f(q) - C q'`` with ``C`` the crystal's dashpot blocks
(``crystal.damping_onsite``, ``crystal.damping_offsite``, the same kinematics as the
springs), applied by the same gather-and-product kernel as the force constants
(:class:`~granphon.simulate.integrate.LinearKernel` with ``blocks``).  The leapfrog
of :mod:`granphon.simulate.integrate` (``s = dt v``, ``a = dt^2 M^-1 f``) takes the
damping force at the synchronous velocity ``v_{n+1} = (s_{n+1/2} + s_{n+3/2}) /
(2 dt)``, which is implicit; one predictor step makes it explicit:

    s* = s + a_K + c(s),   a = a_K + c((s + s*) / 2),   s += a,

with ``a_K = dt^2 M^-1 f(q_{n+1})`` and ``c(x) = -dt M^-1 C x``.  The scheme is of
second order (the damping force is centred in time), conditionally stable like the
Verlet step for ``dt gamma << 1``.  The lossless leapfrog is untouched: this path is
taken only for crystals with :attr:`~granphon.GranularCrystal.damped`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .integrate import LinearKernel

if TYPE_CHECKING:
    from .supercell import LayeredSupercell

__all__ = ["DampedKernel"]


class DampedKernel:
    """An elastic kernel plus the crystal's dashpots (module docstring).

    Parameters
    ----------
    elastic : LinearKernel
        The kernel of the elastic forces (linear or Hertz), with ``scale = dt^2``.
    supercell : LayeredSupercell
        The supercell integrated (its crystal's dashpot blocks are read).
    dt : float
        Integration step, s.
    """

    def __init__(self, elastic: LinearKernel, supercell: LayeredSupercell, dt: float):
        cr = supercell.crystal
        self.elastic = elastic
        self.damping = LinearKernel(supercell, dt, (cr.damping_onsite, cr.damping_offsite))
        self.dt = dt
        shape = (supercell.n_beads, 6)
        self._c, self._mid = np.empty(shape), np.empty(shape)

    def __call__(self, q: np.ndarray, out: np.ndarray) -> np.ndarray:
        """The elastic kick ``dt^2 M^-1 f(q)`` (m, rad), as the elastic kernel."""
        return self.elastic(q, out)

    def kick(self, s: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Add the centred damping kick to the elastic kick ``a`` (in place), given the
        scaled velocity ``s = dt v_{n+1/2}`` (module docstring)."""
        c, mid = self._c, self._mid
        self.damping(s, c)  # predictor: c(s)
        np.add(a, c, out=mid)
        mid *= 0.5
        mid += s  # (s + s*) / 2
        self.damping(mid, c)
        a += c
        return a

    def start(self, q0: np.ndarray, v0: np.ndarray) -> np.ndarray:
        """The leapfrog state ``(q_0, s_{1/2}, a_0)`` (3, N, 6) from ``q0`` (m, rad) and
        ``v0`` (m/s, rad/s): ``a_0`` includes the damping kick at ``v0``."""
        state = np.zeros((3, *q0.shape))
        q, s, a = state
        q[...] = q0
        self.elastic(q, a)
        self.damping(np.ascontiguousarray(self.dt * v0), self._c)
        a += self._c
        s[...] = self.dt * v0 + 0.5 * a
        return state

    def stepper(self, q: np.ndarray, s: np.ndarray, a: np.ndarray):
        """A function doing one damped leapfrog step in place (``a`` holds the total
        kick, so that the recorder's ``v_n = (s - a/2)/dt`` is the synchronous
        velocity)."""
        elastic = self.elastic

        def step():
            np.add(q, s, out=q)
            elastic(q, a)
            self.kick(s, a)
            np.add(s, a, out=s)

        return step
