"""Past one machine: a packing compressed and relaxed in LAMMPS, read back, made a crystal.

Checks against routes that do not use LAMMPS's numbers: the force balance of every bead
summed from the table; the Hertz force of the read-back geometry with granphon's
``E*``; an own neighbour search of the relaxed positions (the same contacts, and a
crystal with the same frequencies); for a monodisperse FCC supercell, the bands of the
one-bead prestressed crystal folded into the supercell.  Skipped without LAMMPS.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from ase import Atoms
from conftest import RHO, A

import granphon as gp
from granphon import lammps
from granphon.io.lammps.packing import packing_script, run_packing, write_packing
from granphon.io.lammps.packing_readback import read_packing

HAVE_LAMMPS = lammps.lammps_available()
needs_lammps = pytest.mark.skipif(
    not HAVE_LAMMPS, reason='LAMMPS extra not installed (pip install "granphon[lammps]")'
)
GLASS = gp.HertzMindlin(63e9, 0.2, 1.0)
E_STAR = GLASS.effective_modulus


def cubic_fcc(n: int, spread: float = 0.0, seed: int = 0) -> Atoms:
    """``n x n x n`` conventional FCC cells of touching beads (4 n^3 beads), diameters
    drawn with relative spread ``spread``."""
    c = A * np.sqrt(2)
    frac = [[0, 0, 0], [0, 0.5, 0.5], [0.5, 0, 0.5], [0.5, 0.5, 0]]
    base = Atoms("X4", scaled_positions=frac, cell=np.eye(3) * c, pbc=True).repeat(n)
    d = A * (1 + spread * np.random.default_rng(seed).normal(size=len(base)))
    return gp.make_packing(base, d, RHO)


def relax(tmp_path, atoms, strain):
    job = run_packing(write_packing(atoms, GLASS, tmp_path, strain=strain))
    return job, *read_packing(tmp_path, GLASS)


def branch_vectors(atoms, table):
    pos, cell = atoms.get_positions(), np.asarray(atoms.cell)
    return pos[table["j"]] + table["shift"] @ cell - pos[table["i"]]


def hertz_table(atoms):
    """An own contact table of a packing: every overlapping pair (ASE's neighbour list),
    Hertz force of the overlap and Hertz-Mindlin stiffness dF/d delta."""
    from ase.neighborlist import neighbor_list

    r = atoms.arrays["diameter"] / 2
    scaled = atoms.copy()
    scaled.set_cell(atoms.cell / A, scale_atoms=True)
    i, j, dist, S = neighbor_list("ijdS", scaled, r / A, self_interaction=False)
    keep = i < j
    i, j, S, dist = i[keep], j[keep], S[keep], dist[keep] * A
    delta = r[i] + r[j] - dist
    root = E_STAR * np.sqrt(r[i] * r[j] / (r[i] + r[j]))
    k_n = 2 * root * np.sqrt(delta)
    table = {"i": i, "j": j, "shift": S, "force": 4 / 3 * root * delta**1.5, "k_n": k_n}
    table["k_s"] = GLASS.shear_ratio * k_n
    return table


def crystal(atoms, table):
    with warnings.catch_warnings():  # large supercells skip the check; small ones may warn
        warnings.simplefilter("ignore", gp.MechanismWarning)
        return gp.GranularCrystal.from_contacts(atoms, table)


@needs_lammps
def test_lammps_relaxed_polydisperse_packing_balances_and_is_hertz(tmp_path):
    job, atoms, table = relax(tmp_path, cubic_fcc(2, spread=3e-4), strain=1e-3)
    assert job.converged
    D = branch_vectors(atoms, table)
    length = np.linalg.norm(D, axis=1)
    n = D / length[:, None]
    f = table["force"]
    net = np.zeros((len(atoms), 3))
    np.add.at(net, table["i"], -f[:, None] * n)
    np.add.at(net, table["j"], f[:, None] * n)
    assert np.abs(net).max() < 1e-8 * f.mean()  # fix halt at 1e-9 of the nominal force
    r = atoms.arrays["diameter"] / 2
    delta = r[table["i"]] + r[table["j"]] - length
    np.testing.assert_allclose(table["overlap"], delta, rtol=1e-9)
    own = hertz_table(atoms)
    assert len(own["i"]) == len(table["i"])
    np.testing.assert_allclose(np.sort(f), np.sort(own["force"]), rtol=1e-10)
    np.testing.assert_allclose(table["k_n"], 1.5 * f / delta, rtol=1e-8)  # dF/d delta of Hertz
    k = np.array([[0.0, 0.0, 0.0], [0.3, 0.1, 0.0], [0.2, -0.4, 0.5]]) * np.pi / A
    w_lammps = crystal(atoms, table).omega(k)
    w_own = crystal(atoms, own).omega(k)
    # omega^2 (the zero modes at k = 0 are rounding: omega ~ 1e-8 omega_max)
    np.testing.assert_allclose(w_lammps**2, w_own**2, rtol=0, atol=1e-10 * w_own.max() ** 2)


@needs_lammps
def test_lammps_monodisperse_fcc_folds_the_prestressed_one_bead_bands(tmp_path):
    strain = 1e-3
    job, atoms, table = relax(tmp_path, cubic_fcc(2), strain=strain)
    f0 = 4 / 3 * E_STAR * np.sqrt(A / 4) * (A * strain) ** 1.5
    np.testing.assert_allclose(table["force"], f0, rtol=1e-9)
    assert len(table["i"]) == 6 * len(atoms)
    # the one-bead FCC under the same strain, prestressed, from the table of its contacts
    one = gp.fcc(A, RHO, orientation="cubic")
    law = gp.GranularCrystal(one, gp.LinearContact(1.0, 1.0))
    c = law.contacts
    keep = np.arange(len(c)) < c.reverse
    one.set_cell(one.cell * (1 - strain), scale_atoms=True)
    k_n = 1.5 * f0 / (A * strain)
    prim = {"i": c.i[keep], "j": c.j[keep], "shift": c.shift[keep], "force": np.full(6, f0)}
    prim.update(k_n=np.full(6, k_n), k_s=np.full(6, GLASS.shear_ratio * k_n))
    primitive = gp.GranularCrystal.from_contacts(one, prim)
    # k = 0 of the 2x2x2 cubic supercell = the primitive bands at the 32 folded points
    side = 2 * A * np.sqrt(2) * (1 - strain)
    grid = np.stack(np.meshgrid(*[np.arange(4)] * 3, indexing="ij"), -1).reshape(-1, 3)
    folded = np.sort(primitive.omega(2 * np.pi / side * grid).ravel())[::2]
    w = crystal(atoms, table).omega(np.zeros(3))
    np.testing.assert_allclose(w**2, folded**2, rtol=0, atol=1e-10 * w.max() ** 2)


@needs_lammps
def test_lammps_triclinic_polydisperse_hcp_on_two_mpi_ranks(tmp_path):
    atoms = gp.make_packing(gp.hcp(A, RHO).repeat((3, 3, 2)), None, None)
    atoms.arrays["diameter"] *= 1 + 3e-4 * np.random.default_rng(1).normal(size=len(atoms))
    relaxed, table = lammps.relax_with_lammps(
        atoms, GLASS, tmp_path, strain=1e-3, ranks=2, timeout=300
    )
    assert "Stopping criterion = force tolerance" in (tmp_path / "log.granphon-packing").read_text()
    np.testing.assert_allclose(relaxed.cell, atoms.cell * (1 - 1e-3), rtol=0, atol=1e-15)
    own = hertz_table(relaxed)
    assert len(own["i"]) == len(table["i"])
    np.testing.assert_allclose(np.sort(table["force"]), np.sort(own["force"]), rtol=1e-10)
    k = np.array([[0.2, 0.1, 0.3]]) * np.pi / A
    w = crystal(relaxed, own).omega(k)
    np.testing.assert_allclose(crystal(relaxed, table).omega(k), w, rtol=1e-10)


def test_packing_script_compresses_relaxes_and_dumps_contacts(tmp_path):
    job = write_packing(cubic_fcc(1), GLASS, tmp_path, strain=1e-4)
    script = (tmp_path / "in.granphon-packing").read_text()
    assert "hertz/material 63000000000.0 0.0 0.2 tangential linear_nohistory 0.0 0.0" in script
    assert "change_box all x scale 0.9999 y scale 0.9999 z scale 0.9999 remap" in script
    assert "min_style fire" in script
    assert "pair/local dist force p10 p11 p12 cutoff radius" in script
    assert script == packing_script(job, 0.01 * A)
    assert job.command(64)[:3] == ["mpirun", "-np", "64"]


@pytest.mark.parametrize(
    "change, match",
    [
        (lambda a: a.set_pbc([True, True, False]), "3D-periodic"),
        (lambda a: a.set_cell(a.cell[[1, 0, 2]], scale_atoms=False), "standard form"),
    ],
    ids=["not-periodic", "cell-not-standard"],
)
def test_write_packing_refuses_what_lammps_cannot_hold(tmp_path, change, match):
    atoms = cubic_fcc(1)
    change(atoms)
    with pytest.raises(gp.GranphonError, match=match):
        write_packing(atoms, GLASS, tmp_path)


def test_write_packing_checks_its_numbers(tmp_path):
    with pytest.raises(gp.GranphonError, match="HertzMindlin"):
        write_packing(cubic_fcc(1), gp.LinearContact(1.0, 1.0), tmp_path)
    with pytest.raises(gp.GranphonError, match="strain"):
        write_packing(cubic_fcc(1), GLASS, tmp_path, strain=0.2)


@needs_lammps
def test_unconverged_lammps_relaxation_warns(tmp_path):
    job = write_packing(cubic_fcc(2, spread=3e-4), GLASS, tmp_path, strain=1e-3, max_iterations=3)
    with pytest.warns(gp.GranphonWarning, match="raise max_iterations"):
        job = run_packing(job)
    assert job.converged is False and job.iterations == 3


@needs_lammps
def test_lammps_relaxation_agrees_with_granphon_statics(tmp_path):
    """The same polydisperse packing, compressed by the same strain, relaxed by LAMMPS's
    FIRE and by granphon.statics.relax (L-BFGS + Newton) at that fixed cell: the same
    contacts with the same forces, and crystals with the same bands."""
    from granphon.statics import relax as granphon_relax

    strain = 1e-3
    atoms = cubic_fcc(2, spread=1e-3, seed=5)  # spread = overlap: some contacts open
    job, relaxed, table = relax(tmp_path, atoms, strain)
    assert len(table["i"]) < 6 * len(atoms)
    compressed = atoms.copy()
    compressed.set_cell(atoms.cell * (1 - strain), scale_atoms=True)
    eq = granphon_relax(compressed, GLASS)

    def keyed(atoms, t):
        """Each directed contact by its beads and branch vector (shifts depend on how
        each code wraps the positions into the cell)."""
        D = np.round(branch_vectors(atoms, t) / A, 3)
        out = {}
        for i, j, d, f in zip(t["i"], t["j"], D, t["force"], strict=True):
            out[(int(i), int(j), *d)] = out[(int(j), int(i), *(-d))] = f
        return out

    ours, theirs = keyed(eq.atoms, eq.contacts), keyed(relaxed, table)
    assert ours.keys() == theirs.keys()
    mean = np.mean(list(ours.values()))
    diff = max(abs(ours[k] - theirs[k]) for k in ours)
    assert diff < 1e-8 * mean  # LAMMPS stops at 1e-9 of the nominal force per component
    k = np.array([[0.3, 0.1, 0.0], [0.2, -0.4, 0.5]]) * np.pi / A
    w_statics = crystal(eq.atoms, eq.contacts).omega(k)
    w_lammps = crystal(relaxed, table).omega(k)
    np.testing.assert_allclose(w_lammps, w_statics, rtol=1e-9)
