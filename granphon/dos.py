"""Density of states of a granular crystal, split into translational and rotational parts.

The DOS per cell is

    g(omega) = (1 / N_k) sum_k sum_nu delta(omega - omega_nu(k)),

with ``omega_nu(k)`` the plane-wave solutions of the equations of motion (paper,
eqs. ``eqmottrans``, ``eqmotrot``) from :meth:`GranularCrystal.modes`,
normalised so that ``int_0^inf g d omega = 6 n`` (``n`` beads per cell), sampled
on a Gamma-centred ``n1 x n2 x n3`` mesh of the first Brillouin zone.  Each mode
is split by its kinetic-energy weights (:attr:`granphon.dynamics.Modes.translational`):
``g = g_T + g_R`` with ``g_T`` weighting every mode by its translational fraction
``sum_b |e_u|^2`` and ``g_R`` by its rotational fraction ``sum_b |e_w|^2``.

Symmetry: the mesh is reduced to irreducible points with spglib's
``get_ir_reciprocal_mesh`` on the diameter-scaled cell
(:func:`granphon.spacegroup.irreducible_mesh`, re-exported here).  Rotations of the
beads are axial vectors while spglib's point group acts on polar ones, but ``omega(S k) =
omega(k)`` for every operation ``S`` of the packing's space group, and the
translational/rotational weights are invariant too (``|det S| = 1``), so the
irreducible mesh gives exactly the full-mesh DOS (tested).

Broadening: ``"gaussian"`` (normal distribution of width ``sigma``, reflected at
``omega = 0`` so that no weight is lost below zero and the integral stays ``6 n``)
or ``"histogram"`` (bins of the frequency grid, exact integral).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .errors import GranphonError, check_int
from .spacegroup import as_mesh, grid_kpoints, irreducible_mesh
from .units import convert_frequency, frequency_factor

if TYPE_CHECKING:
    from .crystal import GranularCrystal

__all__ = ["DensityOfStates", "density_of_states", "irreducible_mesh", "mesh_kpoints"]

#: Above this many k-points a progress bar is shown by default.
PROGRESS_THRESHOLD = 20_000


@dataclass
class DensityOfStates:
    """DOS of a crystal on a frequency grid (per cell, per rad/s).

    Attributes
    ----------
    omega : ndarray (M,)
        Angular-frequency grid, rad/s (uniform, from 0).
    total, translational, rotational : ndarray (M,)
        DOS in states per (rad/s) per cell; ``total = translational + rotational``
        and ``int total d omega = 6 n``.
    mesh : tuple of int
        k-mesh ``(n1, n2, n3)`` (Gamma-centred).
    sigma : float
        Gaussian width, rad/s (bin width for the histogram method).
    method : str
        ``"gaussian"`` or ``"histogram"``.
    n_kpoints, n_irreducible : int
        Points of the full mesh and irreducible points actually diagonalised.
    n_beads : int
        Beads per cell.
    frequencies : ndarray (n_irreducible, 6n)
        Sampled angular frequencies (rad/s), with ``weights`` (n_irreducible,)
        (multiplicities, summing to ``n_kpoints``) and ``translational_weight``
        (n_irreducible, 6n), for re-broadening.
    """

    omega: np.ndarray
    total: np.ndarray
    translational: np.ndarray
    rotational: np.ndarray
    mesh: tuple
    sigma: float
    method: str
    n_kpoints: int
    n_irreducible: int
    n_beads: int
    frequencies: np.ndarray = field(repr=False)
    weights: np.ndarray = field(repr=False)
    translational_weight: np.ndarray = field(repr=False)

    def __repr__(self) -> str:
        return (
            f"DensityOfStates({self.method}, mesh {tuple(self.mesh)} ({self.n_kpoints} k, "
            f"{self.n_irreducible} irreducible), {self.n_beads} bead(s), {len(self.omega)} "
            f"omega from 0 to {self.omega[-1]:.4g} rad/s, sigma {self.sigma:.4g} rad/s, "
            f"states/(rad/s)/cell, integral {self.integral():.6g})"
        )

    def integral(self, part: str = "total") -> float:
        """``int g d omega`` of ``part`` ("total", "translational", "rotational"): the
        trapezoidal rule for the Gaussian, the bin sum for the histogram (``6 n`` for the
        total)."""
        if part not in ("total", "translational", "rotational"):
            raise GranphonError(
                f"unknown DOS part {part!r}: use 'total', 'translational' or 'rotational'"
            )
        values = getattr(self, part)
        if self.method == "histogram":  # bins centred on the grid points
            return float(np.sum(values) * (self.omega[1] - self.omega[0]))
        return float(np.trapezoid(values, self.omega))

    def evaluate(self, omega: ArrayLike, part: str = "total") -> np.ndarray:
        """Re-broaden the sampled modes at arbitrary angular frequencies ``omega`` (rad/s)
        with this DOS's method and width; states per (rad/s) per cell."""
        self.integral(part)  # validates the name
        omega = np.asarray(omega, float)
        if not np.all(np.isfinite(omega)):
            raise GranphonError("omega must be finite angular frequencies (rad/s)")
        if self.method == "histogram":
            return np.interp(omega, self.omega, getattr(self, part), left=0.0, right=0.0)
        w = np.repeat(self.weights / self.n_kpoints, self.frequencies.shape[1])
        t = self.translational_weight.ravel()
        share = {"total": 1.0, "translational": t, "rotational": 1.0 - t}[part]
        flat = omega.ravel()
        return _broaden(flat, self.frequencies.ravel(), w * share, "gaussian", self.sigma).reshape(
            omega.shape
        )

    @property
    def frequency(self) -> np.ndarray:
        """The grid as cyclic frequency ``omega / 2 pi`` in Hz."""
        return convert_frequency(self.omega, "Hz")

    def per_hz(self, part: str = "total") -> np.ndarray:
        """DOS in states per Hz per cell (``2 pi g(omega)``), on :attr:`frequency`."""
        self.integral(part)  # validates the name
        return getattr(self, part) / frequency_factor("Hz")


def mesh_kpoints(crystal: GranularCrystal, mesh: int | ArrayLike) -> np.ndarray:
    """All points of the Gamma-centred mesh as Cartesian wave vectors (N, 3), rad/m
    (fractional coordinates ``i / n`` in ``[-1/2, 1/2)``)."""
    mesh = as_mesh(mesh, crystal.pbc)
    grid = np.stack(np.meshgrid(*[np.arange(n) for n in mesh], indexing="ij"), -1).reshape(-1, 3)
    return grid_kpoints(crystal, grid, mesh)


#: Gaussians are summed within this many widths of their centre (e^-40.5 beyond).
GAUSSIAN_WINDOW = 9.0


def _broaden(omega_grid, freqs, weights, method, sigma):
    """Sum of normalised line shapes at ``freqs`` (P,) with ``weights`` (P,) or (C, P)
    (several weightings at once) on ``omega_grid`` -> (M,) or (C, M)."""
    weights = np.asarray(weights, float)
    single = weights.ndim == 1
    weights = np.atleast_2d(weights)
    M = len(omega_grid)
    if method == "histogram":
        h = omega_grid[1] - omega_grid[0]
        edges = np.concatenate([omega_grid - h / 2, [omega_grid[-1] + h / 2]])
        idx = np.searchsorted(edges, freqs, side="right") - 1
        ok = (idx >= 0) & (idx < M)
        out = np.stack([np.bincount(idx[ok], w[ok], minlength=M) for w in weights]) / h
        return out[0] if single else out
    norm = 1.0 / (sigma * np.sqrt(2 * np.pi))
    # reflection at omega = 0: a mirror line at -f for every f within the window of 0
    near = freqs < GAUSSIAN_WINDOW * sigma
    freqs = np.concatenate([freqs, -freqs[near]])
    weights = np.concatenate([weights, weights[:, near]], axis=1)
    h = omega_grid[1] - omega_grid[0] if M > 1 else 0.0
    uniform = M > 2 and np.allclose(np.diff(omega_grid), h, rtol=1e-9, atol=0)
    out = np.zeros((len(weights), M))
    if uniform and GAUSSIAN_WINDOW * sigma < 0.5 * (omega_grid[-1] - omega_grid[0]):
        # each line touches only the grid points within the window: O(P * window)
        half = int(np.ceil(GAUSSIAN_WINDOW * sigma / h))
        offsets = np.arange(-half, half + 1)
        step = max(1, 4_000_000 // len(offsets))
        for s in range(0, len(freqs), step):
            f = freqs[s : s + step]
            centre = np.rint((f - omega_grid[0]) / h).astype(int)
            idx = centre[:, None] + offsets[None, :]
            ok = (idx >= 0) & (idx < M)
            idx_c = np.clip(idx, 0, M - 1)
            g = np.exp(-0.5 * ((omega_grid[idx_c] - f[:, None]) / sigma) ** 2) * ok
            for c, w in enumerate(weights[:, s : s + step]):
                out[c] += np.bincount(idx_c.ravel(), (g * w[:, None]).ravel(), minlength=M)
    else:
        step = max(1, 2_000_000 // max(M, 1))
        for s in range(0, len(freqs), step):
            g = np.exp(-0.5 * ((omega_grid[None, :] - freqs[s : s + step, None]) / sigma) ** 2)
            out += weights[:, s : s + step] @ g
    out *= norm
    return out[0] if single else out


def density_of_states(
    crystal: GranularCrystal,
    mesh: int | ArrayLike = (20, 20, 20),
    sigma: float | None = None,
    method: str = "gaussian",
    npoints: int = 1000,
    omega_max: float | None = None,
    symmetry: bool = True,
    progress: bool | None = None,
) -> DensityOfStates:
    """Density of states on a Gamma-centred k-mesh, split into translations and rotations.

    Parameters
    ----------
    crystal : GranularCrystal
    mesh : int or (3,) ints
        Points along each reciprocal vector.
    sigma : float, optional
        Gaussian width in rad/s; default 1/100 of the highest sampled frequency.
    method : {"gaussian", "histogram"}
        Broadening (see the module docstring).  The histogram uses the grid spacing
        as bin width.
    npoints : int
        Points of the frequency grid.
    omega_max : float, optional
        Top of the grid, rad/s; default the highest frequency plus ``6 sigma``.
    symmetry : bool
        Reduce the mesh with spglib (irreducible points and weights).
    progress : bool, optional
        tqdm progress bar; default on for more than 20 000 irreducible points.

    Returns
    -------
    DensityOfStates
        In states per (rad/s) per cell; ``int total d omega = 6 n``.
    """
    if method not in ("gaussian", "histogram"):
        raise GranphonError(f"unknown DOS method {method!r}: use 'gaussian' or 'histogram'")
    mesh = as_mesh(mesh, crystal.pbc)
    npoints = check_int("npoints", npoints, 10)
    if symmetry:
        k, weights = irreducible_mesh(crystal, mesh)
    else:
        k = mesh_kpoints(crystal, mesh)
        weights = np.ones(len(k), int)
    if progress is None:
        progress = len(k) > PROGRESS_THRESHOLD
    nb = crystal.n_branches
    freqs = np.empty((len(k), nb))
    trans = np.empty((len(k), nb))
    step = max(1, 2**24 // (16 * nb * nb))  # ~16 MB of eigenvectors per chunk
    starts = range(0, len(k), step)
    if progress:
        from tqdm.auto import tqdm

        starts = tqdm(starts, desc="DOS k-mesh", unit="chunk")
    for s in starts:
        modes = crystal.modes(k[s : s + step])
        freqs[s : s + step] = modes.omega
        trans[s : s + step] = modes.translational
    top = float(freqs.max())
    if top <= 0:
        raise GranphonError("all sampled frequencies are zero: the crystal has no stiffness")
    if sigma is None:
        sigma = top / 100.0
    sigma = float(sigma)
    if not np.isfinite(sigma) or sigma <= 0:
        raise GranphonError(f"sigma must be a positive width in rad/s, got {sigma!r}")
    if omega_max is None:
        omega_max = top + (6 * sigma if method == "gaussian" else 0.0)
        omega_max *= 1 + 2.0 / npoints
    omega_max = float(omega_max)
    if not np.isfinite(omega_max) or omega_max <= 0:
        raise GranphonError(f"omega_max must be a positive frequency in rad/s, got {omega_max!r}")
    grid = np.linspace(0.0, omega_max, npoints)
    if method == "histogram":
        sigma = grid[1] - grid[0]
    n_k = int(np.sum(weights))
    w = np.repeat(weights / n_k, nb)
    f = freqs.ravel()
    t = trans.ravel()
    g_t, g_r = _broaden(grid, f, np.stack([w * t, w * (1 - t)]), method, sigma)
    return DensityOfStates(
        omega=grid,
        total=g_t + g_r,
        translational=g_t,
        rotational=g_r,
        mesh=mesh,
        sigma=sigma,
        method=method,
        n_kpoints=n_k,
        n_irreducible=len(k),
        n_beads=crystal.n_beads,
        frequencies=freqs,
        weights=weights,
        translational_weight=trans,
    )
