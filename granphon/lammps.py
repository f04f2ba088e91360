"""LAMMPS for runs beyond one machine: input writer, runner and per-layer read-back.

granphon's own time-domain simulation is for one machine; large or disordered
packings belong on a distributed DEM engine.  This module writes a granphon
crystal as a LAMMPS run (``atom_style sphere``, ``units si``, ``pair_style
granular``) whose contact law is granphon's linear law (paper, eqs. ``eqforce``,
``eqmoment``), runs it (in-process through the ``lammps`` Python module, or
``mpirun -np N`` on the ``lmp`` binary), reads the per-layer averages of the
velocities and angular velocities back, and hands them to the same 2D-FFT code as
granphon's own simulation (:func:`granphon.simulate.dispersion_map`).

Install the optional extra with ``pip install "granphon[lammps]"`` (the PyPI
``lammps`` wheel with the GRANULAR package, plus ``mpich``).  See docs/lammps.md.

The contact-law mapping (derived from LAMMPS's ``granular_model.cpp`` and its
hooke / linear_history / sds sub-models, checked by re-implementing their kinematics
against :func:`granphon.crystal.contact_blocks` and by LAMMPS 2025-07-22 runs whose
ridges lie on granphon's branches; tests/test_lammps.py, docs/lammps.md)::

    granphon                         LAMMPS pair_coeff (pair_style granular)
    k_n (N/m)                        hooke  k_n  eta_n=0
    k_s (N/m)                        tangential linear_history  k_t=k_s  x_gamma_t=0  mu
    g_b (N m/rad)                    rolling sds  k_roll = g_b / R_eff^2  gamma_r=0  mu
    g_t (N m/rad)                    twisting sds  k_twist = g_t  gamma_tw=0  mu
    (no dissipation)                 damping velocity   (with eta_n = 0)

with ``R_eff = r_i r_j / (r_i + r_j)`` (``a/4`` for equal beads of diameter ``a``,
so ``k_roll = 16 g_b / a^2``) and ``mu`` a friction coefficient so large that no
contact ever slides, rolls or twists plastically.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .crystal import GranularCrystal
from .errors import GranphonError

__all__ = [
    "INSTALL_HINT",
    "DEFAULT_PRECOMPRESSION",
    "NO_SLIP_FRICTION",
    "COMPONENTS",
    "GranularCoefficients",
    "LammpsJob",
    "LayerSamples",
    "lammps_available",
    "granular_coefficients",
    "write_lammps",
    "run_lammps",
    "read_layer_samples",
]

#: How to get the optional LAMMPS dependency.
INSTALL_HINT = 'pip install "granphon[lammps]"   (or: pip install "lammps[mpi]")'

#: Static relative pre-compression of the packing (positions and cell scaled by
#: ``1 - DEFAULT_PRECOMPRESSION``).  Contacts at exactly zero overlap flicker in
#: LAMMPS (rounding decides whether they touch); a small static overlap keeps
#: every granphon contact closed as long as the wave amplitude stays far below it.
DEFAULT_PRECOMPRESSION = 1e-5

#: Friction coefficient written for sliding, rolling and twisting: the Coulomb
#: limits ``mu F_n`` are then many orders of magnitude above any elastic force of a
#: small-amplitude wave, i.e. the contacts never slide (granphon's law).
NO_SLIP_FRICTION = 1e8

_METADATA = "granphon-lammps.json"
_INPUT = "in.granphon"
_DATA = "data.granphon"
_SAMPLES = "samples.granphon"
_LOG = "log.granphon"

#: Per-layer values written by the run, in the order of the samples file.
COMPONENTS = ("vx", "vy", "vz", "wx", "wy", "wz")
_ALIASES = {"L": "vx", "T": "vy", "T2": "vz", "R": "wx", "RT": "wz"}


# --------------------------------------------------------------------------------------
# the optional dependency
# --------------------------------------------------------------------------------------
def _mpich_library_dir() -> Path | None:
    """Directory holding ``libmpi.so`` of the ``mpich`` wheel, if installed."""
    try:
        from importlib import metadata

        files = metadata.files("mpich") or []
    except Exception:  # PackageNotFoundError and broken metadata alike
        return None
    for f in files:
        if "libmpi.so" in str(f):
            return Path(str(f.locate())).resolve().parent
    return None


def _lammps_package_dir() -> Path:
    """Directory of the installed ``lammps`` Python package (without importing it)."""
    import importlib.util

    spec = importlib.util.find_spec("lammps")
    if spec is None or spec.origin is None:
        raise GranphonError(f"the LAMMPS extra is not installed: {INSTALL_HINT}")
    return Path(spec.origin).resolve().parent


def _import_lammps():
    """Import the ``lammps`` module, preloading the mpich wheel's ``libmpi``.

    ``liblammps.so`` of the PyPI wheel links ``libmpi.so.12`` from the ``mpich``
    wheel, which lives in the environment's ``lib/`` and is not on the loader's path
    unless ``LD_LIBRARY_PATH`` says so.  Loading it globally first (ctypes,
    ``RTLD_GLOBAL``) satisfies the dependency without touching the environment.
    """
    try:
        import lammps  # noqa: F401  (the optional extra)
    except ImportError:
        raise GranphonError(f"the LAMMPS extra is not installed: {INSTALL_HINT}") from None
    libdir = _mpich_library_dir()
    if libdir is not None:
        import ctypes

        for name in ("libmpi.so.12", "libmpi.so"):
            path = libdir / name
            if path.exists():
                try:
                    ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
                except OSError:
                    continue
                break
    return lammps


def lammps_available() -> bool:
    """True when the ``lammps`` module imports and has the GRANULAR package."""
    try:
        lammps = _import_lammps()
        lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    except Exception:
        return False
    try:
        return bool(lmp.has_package("GRANULAR"))
    finally:
        lmp.close()


def _lammps_env() -> dict:
    """Environment for the ``lmp`` binary: the mpich wheel's lib/ on LD_LIBRARY_PATH."""
    env = dict(os.environ)
    libdir = _mpich_library_dir()
    if libdir is not None:
        old = env.get("LD_LIBRARY_PATH", "")
        env["LD_LIBRARY_PATH"] = f"{libdir}:{old}" if old else str(libdir)
    return env


# --------------------------------------------------------------------------------------
# the contact-law mapping
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class GranularCoefficients:
    """``pair_coeff`` of one pair of LAMMPS atom types (granphon's linear law).

    Attributes
    ----------
    type_i, type_j : int
        LAMMPS atom types (1-based), one type per distinct bead diameter.
    diameter_i, diameter_j : float
        Bead diameters of the two types, m.
    k_n : float
        ``hooke`` normal stiffness = granphon ``k_n`` (N/m): LAMMPS's normal force is
        ``k_n delta`` with ``delta`` the overlap.
    k_t : float
        ``linear_history`` tangential stiffness = granphon ``k_s`` (N/m): LAMMPS
        accumulates the contact-point slip ``int v_t - (r_i w_i + r_j w_j) x n dt``,
        which for small motions is granphon's tangential ``delta``.
    k_roll : float
        ``sds`` rolling stiffness = ``g_b / R_eff^2`` (N/m): LAMMPS's rolling
        displacement is ``R_eff (theta_i - theta_j) x n`` and its torque
        ``R_eff n x F_r``, so the torque is ``k_roll R_eff^2`` per radian.
    k_twist : float
        ``sds`` twisting stiffness = granphon ``g_t`` (N m/rad): the twisting torque
        is ``k_twist n.(theta_i - theta_j)``.
    friction : float
        Coulomb coefficient used for sliding, rolling and twisting (no slip).
    """

    type_i: int
    type_j: int
    diameter_i: float
    diameter_j: float
    k_n: float
    k_t: float
    k_roll: float
    k_twist: float
    friction: float = NO_SLIP_FRICTION

    @property
    def effective_radius(self) -> float:
        """``R_eff = r_i r_j / (r_i + r_j)`` in m (LAMMPS's ``Reff``)."""
        r_i, r_j = self.diameter_i / 2, self.diameter_j / 2
        return r_i * r_j / (r_i + r_j)

    def pair_coeff(self) -> str:
        """The LAMMPS ``pair_coeff`` line (zero damping, no-slip friction)."""
        mu = _num(self.friction)
        line = (
            f"pair_coeff {self.type_i} {self.type_j} hooke {_num(self.k_n)} 0.0 "
            f"tangential linear_history {_num(self.k_t)} 0.0 {mu}"
        )
        if self.k_roll > 0:
            line += f" rolling sds {_num(self.k_roll)} 0.0 {mu}"
        if self.k_twist > 0:
            line += f" twisting sds {_num(self.k_twist)} 0.0 {mu}"
        return line + " damping velocity"


def _num(x: float) -> str:
    """A float written so that LAMMPS reads back the same double."""
    return repr(float(x))


def _bead_types(diameter: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """LAMMPS types (1-based) per bead and the diameter of each type (m)."""
    d = np.asarray(diameter, float)
    key = np.round(d / d.max(), 12)
    _, first, types = np.unique(key, return_index=True, return_inverse=True)
    return types.ravel() + 1, d[first]


def granular_coefficients(crystal: GranularCrystal) -> list[GranularCoefficients]:
    """The LAMMPS ``pair_coeff`` data of a crystal's contact law, per pair of types.

    One LAMMPS atom type per distinct bead diameter; the stiffnesses come from the
    crystal's own contact law (``contact.stiffness(r_i, r_j)``), so Hertz-Mindlin
    linearisations of polydisperse packings map pair by pair.

    Parameters
    ----------
    crystal : GranularCrystal
        Any granphon crystal.

    Returns
    -------
    list of GranularCoefficients
        For every type pair ``i <= j``; see :class:`GranularCoefficients` for the
        mapping ``k_n -> hooke``, ``k_s -> linear_history``,
        ``g_b -> sds rolling (g_b / R_eff^2)``, ``g_t -> sds twisting``.
    """
    if not isinstance(crystal, GranularCrystal):
        raise GranphonError(
            f"expected a granphon GranularCrystal, got {type(crystal).__name__}: build one "
            "with granphon.GranularCrystal(atoms, contact)"
        )
    _, type_d = _bead_types(crystal.atoms.arrays["diameter"])
    out = []
    for ti in range(len(type_d)):
        for tj in range(ti, len(type_d)):
            r_i, r_j = type_d[ti] / 2, type_d[tj] / 2
            k_n, k_s, g_b, g_t = (float(v) for v in crystal.contact.stiffness(r_i, r_j))
            r_eff = r_i * r_j / (r_i + r_j)
            out.append(
                GranularCoefficients(
                    ti + 1,
                    tj + 1,
                    float(type_d[ti]),
                    float(type_d[tj]),
                    k_n=k_n,
                    k_t=k_s,
                    k_roll=g_b / r_eff**2,
                    k_twist=g_t,
                )
            )
    return out


def _positive_ints(name: str, values, n: int) -> tuple[int, ...]:
    try:
        vals = tuple(int(v) for v in values)
        ok = len(vals) == n and all(v == f for v, f in zip(vals, values, strict=True))
    except (TypeError, ValueError):
        ok = False
    if not ok or any(v < 1 for v in vals):
        raise GranphonError(f"{name} must be {n} positive integer(s), got {values!r}")
    return vals


# --------------------------------------------------------------------------------------
# writing a run
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LammpsJob:
    """A LAMMPS run written by :func:`write_lammps` (all quantities SI).

    Attributes
    ----------
    directory : Path
        Folder holding ``in.granphon``, ``data.granphon`` and, after the run,
        ``samples.granphon`` and ``log.granphon``.
    n_beads, n_layers : int
        Beads of the supercell and layers along the propagation axis.
    layer_spacing : float
        Layer spacing of the pre-compressed packing, m.
    timestep : float
        Integration step, s.
    sample_every, n_samples : int
        Steps between samples and number of samples (the run has
        ``sample_every * (n_samples - 1)`` steps).
    precompression : float
        Relative static compression (dimensionless).
    excitation : str
        Kicked component of layer 0 (one of ``vx vy vz wx wy wz``).
    amplitude : float
        Initial velocity (m/s) or angular velocity (rad/s) of layer 0.
    axis : int
        Propagation axis (0, 1, 2 for x, y, z), normal to the layers.
    coefficients : tuple of GranularCoefficients
        The ``pair_coeff`` data written (see :func:`granular_coefficients`).
    """

    directory: Path
    n_beads: int
    n_layers: int
    layer_spacing: float
    timestep: float
    sample_every: int
    n_samples: int
    precompression: float
    excitation: str
    amplitude: float
    axis: int = 0
    coefficients: tuple = field(default=(), repr=False)

    @property
    def sample_dt(self) -> float:
        """Time between samples, s."""
        return self.timestep * self.sample_every

    @property
    def n_steps(self) -> int:
        """Number of time steps of the run."""
        return self.sample_every * (self.n_samples - 1)

    @property
    def input_file(self) -> Path:
        """The LAMMPS input script."""
        return self.directory / _INPUT

    def command(self, ranks: int = 1) -> list[str]:
        """The command line that runs this job on ``ranks`` MPI ranks (cwd: directory)."""
        lmp = ["lmp", "-in", _INPUT, "-log", _LOG, "-screen", "none", "-nocite"]
        return lmp if ranks == 1 else ["mpirun", "-np", str(ranks), *lmp]


def _max_frequency(crystal: GranularCrystal) -> float:
    """Largest angular frequency (rad/s) on a k-mesh of the whole Brillouin zone."""
    n = 6
    f = (np.arange(n) + 0.5) / n - 0.5
    frac = np.stack(np.meshgrid(f, f, f, indexing="ij"), -1).reshape(-1, 3)
    frac = np.concatenate([frac, np.eye(3) * 0.5, [[0.5, 0.5, 0.5], [0.0, 0.0, 0.0]]])
    return float(crystal.omega(frac @ crystal.reciprocal_cell).max())


def _resolve_excitation(excitation: str) -> str:
    comp = _ALIASES.get(excitation, excitation)
    if comp not in COMPONENTS:
        raise GranphonError(
            f"unknown excitation {excitation!r}: choose one of {', '.join(COMPONENTS)} "
            f"(velocity or angular velocity component of layer 0) or an alias "
            f"{', '.join(f'{k}={v}' for k, v in _ALIASES.items())}"
        )
    return comp


def write_lammps(
    crystal: GranularCrystal,
    directory,
    n_layers: int = 64,
    cross_section: tuple[int, int] = (2, 2),
    n_samples: int = 512,
    sample_every: int = 10,
    timestep: float | None = None,
    direction="x",
    excitation: str = "vy",
    amplitude: float | None = None,
    precompression: float = DEFAULT_PRECOMPRESSION,
    overwrite: bool = False,
) -> LammpsJob:
    """Write a LAMMPS run of a layered supercell of ``crystal`` with its contact law.

    The supercell (:func:`layered_supercell`) is pre-compressed by the factor
    ``1 - precompression`` (every contact then overlaps by ``precompression`` of its
    length), every bead of layer 0 gets the initial velocity (or angular velocity)
    ``amplitude`` in the component ``excitation`` -- a kick that excites every wave
    number along x -- and LAMMPS integrates (``fix nve/sphere``, velocity Verlet)
    without dissipation, writing the per-layer means of ``vx vy vz`` (m/s) and
    ``omegax omegay omegaz`` (rad/s) every ``sample_every`` steps (``fix
    ave/chunk`` on ``compute chunk/atom bin/1d x``).

    Parameters
    ----------
    crystal : GranularCrystal
        The crystal; its contact law is mapped by :func:`granular_coefficients`.
    directory : str or Path
        Existing folder to write ``in.granphon``, ``data.granphon`` and
        ``granphon-lammps.json`` into.
    n_layers, cross_section
        Supercell size (see :func:`layered_supercell`).
    n_samples, sample_every : int
        Number of samples and steps between them.
    timestep : float, optional
        Integration step in s; default ``2 pi / omega_max / 40`` with ``omega_max``
        the largest frequency of the crystal (rad/s).
    excitation : str
        ``vx vy vz`` (m/s) or ``wx wy wz`` (rad/s) of layer 0; aliases ``L`` (vx),
        ``T`` (vy), ``R`` (wx).
    amplitude : float, optional
        Kick size in m/s (rad/s for rotations); default such that displacements stay
        about ``1e-2`` of the static overlap (positions are rounded to ~1e-16 of the
        box size, so much smaller waves get noisy).
    precompression : float
        Static relative compression, default 1e-5.  Keep the wave amplitude far
        below the static overlap ``precompression * a``: contacts must never open.
    overwrite : bool
        Replace existing files of a previous run.

    Returns
    -------
    LammpsJob
        What was written; run it with :func:`run_lammps`.
    """
    if not isinstance(crystal, GranularCrystal):
        raise GranphonError(
            f"expected a granphon GranularCrystal, got {type(crystal).__name__}: build one "
            "with granphon.GranularCrystal(atoms, contact)"
        )
    directory = Path(directory)
    if not directory.is_dir():
        raise GranphonError(
            f"output directory {str(directory)!r} does not exist: create it first "
            f"(mkdir -p {directory})"
        )
    outputs = [directory / f for f in (_INPUT, _DATA, _METADATA, _SAMPLES, _LOG)]
    existing = [p.name for p in outputs if p.exists()]
    if existing and not overwrite:
        raise GranphonError(
            f"{directory} already holds {', '.join(existing)}: pass overwrite=True "
            "(command line: --force) to replace them, or choose another directory"
        )
    comp = _resolve_excitation(excitation)
    axis = _resolve_axis(direction)
    (n_samples,) = _positive_ints("n_samples", (n_samples,), 1)
    (sample_every,) = _positive_ints("sample_every", (sample_every,), 1)
    if n_samples < 8:
        raise GranphonError(f"n_samples must be at least 8 for a spectrum, got {n_samples}")
    precompression = float(precompression)
    if not np.isfinite(precompression) or not 0 < precompression < 1e-2:
        raise GranphonError(
            f"precompression must be in (0, 1e-2) (relative static overlap; 1e-5 is the "
            f"default), got {precompression!r}"
        )

    omega_max = _max_frequency(crystal)
    if timestep is None:
        timestep = 2 * np.pi / omega_max / 40
    timestep = float(timestep)
    if not np.isfinite(timestep) or timestep <= 0:
        raise GranphonError(f"timestep must be a positive time in s, got {timestep!r}")
    if omega_max * timestep >= 1.0:
        raise GranphonError(
            f"timestep {timestep:.3g} s is too large for the fastest mode "
            f"(omega_max = {omega_max:.4g} rad/s; velocity Verlet needs omega dt < 2, "
            f"use dt < {1.0 / omega_max:.3g} s for accuracy)"
        )

    box, pos, diameter, density, spacing = _box_geometry(
        crystal, n_layers, cross_section, axis, precompression
    )
    n_layers = int(n_layers)
    overlap = precompression * float(np.min(diameter))
    if amplitude is None:
        # a kicked layer moves about amplitude / omega: keep that ~1e-2 of the static
        # overlap (contacts never open, and far above the rounding of the positions)
        amplitude = 1e-2 * overlap * omega_max / 4
        if comp.startswith("w"):
            amplitude /= float(np.mean(diameter)) / 2
    amplitude = float(amplitude)
    if not np.isfinite(amplitude) or amplitude <= 0:
        raise GranphonError(
            f"amplitude must be a positive number (m/s or rad/s), got {amplitude!r}"
        )
    types, type_d = _bead_types(diameter)
    coeffs = granular_coefficients(crystal)
    _write_data(directory / _DATA, box, pos, types, diameter, density, len(type_d))
    skin = 0.01 * float(np.min(type_d))
    total_steps = sample_every * (n_samples - 1)
    kick = {c: 0.0 for c in COMPONENTS}
    kick[comp] = amplitude
    kick_region = ["INF"] * 6
    kick_region[2 * axis : 2 * axis + 2] = ["0.0", _num(spacing)]
    lines = [
        f"# granphon -> LAMMPS: {len(pos)} beads, {n_layers} layers along {'xyz'[axis]}, "
        f"cross section {cross_section[0]}x{cross_section[1]}",
        f"# {crystal.contact!r}",
        "# written by granphon.lammps.write_lammps; run: lmp -in in.granphon",
        "variable dir index .",
        "units si",
        "atom_style sphere",
        "atom_modify map array",
        "boundary p p p",
        "newton on",
        "comm_modify vel yes",
        "read_data ${dir}/" + _DATA,
        "pair_style granular",
        *(c.pair_coeff() for c in coeffs),
        f"neighbor {_num(skin)} bin",
        "neigh_modify delay 0 every 1 check yes",
        f"timestep {_num(timestep)}",
        "fix integrate all nve/sphere",
        f"region kick block {' '.join(kick_region)} units box",
        "group kick region kick",
        f"velocity kick set {_num(kick['vx'])} {_num(kick['vy'])} {_num(kick['vz'])} "
        "sum no units box",
        f"set group kick omega {_num(kick['wx'])} {_num(kick['wy'])} {_num(kick['wz'])}",
        f"compute layer all chunk/atom bin/1d {'xyz'[axis]} 0.0 {_num(spacing)} units box",
        "compute spin all property/atom omegax omegay omegaz",
        f"fix samples all ave/chunk {sample_every} 1 {sample_every} layer "
        "vx vy vz c_spin[1] c_spin[2] c_spin[3] norm sample "
        "file ${dir}/" + _SAMPLES + ' format " %.17g"',
        "thermo_style custom step time ke pe",
        f"thermo {max(total_steps // 10, 1)}",
        f"run {total_steps}",
        "",
    ]
    (directory / _INPUT).write_text("\n".join(lines))
    job = LammpsJob(
        directory=directory,
        n_beads=len(pos),
        n_layers=int(n_layers),
        layer_spacing=float(spacing),
        axis=axis,
        timestep=timestep,
        sample_every=sample_every,
        n_samples=n_samples,
        precompression=precompression,
        excitation=comp,
        amplitude=amplitude,
        coefficients=tuple(coeffs),
    )
    meta = {
        "n_beads": job.n_beads,
        "n_layers": job.n_layers,
        "layer_spacing": job.layer_spacing,
        "timestep": job.timestep,
        "sample_every": job.sample_every,
        "n_samples": job.n_samples,
        "precompression": job.precompression,
        "axis": "xyz"[job.axis],
        "excitation": job.excitation,
        "amplitude": job.amplitude,
        "omega_max": omega_max,
        "units": "SI: m, s, m/s, rad/s",
    }
    (directory / _METADATA).write_text(json.dumps(meta, indent=1))
    return job


def _resolve_axis(direction) -> int:
    """Index 0, 1, 2 of a propagation direction along x, y or z."""
    if isinstance(direction, str) and direction.lower() in ("x", "y", "z"):
        return "xyz".index(direction.lower())
    try:
        d = np.asarray(direction, float).reshape(3)
    except (TypeError, ValueError):
        d = None
    if d is not None and np.all(np.isfinite(d)) and np.count_nonzero(np.abs(d) > 1e-12) == 1:
        if d[np.argmax(np.abs(d))] > 0:
            return int(np.argmax(np.abs(d)))
    raise GranphonError(
        f"direction must be 'x', 'y' or 'z' (or a positive Cartesian axis vector), got "
        f"{direction!r}: the LAMMPS layers are bins along a box axis; rotate the packing so "
        "that the propagation direction is a Cartesian axis"
    )


def _box_geometry(
    crystal: GranularCrystal, n_layers, cross_section, axis: int, precompression: float
):
    """Pre-compressed orthogonal box of the layered supercell, layer ``l`` centred at
    ``(l + 1/2) spacing`` along ``axis``; returns box lengths (3,), positions (N, 3),
    diameters, densities (N,) and the layer spacing (all SI)."""
    from .simulate import layered_supercell

    sc = layered_supercell(crystal, n_layers, cross_section, direction=np.eye(3)[axis])
    cell = np.asarray(sc.cell)
    lengths = np.linalg.norm(cell, axis=1)
    dominant = np.argmax(np.abs(cell), axis=1)
    aligned = np.abs(cell[np.arange(3), dominant]) > lengths * (1 - 1e-12)
    if not np.all(aligned) or sorted(dominant) != [0, 1, 2]:
        raise GranphonError(
            f"the layered supercell along {'xyz'[axis]} is not an orthogonal box along x, y, z "
            f"(cell rows {np.round(cell / lengths[:, None], 6).tolist()}): LAMMPS bins the "
            "layers in an orthogonal box; rotate the packing so that lattice vectors lie "
            "along x, y and z"
        )
    box = np.empty(3)
    box[dominant] = lengths  # a row along -x spans the same periodic box as one along +x
    atoms = sc.to_atoms()
    _check_contacts_close(crystal, precompression)
    shrink = 1.0 - precompression
    spacing = sc.layer_spacing * shrink
    box = box * shrink
    pos = atoms.get_positions() * shrink
    resid = pos[:, axis] - sc.layer * spacing
    resid -= box[axis] * np.round((resid - resid[0]) / box[axis])
    offset = np.mean(resid)
    if np.ptp(resid) > 1e-6 * spacing:
        raise GranphonError(
            "the beads of a layer do not share one plane normal to "
            f"{'xyz'[axis]}: the per-layer bins would mix layers"
        )
    pos[:, axis] += spacing / 2 - offset
    pos = np.mod(pos, box)
    return box, pos, atoms.arrays["diameter"], atoms.arrays["density"], spacing


def _check_contacts_close(crystal: GranularCrystal, precompression: float) -> None:
    """Every granphon contact must overlap after the pre-compression."""
    c = crystal.contacts
    dist = np.linalg.norm(c.vector, axis=1) * (1.0 - precompression)
    if np.any(dist >= c.r_i + c.r_j):
        k = int(np.argmax(dist - (c.r_i + c.r_j)))
        raise GranphonError(
            f"contact {c.i[k]}-{c.j[k]} stays open after the pre-compression (centre "
            f"distance {dist[k]:.9g} m >= sum of radii {c.r_i[k] + c.r_j[k]:.9g} m): LAMMPS "
            "only sees overlapping beads as touching; raise precompression or make the "
            "beads touch exactly"
        )


def _write_data(path: Path, box, pos, types, diameter, density, n_types: int) -> None:
    """LAMMPS data file, ``atom_style sphere``: id type diameter density x y z."""
    n = len(pos)
    head = [
        "granphon packing (SI units: m, kg/m^3)",
        "",
        f"{n} atoms",
        f"{n_types} atom types",
        "",
        f"0.0 {_num(box[0])} xlo xhi",
        f"0.0 {_num(box[1])} ylo yhi",
        f"0.0 {_num(box[2])} zlo zhi",
        "",
        "Atoms # sphere",
        "",
    ]
    table = np.column_stack([np.arange(1, n + 1), types, diameter, density, pos])
    with open(path, "w") as fh:
        fh.write("\n".join(head) + "\n")
        np.savetxt(fh, table, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g"])


# --------------------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------------------
def _job_from_directory(directory) -> tuple[Path, dict]:
    directory = Path(directory)
    meta_path = directory / _METADATA
    if not meta_path.is_file():
        raise GranphonError(
            f"{directory} holds no granphon LAMMPS run ({_METADATA} missing): write one with "
            "granphon.lammps.write_lammps(crystal, directory)"
        )
    return directory, json.loads(meta_path.read_text())


def run_lammps(
    job,
    ranks: int = 1,
    in_process: bool | None = None,
    mpirun: str | None = None,
    timeout: float | None = None,
) -> LayerSamples:
    """Run a written job and read its per-layer samples back.

    Parameters
    ----------
    job : LammpsJob or str or Path
        What :func:`write_lammps` returned, or its directory.
    ranks : int
        MPI ranks.  ``1`` runs in this process through the ``lammps`` Python module
        (unless ``in_process=False``); more runs ``mpirun -np ranks lmp -in
        in.granphon`` in the job's directory.
    in_process : bool, optional
        Force the in-process (True) or subprocess (False) route for one rank.
    mpirun : str, optional
        The MPI launcher (default: ``mpirun`` on PATH, e.g. the mpich wheel's).
    timeout : float, optional
        Seconds after which a subprocess run is killed.

    Returns
    -------
    LayerSamples
        With ``elapsed`` (s, wall time of LAMMPS) and ``neighbor_builds`` set.
    """
    directory = Path(job.directory) if isinstance(job, LammpsJob) else Path(job)
    directory, _ = _job_from_directory(directory)
    (ranks,) = _positive_ints("ranks", (ranks,), 1)
    if in_process is None:
        in_process = ranks == 1
    if in_process and ranks != 1:
        raise GranphonError("an in-process run uses one rank: pass ranks=1 or in_process=False")
    for stale in (_SAMPLES, _LOG):
        (directory / stale).unlink(missing_ok=True)
    start = time.perf_counter()
    if in_process:
        lammps = _import_lammps()
        # relative paths (the input's ${dir} defaults to ".") resolve against the job's
        # directory: LAMMPS cannot take a path with blanks through a variable
        args = ["-log", _LOG, "-screen", "none", "-nocite"]
        cwd = os.getcwd()
        os.chdir(directory)
        try:
            try:
                lmp = lammps.lammps(cmdargs=args)
            except Exception as exc:
                raise GranphonError(
                    f"LAMMPS could not start: {exc}; reinstall with {INSTALL_HINT}"
                ) from exc
            try:
                lmp.file(_INPUT)
            except Exception as exc:
                raise GranphonError(
                    f"LAMMPS stopped with an error: {exc} (see {directory / _LOG})"
                ) from exc
            finally:
                lmp.close()
        finally:
            os.chdir(cwd)
    else:
        binary = _lammps_package_dir() / "lmp"
        if not binary.exists():
            found = shutil.which("lmp")
            if found is None:
                raise GranphonError(f"no LAMMPS executable 'lmp' found: {INSTALL_HINT}")
            binary = Path(found)
        cmd = [str(binary), "-in", _INPUT, "-log", _LOG, "-screen", "none", "-nocite"]
        if ranks > 1:
            launcher = mpirun or shutil.which("mpirun") or shutil.which("mpiexec")
            if launcher is None:
                raise GranphonError(
                    f"no MPI launcher (mpirun/mpiexec) on PATH for {ranks} ranks: install "
                    f"{INSTALL_HINT} or pass mpirun='/path/to/mpirun'"
                )
            cmd = [launcher, "-np", str(ranks), *cmd]
        try:
            proc = subprocess.run(
                cmd,
                cwd=directory,
                env=_lammps_env(),
                capture_output=True,
                text=True,
                timeout=timeout,
            )
        except subprocess.TimeoutExpired:
            raise GranphonError(
                f"LAMMPS did not finish within {timeout} s: raise the "
                "timeout or shorten the run (n_samples)"
            ) from None
        if proc.returncode != 0:
            tail = (proc.stdout + proc.stderr).strip().splitlines()[-5:]
            raise GranphonError(
                f"LAMMPS failed (exit {proc.returncode}): {' | '.join(tail)} "
                f"(see {directory / _LOG})"
            )
    elapsed = time.perf_counter() - start
    samples = read_layer_samples(directory)
    samples.elapsed = elapsed
    samples.ranks = ranks
    return samples


# --------------------------------------------------------------------------------------
# reading back
# --------------------------------------------------------------------------------------
@dataclass
class LayerSamples:
    """Per-layer mean velocities and angular velocities of a LAMMPS run.

    Attributes
    ----------
    time : ndarray (n_samples,)
        Sample times, s (0 is the kick).
    velocity : ndarray (n_samples, n_layers, 3)
        Layer means of ``(vx, vy, vz)``, m/s.
    angular_velocity : ndarray (n_samples, n_layers, 3)
        Layer means of ``(omegax, omegay, omegaz)``, rad/s.
    layer_spacing : float
        m.
    sample_dt : float
        s.
    elapsed : float
        Wall time of the LAMMPS run, s (NaN when only read from files).
    neighbor_builds : int
        Neighbour-list rebuilds during the run (from the log; -1 if unknown).  0 means
        the contacts never changed: a linear run.
    ranks : int
        MPI ranks of the run (1 when only read from files).
    """

    time: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    layer_spacing: float
    sample_dt: float
    elapsed: float = float("nan")
    neighbor_builds: int = -1
    ranks: int = 1

    @property
    def n_layers(self) -> int:
        """Number of layers."""
        return self.velocity.shape[1]

    def component(self, name: str) -> np.ndarray:
        """Samples of one component, shape (n_samples, n_layers): ``vx vy vz`` (m/s),
        ``wx wy wz`` (rad/s) or an alias ``L T R RT``."""
        comp = _resolve_excitation(name)
        i = COMPONENTS.index(comp)
        return self.velocity[:, :, i] if i < 3 else self.angular_velocity[:, :, i - 3]

    def dispersion_map(self, component: str = "vy"):
        """2D FFT of one component with granphon's own analysis,
        :func:`granphon.simulate.dispersion_map`: returns ``(k, omega, magnitude)``
        (rad/m, rad/s, arbitrary)."""
        from .simulate import dispersion_map

        return dispersion_map(self.component(component), self.layer_spacing, self.sample_dt)


def read_layer_samples(directory) -> LayerSamples:
    """Read the per-layer samples of a finished run in ``directory``.

    Parses the ``fix ave/chunk`` file (``samples.granphon``: per sample a line
    ``step n_chunks count`` then one line per layer ``chunk coord count vx vy vz
    wx wy wz``) and the neighbour-list builds from ``log.granphon``.
    """
    directory, meta = _job_from_directory(directory)
    path = directory / _SAMPLES
    if not path.is_file():
        raise GranphonError(
            f"{path} does not exist: run the job first (granphon.lammps.run_lammps or "
            f"`lmp -in {_INPUT}` in {directory})"
        )
    n_layers = int(meta["n_layers"])
    rows = []
    steps = []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or not line.strip():
                continue
            parts = line.split()
            if len(parts) == 3:
                steps.append(int(parts[0]))
                if int(parts[1]) != n_layers:
                    raise GranphonError(
                        f"{path}: {parts[1]} chunks per sample but the job has {n_layers} "
                        "layers (the binning along x does not match the layers)"
                    )
            else:
                rows.append([float(v) for v in parts[3:9]])
    data = np.asarray(rows, float)
    n_samples = len(steps)
    if n_samples == 0 or data.shape != (n_samples * n_layers, 6):
        raise GranphonError(f"{path} is incomplete or not a granphon samples file")
    data = data.reshape(n_samples, n_layers, 6)
    dt = float(meta["timestep"])
    builds = -1
    log = directory / _LOG
    if log.is_file():
        for line in log.read_text(errors="replace").splitlines():
            if line.startswith("Neighbor list builds"):
                builds = int(line.split("=")[1])
    return LayerSamples(
        time=np.asarray(steps, float) * dt,
        velocity=data[:, :, :3].copy(),
        angular_velocity=data[:, :, 3:].copy(),
        layer_spacing=float(meta["layer_spacing"]),
        sample_dt=dt * int(meta["sample_every"]),
        neighbor_builds=builds,
    )
