"""The paper's numerical section, once: its glass beads and its crystal.

A. Merkel and S. Luding, "Enhanced micropolar model for wave propagation in ordered
granular materials", Sec. IV: glass beads of diameter ``a = 2 mm`` and density
``rho_b = 2000 kg/m^3`` (Young's modulus 69 GPa, Poisson's ratio 0.3) in an FCC
packing, pressed by a static normal force ``F_N^0 = 2 mN``; linearised
Hertz-Mindlin contacts ``K_N = 2.051e5 N/m``, ``K_S = 1.689e5 N/m``.  The
rolling/twisting resistant cases (figdiscretedispersionCOH, figSimCoh) take
``G_B = r K_N a^2`` and ``G_T = r K_S a^2`` with ``r`` in :data:`ROLLING`.
"""

from __future__ import annotations

from .build import lattice as build_lattice
from .contacts import HertzMindlin, LinearContact
from .crystal import GranularCrystal
from .errors import GranphonError, check_nonnegative

__all__ = [
    "DIAMETER",
    "DENSITY",
    "YOUNG",
    "POISSON",
    "STATIC_FORCE",
    "ROLLING",
    "paper_glass",
    "paper_contact",
    "paper_crystal",
]

#: Bead diameter ``a`` (m).
DIAMETER = 2e-3
#: Bead material density ``rho_b`` (kg/m^3).
DENSITY = 2000.0
#: Young's modulus ``E`` of the glass (Pa).
YOUNG = 69e9
#: Poisson's ratio ``nu`` of the glass.
POISSON = 0.3
#: Static normal contact force ``F_N^0`` (N).
STATIC_FORCE = 2e-3
#: The rolling/twisting resistant cases (a) and (b): ``G_B = r K_N a^2``,
#: ``G_T = r K_S a^2``, as (panel tag, r).
ROLLING = (("a", 0.1), ("b", 1.0))


def paper_glass(g_b: float = 0.0, g_t: float = 0.0) -> HertzMindlin:
    """The glass beads of the paper's numerical section: E = 69 GPa, nu = 0.3,
    static normal force 2 mN, with optional rolling/twisting stiffness ``g_b``,
    ``g_t`` (N m/rad)."""
    return HertzMindlin(YOUNG, POISSON, STATIC_FORCE, g_b=g_b, g_t=g_t)


def paper_contact(g_b: float = 0.0, g_t: float = 0.0, rel: float | None = None) -> LinearContact:
    """The paper's linearised contact of two 2 mm glass beads (k_n = 2.051e5 N/m,
    k_s = 1.689e5 N/m).

    Parameters
    ----------
    g_b, g_t : float
        Rolling and twisting stiffness (N m/rad).
    rel : float, optional
        Instead of ``g_b``, ``g_t``: the paper's relative resistance ``r``,
        ``G_B = r K_N a^2`` and ``G_T = r K_S a^2`` (dimensionless, e.g. 0.1 or 1.0).

    Raises
    ------
    GranphonError
        ``rel`` given together with a non-zero ``g_b`` or ``g_t``, or negative.
    """
    if rel is None:
        return paper_glass(g_b, g_t).linearize(DIAMETER)
    if g_b or g_t:
        raise GranphonError(
            "give either g_b/g_t (N m/rad) or rel (units of k_n a^2 and k_s a^2), not both"
        )
    rel = check_nonnegative("rel", rel)
    law = paper_glass().linearize(DIAMETER)
    a2 = DIAMETER**2
    return LinearContact(law.k_n, law.k_s, rel * law.k_n * a2, rel * law.k_s * a2)


def paper_crystal(
    g_b: float = 0.0,
    g_t: float = 0.0,
    orientation: str = "layers",
    *,
    rel: float | None = None,
    lattice: str = "fcc",
) -> GranularCrystal:
    """The paper's FCC crystal of 2 mm glass beads (density 2000 kg/m^3), linearised
    Hertz-Mindlin contacts (k_n = 2.051e5 N/m, k_s = 1.689e5 N/m).

    Parameters
    ----------
    g_b, g_t : float
        Rolling and twisting stiffness (N m/rad).
    orientation : {"layers", "cubic"}
        FCC orientation (see :func:`granphon.fcc`); ignored for other lattices.
    rel : float, optional
        The paper's relative resistance ``r`` instead of ``g_b``, ``g_t``:
        ``G_B = r K_N a^2``, ``G_T = r K_S a^2`` (see :func:`paper_contact`).
    lattice : {"fcc", "hcp", "bcc", "sc"}
        The same beads and contacts in another built-in packing.

    Returns
    -------
    GranularCrystal
    """
    kwargs = {"orientation": orientation} if str(lattice).lower() == "fcc" else {}
    atoms = build_lattice(lattice, DIAMETER, DENSITY, **kwargs)
    return GranularCrystal(atoms, paper_contact(g_b, g_t, rel))
