"""Force kernels and the symplectic (velocity-Verlet / leapfrog) integrator.

Equations of motion of the Core model (paper, eqs. ``eqmottrans``, ``eqmotrot``)
on a supercell, with ``q = (u, w)`` per bead and ``M = diag(m, m, m, I, I, I)``:

    M q'' = f(q),   f_I = -(onsite_b q_I + sum_{e from b} offsite_e q_{J(I, e)})

where ``b`` is the basis index of bead ``I`` and ``J(I, e)`` the bead its contact
``e`` reaches.  The blocks are the crystal's own (``crystal.onsite``,
``crystal.offsite``, from :func:`granphon.contacts.contact_blocks`); nothing is
re-derived here.  Because the supercell repeats the same few 6x6 blocks on every
bead of a basis index, the force is, per basis index, ONE gather of the neighbours'
DOFs through a precomputed index table (n_cells, 1 + C) and ONE dense product
(n_cells, 6 (1 + C)) @ (6 (1 + C), 6), into preallocated buffers (done in row chunks
of about a thousand cells, see :class:`LinearKernel`).

The integrator is velocity Verlet written as a leapfrog in the scaled velocity
``s = dt v``: ``q_{n+1} = q_n + s_{n+1/2}``, ``s_{n+3/2} = s_{n+1/2} + dt^2 M^-1 f(q_{n+1})``
(``dt^2 M^-1`` is folded into the weight matrices), so one step is a gather, a
product and two additions.  The same scheme integrates translations and rotations
(small rotations are additive vectors in the linear model).
"""

from __future__ import annotations

import numpy as np

__all__ = ["LinearKernel", "HertzKernel", "max_stable_step"]


def max_stable_step(omega_max: float) -> float:
    """Largest stable Verlet step ``2 / omega_max`` (s) for the highest angular frequency
    ``omega_max`` (rad/s) of a linear system."""
    return 2.0 / omega_max


class LinearKernel:
    """``out = scale * M^-1 f(q)`` for the linear model on a :class:`LayeredSupercell`.

    Parameters
    ----------
    supercell : LayeredSupercell
    scale : float
        Factor folded into the weights (``dt^2`` in s^2 for the leapfrog, 1 for plain
        accelerations in m/s^2 and rad/s^2).
    blocks : (ndarray (n, 6, 6), ndarray (E, 6, 6)), optional
        Other real-space blocks of the crystal's contact list to apply instead of the
        force constants, e.g. its dashpots ``(damping_onsite, damping_offsite)``
        (:mod:`granphon.simulate.damped`).
    """

    def __init__(self, supercell, scale: float = 1.0, blocks: tuple | None = None):
        cr = supercell.crystal
        onsite, offsite = (cr.onsite, cr.offsite) if blocks is None else blocks
        self.n_basis = cr.n_beads
        self.n_cells = supercell.n_cells
        self.n_beads = supercell.n_beads
        minv = 1.0 / cr.mass_vector.reshape(-1, 6)
        self.index, self.weights, self.buffers, self.acc = [], [], [], []
        self.chunks = []
        for b in range(self.n_basis):
            ids = supercell.contact_ids[b]
            blocks = np.concatenate([onsite[b][None], offsite[ids]], 0)  # (1+C, 6, 6)
            # row-vector form: f_row = -sum_c q_c @ H_c^T
            W = -np.ascontiguousarray(blocks.transpose(0, 2, 1)).reshape(-1, 6)
            self.weights.append(W * (scale * minv[b])[None, :])
            self.index.append(np.ascontiguousarray(supercell.neighbours[b]))
            self.buffers.append(np.empty((self.n_cells, len(ids) + 1, 6)))
            self.acc.append(np.empty((self.n_cells, 6)))
            # Row chunks: a skinny (rows, 6 (1+C)) @ (6 (1+C), 6) product is fastest on one
            # thread (a multi-threaded BLAS loses time to synchronisation, badly so on a
            # busy machine) and a chunk of the gather buffer stays in cache.
            rows = int(max(64, min(1024, 2**19 // W.size)))
            self.chunks.append(
                [
                    (
                        self.index[b][i : i + rows],
                        self.buffers[b][i : i + rows],
                        self.buffers[b][i : i + rows].reshape(-1, W.shape[0]),
                        self.acc[b][i : i + rows],
                    )
                    for i in range(0, self.n_cells, rows)
                ]
            )
        if self.n_basis == 1:
            self.acc[0] = None

    def __call__(self, q: np.ndarray, out: np.ndarray) -> np.ndarray:
        """``q`` (N, 6) C-contiguous -> ``out`` (N, 6) (overwritten)."""
        if self.n_basis == 1:
            W = self.weights[0]
            rows = 0
            take, matmul = q.take, np.matmul
            for idx, buf, flat, _ in self.chunks[0]:
                take(idx, axis=0, out=buf, mode="clip")
                matmul(flat, W, out=out[rows : rows + len(idx)])
                rows += len(idx)
            return out
        out3 = out.reshape(self.n_cells, self.n_basis, 6)
        for b in range(self.n_basis):
            W = self.weights[b]
            for idx, buf, flat, acc in self.chunks[b]:
                np.take(q, idx, axis=0, out=buf, mode="clip")
                np.matmul(flat, W, out=acc)
            out3[:, b, :] = self.acc[b]
        return out

    def stepper(self, q: np.ndarray, s: np.ndarray, a: np.ndarray):
        """A function doing one leapfrog step in place: ``q += s``, ``a = kernel(q)``,
        ``s += a`` (``s = dt v`` and ``a = dt^2 M^-1 f`` when ``scale = dt^2``); for
        one-bead cells the kick is fused into the chunk loop while the chunk is in cache."""
        if self.n_basis != 1 or type(self) is not LinearKernel:

            def step():
                np.add(q, s, out=q)
                self(q, a)
                np.add(s, a, out=s)

            return step
        W = self.weights[0]
        parts, rows = [], 0
        for idx, buf, flat, _ in self.chunks[0]:
            n = len(idx)
            parts.append((idx, buf, flat, a[rows : rows + n], s[rows : rows + n]))
            rows += n
        take, matmul, add = q.take, np.matmul, np.add

        def step():
            add(q, s, out=q)
            for idx, buf, flat, a_c, s_c in parts:
                take(idx, axis=0, out=buf, mode="clip")
                matmul(flat, W, out=a_c)
                add(s_c, a_c, out=s_c)

        return step


class HertzKernel(LinearKernel):
    """The linear kernel with the normal contact force replaced by Hertz's law.

    For a contact with unit normal ``n`` (from the bead to its partner), the change of
    overlap is ``x = -n . (u_partner - u_bead)`` and the normal force on the bead,
    counted from the static pre-load ``F0``, is ``-n (F_H(delta_0 + x) - F0)`` with
    ``F_H(delta) = 4/3 E* sqrt(R*) delta^(3/2)`` (zero for ``delta < 0``: the contact
    opens) instead of the linear ``-n k_n x``.  The sliding spring ``k_s`` and the
    rolling/twisting springs stay those of the linearisation; rotations stay small
    (additive), and the normal force has no moment about the bead centre, so only
    translations get the correction

        f_corr = -sum_e n_e (F_H(delta_0 + x_e) - F0 - k_n x_e).

    Parameters
    ----------
    supercell : LayeredSupercell
    hertz : HertzMindlin
        The law whose linearisation the crystal's contacts are.
    scale : float
        As in :class:`LinearKernel`.
    """

    def __init__(self, supercell, hertz, scale: float = 1.0):
        super().__init__(supercell, scale)
        cr = supercell.crystal
        con = cr.contacts
        self.normals, self.params, self.cscale = [], [], []
        minv = 1.0 / cr.mass[np.arange(self.n_basis)]
        for b in range(self.n_basis):
            ids = supercell.contact_ids[b]
            # equal beads of the same basis diameter (HertzMindlin.normal_force_at)
            diam = 4.0 * con.r_i[ids] * con.r_j[ids] / (con.r_i[ids] + con.r_j[ids])  # 4 R*
            delta0 = np.array(
                [
                    hertz.overlap(2 * ri, 2 * rj)
                    for ri, rj in zip(con.r_i[ids], con.r_j[ids], strict=True)
                ]
            )
            self.normals.append(np.ascontiguousarray(con.normal[ids]))
            self.params.append((delta0, con.k_n[ids], diam))
            self.cscale.append(-scale * minv[b])
        self.hertz = hertz
        self.x = [np.empty((self.n_cells, len(ids))) for ids in supercell.contact_ids]
        # x = buf_flat @ Nmat: +n_c . u_bead - n_c . u_partner(c), one product per basis
        self.nmat = []
        for b, ids in enumerate(supercell.contact_ids):
            C = len(ids)
            Nm = np.zeros((6 * (1 + C), C))
            for c in range(C):
                Nm[0:3, c] = self.normals[b][c]
                Nm[6 * (1 + c) : 6 * (1 + c) + 3, c] = -self.normals[b][c]
            self.nmat.append(Nm)
        self.corr = np.empty((self.n_cells, 3))

    def overlap_change(self, b: int, buf: np.ndarray, out: np.ndarray) -> np.ndarray:
        """``x_e = -n_e . (u_partner - u_bead)`` (m), shape (n_cells, C_b)."""
        np.matmul(buf.reshape(len(buf), -1), self.nmat[b], out=out)
        return out

    def correction_force(self, b: int, x: np.ndarray) -> np.ndarray:
        """``F_H(delta_0 + x) - F0 - k_n x`` (N) per contact, shape (n_cells, C_b)."""
        delta0, k_n, diam = self.params[b]
        F = self.hertz.normal_force_at(delta0 + x, diam)
        F0 = self.hertz.normal_force_at(delta0, diam)
        return F - F0 - k_n * x

    def correction_energy(self, b: int, x: np.ndarray) -> np.ndarray:
        """Hertz energy minus its quadratic part (J) of each directed contact, shape
        (n_cells, C_b): ``U_H(delta_0 + x) - U_H(delta_0) - F0 x - k_n x^2 / 2`` with
        ``U_H(delta) = 2/5 delta F_H(delta)``; every contact is seen from both beads, so
        the energy of the packing is half the sum."""
        delta0, k_n, diam = self.params[b]
        d1 = np.clip(delta0 + x, 0.0, None)
        F1 = self.hertz.normal_force_at(d1, diam)
        F0 = self.hertz.normal_force_at(delta0, diam)
        return 0.4 * d1 * F1 - 0.4 * delta0 * F0 - F0 * x - 0.5 * k_n * x**2

    def __call__(self, q: np.ndarray, out: np.ndarray) -> np.ndarray:
        super().__call__(q, out)
        out3 = out.reshape(self.n_cells, self.n_basis, 6)
        for b in range(self.n_basis):
            x = self.overlap_change(b, self.buffers[b], self.x[b])
            c = self.correction_force(b, x)
            np.matmul(c, self.normals[b], out=self.corr)
            out3[:, b, :3] += self.cscale[b] * self.corr
        return out
