"""GranularCrystal.from_contacts: explicit contact tables, lever arms, prestress.

Independent routes: the ordinary crystal of a contact law (same contacts, no force);
the lens plane of two overlapping spheres found by root finding; finite differences of
the nonlinear Hertz forces written out here (not from granphon's blocks); the energy of
a rigid rotation of a self-stressed free cluster (zero) and its closed form through the
virial when the forces do not balance.
"""

import numpy as np
import pytest
from conftest import RHO, A
from scipy.optimize import brentq

import granphon as gp
from granphon.contact_list import lever_arms

HERTZ = gp.HertzMindlin(63e9, 0.2, 1.0)
E_STAR = HERTZ.effective_modulus


def table_of(crystal, force=None):
    """The undirected contact table (Interface 1) of a crystal's own contacts."""
    c = crystal.contacts
    keep = np.arange(len(c)) < c.reverse
    names = ("i", "j", "shift", "k_n", "k_s", "g_b", "g_t", "eta_n", "eta_s", "eta_b", "eta_t")
    t = {name: getattr(c, name)[keep] for name in names}
    if force is not None:
        t["force"] = force
    return t


def rock_salt(big=A, small=0.6 * A):
    """Two bead sizes touching along the cube edges (NaCl, 2 beads per primitive cell)."""
    from ase import Atoms

    a = (big + small) / 2  # nearest-neighbour distance = half the cube edge
    cell = a * np.array([[0.0, 1, 1], [1, 0, 1], [1, 1, 0]])
    atoms = Atoms("X2", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
    return gp.make_packing(atoms, [big, small], RHO)


LAW_CRYSTALS = {
    "fcc": lambda: gp.paper_crystal(rel=0.1),
    "hcp": lambda: gp.GranularCrystal(gp.hcp(A, RHO), gp.paper.paper_contact(1e-3, 2e-3)),
    "rock-salt-hertz": lambda: gp.GranularCrystal(rock_salt(), HERTZ),
    "fcc-damped": lambda: gp.GranularCrystal(
        gp.fcc(A, RHO), gp.LinearContact(2e5, 1.7e5, 1e-3, 2e-3, 0.5, 0.3, 1e-7, 2e-7)
    ),
}


@pytest.mark.parametrize("name", LAW_CRYSTALS)
def test_from_contacts_reproduces_the_law_crystal(name):
    law = LAW_CRYSTALS[name]()
    explicit = gp.GranularCrystal.from_contacts(law.atoms, table_of(law, force=None))
    assert explicit.contact is None
    scale = np.abs(law.onsite).max()
    np.testing.assert_allclose(explicit.onsite, law.onsite, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(explicit.offsite, law.offsite, rtol=0, atol=1e-12 * scale)
    for name in ("damping_onsite", "damping_offsite"):
        ref = getattr(law, name)
        np.testing.assert_allclose(getattr(explicit, name), ref, atol=1e-12 * np.abs(ref).max())
    k = np.random.default_rng(3).normal(size=(6, 3)) * np.pi / A
    w = law.omega(k)
    np.testing.assert_allclose(explicit.omega(k), w, rtol=0, atol=1e-12 * w.max())


def test_touching_contacts_have_the_radii_as_lever_arms():
    law = LAW_CRYSTALS["rock-salt-hertz"]()
    c = law.contacts
    np.testing.assert_allclose(c.arm_i, c.r_i, rtol=1e-14)
    np.testing.assert_allclose(c.arm_j, c.r_j, rtol=1e-14)
    assert np.all(c.force == 0)


@pytest.mark.parametrize("r_i, r_j, overlap", [(1.0, 1.0, 0.1), (1.0, 0.4, 0.05), (0.3, 1.2, 0.2)])
def test_lever_arm_is_the_plane_of_the_overlap_lens(r_i, r_j, overlap):
    d = r_i + r_j - overlap
    # a point of sphere i at polar angle t from the line of centres lies on sphere j
    # where |r_i (cos t, sin t) - (d, 0)| = r_j: the rim of the lens
    t = brentq(lambda t: np.hypot(r_i * np.cos(t) - d, r_i * np.sin(t)) - r_j, 0.0, np.pi)
    arm_i, arm_j = lever_arms(np.array([d]), np.array([r_i]), np.array([r_j]))
    assert arm_i[0] == pytest.approx(r_i * np.cos(t), rel=1e-12)
    assert arm_i[0] + arm_j[0] == pytest.approx(d, rel=1e-15)


# --- prestress: finite differences of the nonlinear Hertz forces --------------------------
def hertz_forces(pos, cell, radius, table, arms, q):
    """Generalised forces (N, N m), shape (n, 6), at displacements/rotations ``q`` (n, 6):
    the Hertz normal force of the exact overlap, plus linear sliding springs on the
    contact-point slip (lever arms ``arms``) and linear rolling/twisting springs."""
    u, w = q[:, :3], q[:, 3:]
    i, j, S = table["i"], table["j"], table["shift"]
    D0 = pos[j] + S @ cell - pos[i]
    n0 = D0 / np.linalg.norm(D0, axis=1)[:, None]
    D = D0 + u[j] - u[i]
    length = np.linalg.norm(D, axis=1)
    n = D / length[:, None]
    r_i, r_j = radius[i], radius[j]
    delta = r_i + r_j - length
    f = 4.0 / 3.0 * E_STAR * np.sqrt(r_i * r_j / (r_i + r_j)) * delta**1.5
    l_i, l_j = arms
    slip = u[j] - u[i] + np.cross(n0, l_i[:, None] * w[i] + l_j[:, None] * w[j])
    slip -= np.sum(slip * n0, axis=1)[:, None] * n0
    F_t = table["k_s"][:, None] * slip  # on bead i
    theta = w[j] - w[i]
    M = table["g_b"][:, None] * (theta - np.sum(theta * n0, 1)[:, None] * n0)
    M += table["g_t"][:, None] * np.sum(theta * n0, 1)[:, None] * n0
    out = np.zeros_like(q)
    np.add.at(out[:, :3], i, -f[:, None] * n + F_t)
    np.add.at(out[:, :3], j, f[:, None] * n - F_t)
    np.add.at(out[:, 3:], i, M + l_i[:, None] * np.cross(n0, F_t))
    np.add.at(out[:, 3:], j, -M + l_j[:, None] * np.cross(n0, F_t))
    return out, f


def compressed_packing(strain, spread=0.0, jitter=0.0, seed=0):
    """An FCC 2x2x2 supercell (8 beads) compressed by ``strain``, with diameters and
    positions perturbed by ``spread`` and ``jitter`` (relative), and its contact table
    with Hertz forces and stiffnesses at every contact's own overlap."""
    touching = gp.GranularCrystal(gp.fcc(A, RHO).repeat((2, 2, 2)), gp.LinearContact(1.0, 1.0))
    t = table_of(touching)
    atoms = touching.atoms
    rng = np.random.default_rng(seed)
    atoms.set_cell(atoms.cell * (1 - strain), scale_atoms=True)
    atoms.positions += jitter * A * rng.normal(size=(len(atoms), 3))
    atoms.arrays["diameter"] *= 1 + spread * rng.normal(size=len(atoms))
    pos, cell = atoms.get_positions(), np.asarray(atoms.cell)
    radius = atoms.arrays["diameter"] / 2
    D = pos[t["j"]] + t["shift"] @ cell - pos[t["i"]]
    length = np.linalg.norm(D, axis=1)
    r_i, r_j = radius[t["i"]], radius[t["j"]]
    delta = r_i + r_j - length
    assert np.all(delta > 0)
    root = E_STAR * np.sqrt(r_i * r_j / (r_i + r_j))
    t["force"] = 4.0 / 3.0 * root * delta**1.5
    t["k_n"] = 2.0 * root * np.sqrt(delta)
    t["k_s"] = 0.8 * t["k_n"]
    t["g_b"] = 0.1 * t["k_n"] * A**2
    t["g_t"] = 0.05 * t["k_s"] * A**2
    return atoms, t, lever_arms(length, r_i, r_j)


def finite_difference_stiffness(atoms, table, arms, step):
    """``-d(generalised force)/dq`` (6n, 6n) by central differences."""
    pos, cell = atoms.get_positions(), np.asarray(atoms.cell)
    radius = atoms.arrays["diameter"] / 2
    n = len(atoms)
    H = np.zeros((6 * n, 6 * n))
    for col in range(6 * n):
        q = np.zeros((n, 6))
        q.flat[col] = step if col % 6 < 3 else step / A
        plus = hertz_forces(pos, cell, radius, table, arms, q)[0]
        minus = hertz_forces(pos, cell, radius, table, arms, -q)[0]
        H[:, col] = -(plus - minus).ravel() / (2 * q.flat[col])
    return H


def stiffness_matrix(crystal):
    """The k = 0 force constants (6n, 6n) of a crystal, un-mass-scaled."""
    s = np.sqrt(crystal.mass_vector)
    return s[:, None] * crystal.dynamical_matrix(np.zeros(3)).real * s[None, :]


@pytest.mark.parametrize(
    "spread, jitter", [(0.0, 0.0), (3e-3, 1e-3)], ids=["fcc-equilibrium", "polydisperse"]
)
def test_prestress_equals_finite_difference_hessian_of_hertz_forces(spread, jitter):
    atoms, t, arms = compressed_packing(1e-2, spread, jitter)
    delta_min = np.min(A - np.linalg.norm(atoms.get_distance(0, 1, mic=True)))  # ~ 1e-2 A
    H_fd = finite_difference_stiffness(atoms, t, arms, step=1e-4 * abs(delta_min) + 1e-7 * A)
    with_prestress = stiffness_matrix(gp.GranularCrystal.from_contacts(atoms, t))
    without = stiffness_matrix(gp.GranularCrystal.from_contacts(atoms, t, prestress=False))
    scale = np.abs(H_fd).max()
    assert np.abs(without - H_fd).max() > 1e-3 * scale  # the geometric term is visible
    np.testing.assert_allclose(with_prestress, H_fd, rtol=0, atol=1e-7 * scale)
    if spread == 0:  # equilibrium by symmetry: the forces on every bead balance
        forces, f = hertz_forces(
            atoms.get_positions(),
            atoms.cell,
            atoms.arrays["diameter"] / 2,
            t,
            arms,
            0 * H_fd[:8, :6],
        )
        assert np.abs(forces).max() < 1e-12 * f.max()


# --- a rigid rotation of a free, self-stressed cluster -----------------------------------
def self_stressed_cluster(seed=0, balanced=True):
    """A bead inside a tetrahedron of four beads (10 contacts, one state of self-stress:
    spokes compressed, edges in tension), positions jittered; its contact table with the
    self-stress as the contact forces (``balanced``) or arbitrary compressive forces."""
    from ase import Atoms
    from scipy.linalg import null_space

    rng = np.random.default_rng(seed)
    R = A
    verts = R * np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / np.sqrt(3)
    pos = np.vstack([np.zeros(3), verts]) + 1e-3 * A * rng.normal(size=(5, 3))
    r_v = R * np.sqrt(8 / 3) / 2
    diameter = 2 * np.array([R - r_v, r_v, r_v, r_v, r_v])
    atoms = gp.make_packing(
        Atoms("X5", positions=pos, cell=4 * A * np.eye(3), pbc=False), diameter, RHO
    )
    pairs = [(0, v) for v in range(1, 5)] + [(a, b) for a in range(1, 5) for b in range(a + 1, 5)]
    i, j = np.array(pairs).T
    D = pos[j] - pos[i]
    n = D / np.linalg.norm(D, axis=1)[:, None]
    equilibrium = np.zeros((15, len(pairs)))  # net force on each bead of unit contact forces
    for c, (a, b) in enumerate(pairs):
        equilibrium[3 * a : 3 * a + 3, c] -= n[c]
        equilibrium[3 * b : 3 * b + 3, c] += n[c]
    stress = null_space(equilibrium)
    assert stress.shape[1] == 1
    f = stress[:, 0] * np.sign(stress[0, 0]) * 0.5 / np.abs(stress[:, 0]).max()  # N
    if not balanced:
        f = 0.5 * rng.uniform(0.5, 1.0, len(pairs))
    k_n = 1e5 * rng.uniform(1, 2, len(pairs))
    table = {
        "i": i,
        "j": j,
        "shift": np.zeros((len(pairs), 3), int),
        "k_n": k_n,
        "k_s": 0.7 * k_n,
        "g_b": 0.1 * k_n * A**2,
        "g_t": 0.05 * k_n * A**2,
        "force": f,
    }
    return atoms, table, D


@pytest.mark.filterwarnings("ignore::granphon.MechanismWarning")  # a free cluster's rigid motions
@pytest.mark.parametrize("balanced", [True, False])
def test_rigid_rotation_of_a_prestressed_cluster(balanced):
    atoms, t, D = self_stressed_cluster(balanced=balanced)
    crystal = gp.GranularCrystal.from_contacts(atoms, t)
    H = stiffness_matrix(crystal)
    W = np.array([0.3, -0.5, 0.8])
    q = np.hstack([np.cross(W, atoms.get_positions()), np.tile(W, (len(atoms), 1))]).ravel()
    energy = 0.5 * q @ H @ q
    scale = 0.5 * np.max(t["k_n"]) * (np.linalg.norm(W) * A) ** 2
    # closed form: -1/2 W.(tr S - S).W, S = sum f D D / |D| (the virial; 0 in equilibrium)
    S = np.einsum("c,ca,cb->ab", t["force"] / np.linalg.norm(D, axis=1), D, D)
    expected = -0.5 * W @ (np.trace(S) * np.eye(3) - S) @ W
    if balanced:
        assert abs(expected) < 1e-12 * scale
    else:
        assert abs(expected) > 1e-6 * scale
    assert energy == pytest.approx(expected, abs=1e-12 * scale)
    # the lever arms: the same cluster without prestress, its contacts overlapping
    free = stiffness_matrix(gp.GranularCrystal.from_contacts(atoms, t, prestress=False))
    assert abs(q @ free @ q) < 1e-12 * scale


# --- bad input --------------------------------------------------------------------------
def _fcc_table(**change):
    crystal = gp.paper_crystal()
    t = table_of(crystal)
    t.update(change)
    return crystal.atoms, t


def _far_apart():
    atoms, t = _fcc_table()
    t["shift"] = 2 * t["shift"]
    return atoms, t


def _duplicate_reversed():
    atoms, t = _fcc_table()
    t = {k: np.concatenate([v, v[:1]]) for k, v in t.items()}
    t["i"][-1], t["j"][-1], t["shift"][-1] = t["j"][0], t["i"][0], -t["shift"][0]
    return atoms, t


BAD_TABLES = {
    "not-a-mapping": (lambda: (gp.fcc(A, RHO), [1, 2, 3]), "mapping"),
    "missing-k_s": (lambda: _fcc_table(k_s=None), "k_s"),
    "wrong-shape": (lambda: _fcc_table(k_n=np.ones(3)), "shape"),
    "not-finite": (lambda: _fcc_table(k_s=np.full(6, np.nan)), "not finite"),
    "float-index": (lambda: _fcc_table(j=np.full(6, 0.5)), "integers"),
    "index-out-of-range": (lambda: _fcc_table(j=np.full(6, 3)), "out of range"),
    "self-zero-shift": (lambda: _fcc_table(shift=np.zeros((6, 3), int)), "itself"),
    "duplicate-reversed": (_duplicate_reversed, "same contact"),
    "k_n-zero": (lambda: _fcc_table(k_n=np.zeros(6)), "positive"),
    "k_s-negative": (lambda: _fcc_table(k_s=-np.ones(6)), "non-negative"),
    "eta-negative": (lambda: _fcc_table(eta_t=-np.ones(6)), "eta_t .* non-negative"),
    "far-apart": (_far_apart, "do not touch"),
}


@pytest.mark.parametrize("case", BAD_TABLES)
def test_bad_contact_tables_raise_granphon_error(case):
    make, match = BAD_TABLES[case]
    atoms, t = make()
    if isinstance(t, dict):
        t = {k: v for k, v in t.items() if v is not None}
    with pytest.raises(gp.GranphonError, match=match):
        gp.GranularCrystal.from_contacts(atoms, t)


def test_far_apart_contact_message_has_the_numbers():
    atoms, t = _far_apart()
    with pytest.raises(gp.GranphonError, match=r"centre distance 0\.004 m .* = 0\.002 m"):
        gp.GranularCrystal.from_contacts(atoms, t)


@pytest.mark.filterwarnings("ignore::granphon.MechanismWarning")
def test_shift_along_a_free_axis_is_refused():
    atoms, t, _ = self_stressed_cluster()
    t["shift"] = t["shift"].copy()
    t["shift"][0] = [1, 0, 0]
    with pytest.raises(gp.GranphonError, match="non-periodic"):
        gp.GranularCrystal.from_contacts(atoms, t)


def test_wall_without_its_own_law_is_refused():
    atoms, t = _fcc_table()
    wall = gp.Wall((0.0, 0.0, -A / 2), (0.0, 0.0, 1.0))
    with pytest.raises(gp.GranphonError, match="own"):
        gp.GranularCrystal.from_contacts(atoms, t, walls=[wall])


def test_code_that_needs_one_law_refuses_a_table_crystal():
    from granphon.analytic.discrete import DiscreteFCC
    from granphon.io.lammps import granular_coefficients

    atoms, t = _fcc_table(force=np.full(6, 0.5))
    crystal = gp.GranularCrystal.from_contacts(atoms, t)
    assert "contact table" in repr(crystal)
    with pytest.raises(gp.GranphonError, match="contact table"):
        granular_coefficients(crystal)
    with pytest.raises(gp.GranphonError, match="prestress"):
        DiscreteFCC.from_crystal(crystal)
    unstressed = gp.GranularCrystal.from_contacts(atoms, t, prestress=False)
    assert DiscreteFCC.from_crystal(unstressed).k_n == pytest.approx(gp.paper.paper_contact().k_n)


def test_from_contacts_with_a_wall_of_its_own_law_matches_the_law_crystal():
    from granphon.figures.boundaries import monolayer_crystal

    law = monolayer_crystal(substrate=True)
    explicit = gp.GranularCrystal.from_contacts(law.atoms, table_of(law), walls=law.walls)
    assert len(explicit.wall_contacts) == len(law.wall_contacts) > 0
    np.testing.assert_allclose(explicit.onsite, law.onsite, rtol=0, atol=1e-12 * law.onsite.max())
    np.testing.assert_allclose(explicit.offsite, law.offsite, rtol=0, atol=1e-12 * law.onsite.max())


@pytest.mark.filterwarnings("ignore::granphon.MechanismWarning")
def test_law_crystal_contacts_within_tolerance_use_exact_lever_arms():
    """A compressed trimer (overlaps 5e-4 of the contact distance, within the detection
    tolerance 1e-3) of unequal beads: the arms are the lens plane's, so that a rigid
    rotation costs no energy (with the radii as arms it would cost ~(5e-4)^2 k_s a^2)."""
    from ase import Atoms

    d = np.array([A, 0.7 * A, 1.2 * A])
    pos = np.zeros((3, 3))
    # place bead 2 so that both its contacts overlap by 5e-4 (two sphere intersections)
    squeeze = 1 - 5e-4
    pos[1] = [(d[0] + d[1]) / 2 * squeeze, 0, 0]
    r02, r12 = (d[0] + d[2]) / 2 * squeeze, (d[1] + d[2]) / 2 * squeeze
    x = (r02**2 - r12**2 + pos[1, 0] ** 2) / (2 * pos[1, 0])
    pos[2] = [x, np.sqrt(r02**2 - x**2), 0.0]
    atoms = gp.make_packing(Atoms("X3", positions=pos, cell=10 * A * np.eye(3), pbc=False), d, RHO)
    crystal = gp.GranularCrystal(atoms, gp.LinearContact(1e5, 8e4, 1.0, 1.0))
    c = crystal.contacts
    assert len(c) == 6
    np.testing.assert_allclose(c.arm_i + c.arm_j, np.linalg.norm(c.vector, axis=1), rtol=1e-15)
    assert np.abs(c.arm_i - c.r_i).max() > 1e-5 * A
    W = np.array([0.2, -0.7, 0.4])
    q = np.hstack([np.cross(W, pos), np.tile(W, (3, 1))]).ravel()
    energy = 0.5 * q @ stiffness_matrix(crystal) @ q
    assert abs(energy) < 1e-12 * 1e5 * (A * np.linalg.norm(W)) ** 2


def test_contact_title_refuses_a_table_crystal():
    from granphon.plotting.bands import contact_title

    atoms, t = _fcc_table()
    with pytest.raises(gp.GranphonError, match="contact table"):
        contact_title("fcc", gp.GranularCrystal.from_contacts(atoms, t).contact)


def test_layer_blocks_of_a_prestressed_table_crystal_are_its_own():
    """granphon.layers (transfer matrices) rebuilds per-contact blocks: with lever arms
    and prestress they must be the crystal's, leaving no spurious wall on-site part."""
    from granphon.layers import _bead_blocks

    atoms, t, _ = compressed_packing(1e-2, 3e-3, 1e-3)
    crystal = gp.GranularCrystal.from_contacts(atoms, t)
    H_ii, H_ij, walls = _bead_blocks(crystal, damping=False)
    np.testing.assert_array_equal(H_ij, crystal.offsite)
    assert np.abs(walls).max() < 1e-12 * np.abs(crystal.onsite).max()
