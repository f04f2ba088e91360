"""k-paths and band structures.

A path is an ASE special-point string (``"GX"``, ``"GXWKGLUWLK"``, ``","`` for a
jump), ``"auto"`` (the lattice's standard path, from ASE's Bravais-lattice
analysis in the user's own orientation -- unlike ``seekpath.get_path``, which
re-orients the cell), an :class:`ase.dft.kpoints.BandPath`, or explicit points
``[("G", (0, 0, 0)), ("X", (0.5, 0, 0.5)), ...]`` in fractional reciprocal
coordinates (``None`` between two points makes a jump).  A path passes through at
least two distinct k-points and every segment between jumps holds at least two
points: a single point (``"G"`` or ``[("G", (0, 0, 0))]``) is refused alike, since
a band structure needs a path (the modes at one wave vector are ``crystal.modes(k)``).
A BandPath is used in its own cell; :mod:`granphon.kpaths` has the rules.

Bands are connected by eigenvector overlap, so a band index follows one branch
through crossings; each point carries its own mode character (on FCC Gamma-X the
TR branch ends at X as a pure rotation: labels are per point, not per branch).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from ase.spectrum.band_structure import BandStructure as _AseBandStructure

from .kpaths import MAX_BAND_BYTES, band_path
from .spacegroup import seekpath_points  # noqa: F401 - its old home
from .units import convert_frequency

__all__ = [
    "BandStructure",
    "FrequencyBands",
    "band_path",
    "band_structure",
    "connect_bands",
    "gamma_first",
    "DEFAULT_PATHS",
    "MAX_BAND_BYTES",
]

#: One-direction paths used by the command line when no path is given: the paper's
#: Gamma-X for FCC, and the analogous first segment for the other lattices.
DEFAULT_PATHS = {"fcc": "GX", "bcc": "GH", "sc": "GX", "hcp": "GA"}


def connect_bands(eigenvectors: np.ndarray, breaks: Any = ()) -> np.ndarray:
    """Order of the bands at each point that follows eigenvector overlap.

    Parameters
    ----------
    eigenvectors : ndarray (N, dof, nb)
        Eigenvectors at consecutive points of a path (columns sorted by omega).
    breaks : iterable of int
        Indices where a new segment starts (a jump): ordering restarts by value.

    Returns
    -------
    order : ndarray (N, nb) of int
        ``omega[i, order[i]]`` is band-connected along the path.
    """
    from scipy.optimize import linear_sum_assignment

    N, _, nb = eigenvectors.shape
    order = np.empty((N, nb), int)
    order[0] = np.arange(nb)
    if N == 1:
        return order
    overlap = np.abs(np.einsum("kdi,kdj->kij", eigenvectors[:-1].conj(), eigenvectors[1:])) ** 2
    breaks = set(int(b) for b in breaks)
    for i in range(1, N):  # sequential by nature; each step is a tiny assignment problem
        if i in breaks:
            order[i] = np.arange(nb)
            continue
        rows, cols = linear_sum_assignment(-overlap[i - 1])
        sigma = np.empty(nb, int)
        sigma[rows] = cols
        order[i] = sigma[order[i - 1]]
    return order


class FrequencyBands(_AseBandStructure):
    """An :class:`ase.spectrum.band_structure.BandStructure` of frequencies (what
    :meth:`BandStructure.to_ase` returns): ``energies`` hold frequencies in ``unit``,
    and :meth:`plot` defaults to a frequency axis from 0 to just above the top band,
    labelled with the unit (ASE's own default, -10 ... 5 "energies [eV]" around a
    Fermi level, would show none of the bands)."""

    def __init__(self, path: Any, energies: Any, unit: str = "kHz") -> None:
        super().__init__(path, energies, reference=0.0)
        self.unit = unit

    def plot(self, *args: Any, **kwargs: Any) -> Any:
        """ASE's ``plot`` with ``emin = 0``, ``emax = 1.05 x`` the top band and
        ``ylabel = "frequency [<unit>]"`` unless given."""
        top = float(np.max(self.energies)) if np.size(self.energies) else 1.0
        kwargs.setdefault("emin", 0.0)
        kwargs.setdefault("emax", 1.05 * top if top > 0 else 1.0)
        kwargs.setdefault("ylabel", f"frequency [{self.unit}]")
        return super().plot(*args, **kwargs)


@dataclass
class BandStructure:
    """Frequencies and mode character along a k-path.

    Attributes
    ----------
    path : ase.dft.kpoints.BandPath
        The path in the crystal's cell (metres).
    kpts : ndarray (N, 3)
        Cartesian wave vectors, rad/m.
    distance : ndarray (N,)
        Cumulative path length, rad/m (jumps add nothing).
    ticks : ndarray
        Positions of the special points on ``distance``, rad/m.
    tick_labels : list of str
        Their labels (``"G"`` printed as Gamma by the plots; ``"X|U"`` at a jump).
    omega : ndarray (N, nb)
        Angular frequencies, rad/s; band ``b`` is connected by eigenvector overlap.
    translational, longitudinal, axial : ndarray (N, nb)
        Mode character (see :class:`granphon.dynamics.Modes`), in band order.
    labels : ndarray of str (N, nb)
        The paper's mode labels, per point.
    eigenvectors : ndarray (N, 6n, nb)
        Mass-weighted eigenvectors, in band order.
    omega_ref : float
        Longitudinal cut-off used by the ``normalized`` plots: the highest frequency of
        an ``L`` mode on the path (rad/s); for the paper's Gamma-X path this is
        ``omega_L^c`` of eq. ``eqcutoffL``.
    """

    path: object
    kpts: np.ndarray
    distance: np.ndarray
    ticks: np.ndarray
    tick_labels: list
    omega: np.ndarray
    translational: np.ndarray
    longitudinal: np.ndarray
    axial: np.ndarray
    labels: np.ndarray
    eigenvectors: np.ndarray = field(repr=False)
    omega_ref: float = float("nan")

    @property
    def n_bands(self) -> int:
        return self.omega.shape[1]

    def __repr__(self) -> str:
        f = self.frequency
        name = getattr(self.path, "path", "?")
        return (
            f"BandStructure(path {name!r}: {len(self.kpts)} k-points over "
            f"{self.distance[-1]:.4g} rad/m, {self.n_bands} bands, omega "
            f"{self.omega.min():.4g} ... {self.omega.max():.4g} rad/s "
            f"(f {f.min():.4g} ... {f.max():.4g} Hz), omega_ref {self.omega_ref:.4g} rad/s)"
        )

    @property
    def frequency(self) -> np.ndarray:
        """Cyclic frequencies ``omega / 2 pi`` in Hz, (N, nb)."""
        return convert_frequency(self.omega, "Hz")

    def to_ase(self, unit: str = "kHz") -> FrequencyBands:
        """An :class:`ase.spectrum.band_structure.BandStructure` (a
        :class:`FrequencyBands`) holding the frequencies (sorted per point) in ``unit``
        (one of :data:`granphon.units.FREQUENCY_UNITS`: "rad/s", "Hz", "kHz", "THz")
        as its "energies", reference 0; its ``plot()`` shows every band from 0 with
        the unit on the axis (``bs.to_ase().plot(filename="bands.png")``)."""
        energies = convert_frequency(np.sort(self.omega, axis=1)[None], unit)
        return FrequencyBands(self.path, energies, unit)

    def write_band_yaml(
        self, filename: str | os.PathLike = "band.yaml", force: bool = False, **kwargs: Any
    ) -> None:
        """Write phonopy's ``band.yaml`` (frequencies in Hz) so ``phonopy-bandplot`` reads
        it; see :func:`granphon.io.band_yaml.write_band_yaml`."""
        from .io.band_yaml import write_band_yaml

        write_band_yaml(self, filename, force=force, **kwargs)

    def to_dict(self) -> dict:
        """Plain data (lists) for JSON: SI units (rad/m, rad/s)."""
        return {
            "units": {"kpts": "rad/m", "distance": "rad/m", "omega": "rad/s"},
            "path": self.path.path,
            "kpts": self.kpts.tolist(),
            "distance": self.distance.tolist(),
            "ticks": self.ticks.tolist(),
            "tick_labels": list(self.tick_labels),
            "omega": self.omega.tolist(),
            "labels": self.labels.tolist(),
            "translational": self.translational.tolist(),
            "omega_ref": self.omega_ref,
        }


def _forward(d: np.ndarray) -> bool:
    """A direction whose first non-zero Cartesian component is positive."""
    big = np.abs(d) > 1e-9 * max(float(np.abs(d).max()), 1e-300)
    return bool(big.any() and d[np.argmax(big)] > 0)


def gamma_first(path: str, special: dict, reciprocal_cell: np.ndarray | None = None) -> str:
    """A default path rewritten to start at Gamma and head forward.

    ASE's standard paths do not all start at Gamma (the 2D square lattice's is
    ``"MGXM"``).  The first segment is rewritten: a closed loop through ``G`` is
    rotated to start and end there (``"MGXM"`` -> ``"GXMG"``), an open segment ending
    at ``G`` is reversed.  Of the two senses of a loop, the one whose first step
    (Cartesian, through ``reciprocal_cell``) has its first non-zero component
    positive is kept, ASE's own sense if both or neither do.  Other segments and
    paths already starting at ``G`` are returned unchanged.

    Parameters
    ----------
    path : str
        ASE special-point string (``","`` separates segments).
    special : dict
        Special points, fractional reciprocal coordinates.
    reciprocal_cell : ndarray (3, 3), optional
        Rows: reciprocal vectors (rad/m), for the sense of the loop.

    Returns
    -------
    str
    """
    from ase.dft.kpoints import parse_path_string

    segments = parse_path_string(path)
    if not segments or not segments[0] or segments[0][0] == "G" or "G" not in segments[0]:
        return path
    seg = segments[0]
    if seg[0] == seg[-1]:  # a loop: rotate it to G ... G
        i = seg.index("G")
        seg = seg[i:] + seg[1 : i + 1]
        if reciprocal_cell is not None:
            cart = {n: np.asarray(special[n], float) @ reciprocal_cell for n in seg[:2] + seg[-2:]}
            ahead, back = cart[seg[1]] - cart["G"], cart[seg[-2]] - cart["G"]
            if not _forward(ahead) and _forward(back):
                seg = seg[::-1]
    elif seg[-1] == "G":
        seg = seg[::-1]
    else:
        return path
    return ",".join(["".join(seg)] + ["".join(s) for s in segments[1:]])


def _segment_breaks(path) -> list[int]:
    """Indices of k-points that start a new segment after a jump (',')."""
    kpts = path.kpts
    special = path.special_points
    segments = path.path.split(",")
    if len(segments) == 1:
        return []
    # ASE puts the last point of a segment and the first of the next one consecutively;
    # a jump is a pair of consecutive special points that are not joined by the path
    breaks = []
    ends = {special[s[-1]].tobytes() for s in _names(segments)[:-1]}
    starts = {special[s[0]].tobytes() for s in _names(segments)[1:]}
    for i in range(1, len(kpts)):
        if kpts[i - 1].tobytes() in ends and kpts[i].tobytes() in starts:
            breaks.append(i)
    return breaks


def _names(segments):
    from ase.dft.kpoints import parse_path_string

    return [parse_path_string(s)[0] for s in segments]


def band_structure(crystal: Any, path: Any = "auto", npoints: int = 200) -> BandStructure:
    """Band structure of a crystal along a k-path.

    Parameters
    ----------
    crystal : GranularCrystal
    path : str, BandPath or explicit points
        See :func:`band_path`; ``"auto"`` (the lattice's standard path) starts at
        Gamma (:func:`gamma_first`).
    npoints : int
        Number of k-points.

    Returns
    -------
    BandStructure
    """
    bp = band_path(crystal, path, npoints)
    if isinstance(path, str) and path.strip().lower() == "auto":
        start = gamma_first(bp.path, bp.special_points, crystal.reciprocal_cell)
        if start != bp.path:
            bp = band_path(crystal, start, npoints)
    frac = bp.kpts
    kpts = frac @ crystal.reciprocal_cell
    distance, ticks, tick_labels = bp.get_linear_kpoint_axis()
    breaks = _segment_breaks(bp)
    # a direction for the mode character at k = 0: the local path direction
    step = np.zeros_like(kpts)
    if len(kpts) > 1:
        step[:-1] = kpts[1:] - kpts[:-1]
        step[-1] = kpts[-1] - kpts[-2]
        for b in breaks:
            step[b - 1] = kpts[b - 1] - kpts[b - 2] if b >= 2 else step[b - 1]
        zero = np.linalg.norm(step, axis=1) == 0
        step[zero] = np.roll(step, 1, axis=0)[zero]
    modes = crystal.modes(kpts, direction=step)
    order = connect_bands(modes.eigenvectors, breaks)
    take = np.take_along_axis
    omega = take(modes.omega, order, 1)
    labels = take(modes.labels, order, 1)
    is_l = labels == "L"
    omega_ref = float(omega[is_l].max()) if np.any(is_l) else float(omega.max())
    return BandStructure(
        path=bp,
        kpts=kpts,
        distance=np.asarray(distance),
        ticks=np.asarray(ticks),
        tick_labels=list(tick_labels),
        omega=omega,
        translational=take(modes.translational, order, 1),
        longitudinal=take(modes.longitudinal, order, 1),
        axial=take(modes.axial, order, 1),
        labels=labels,
        eigenvectors=take(modes.eigenvectors, order[:, None, :], 2),
        omega_ref=omega_ref,
    )
