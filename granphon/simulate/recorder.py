"""The samples of a leapfrog run: layer averages and energies.

The integrator (:mod:`granphon.simulate.integrate`) keeps its state as one array
``state`` of shape (3, N, 6): the displacements and rotations ``q_n`` (m, rad), the
scaled velocity ``s = dt v_{n+1/2}`` (m, rad) and the scaled acceleration
``a = dt^2 M^-1 f(q_n)`` (m, rad) side by side.  A :class:`Recorder` reads that
array at every sample without copying it: one 2D product averages all three over
the layers (:class:`LayerMeans`) and one 2D product gives every mass-weighted dot
product the energies need; the synchronous velocity ``v_n = (s - a/2) / dt`` is
linear in ``s`` and ``a`` and is averaged and squared without being formed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .integrate import HertzKernel, LinearKernel
from .result import EnergyHistory

if TYPE_CHECKING:
    from .supercell import LayeredSupercell

__all__ = ["LayerMeans", "Recorder"]


class LayerMeans:
    """Per-layer means of per-bead values on a :class:`LayeredSupercell`.

    ``means(x, out)`` writes the means of ``x`` (..., N, 6) over the beads of each
    layer into ``out`` (..., n_layers, 6) and returns it.  When the layers are
    contiguous blocks of equal size (one-bead lattices) this is ONE small 2D product
    ``(rows, per_layer * 6) @ (per_layer * 6, 6)``; otherwise a sparse averaging
    matrix per leading index.
    """

    def __init__(self, sc: LayeredSupercell):
        counts = sc.beads_per_layer
        per = int(counts[0])
        self._per = per
        self._matrix = None
        self._sparse = None
        if np.all(counts == per) and np.array_equal(sc.layer, np.arange(sc.n_beads) // per):
            self._matrix = np.tile(np.eye(6), (per, 1)) / per  # (per * 6, 6)
        else:
            import scipy.sparse as sp

            self._sparse = sp.csr_array(
                (1.0 / counts[sc.layer], (sc.layer, np.arange(sc.n_beads))),
                shape=(sc.n_layers, sc.n_beads),
            )

    def __call__(self, x: np.ndarray, out: np.ndarray) -> np.ndarray:
        """``x`` (..., N, 6) C-contiguous -> ``out`` (..., n_layers, 6) (overwritten)."""
        if self._matrix is not None:
            np.matmul(x.reshape(-1, self._per * 6), self._matrix, out=out.reshape(-1, 6))
            return out
        for i in np.ndindex(x.shape[:-2]):
            out[i] = self._sparse @ x[i]
        return out


class Recorder:
    """Layer averages and energies of a leapfrog run, sample by sample.

    Parameters
    ----------
    sc : LayeredSupercell
        The supercell integrated.
    n_samples : int
        Number of samples to hold.
    dt : float
        Integration step, s.
    state : ndarray (3, N, 6)
        The integrator's ``(q, s, a)`` (module docstring), read in place at every
        :meth:`record`.
    hertz : HertzKernel or LinearKernel, optional
        The nonlinear kernel when the run integrates Hertz's law: the potential energy
        then adds its correction energy, and :attr:`shadow` is NaN.  For a damped run
        (``a`` then holds the damping kick too, :mod:`granphon.simulate.damped`) the
        elastic kernel: the potential energy is computed from ``q`` alone.

    Attributes
    ----------
    layer_q : ndarray (n_samples, n_layers, 6)
        Layer means of ``(u, w)``, m and rad.
    layer_v : ndarray (n_samples, n_layers, 6)
        Layer means of the synchronous ``(du/dt, dw/dt)``, m/s and rad/s.
    kinetic, potential, shadow : ndarray (n_samples,)
        Energies, J (see :class:`~granphon.simulate.EnergyHistory`).
    """

    def __init__(
        self,
        sc: LayeredSupercell,
        n_samples: int,
        dt: float,
        state: np.ndarray,
        hertz: HertzKernel | None = None,
    ):
        n_layers = sc.n_layers
        self.dt = dt
        self.state = state
        self.layer_q = np.empty((n_samples, n_layers, 6))
        self.layer_v = np.empty((n_samples, n_layers, 6))
        self.kinetic = np.empty(n_samples)
        self.potential = np.empty(n_samples)
        self.shadow = np.empty(n_samples)
        self._means = LayerMeans(sc)
        self._layers = np.empty((3, n_layers, 6))
        self._flat = state.reshape(3, -1)
        self._mass = np.ascontiguousarray(sc.mass_vector).reshape(-1)
        self._weighted = np.empty((2, self._flat.shape[1]))
        self._gram = np.empty((2, 3))
        self._hertz = hertz
        if hertz is not None:
            self._linear = LinearKernel(sc, scale=dt**2)
            self._a_linear = np.empty(state.shape[1:])

    def record(self, n: int) -> float:
        """Store sample ``n`` of the current state; returns its kinetic energy (J)."""
        dt = self.dt
        lay = self._means(self.state, self._layers)
        self.layer_q[n] = lay[0]
        v = self.layer_v[n]
        np.multiply(lay[2], -0.5, out=v)
        v += lay[1]
        v /= dt
        # sum M x y for x in (s, a), y in (q, s, a): one product
        flat, gram = self._flat, self._gram
        np.matmul(np.multiply(flat[1:], self._mass, out=self._weighted), flat.T, out=gram)
        (_, ss, sa), (qa, _, aa) = gram.tolist()
        dt2 = dt * dt
        kinetic = 0.5 * (ss - sa + 0.25 * aa) / dt2
        self.kinetic[n] = kinetic
        if self._hertz is None:
            potential = -0.5 * qa / dt2
            self.potential[n] = potential
            # 1/2 v_{n-1/2} M v_{n+1/2} with dt v_{n-1/2} = s - a
            self.shadow[n] = 0.5 * (ss - sa) / dt2 + potential
        else:
            self.potential[n] = self._hertz_potential()
            self.shadow[n] = np.nan
        return kinetic

    def _hertz_potential(self) -> float:
        """``1/2 q . K q`` plus the Hertz correction energy of every contact (J)."""
        q = self.state[0]
        lin, hertz = self._linear, self._hertz
        lin(q, self._a_linear)
        # einsum, not np.dot: a multi-threaded BLAS ddot is slow on a busy machine
        qa = float(np.einsum("i,i->", self._mass * self._a_linear.reshape(-1), q.reshape(-1)))
        e = -0.5 * qa / self.dt**2
        for b in range(hertz.n_basis if isinstance(hertz, HertzKernel) else 0):
            x = hertz.overlap_change(b, lin.buffers[b], hertz.x[b])
            e += 0.5 * float(np.sum(hertz.correction_energy(b, x)))
        return e

    def energy_history(self, time: np.ndarray) -> EnergyHistory:
        """The recorded energies (J) at the sample times ``time`` (s, (n_samples,))."""
        kin, pot = self.kinetic, self.potential
        return EnergyHistory(time, kin, pot, kin + pot, self.shadow)
