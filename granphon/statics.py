"""Static equilibrium of a packing of Hertz beads: :func:`relax` and :class:`Equilibrium`.

A packing whose beads differ in size (:func:`granphon.build.polydisperse`) is not in
equilibrium where the lattice put it: the larger beads overlap their neighbours, the
smaller leave gaps.  :func:`relax` finds the positions (and, under an isotropic
pressure ``p``, the cell) where every bead's forces balance, for frictionless Hertz
contacts (the static normal law of :class:`~granphon.HertzMindlin`; the tangential
stiffness enters only the linearised dynamics):

* fixed cell: minimise the Hertz energy ``sum (8/15) E* sqrt(R*) delta^(5/2)`` over the
  positions;
* under pressure: minimise the enthalpy ``U + p V`` over the positions and a symmetric
  cell strain; at the minimum the pressure tensor ``P = (1/V) sum f n (x) D`` (virial,
  compressive positive) equals ``p I``.

The minimiser (:mod:`granphon.minimise`) is L-BFGS-B with the analytic gradient, then
Newton steps with the exact sparse Hessian (:mod:`granphon.hertz_network`), to a force
balance of ``1e-11`` of the mean contact force; contacts close and open as the
overlaps dictate (a Verlet list with a margin, rebuilt as the beads move).

**Rattlers.** A bead is *held* when it has at least four compressed contacts with held
beads and their stiffness on it, ``sum k n n - (f/|D|)(1 - n n)``, is positive definite.
Four is ``d + 1`` in 3D: normal forces ``f > 0`` balance only if the normals do not all
lie in one half-space, which needs four of them (two opposite or three coplanar
contacts balance too, but leave the bead free, even unstable, across the line or
plane: the positive-definite test catches them).  Held-ness is iterated: a bead that
leans only on rattlers is a rattler.  ``rattlers=`` chooses what :func:`relax` does with
them: ``"keep"`` (default) leaves them in the packing (a bead with no compressed
contact gives six zero-frequency modes in the crystal), ``"pin"`` fixes them where the
first relaxation stage left them (the balance is then required of the held beads
only), ``"remove"`` deletes them and relaxes again until every bead is held.

Only 3D-periodic packings are supported: a monolayer, slab or chain has no volume to
put under pressure, and a free surface lets beads escape; :func:`relax` refuses them.

:func:`pressure_for_force` gives the pressure at which a lattice carries a given mean
contact force (the paper's 2 mN is ``p = 2 sqrt2 f / a^2 = 1414 Pa`` on FCC of 2 mm
beads, to the overlap's ``1e-5``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from ase import Atoms
from scipy.optimize import brentq

from .contacts import HertzMindlin
from .errors import GranphonError, GranphonWarning, check_positive
from .hertz_network import Network, contact_state, make_network, strain_matrix
from .minimise import Problem
from .packing import validate_packing
from .relaxation import Outcome, relax_network

__all__ = ["Equilibrium", "relax", "pressure_for_force", "RATTLER_POLICIES", "MARGIN"]

#: What :func:`relax` does with rattlers.
RATTLER_POLICIES = ("keep", "pin", "remove")
#: Skin of the candidate contact list, in units of the mean bead diameter.
MARGIN = 0.2
#: Force balance (of the mean contact force) above which :func:`relax` warns that its
#: result is not an equilibrium.
UNBALANCED = 1e-9


@dataclass(frozen=True)
class Equilibrium:
    """A packing in static equilibrium and its compressed contacts.

    Attributes
    ----------
    atoms : ase.Atoms
        The relaxed packing (positions in m, and the cell under pressure).
    contacts : dict of arrays
        Each compressed contact once (the explicit contact table of
        :meth:`granphon.GranularCrystal.from_contacts`): ``"i"``, ``"j"`` (C,),
        ``"shift"`` (C, 3) (bead ``j``'s image at ``positions[j] + shift @ cell``),
        ``"overlap"`` (m), ``"force"`` (Hertz normal force, N, compressive positive),
        ``"k_n"``, ``"k_s"`` (Hertz-Mindlin linearised at that force, N/m).
    pressure_tensor : ndarray (3, 3)
        ``(1/V) sum f n (x) D`` over the contacts, Pa, compressive positive.
    rattlers : int array
        Beads that are not held (indices into the input packing).
    beads : int array
        Index in the input packing of each bead of :attr:`atoms` (all of them unless
        rattlers were removed).
    pressure : float or None
        The imposed pressure (Pa), or None for a fixed cell.
    balance : float
        Largest net force on a bead that must balance (all but the rattlers), over the
        mean contact force.
    dropped_force : float
        ``rattlers="keep"``: the largest force (N) of a rattler's contact that is left
        out of the network (a rattler squeezed in a cage narrower than itself; 0 when
        every rattler found room).  0 otherwise.
    material : HertzMindlin
        The material the contacts were linearised with.
    """

    atoms: Atoms
    contacts: dict
    pressure_tensor: np.ndarray
    rattlers: np.ndarray
    beads: np.ndarray
    pressure: float | None
    balance: float
    material: HertzMindlin
    dropped_force: float = 0.0

    def crystal(self, g_b_rel: float = 0.0, g_t_rel: float = 0.0, prestress: bool = True):
        """The linearised crystal of this equilibrium (each contact with the
        Hertz-Mindlin stiffness at its own force; with ``prestress``, the geometric
        stiffness of its force).  ``g_b = g_b_rel k_n a^2``, ``g_t = g_t_rel k_s a^2``
        with ``a = r_i + r_j`` per contact (N m/rad; the convention of
        :mod:`granphon.paper`).  Returns a :class:`~granphon.GranularCrystal`."""
        from .crystal import GranularCrystal

        c = dict(self.contacts)
        d = self.atoms.arrays["diameter"]
        a2 = ((d[c["i"]] + d[c["j"]]) / 2.0) ** 2
        c["g_b"] = float(g_b_rel) * c["k_n"] * a2
        c["g_t"] = float(g_t_rel) * c["k_s"] * a2
        return GranularCrystal.from_contacts(self.atoms, c, prestress=prestress)

    @property
    def mean_force(self) -> float:
        """Mean normal force of the compressed contacts (N)."""
        return float(np.mean(self.contacts["force"]))


def _check_inputs(atoms: Atoms, material: object, pressure: object, rattlers: object):
    validate_packing(atoms)
    if not np.all(atoms.pbc):
        raise GranphonError(
            f"relax needs a 3D-periodic packing (pbc=True along all three cell vectors), got "
            f"pbc={atoms.pbc.tolist()}: a monolayer, slab or chain has no volume to put under "
            "pressure and lets beads escape across its free surface"
        )
    if not isinstance(material, HertzMindlin):
        raise GranphonError(
            f"material must be a granphon.HertzMindlin (its young, poisson give the Hertz law; "
            f"e.g. granphon.paper_glass()), got {type(material).__name__}"
        )
    if pressure is not None:
        pressure = check_positive("pressure (Pa)", pressure)
    if rattlers not in RATTLER_POLICIES:
        raise GranphonError(
            f"rattlers must be one of {', '.join(map(repr, RATTLER_POLICIES))}, got {rattlers!r}"
        )
    return pressure


def _network(atoms: Atoms, material: HertzMindlin) -> Network:
    radius = np.asarray(atoms.arrays["diameter"], float) / 2.0
    margin = MARGIN * 2.0 * radius.mean()
    cell = np.array(atoms.cell, float)
    return make_network(atoms.get_positions(), cell, radius, material.effective_modulus, margin)


def _affine(net: Network, s: float) -> tuple[float, np.ndarray]:
    """Pressure (Pa) and contact forces (N) of the packing shrunk by ``1 - s``."""
    state = contact_state(net, (1.0 - s) * net.reference, -s * net.reference)
    volume = net.volume * (1.0 - s) ** 3
    return float(np.sum(state.force * state.distance)) / (3.0 * volume), state.force


def _affine_shrink(net: Network, target, value) -> float:
    """The shrink ``s`` at which ``value(pressure, forces)`` reaches ``target``."""
    dist = np.linalg.norm(net.reference, axis=1)
    lo = float(np.min(1.0 - net.reach / dist))  # below: no contact at all
    hi = max(lo, 0.0) + 1e-12
    while value(*_affine(net, hi)) < target:
        hi = lo + 2.0 * (hi - lo)
        if hi > 0.5:
            raise GranphonError("no affine compression of this packing reaches the target")
    return brentq(lambda s: value(*_affine(net, s)) - target, lo, hi, xtol=1e-300, rtol=1e-15)


def pressure_for_force(atoms: Atoms, material: HertzMindlin, force: float | None = None) -> float:
    """The isotropic pressure (Pa) at which the packing, compressed affinely, carries a
    mean contact force ``force`` (N) in its touching contacts.

    Exact for lattices of equal beads, where the compression is affine and every
    contact carries ``force``: then by the virial ``p = z f |D| / (6 v)`` with ``z``
    contacts per bead, ``|D| = a - delta_0`` and ``v`` the volume per bead; FCC:
    ``p = 2 sqrt2 f |D| / a^3 / (1 - delta_0/a)^3``, 1414 Pa for the paper's 2 mm glass
    beads at 2 mN.  For a polydisperse packing it is the affine estimate (the mean force
    after :func:`relax` differs by the non-affine relaxation).

    Parameters
    ----------
    atoms : ase.Atoms
        A 3D-periodic packing (m).
    material : HertzMindlin
        Gives ``E*``; its ``normal_force`` is the default ``force``.
    force : float, optional
        Mean normal force (N) of the contacts that touch (gap below ``1e-3`` of the sum
        of radii).
    """
    _check_inputs(atoms, material, None, "keep")
    force = material.normal_force if force is None else check_positive("force (N)", force)
    net = _network(atoms, material)
    dist = np.linalg.norm(net.reference, axis=1)
    touching = dist < net.reach * (1.0 + 1e-3)
    if not np.any(touching):
        raise GranphonError("no two beads of the packing touch: build it with touching beads")
    s = _affine_shrink(net, force, lambda p, f: f[touching].mean())
    return _affine(net, s)[0]


def _start(atoms: Atoms, material: HertzMindlin, pressure: float | None) -> Problem:
    """The problem in scaled variables, and its starting strain (isotropic shrink whose
    affine pressure is ``pressure``; none for a fixed cell)."""
    net = _network(atoms, material)
    radius = np.asarray(atoms.arrays["diameter"], float) / 2.0
    if pressure is None:
        force = contact_state(net, net.reference, 0.0 * net.reference).force
        if not np.any(force > 0):
            raise GranphonError(
                "no two beads overlap in this fixed cell: nothing holds them (every bead is a "
                "rattler); give a pressure (Pa), e.g. granphon.statics.pressure_for_force("
                "atoms, material), or shrink the cell"
            )
        shrink, mean = 0.0, float(force[force > 0].mean())
    else:
        shrink = _affine_shrink(net, pressure, lambda p, f: p)
        force = _affine(net, shrink)[1]
        mean = float(force[force > 0].mean())
    length = float((mean / np.mean(net.prefactor)) ** (2.0 / 3.0))
    problem = Problem(
        positions=atoms.get_positions(),
        cell=np.array(atoms.cell, float),
        radius=radius,
        modulus=material.effective_modulus,
        pressure=pressure,
        margin=MARGIN * 2.0 * radius.mean(),
        length=length,
        force=mean,
    )
    if pressure is not None:
        problem.start[-6:-3] = -shrink
    return problem


def relax(
    atoms: Atoms,
    material: HertzMindlin,
    pressure: float | None = None,
    *,
    rattlers: str = "keep",
    progress: bool = False,
) -> Equilibrium:
    """Static equilibrium of a 3D-periodic packing of frictionless Hertz beads (module
    docstring): positions, and the cell when ``pressure`` is given.

    Parameters
    ----------
    atoms : ase.Atoms
        The packing (positions, cell and ``diameter`` in m), e.g. from
        :func:`granphon.build.polydisperse`; periodic along all three cell vectors.
    material : HertzMindlin
        The beads' material (its ``young`` in Pa and ``poisson``; its ``normal_force`` is
        not used).
    pressure : float, optional
        Isotropic pressure (Pa) under which the cell relaxes too; None keeps the cell
        (which must then be compressed enough for beads to overlap).
        :func:`pressure_for_force` gives the pressure of a mean contact force.
    rattlers : {"keep", "pin", "remove"}
        What to do with the beads that are not held (module docstring).
    progress : bool
        Show tqdm progress bars for the two stages.

    Returns
    -------
    Equilibrium

    Raises
    ------
    GranphonError
        Not a 3D-periodic packing; ``material`` not a HertzMindlin; a pressure that is
        not positive; an unknown ``rattlers``; a fixed cell where no beads overlap.

    Warns
    -----
    GranphonWarning
        The forces did not balance to :data:`UNBALANCED` of the mean contact force (a
        nearly isostatic packing where the minimisers stall): ``Equilibrium.balance``
        says by how much.
    """
    pressure = _check_inputs(atoms, material, pressure, rattlers)
    problem = _start(atoms, material, pressure)
    outcome = relax_network(problem, rattlers, progress)
    eq = _equilibrium(atoms, problem, outcome, material, rattlers == "remove")
    if eq.balance > UNBALANCED:
        warnings.warn(
            f"the relaxation did not balance the forces: the largest net force on a bead is "
            f"{eq.balance:.2g} of the mean contact force (it polishes to 1e-12): this is not "
            "an equilibrium; lower the size spread, raise the pressure, or use "
            "rattlers='remove'",
            GranphonWarning,
            stacklevel=2,
        )
    return eq


def _relaxed_atoms(atoms: Atoms, problem: Problem, x: np.ndarray) -> Atoms:
    u, eps = problem.split(x)
    F = np.eye(3) if eps is None else np.eye(3) + strain_matrix(eps)
    out = atoms.copy()
    out.set_cell(problem.cell @ F.T, scale_atoms=False)
    out.set_positions((problem.positions + u) @ F.T)
    return out


def _balance(net: Network, state, on: np.ndarray, free: np.ndarray) -> float:
    """Largest net contact force on a bead of ``free`` over the mean contact force."""
    fn = state.force[on, None] * state.normal[on]
    n = net.n_beads
    net_force = np.stack(
        [
            np.bincount(net.j[on], fn[:, a], n) - np.bincount(net.i[on], fn[:, a], n)
            for a in range(3)
        ],
        axis=1,
    )
    mean = state.force[on].mean() if np.any(on) else 1.0
    return float(np.linalg.norm(net_force[free], axis=1).max(initial=0.0) / mean)


def _equilibrium(
    atoms: Atoms, problem: Problem, outcome: Outcome, material: HertzMindlin, remove: bool
) -> Equilibrium:
    x, present = outcome.x, outcome.present
    net = outcome.cache.get(x)
    u, eps = problem.split(x)
    s = contact_state(net, *net.branch(u, eps)[1:])
    on = s.overlap > 0
    dropped = 0.0
    if outcome.rattlers.any() and not remove:  # pinned or kept rattlers
        loose = on & (outcome.rattlers[net.i] | outcome.rattlers[net.j])
        if not outcome.pinned.any():  # kept: their contacts are not in the network
            dropped = float(s.force[loose].max(initial=0.0))
            on &= ~loose
    relaxed = _relaxed_atoms(atoms, problem, x)
    beads = np.flatnonzero(present) if remove else np.arange(len(atoms))
    number = np.full(len(atoms), -1)
    number[beads] = np.arange(len(beads))
    r_i, r_j = problem.radius[net.i[on]], problem.radius[net.j[on]]
    k_n = 2.0 * material.effective_modulus * np.sqrt(r_i * r_j / (r_i + r_j) * s.overlap[on])
    contacts = {
        "i": number[net.i[on]],
        "j": number[net.j[on]],
        "shift": net.shift[on].copy(),
        "overlap": s.overlap[on],
        "force": s.force[on],
        "k_n": k_n,
        "k_s": material.shear_ratio * k_n,
    }
    volume = abs(float(np.linalg.det(np.asarray(relaxed.cell))))
    tensor = (
        np.einsum("c,ca,cb->ab", s.force[on] * s.distance[on], s.normal[on], s.normal[on]) / volume
    )
    balanced = present & ~outcome.pinned
    return Equilibrium(
        atoms=relaxed[beads] if remove else relaxed,
        contacts=contacts,
        pressure_tensor=tensor,
        rattlers=np.flatnonzero(outcome.rattlers),
        beads=beads,
        pressure=problem.pressure,
        balance=_balance(net, s, on, balanced),
        material=material,
        dropped_force=dropped,
    )
