"""A packing compressed and relaxed in LAMMPS: the static equilibrium beyond one machine.

:func:`write_packing` writes a (polydisperse) packing as a LAMMPS job that compresses
its cell isotropically by ``strain`` (``change_box ... remap``: every length scales by
``1 - strain``) and relaxes the bead positions at that fixed cell with the FIRE
minimiser (``min_style fire``, ``min_modify norm max``) under frictionless Hertz
contacts (``pair_style granular``, ``hertz/material E 0 nu``, ``tangential
linear_nohistory 0 0``: the Hertz energy of :mod:`granphon.statics`), until the
largest force component on a bead falls below ``force_tolerance`` times the Hertz
force of the nominal overlap ``strain * mean diameter``.  It then dumps the beads
(``id radius mass x y z fx fy fz``) and every contact (``compute property/local
patom1 patom2`` and ``compute pair/local dist force p10 p11 p12``, both with ``cutoff
radius``: overlapping pairs only).  :func:`run_packing` runs it in this process or with
``mpirun -np N lmp``; :func:`~granphon.io.lammps.packing_readback.read_packing` turns
the dumps into ``ase.Atoms`` and a contact table for ``GranularCrystal.from_contacts``.

LAMMPS's ``hertz/material`` force is ``4/3 E_eff sqrt(R_eff) delta^(3/2)`` with
``E_eff = E / (2 (1 - nu^2))`` for one material: granphon's
:attr:`~granphon.HertzMindlin.effective_modulus` (tests/test_lammps_packing.py checks
the forces read back against it to 1e-10).
"""

from __future__ import annotations

import json
import time
import warnings
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
from ase import Atoms

from ...contacts import HertzMindlin
from ...errors import GranphonError, GranphonWarning, check_int, check_positive
from ...packing import validate_packing
from .. import check_output_path
from .coefficients import lammps_number
from .runtime import run_in_process, run_subprocess

__all__ = ["PackingJob", "write_packing", "run_packing", "packing_script"]

INPUT = "in.granphon-packing"
DATA = "data.granphon-packing"
BEADS = "beads.granphon"
CONTACTS = "contacts.granphon"
LOG = "log.granphon-packing"
METADATA = "granphon-packing.json"


@dataclass(frozen=True)
class PackingJob:
    """A LAMMPS compression and relaxation written by :func:`write_packing` (SI units).

    Attributes
    ----------
    directory : Path
        Folder of the input, data, log and dump files.
    n_beads : int
    young, poisson : float
        Bead material (Pa, dimensionless), ``hertz/material``.
    strain : float
        Isotropic compression of the cell, relative (lengths scale by ``1 - strain``).
    timestep : float
        FIRE's initial time step, s (its largest is ten times this).
    max_iterations : int
        Largest number of FIRE iterations.
    force_tolerance : float
        The relaxation stops when every force component on every bead is below this
        fraction of ``reference_force``.
    reference_force : float
        Hertz force of the nominal overlap ``strain * mean diameter``, N.
    triclinic : bool
        Whether the box has tilt factors.
    elapsed : float
        Wall time of the LAMMPS run, s (NaN before :func:`run_packing`).
    iterations : int
        FIRE iterations of the run (-1 before :func:`run_packing`).
    converged : bool or None
        Whether FIRE stopped on the force tolerance (None before :func:`run_packing`).
    """

    directory: Path
    n_beads: int
    young: float
    poisson: float
    strain: float
    timestep: float
    max_iterations: int
    force_tolerance: float
    reference_force: float
    triclinic: bool = False
    elapsed: float = float("nan")
    iterations: int = -1
    converged: bool | None = None

    def lammps_arguments(self) -> list[str]:
        """LAMMPS's command-line options (log file, no screen), without ``-in``."""
        return ["-log", LOG, "-screen", "none", "-nocite"]

    def command(self, ranks: int = 1, lmp: str = "lmp", mpirun: str = "mpirun") -> list[str]:
        """The command line that runs this job on ``ranks`` MPI ranks (cwd: directory),
        e.g. ``mpirun -np 64 lmp -in in.granphon-packing -log log.granphon-packing``."""
        line = [lmp, "-in", INPUT, *self.lammps_arguments()]
        return line if ranks == 1 else [mpirun, "-np", str(ranks), *line]


def _lammps_box(cell: np.ndarray) -> tuple[list[float], bool]:
    """``(xhi, yhi, zhi, xy, xz, yz)`` of a lower-triangular cell (rows a, b, c)."""
    upper = np.array([cell[0, 1], cell[0, 2], cell[1, 2]])
    if np.any(np.abs(upper) > 1e-12 * np.abs(cell).max()) or np.any(np.diag(cell) <= 0):
        raise GranphonError(
            "LAMMPS needs the cell in its standard form (a along +x, b in the xy plane, c "
            f"with a positive z): got rows {np.round(cell, 9).tolist()} m; rotate the packing "
            "first, e.g. atoms.set_cell(atoms.cell.standard_form()[0], scale_atoms=True)"
        )
    box = [cell[0, 0], cell[1, 1], cell[2, 2], cell[1, 0], cell[2, 0], cell[2, 1]]
    return [float(x) for x in box], bool(np.any(np.abs(box[3:]) > 0))


def write_data(path: Path, atoms: Atoms) -> None:
    """The LAMMPS data file, ``atom_style sphere``: ``id 1 diameter density x y z``."""
    box, triclinic = _lammps_box(np.asarray(atoms.cell))
    num = lammps_number
    n = len(atoms)
    head = [
        "granphon packing (SI units: m, kg/m^3)",
        "",
        f"{n} atoms",
        "1 atom types",
        "",
        *(f"0.0 {num(box[i])} {a}lo {a}hi" for i, a in enumerate("xyz")),
        *([f"{num(box[3])} {num(box[4])} {num(box[5])} xy xz yz"] if triclinic else []),
        "",
        "Atoms # sphere",
        "",
    ]
    wrapped = atoms.copy()
    wrapped.wrap()
    table = np.column_stack(
        [
            np.arange(1, n + 1),
            np.ones(n),
            atoms.arrays["diameter"],
            atoms.arrays["density"],
            wrapped.get_positions(),
        ]
    )
    with open(path, "w") as fh:
        fh.write("\n".join(head) + "\n")
        np.savetxt(fh, table, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g"])


def packing_script(
    job: PackingJob, skin: float, tilt: tuple[float, float, float] = (0.0, 0.0, 0.0)
) -> str:
    """The LAMMPS input of ``job`` (pure): neighbour ``skin`` (m); ``tilt`` = the final
    ``xy xz yz`` of a triclinic box (m)."""
    num = lammps_number
    scale = 1.0 - job.strain
    squeeze = " ".join(f"{a} scale {num(scale)}" for a in "xyz")
    if job.triclinic:
        pairs = zip(("xy", "xz", "yz"), tilt, strict=True)
        squeeze += " " + " ".join(f"{a} final {num(t)}" for a, t in pairs)
    halt = job.force_tolerance * job.reference_force
    lines = [
        f"# granphon -> LAMMPS: compress {job.n_beads} beads by {job.strain:g} and relax",
        f"# written by granphon.io.lammps.write_packing; run: lmp -in {INPUT}",
        "units si",
        "atom_style sphere",
        "atom_modify map array",
        "boundary p p p",
        "newton on",
        "comm_modify vel yes",
        f"read_data {DATA}",
        "pair_style granular",
        f"pair_coeff * * hertz/material {num(job.young)} 0.0 {num(job.poisson)} "
        "tangential linear_nohistory 0.0 0.0 damping velocity",
        f"neighbor {num(skin)} bin",
        "neigh_modify delay 0 every 1 check yes",
        f"change_box all {squeeze} remap",
        f"timestep {num(job.timestep)}",
        "thermo_style custom step fmax fnorm press",
        f"thermo {max(job.max_iterations // 100, 1)}",
        "min_style fire",
        "min_modify norm max",
        f"minimize 0.0 {num(halt)} {job.max_iterations} {10 * job.max_iterations}",
        "compute ids all property/local patom1 patom2 cutoff radius",
        "compute pairs all pair/local dist force p10 p11 p12 cutoff radius",
        f"dump contacts all local 1 {CONTACTS} c_ids[1] c_ids[2] c_pairs[1] c_pairs[2] "
        "c_pairs[3] c_pairs[4] c_pairs[5]",
        "dump_modify contacts format float %.17g",
        f"dump beads all custom 1 {BEADS} id radius mass x y z fx fy fz",
        "dump_modify beads sort id format float %.17g",
        "run 0",
        "",
    ]
    return "\n".join(lines)


def _defaults(atoms: Atoms, material: HertzMindlin, strain: float) -> dict[str, float]:
    """Reference force (N) and FIRE's initial time step (s) of the compressed packing:
    ``0.1 / omega_max`` of the lightest bead on 12 contacts of the stiffest, at three times
    the nominal overlap."""
    d = np.asarray(atoms.arrays["diameter"], float)
    mass = np.pi / 6 * d**3 * np.asarray(atoms.arrays["density"], float)
    E = material.effective_modulus
    overlap = strain * float(np.mean(d))
    force = 4.0 / 3.0 * E * np.sqrt(float(np.mean(d)) / 4) * overlap**1.5
    d_max = float(np.max(d))
    k_max = 2.0 * E * np.sqrt(d_max / 4 * 3 * strain * d_max)
    omega_max = np.sqrt(12 * k_max / float(np.min(mass)))
    return {"reference_force": float(force), "timestep": float(0.1 / omega_max)}


def write_packing(
    atoms: Atoms,
    material: HertzMindlin,
    directory: str | Path,
    strain: float = 1e-4,
    *,
    max_iterations: int = 100_000,
    force_tolerance: float = 1e-9,
    timestep: float | None = None,
) -> PackingJob:
    """Write the LAMMPS compression and relaxation of a periodic packing.

    Parameters
    ----------
    atoms : ase.Atoms
        A 3D-periodic packing (positions, cell in m; ``diameter`` m, ``density``
        kg/m^3), e.g. :func:`granphon.build.polydisperse` of a supercell; its cell in
        LAMMPS's standard (lower-triangular) form.
    material : HertzMindlin
        Its ``young`` (Pa) and ``poisson`` give the Hertz law (``normal_force`` unused).
    directory : str or Path
        An existing folder.
    strain : float
        Isotropic compression of the cell (relative, in (0, 0.05)).
    max_iterations : int
        Largest number of FIRE iterations (a few thousand for 10^3 beads).
    force_tolerance : float
        Stop when every force component is below this fraction of the Hertz force of
        the nominal overlap ``strain * mean diameter`` (:attr:`PackingJob.reference_force`).
    timestep : float, optional
        FIRE's initial time step, s; default ``0.1 / omega_max`` of the lightest bead
        on 12 contacts of the stiffest at three times the nominal overlap.

    Returns
    -------
    PackingJob
    """
    validate_packing(atoms)
    if not np.all(atoms.pbc):
        raise GranphonError(
            f"write_packing relaxes a 3D-periodic packing, got pbc {atoms.pbc.tolist()}"
        )
    if not isinstance(material, HertzMindlin):
        raise GranphonError(
            f"material must be a HertzMindlin (its young and poisson are used), got "
            f"{type(material).__name__}"
        )
    strain = check_positive("strain (relative compression)", strain)
    if strain >= 0.05:
        raise GranphonError(f"strain must be a small compression in (0, 0.05), got {strain!r}")
    directory = Path(directory)
    for name in (INPUT, DATA, BEADS, CONTACTS, LOG, METADATA):
        check_output_path(directory / name, force=True)
    auto = _defaults(atoms, material, strain)
    box, triclinic = _lammps_box(np.asarray(atoms.cell))
    job = PackingJob(
        directory=directory,
        n_beads=len(atoms),
        young=material.young,
        poisson=material.poisson,
        strain=strain,
        timestep=auto["timestep"] if timestep is None else check_positive("timestep", timestep),
        max_iterations=check_int("max_iterations", max_iterations, 1),
        force_tolerance=check_positive("force_tolerance", force_tolerance),
        reference_force=auto["reference_force"],
        triclinic=triclinic,
    )
    write_data(directory / DATA, atoms)
    tilt = tuple(float(t) * (1.0 - strain) for t in box[3:])
    skin = 0.01 * float(np.min(atoms.arrays["diameter"]))
    (directory / INPUT).write_text(packing_script(job, skin, tilt))
    meta = asdict(job)
    meta.pop("directory")
    (directory / METADATA).write_text(json.dumps(meta, indent=1))
    return job


def run_packing(
    job: PackingJob,
    ranks: int = 1,
    in_process: bool | None = None,
    mpirun: str | None = None,
    timeout: float | None = None,
) -> PackingJob:
    """Run a written packing job: in this process (one rank, the ``lammps`` module) or
    ``mpirun -np ranks lmp -in in.granphon-packing`` in its directory.

    Returns
    -------
    PackingJob
        The job with ``elapsed`` (s, wall time of LAMMPS) set.
    """
    ranks = check_int("ranks", ranks, 1)
    in_process = ranks == 1 if in_process is None else bool(in_process)
    if in_process and ranks != 1:
        raise GranphonError("an in-process run uses one rank: pass ranks=1 or in_process=False")
    for stale in (BEADS, CONTACTS, LOG):
        (job.directory / stale).unlink(missing_ok=True)
    start = time.perf_counter()
    if in_process:
        _run_in_process(job)
    else:
        run_subprocess(job, ranks, mpirun, timeout, LOG, "raise the timeout or use more ranks")
    elapsed = time.perf_counter() - start
    iterations, criterion = _minimization(job.directory / LOG)
    converged = criterion == "force tolerance"
    if not converged:
        warnings.warn(
            f"LAMMPS's FIRE relaxation stopped on {criterion!r} after {iterations} iterations, "
            f"not on the force tolerance ({job.force_tolerance:g} of {job.reference_force:.4g} "
            "N): the packing read back is not balanced to it; raise max_iterations",
            GranphonWarning,
            stacklevel=2,
        )
    return replace(job, elapsed=elapsed, iterations=iterations, converged=converged)


def _minimization(log: Path) -> tuple[int, str]:
    """FIRE iterations and stopping criterion of a finished run's log."""
    iterations, criterion = -1, "unknown"
    lines = log.read_text(errors="replace").splitlines() if log.is_file() else []
    for line in lines:
        if "Stopping criterion =" in line:
            criterion = line.split("=", 1)[1].strip()
        elif "Iterations, force evaluations =" in line:
            iterations = int(line.split("=")[1].split()[0])
    return iterations, criterion


def _run_in_process(job: PackingJob) -> None:
    """Run ``job`` through the ``lammps`` Python module, in its directory
    (:func:`granphon.io.lammps.runtime.run_in_process`)."""
    run_in_process(job.directory, job.lammps_arguments(), INPUT, LOG)
