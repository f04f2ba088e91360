"""A LAMMPS-relaxed packing read back: ``ase.Atoms`` and the contact table.

:func:`read_packing` reads the dumps of a finished
:func:`~granphon.io.lammps.packing.write_packing` job (or any LAMMPS run that writes
the same two dumps): the beads (``dump custom ... id radius mass x y z fx fy fz``,
sorted by id) and the contacts (``dump local`` of ``compute property/local patom1
patom2`` and ``compute pair/local dist force p10 p11 p12``, overlapping pairs only).
It returns the packing and the contact table of Interface 1
(:mod:`granphon.explicit`): bead indices ``id - 1``, the cell shift of each contact from
LAMMPS's minimum-image branch vector, the normal force (N) and overlap (m) LAMMPS
computed, and ``k_n``, ``k_s`` of Hertz-Mindlin linearised at each contact's own force
(:class:`~granphon.HertzMindlin`: ``k_n = (6 f E*^2 R*)^(1/3)``, ``k_s = k_n k_s/k_n``
of the material).  ``GranularCrystal.from_contacts(atoms, table)`` builds the crystal.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from ase import Atoms

from ...contacts import HertzMindlin
from ...errors import GranphonError
from .packing import BEADS, CONTACTS, run_packing, write_packing

__all__ = ["read_packing", "read_dump", "relax_with_lammps"]


def read_dump(path: Path) -> tuple[np.ndarray, list[str], np.ndarray]:
    """The last snapshot of a LAMMPS text dump: box rows (3, 3) of ``ITEM: BOX BOUNDS``
    (``[lo, hi, tilt]``), the column names and the table (rows, columns)."""
    if not path.is_file():
        raise GranphonError(f"{path} does not exist: run the job first (run_packing)")
    lines = path.read_text().splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise GranphonError(f"{path} is not a LAMMPS dump (no ITEM: TIMESTEP)")
    lines = lines[starts[-1] :]
    box = np.zeros((3, 3))
    names, rows = [], []
    k = 0
    while k < len(lines):
        line = lines[k]
        if line.startswith("ITEM: BOX BOUNDS"):
            for a in range(3):
                values = [float(v) for v in lines[k + 1 + a].split()]
                box[a, : len(values)] = values
            k += 4
            continue
        if line.startswith(("ITEM: ATOMS", "ITEM: ENTRIES")):
            names = line.split()[2:]
            rows = [[float(v) for v in row.split()] for row in lines[k + 1 :] if row.strip()]
            break
        k += 1
    table = np.asarray(rows, float).reshape(-1, len(names))
    return box, names, table


def _cell(box: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cell rows (3, 3) and origin (3,) of a dump's ``BOX BOUNDS`` (orthogonal or
    triclinic, whose x and y bounds include the tilt: LAMMPS's Howto triclinic)."""
    (xlo_b, xhi_b, xy), (ylo_b, yhi_b, xz), (zlo, zhi, yz) = box
    xlo = xlo_b - min(0.0, xy, xz, xy + xz)
    xhi = xhi_b - max(0.0, xy, xz, xy + xz)
    ylo = ylo_b - min(0.0, yz)
    yhi = yhi_b - max(0.0, yz)
    cell = np.array([[xhi - xlo, 0, 0], [xy, yhi - ylo, 0], [xz, yz, zhi - zlo]])
    return cell, np.array([xlo, ylo, zlo])


def _beads(directory: Path) -> Atoms:
    """The packing of the beads dump (positions from the box origin)."""
    box, names, table = read_dump(directory / BEADS)
    col = {name: table[:, names.index(name)] for name in names}
    if not np.array_equal(col["id"], np.arange(1, len(table) + 1)):
        raise GranphonError(f"{directory / BEADS}: bead ids are not 1 .. n in order")
    radius = col["radius"]
    cell, origin = _cell(box)
    pos = np.column_stack([col["x"], col["y"], col["z"]]) - origin
    atoms = Atoms(numbers=np.zeros(len(pos), int), positions=pos, cell=cell, pbc=True)
    atoms.set_array("diameter", 2 * radius)
    atoms.set_array("density", col["mass"] / (4.0 / 3.0 * np.pi * radius**3))
    return atoms


def read_packing(
    directory: str | Path, material: HertzMindlin
) -> tuple[Atoms, dict[str, np.ndarray]]:
    """The relaxed packing and its contact table (Interface 1 of issue 11).

    Parameters
    ----------
    directory : str or Path
        A finished :func:`~granphon.io.lammps.packing.write_packing` job.
    material : HertzMindlin
        The beads' material (``young`` Pa, ``poisson``): the linearisation of each
        contact's force.

    Returns
    -------
    atoms : ase.Atoms
        Positions and cell (m) of the relaxed packing, ``diameter`` (m), ``density``
        (kg/m^3).
    table : dict of ndarray
        ``i, j, shift, force`` (N), ``overlap`` (m), ``k_n, k_s`` (N/m), ``g_b, g_t``
        (zero, N m/rad), each undirected contact once.
    """
    directory = Path(directory)
    atoms = _beads(directory)
    _, names, rows = read_dump(directory / CONTACTS)
    if rows.shape[1] != 7:
        raise GranphonError(
            f"{directory / CONTACTS}: expected 7 columns (patom1 patom2 dist force p10 p11 p12), "
            f"got {rows.shape[1]}"
        )
    i, j = rows[:, 0].astype(int) - 1, rows[:, 1].astype(int) - 1
    dist, force = rows[:, 2], rows[:, 3]
    branch = -rows[:, 4:7]  # LAMMPS's p10..p12 = x_I - x_J, from the image of j to i
    pos, cell = atoms.get_positions(), np.asarray(atoms.cell)
    shift = np.rint((pos[i] + branch - pos[j]) @ np.linalg.inv(cell)).astype(int)
    radius = atoms.arrays["diameter"] / 2
    r_eff = HertzMindlin.effective_radius(radius[i], radius[j])
    k_n = np.cbrt(6.0 * np.clip(force, 0.0, None) * material.effective_modulus**2 * r_eff)
    table = {
        "i": i,
        "j": j,
        "shift": shift,
        "force": force,
        "overlap": radius[i] + radius[j] - dist,
        "k_n": k_n,
        "k_s": material.shear_ratio * k_n,
        "g_b": np.zeros(len(i)),
        "g_t": np.zeros(len(i)),
    }
    return atoms, table


def relax_with_lammps(
    atoms: Atoms,
    material: HertzMindlin,
    directory: str | Path,
    strain: float = 1e-4,
    ranks: int = 1,
    timeout: float | None = None,
    **options: object,
) -> tuple[Atoms, dict[str, np.ndarray]]:
    """:func:`~granphon.io.lammps.packing.write_packing`, :func:`run_packing` and
    :func:`read_packing` in one call: the packing compressed by ``strain`` (relative) and
    relaxed in LAMMPS on ``ranks`` MPI ranks, and its contact table (``options`` go to
    ``write_packing``: ``max_iterations``, ``force_tolerance``, ``timestep`` in s;
    ``timeout`` in s bounds an MPI run, :func:`run_packing`).

    ``GranularCrystal.from_contacts(*relax_with_lammps(atoms, material, directory))``
    is the crystal of the relaxed packing.
    """
    job = write_packing(atoms, material, directory, strain, **options)
    run_packing(job, ranks=ranks, timeout=timeout)
    return read_packing(directory, material)
