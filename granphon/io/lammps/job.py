"""A written LAMMPS run: :class:`LammpsJob`, its input script and :func:`write_lammps`.

A job is a directory holding ``in.granphon`` (the input script,
:func:`input_script`), ``data.granphon`` (the pre-compressed box,
:func:`~granphon.io.lammps.box.write_data_file`) and ``granphon-lammps.json`` (the
job's fields, :func:`read_job`); the run adds ``samples.granphon`` and
``log.granphon``.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ...crystal import GranularCrystal
from ...errors import GranphonError, check_int, check_positive
from ...simulate import supercell_omega_max
from .. import check_output_path
from .box import LammpsBox, lammps_box, resolve_axis, static_forces, write_data_file
from .coefficients import (
    GranularCoefficients,
    check_crystal,
    granular_coefficients,
    lammps_number,
    wall_coefficients,
)
from .components import ALONG_X, COMPONENTS, resolve_component

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "DEFAULT_PRECOMPRESSION",
    "LammpsJob",
    "input_script",
    "read_job",
    "write_lammps",
]

#: Static relative pre-compression of the packing (positions and cell scaled by
#: ``1 - DEFAULT_PRECOMPRESSION``).  Contacts at exactly zero overlap flicker in
#: LAMMPS (rounding decides whether they touch); a small static overlap keeps
#: every granphon contact closed as long as the wave amplitude stays far below it.
DEFAULT_PRECOMPRESSION = 1e-5

METADATA = "granphon-lammps.json"
INPUT = "in.granphon"
DATA = "data.granphon"
SAMPLES = "samples.granphon"
LOG = "log.granphon"


def _frame(axis: int, transverse: tuple) -> np.ndarray:
    """Rows ``l, t1, t2`` (3, 3) of propagation along box axis ``axis``."""
    return np.array([np.eye(3)[axis], *transverse])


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
    transverse : tuple of two 3-tuples
        The supercell's transverse axes ``t1``, ``t2``
        (:attr:`~granphon.simulate.LayeredSupercell.transverse`): with the axis, the
        frame in which the names ``L T T2 R RT`` are resolved (:attr:`frame`).
    boundary : str
        LAMMPS ``boundary``: ``"p p p"``, ``f`` along a slab's normal.
    walls : tuple of (int, str, float)
        Box axis, side (``"lo"``/``"hi"``) and coordinate (m) of each rigid wall.
    wall_coefficients : tuple of (int, GranularCoefficients)
        ``fix wall/gran granular`` data per wall and bead type
        (:func:`~granphon.io.lammps.coefficients.wall_coefficients`).
    static_force : tuple of 3-tuples
        Static force (N) on each basis bead of the pre-compressed packing
        (:func:`~granphon.io.lammps.box.static_forces`), cancelled by ``fix addforce``.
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
    coefficients: tuple[GranularCoefficients, ...] = field(default=(), repr=False)
    transverse: tuple[tuple[float, float, float], ...] = ALONG_X[1:]
    boundary: str = "p p p"
    walls: tuple = ()
    wall_coefficients: tuple = field(default=(), repr=False)
    static_force: tuple = field(default=(), repr=False)

    @property
    def frame(self) -> np.ndarray:
        """Rows ``l, t1, t2`` (3, 3): the propagation axis and the transverse axes."""
        return _frame(self.axis, self.transverse)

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
        return self.directory / INPUT

    def lammps_arguments(self) -> list[str]:
        """LAMMPS's command-line options of the run, without ``-in`` (the log file,
        no screen output); relative to the job's directory."""
        return ["-log", LOG, "-screen", "none", "-nocite"]

    def command(self, ranks: int = 1, lmp: str = "lmp", mpirun: str = "mpirun") -> list[str]:
        """The command line that runs this job on ``ranks`` MPI ranks (cwd: directory).

        ``lmp`` and ``mpirun`` name the LAMMPS executable and the MPI launcher (used
        for ``ranks > 1`` only).
        """
        line = [lmp, "-in", INPUT, *self.lammps_arguments()]
        return line if ranks == 1 else [mpirun, "-np", str(ranks), *line]


def input_script(job: LammpsJob, comment: str = "") -> str:
    """The LAMMPS input of ``job`` (pure: reads nothing, writes nothing).

    ``units si``, ``atom_style sphere``, the data file, ``pair_style granular`` with
    the job's coefficients, a neighbour skin of 1 % of the smallest bead, ``fix
    nve/sphere``, the kick of layer 0 and the per-layer ``fix ave/chunk`` samples.
    ``comment`` is written as a second header line (e.g. the contact law).
    """
    num = lammps_number
    axis = "xyz"[job.axis]
    skin = 0.01 * min(min(c.diameter_i, c.diameter_j) for c in job.coefficients)
    kick = dict.fromkeys(COMPONENTS, 0.0)
    kick[job.excitation] = job.amplitude
    region = ["INF"] * 6
    region[2 * job.axis : 2 * job.axis + 2] = ["0.0", num(job.layer_spacing)]
    lines = [
        f"# granphon -> LAMMPS: {job.n_beads} beads, {job.n_layers} layers along {axis}",
        *([f"# {comment}"] if comment else []),
        f"# written by granphon.lammps.write_lammps; run: lmp -in {INPUT}",
        "variable dir index .",
        "units si",
        "atom_style sphere",
        "atom_modify map array",
        f"boundary {job.boundary}",
        "newton on",
        "comm_modify vel yes",
        "read_data ${dir}/" + DATA,
        "pair_style granular",
        *(c.pair_coeff() for c in job.coefficients),
        *_wall_lines(job),
        *_balance_lines(job),
        f"neighbor {num(skin)} bin",
        "neigh_modify delay 0 every 1 check yes",
        f"timestep {num(job.timestep)}",
        "fix integrate all nve/sphere",
        f"region kick block {' '.join(region)} units box",
        "group kick region kick",
        f"velocity kick set {num(kick['vx'])} {num(kick['vy'])} {num(kick['vz'])} sum no units box",
        f"set group kick omega {num(kick['wx'])} {num(kick['wy'])} {num(kick['wz'])}",
        f"compute layer all chunk/atom bin/1d {axis} 0.0 {num(job.layer_spacing)} units box",
        "compute spin all property/atom omegax omegay omegaz",
        f"fix samples all ave/chunk {job.sample_every} 1 {job.sample_every} layer "
        "vx vy vz c_spin[1] c_spin[2] c_spin[3] norm sample "
        "file ${dir}/" + SAMPLES + ' format " %.17g"',
        "thermo_style custom step time ke pe",
        f"thermo {max(job.n_steps // 10, 1)}",
        f"run {job.n_steps}",
        "",
    ]
    return "\n".join(lines)


def _wall_lines(job: LammpsJob) -> list[str]:
    """``fix wall/gran granular`` per wall and bead type (one model per fix)."""
    lines = [
        f"group walltype{t} type {t}" for t in sorted({c.type_i for _, c in job.wall_coefficients})
    ]
    for w, coef in job.wall_coefficients:
        axis, side, where = job.walls[w]
        planes = f"{lammps_number(where)} NULL" if side == "lo" else f"NULL {lammps_number(where)}"
        lines.append(
            f"fix wall{w}type{coef.type_i} walltype{coef.type_i} wall/gran granular "
            f"{coef.model_args()} {'xyz'[axis]}plane {planes}"
        )
    return lines


def _balance_lines(job: LammpsJob) -> list[str]:
    """Constant forces cancelling the static forces of the pre-compressed packing
    (atom IDs are ``cell * n_basis + b + 1``)."""
    force = np.asarray(job.static_force, float).reshape(-1, 3)
    if not np.any(force):
        return []
    n = len(force)
    lines = []
    for i, name in enumerate("xyz"):
        terms = [
            f"({lammps_number(-f)})" + (f"*(((id-1)%{n})=={b})" if n > 1 else "")
            for b, f in enumerate(force[:, i])
            if f != 0
        ]
        lines.append(f'variable balance{name} atom "{"+".join(terms) or "0.0"}"')
    return [*lines, "fix balance all addforce v_balancex v_balancey v_balancez"]


def job_metadata(job: LammpsJob, **extra: Any) -> str:
    """``granphon-lammps.json`` of a job: its fields (``dataclasses.asdict``, without
    the directory, which is where the file lies) and ``extra`` entries."""
    meta = dataclasses.asdict(job)
    del meta["directory"]
    meta.update(extra, units="SI: m, s, m/s, rad/s")
    return json.dumps(meta, indent=1)


def read_job(directory: str | Path) -> LammpsJob:
    """The :class:`LammpsJob` written into ``directory`` (from its ``granphon-lammps.json``).

    Raises
    ------
    GranphonError
        ``directory`` holds no granphon LAMMPS run.
    """
    directory = Path(directory)
    meta_path = directory / METADATA
    if not meta_path.is_file():
        raise GranphonError(
            f"{directory} holds no granphon LAMMPS run ({METADATA} missing): write one with "
            "granphon.lammps.write_lammps(crystal, directory)"
        )
    meta = json.loads(meta_path.read_text())
    names = {f.name for f in dataclasses.fields(LammpsJob)} - {"directory"}
    kw = {k: v for k, v in meta.items() if k in names}
    if isinstance(kw.get("axis"), str):  # files of granphon.lammps gave it by name
        kw["axis"] = "xyz".index(kw["axis"])
    kw["coefficients"] = tuple(GranularCoefficients(**c) for c in kw.get("coefficients", ()))
    kw["wall_coefficients"] = tuple(
        (int(w), GranularCoefficients(**c)) for w, c in kw.get("wall_coefficients", ())
    )
    kw["walls"] = tuple((int(a), str(side), float(x)) for a, side, x in kw.get("walls", ()))
    kw["static_force"] = tuple(tuple(float(x) for x in f) for f in kw.get("static_force", ()))
    if "transverse" in kw:
        kw["transverse"] = tuple(tuple(float(x) for x in t) for t in kw["transverse"])
    return LammpsJob(directory=directory, **kw)


def _check_outputs(directory: str | Path, force: bool) -> Path:
    """The job's directory, after checking every file a job writes or its run adds."""
    directory = Path(directory)
    for name in (INPUT, DATA, METADATA, SAMPLES, LOG):
        check_output_path(directory / name, force=force)
    return directory


def _check_sampling(n_samples: int, sample_every: int, precompression: float) -> tuple:
    """Validated ``(n_samples, sample_every, precompression)``."""
    n_samples = check_int("n_samples (samples of a spectrum)", n_samples, 8)
    sample_every = check_int("sample_every (steps between samples)", sample_every, 1)
    precompression = check_positive("precompression (relative static overlap)", precompression)
    if precompression >= 1e-2:
        raise GranphonError(
            f"precompression must be in (0, 1e-2) (relative static overlap; 1e-5 is the "
            f"default), got {precompression!r}"
        )
    return n_samples, sample_every, precompression


def _check_timestep(timestep: float | None, omega_max: float) -> float:
    """The integration step (s): ``2 pi / omega_max / 40`` by default; must resolve
    the fastest mode (``omega_max dt < 1``)."""
    if timestep is None:
        return 2 * np.pi / omega_max / 40
    timestep = check_positive("timestep (s)", timestep)
    if omega_max * timestep >= 1.0:
        raise GranphonError(
            f"timestep {timestep:.3g} s is too large for the fastest mode "
            f"(omega_max = {omega_max:.4g} rad/s; velocity Verlet needs omega dt < 2, "
            f"use dt < {1.0 / omega_max:.3g} s for accuracy)"
        )
    return timestep


def _kick_amplitude(
    amplitude: float | None, component: str, box: LammpsBox, precompression: float, omega_max: float
) -> float:
    """The kick (m/s, rad/s for rotations); by default a kicked layer moves about
    ``amplitude / omega``, ~1e-2 of the static overlap: contacts never open, and the
    motion stays far above the rounding of the positions."""
    if amplitude is not None:
        return check_positive("amplitude (m/s or rad/s)", amplitude)
    overlap = precompression * float(np.min(box.diameter))
    amplitude = 1e-2 * overlap * omega_max / 4
    if component.startswith("w"):
        amplitude /= float(np.mean(box.diameter)) / 2
    return amplitude


def _walls_and_balance(crystal: GranularCrystal, box: LammpsBox, precompression: float) -> dict:
    """The job's fields of a slab: boundary, walls, their coefficients, static forces."""
    return dict(
        boundary=box.boundary,
        walls=box.walls,
        wall_coefficients=tuple(wall_coefficients(crystal)),
        static_force=tuple(map(tuple, static_forces(crystal, precompression).tolist())),
    )


def write_lammps(
    crystal: GranularCrystal,
    directory: str | Path,
    n_layers: int = 64,
    cross_section: tuple[int, int] = (2, 2),
    n_samples: int = 512,
    sample_every: int = 10,
    timestep: float | None = None,
    direction: str | ArrayLike = "x",
    excitation: str = "vy",
    amplitude: float | None = None,
    precompression: float = DEFAULT_PRECOMPRESSION,
    overwrite: bool = False,
    *,
    force: bool = False,
) -> LammpsJob:
    """Write a LAMMPS run of a layered supercell of ``crystal`` with its contact law.

    The supercell (:func:`~granphon.simulate.layered_supercell`) is pre-compressed by
    the factor ``1 - precompression`` (every contact then overlaps by
    ``precompression`` of its length), every bead of layer 0 gets the initial velocity
    (or angular velocity) ``amplitude`` in the component ``excitation`` -- a kick that
    excites every wave number along the axis -- and LAMMPS integrates (``fix
    nve/sphere``, velocity Verlet) without dissipation, writing the per-layer means of
    ``vx vy vz`` (m/s) and ``omegax omegay omegaz`` (rad/s) every ``sample_every``
    steps (``fix ave/chunk`` on ``compute chunk/atom bin/1d``).

    Parameters
    ----------
    crystal : GranularCrystal
        The crystal; its contact law is mapped by :func:`granular_coefficients`.
    directory : str or Path
        Existing folder to write ``in.granphon``, ``data.granphon`` and
        ``granphon-lammps.json`` into.
    n_layers, cross_section
        Supercell size (see :func:`~granphon.simulate.layered_supercell`).
    n_samples, sample_every : int
        Number of samples (at least 8) and steps between them.
    timestep : float, optional
        Integration step in s; default ``2 pi / omega_max / 40``.  ``omega_max``
        (rad/s) is the simulation's :func:`~granphon.simulate.supercell_omega_max` of
        the supercell before the pre-compression: the exact highest frequency of the
        box (the pre-compression shortens the lattice but keeps the stiffnesses, so
        the box's frequencies are the same).
    direction : {"x", "y", "z"} or array_like, shape (3,)
        Propagation axis, normal to the layers (a positive Cartesian axis).
    excitation : str
        ``vx vy vz`` (m/s) or ``wx wy wz`` (rad/s) of layer 0, or a name of the
        simulation's :data:`~granphon.simulate.EXCITATIONS` (``L T T2 R RT``) in the
        supercell's frame (:func:`resolve_component`; along x: ``L`` = vx, ``T`` = vy,
        ``T2`` = vz, ``R`` = wx, ``RT`` = wz).  Only the (angular) velocity is set: an
        ``R`` kick gets no initial rotation angle, unlike the simulation's.
    amplitude : float, optional
        Kick size in m/s (rad/s for rotations); default such that displacements stay
        about ``1e-2`` of the static overlap (positions are rounded to ~1e-16 of the
        box size, so much smaller waves get noisy).
    precompression : float
        Static relative compression, default 1e-5.  Keep the wave amplitude far
        below the static overlap ``precompression * a``: contacts must never open.
    overwrite, force : bool
        Replace existing files of a previous run (``overwrite`` is the former name of
        ``force``, granphon's name for it in every writer).

    Returns
    -------
    LammpsJob
        What was written; run it with :func:`~granphon.io.lammps.run_lammps`.
    """
    check_crystal(crystal)
    directory = _check_outputs(directory, force or overwrite)
    axis = resolve_axis(direction)
    n_samples, sample_every, precompression = _check_sampling(
        n_samples, sample_every, precompression
    )
    box = lammps_box(crystal, n_layers, cross_section, axis, precompression)
    transverse = tuple(tuple(float(x) for x in t) for t in box.supercell.transverse)
    component = resolve_component(excitation, _frame(axis, transverse))
    omega_max = supercell_omega_max(box.supercell)
    job = LammpsJob(
        directory=directory,
        n_beads=len(box.positions),
        n_layers=box.supercell.n_layers,
        layer_spacing=box.layer_spacing,
        axis=axis,
        timestep=_check_timestep(timestep, omega_max),
        sample_every=sample_every,
        n_samples=n_samples,
        precompression=precompression,
        excitation=component,
        amplitude=_kick_amplitude(amplitude, component, box, precompression, omega_max),
        coefficients=tuple(granular_coefficients(crystal)),
        transverse=transverse,
        **_walls_and_balance(crystal, box, precompression),
    )
    write_data_file(directory / DATA, box)
    c1, c2 = box.supercell.cross_section
    comment = f"cross section {c1}x{c2}, {crystal.contact!r}"
    job.input_file.write_text(input_script(job, comment))
    (directory / METADATA).write_text(job_metadata(job, omega_max=omega_max))
    return job
