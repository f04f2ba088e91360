"""The motion of one normal mode ``(k, branch)`` on a supercell, for pictures and
animations (:mod:`granphon.plotting.animation`, :mod:`granphon.io.trajectory`).

Bead ``b`` of cell ``R`` moves as

    u_b(R, t) = Re(A U_b exp(i (k.(R + x_b) - omega t))),   w_b(R, t) likewise,

with ``U = e / sqrt(mass_vector)`` the physical amplitude of the mass-weighted
eigenvector ``e`` (:class:`granphon.dynamics.Modes`), the phase convention of the
dynamical matrix (``exp(i k.D)`` with ``D`` the branch vector from atom positions) and
the time dependence ``exp(-i omega t)``.  Frame ``j`` of ``n`` is at ``t = j T / n``
(``T = 2 pi / omega``), i.e. at phase ``omega t = 2 pi j / n``; a zero-frequency mode
(rigid translation at Gamma) is shown with the same phases, ``Re(A U exp(-i phi))``.

Which vector ``e``
    The eigenvector of a non-degenerate branch is fixed up to a complex phase; that
    phase is chosen so that its largest component (the lowest degree of freedom among
    equal ones) is real and positive: at ``t = 0`` that bead of the cell at the origin
    is at its largest excursion.  In a degenerate group (frequencies within
    ``DEGENERACY`` of the highest) any combination is a mode; granphon takes, for the
    first member, the projection onto the group's eigenspace of the unit vector of the
    degree of freedom with the largest weight in that space, then for the next member
    the same in what is left, and so on (a Gram-Schmidt on the projector, which does not
    depend on the basis the eigensolver returned).  Along a symmetry axis this gives
    linearly polarised modes along Cartesian axes (FCC along x: TR polarised along y,
    ``TR:1`` along z) instead of an arbitrary circular or skew combination.

Exaggeration
    ``A`` is chosen so that the largest displacement over beads and times is
    ``fraction`` of that bead's diameter (default 0.25) and the largest rotation angle
    ``|w|`` is ``max_angle`` (default 30 degrees).  ``scaling="joint"`` (default) uses
    one factor for both, the smaller of the two, so that the ratio of rotation to
    translation is the physical one and neither limit is exceeded;
    ``"independent"`` scales translations and rotations separately (both limits
    reached; the figure says so).  A part carrying less than ``1e-12`` of the mode's
    kinetic energy is dropped (a pure rotation has no displacement).

Supercell
    ``repeats`` of the crystal's cell along its periodic directions (a non-periodic
    direction of a slab is never repeated).  By default, along each periodic direction,
    the smallest count on which the mode is periodic (one at Gamma, two where ``k`` is
    at the zone boundary, ``q`` for a fractional coordinate ``p/q``), enlarged by whole
    periods until the supercell spans ``MIN_EXTENT`` bead diameters, at most
    ``MAX_REPEATS`` cells; a wave vector with no period within ``MAX_REPEATS`` gets
    enough cells for one wavelength (at most ``MAX_REPEATS``) and
    ``ModeShape.periodic`` is false.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .dynamics import as_kpoints
from .errors import GranphonError, check_int, check_positive
from .kpaths import scaled_cell

if TYPE_CHECKING:
    from ase import Atoms

    from .crystal import GranularCrystal
    from .dynamics import Modes

__all__ = [
    "ModeShape",
    "mode_shape",
    "mode_vector",
    "select_branch",
    "special_points",
    "default_repeats",
    "envelope",
    "SCALINGS",
]

#: Ways of scaling translations and rotations (module docstring, "Exaggeration").
SCALINGS = ("joint", "independent")
#: Relative frequency difference (of the highest frequency) below which branches are
#: one degenerate group.
DEGENERACY = 1e-6
#: Supercell span (bead diameters) that the default repeats reach, and their cap.
MIN_EXTENT = 4.0
MAX_REPEATS = 16
_GAMMA_NAMES = ("G", "Gamma", "\u0393")


def special_points(crystal: GranularCrystal) -> dict[str, np.ndarray]:
    """ASE's special points of the crystal's Bravais lattice in the user's orientation
    (as ``granphon bands --path``), fractional reciprocal coordinates; ``{"G": 0}``
    only for a cell ASE cannot classify."""
    try:
        return dict(scaled_cell(crystal).bandpath(npoints=2).special_points)
    except Exception:  # noqa: BLE001 - ASE raises several types for odd cells
        return {"G": np.zeros(3)}


def resolve_k(crystal: GranularCrystal, k: str | ArrayLike) -> tuple[np.ndarray, str]:
    """A wave vector and its name: a special-point name (``"X"``; ``"G"``/``"Gamma"``)
    or Cartesian rad/m (shape (3,)) -> (Cartesian k in rad/m, name or ``""``)."""
    if not isinstance(k, str):
        arr = as_kpoints(k)
        if arr.shape != (3,):
            raise GranphonError(f"k must be one wave vector of shape (3,), got shape {arr.shape}")
        return arr, ""
    points = special_points(crystal)
    name = "G" if k.strip() in _GAMMA_NAMES else k.strip()
    if name not in points:
        raise GranphonError(
            f"unknown special point {k!r} for this lattice; known points: "
            f"{', '.join(sorted(points))} (or give fractional coordinates such as "
            "'0.5,0,0.5')"
        )
    return np.asarray(points[name], float) @ crystal.reciprocal_cell, name


def select_branch(labels: ArrayLike, branch: int | str) -> tuple[int, str]:
    """The branch index (0-based, ascending frequency) of ``branch``: an index, a label
    (``"TR"``: its lowest branch) or ``"TR:1"`` (the label's second branch) -> (index,
    a note when a bare label occurs more than once, else ``""``)."""
    labels = [str(x) for x in np.asarray(labels).ravel()]
    nb = len(labels)
    if not isinstance(branch, str) or branch.strip().lstrip("-").isdigit():
        index = int(branch)
        if not -nb <= index < nb or index != float(branch):
            raise GranphonError(
                f"branch {branch!r} is out of range: the crystal has {nb} branches "
                f"(0 ... {nb - 1}, ascending frequency)"
            )
        return index % nb, ""
    label, _, nth = branch.strip().partition(":")
    where = [i for i, lab in enumerate(labels) if lab == label]
    known = ", ".join(f"{i}: {lab}" for i, lab in enumerate(labels))
    if not where:
        raise GranphonError(
            f"branch label {label!r} does not occur at this k; the branches are {known} "
            "(give an index or one of these labels)"
        )
    try:
        pick = int(nth) if nth else 0
        index = where[pick]
    except (ValueError, IndexError):
        raise GranphonError(
            f"branch {branch!r}: {label} occurs {len(where)} time(s) at this k (branches "
            f"{where}); use {label}:0 ... {label}:{len(where) - 1}"
        ) from None
    note = ""
    if not nth and len(where) > 1:
        note = (
            f"{label} occurs {len(where)} times at this k (branches {where}): took the "
            f"lowest, branch {index}; use {label}:1 for the next"
        )
    return index, note


def mode_vector(modes: Modes, branch: int) -> np.ndarray:
    """The deterministic mass-weighted eigenvector of ``branch`` (module docstring,
    "Which vector"), for modes at one wave vector (``modes.omega`` shape (nb,)).

    Returns
    -------
    ndarray, complex, shape (6n,)
        Unit norm; DOF order ``(u_x, u_y, u_z, w_x, w_y, w_z)`` per bead.
    """
    omega, vec = np.asarray(modes.omega), np.asarray(modes.eigenvectors)
    if omega.ndim != 1:
        raise GranphonError("mode_vector needs the modes at one wave vector (omega of shape (nb,))")
    scale = max(float(np.max(omega)), np.finfo(float).tiny)
    group = np.flatnonzero(np.abs(omega - omega[branch]) <= DEGENERACY * scale)
    V = vec[:, group]
    P = V @ V.conj().T
    for _ in range(list(group).index(branch) + 1):
        weight = np.real(np.diagonal(P))
        d = int(np.flatnonzero(weight >= weight.max() * (1 - 1e-6))[0])
        v = P[:, d] / np.sqrt(weight[d])
        P = P - np.outer(v, v.conj())
    return v


def envelope(amplitude: np.ndarray) -> np.ndarray:
    """Largest length over time of ``Re(U exp(-i phi))`` for complex 3-vectors
    ``U`` (..., 3) -> (...,): the square root of the largest eigenvalue of the Gram
    matrix of ``Re U``, ``Im U``."""
    a, b = amplitude.real, amplitude.imag
    p, q, r = (a * a).sum(-1), (b * b).sum(-1), (a * b).sum(-1)
    return np.sqrt((p + q) / 2 + np.sqrt(((p - q) / 2) ** 2 + r**2))


def default_repeats(
    crystal: GranularCrystal, k: ArrayLike, min_extent: float = MIN_EXTENT
) -> tuple[tuple[int, int, int], bool]:
    """Default supercell (module docstring, "Supercell"): k Cartesian rad/m ->
    (repeats along the three cell vectors, whether the mode is periodic on it)."""
    frac = np.asarray(crystal.cell) @ as_kpoints(k) / (2 * np.pi)
    length = np.linalg.norm(crystal.cell, axis=1) / float(np.mean(crystal.diameter))
    repeats, periodic = [], True
    for f, span, pbc in zip(frac, length, crystal.atoms.pbc, strict=True):
        if not pbc:
            repeats.append(1)
            continue
        fits = [n for n in range(1, MAX_REPEATS + 1) if abs(n * f - round(n * f)) < 1e-6]
        if not fits:  # show one wavelength if the cap allows
            repeats.append(int(min(MAX_REPEATS, max(np.ceil(1 / abs(f)), min_extent / span))))
            periodic = False
            continue
        period = fits[0]
        wanted = int(np.ceil(min_extent / (period * span)))
        repeats.append(period * max(1, min(wanted, MAX_REPEATS // period)))
    return tuple(repeats), periodic


def _check_repeats(crystal: GranularCrystal, k: np.ndarray, repeats) -> tuple[tuple, bool]:
    try:
        reps = tuple(check_int("supercell repeats", n, 1) for n in repeats)
    except TypeError:
        reps = ()
    if len(reps) != 3:
        raise GranphonError(f"supercell must be three repeat counts (n1, n2, n3), got {repeats!r}")
    pbc = crystal.atoms.pbc
    if any(n > 1 and not p for n, p in zip(reps, pbc, strict=True)):
        raise GranphonError(
            f"supercell {reps}: only periodic directions (pbc = {list(pbc)}) can be repeated"
        )
    phase = np.asarray(crystal.cell) @ k / (2 * np.pi) * reps
    return reps, bool(np.all(np.abs(phase - np.round(phase)) < 1e-6))


@dataclass(frozen=True)
class ModeShape:
    """One normal mode on a supercell, exaggerated for display (module docstring).

    Attributes
    ----------
    atoms : ase.Atoms
        The supercell at rest (metres, ``diameter``/``density`` arrays, the crystal's
        ``pbc``); bead ``i`` is bead ``bead[i]`` of the crystal's cell
        (``crystal_atoms``).  :meth:`block` gives another piece of the crystal.
    crystal_atoms : ase.Atoms
    bead : ndarray of int (N,)
    k : ndarray (3,)
        Cartesian wave vector, rad/m; ``k_name`` its special-point name or ``""``.
    branch, label : int, str
        Branch index (ascending frequency) and its label (L, TR, RT, R; T/W at Gamma).
    omega : float
        Angular frequency, rad/s.
    amplitude : ndarray, complex (N, 6)
        Exaggerated complex amplitude ``A U_b exp(i k.(R + x_b))`` of ``(u, w)`` (m, rad);
        ``cell_amplitude`` (n, 6) is ``A U_b`` for the beads of the crystal's cell.
    repeats : tuple of int
        Supercell repeats; ``periodic`` whether the mode is periodic on it.
    scale_u, scale_w : float
        Factors ``A`` applied to the physical amplitude ``U`` of the unit-norm
        mass-weighted mode (0 for a part that is dropped).
    max_displacement, max_angle : float
        Largest ``|u|`` (m) and ``|w|`` (rad) over beads and times.
    fraction, scaling : float, str
        The requested ``max |u| / a`` and the scaling mode; ``note`` says which branch
        a repeated label picked.
    """

    atoms: Atoms
    crystal_atoms: Atoms
    bead: np.ndarray
    k: np.ndarray
    k_name: str
    branch: int
    label: str
    omega: float
    amplitude: np.ndarray
    cell_amplitude: np.ndarray
    repeats: tuple
    periodic: bool
    scale_u: float
    scale_w: float
    max_displacement: float
    max_angle: float
    fraction: float
    scaling: str
    note: str = ""

    @property
    def positions(self) -> np.ndarray:
        """Rest positions of the supercell beads, m, (N, 3)."""
        return self.atoms.get_positions()

    @property
    def frequency(self) -> float:
        """Cyclic frequency, Hz."""
        return self.omega / (2 * np.pi)

    def phase(self, frame: int, n_frames: int) -> float:
        """``omega t`` of frame ``frame`` of ``n_frames``: ``2 pi frame / n_frames``."""
        return 2 * np.pi * frame / n_frames

    def time(self, frame: int, n_frames: int) -> float:
        """Time of a frame, s: ``frame T / n_frames`` (NaN for a zero-frequency mode)."""
        return self.phase(frame, n_frames) / self.omega if self.omega > 0 else float("nan")

    def block(self, lo: ArrayLike, hi: ArrayLike) -> ModeShape:
        """The same mode on the beads of the crystal whose rest positions lie in the box
        ``lo <= x < hi`` (Cartesian, m): a rectangular piece for pictures (``pbc``
        false, ``repeats`` empty; the motion of every bead follows from its Bloch phase,
        so no period is needed)."""
        prim = self.crystal_atoms
        cell, x = np.asarray(prim.cell), prim.get_positions()
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        corners = np.array(list(itertools.product(*zip(lo, hi, strict=True))))
        frac = (corners[None] - x[:, None]) @ np.linalg.inv(cell)
        ranges = [
            range(int(np.floor(frac[..., i].min())), int(np.ceil(frac[..., i].max())) + 1)
            if prim.pbc[i]
            else range(1)
            for i in range(3)
        ]
        R = np.array(list(itertools.product(*ranges))) @ cell
        pos = (x[None] + R[:, None]).reshape(-1, 3)
        bead = np.tile(np.arange(len(prim)), len(R))
        eps = 1e-9 * float(np.mean(prim.arrays["diameter"]))
        keep = np.all((pos >= lo - eps) & (pos < hi - eps), axis=1)
        atoms = prim[bead[keep]]
        atoms.set_positions(pos[keep])
        atoms.set_cell(np.diag(hi - lo))
        atoms.pbc = False
        phase = np.exp(1j * pos[keep] @ self.k)[:, None]
        amplitude = self.cell_amplitude[bead[keep]] * phase
        return replace(
            self, atoms=atoms, bead=bead[keep], amplitude=amplitude, repeats=(), periodic=False
        )

    def motion(self, frame: int, n_frames: int) -> tuple[np.ndarray, np.ndarray]:
        """Exaggerated displacement (m) and rotation (rad) of every bead at a frame,
        ``Re(amplitude exp(-i omega t))`` -> two (N, 3) arrays."""
        value = (self.amplitude * np.exp(-1j * self.phase(frame, n_frames))).real
        return value[:, :3], value[:, 3:]


def _scales(e: np.ndarray, U: np.ndarray, diameter, fraction, angle, scaling):
    """Factors for the translational and rotational parts ``U`` (n, 6) of the unit
    mode ``e``: 0 for a part that is dropped (module docstring, "Exaggeration")."""
    energy = (np.abs(e.reshape(-1, 2, 3)) ** 2).sum(axis=(0, 2))
    peak = np.max(envelope(U[:, :3]) / diameter), np.max(envelope(U[:, 3:]))
    kept = [energy[i] > 1e-12 and peak[i] > 0 for i in (0, 1)]
    limits = zip((fraction, angle), peak, kept, strict=True)
    s = [limit / p if keep else np.inf for limit, p, keep in limits]
    if scaling == "joint":
        s = [min(s)] * 2
    return tuple(float(x) if keep else 0.0 for x, keep in zip(s, kept, strict=True))


def mode_shape(
    crystal: GranularCrystal,
    k: str | ArrayLike,
    branch: int | str,
    repeats: ArrayLike | None = None,
    fraction: float = 0.25,
    max_angle: float = np.radians(30.0),
    scaling: str = "joint",
) -> ModeShape:
    """The motion of mode ``(k, branch)`` on a supercell (module docstring).

    Parameters
    ----------
    crystal : GranularCrystal
    k : str or array_like (3,)
        Special-point name of the crystal's Bravais lattice (``"X"``, ``"G"``), or a
        Cartesian wave vector in rad/m (fractional ``f`` -> ``f @ crystal.reciprocal_cell``).
    branch : int or str
        Index (0-based, ascending frequency) or label (``"TR"`` the lowest TR branch,
        ``"TR:1"`` the next); see :func:`select_branch`.
    repeats : (n1, n2, n3) of int, optional
        Supercell; default :func:`default_repeats`.
    fraction : float
        Largest displacement as a fraction of the bead diameter.
    max_angle : float
        Largest rotation angle, rad.
    scaling : {"joint", "independent"}
        One factor for translations and rotations, or one each.
    """
    if scaling not in SCALINGS:
        raise GranphonError(f"scaling must be one of {', '.join(SCALINGS)}, got {scaling!r}")
    fraction = check_positive("fraction (of the bead diameter)", fraction)
    max_angle = check_positive("max_angle (rad)", max_angle)
    kc, name = resolve_k(crystal, k)
    modes = crystal.modes(kc)
    index, note = select_branch(modes.labels, branch)
    if repeats is None:
        reps, periodic = default_repeats(crystal, kc)
    else:
        reps, periodic = _check_repeats(crystal, kc, repeats)
    atoms = crystal.atoms.repeat(reps)
    n = crystal.n_beads
    bead = np.tile(np.arange(n), len(atoms) // n)
    e = mode_vector(modes, index)
    U = (e / np.sqrt(crystal.mass_vector)).reshape(n, 6)
    s_u, s_w = _scales(e, U, crystal.diameter, fraction, max_angle, scaling)
    cell_amp = U * np.repeat([s_u, s_w], 3)
    amp = cell_amp[bead] * np.exp(1j * atoms.get_positions() @ kc)[:, None]
    return ModeShape(
        atoms=atoms,
        crystal_atoms=crystal.atoms,
        bead=bead,
        k=kc,
        k_name=name,
        branch=index,
        label=str(modes.labels[index]),
        omega=float(modes.omega[index]),
        amplitude=amp,
        cell_amplitude=cell_amp,
        repeats=reps,
        periodic=periodic,
        scale_u=s_u,
        scale_w=s_w,
        max_displacement=float(envelope(amp[:, :3]).max()),
        max_angle=float(envelope(amp[:, 3:]).max()),
        fraction=fraction,
        scaling=scaling,
        note=note,
    )
