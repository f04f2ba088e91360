"""granphon: lattice dynamics of granular crystals.

Periodic packings of elastic beads with six degrees of freedom each (three
translations, three rotations), their dispersion relations on any k-path, the
continuum theories that approximate them, and time-domain simulations that check
them.  SI units throughout: m, kg/m^3, N/m, N m/rad, rad/m, rad/s.

Reference: A. Merkel and S. Luding, "Enhanced micropolar model for wave
propagation in ordered granular materials".
"""

from .build import bcc, fcc, hcp, lattice, make_packing, sc
from .contacts import HertzMindlin, LinearContact
from .crystal import GranularCrystal
from .errors import GranphonError
from .spacegroup import symmetry

__version__ = "0.1.0"

__all__ = [
    "GranularCrystal",
    "GranphonError",
    "HertzMindlin",
    "LinearContact",
    "bcc",
    "fcc",
    "hcp",
    "lattice",
    "make_packing",
    "sc",
    "symmetry",
    "paper_glass",
    "paper_crystal",
]


def paper_glass(g_b: float = 0.0, g_t: float = 0.0) -> HertzMindlin:
    """The glass beads of the paper's numerical section: E = 69 GPa, nu = 0.3,
    static normal force 2 mN (with optional rolling/twisting stiffness, N m/rad)."""
    return HertzMindlin(69e9, 0.3, 2e-3, g_b=g_b, g_t=g_t)


def paper_crystal(g_b: float = 0.0, g_t: float = 0.0, orientation: str = "layers"):
    """The paper's FCC crystal of 2 mm glass beads (density 2000 kg/m^3), linearised
    Hertz-Mindlin contacts (k_n = 2.051e5 N/m, k_s = 1.689e5 N/m)."""
    atoms = fcc(2e-3, 2000.0, orientation=orientation)
    return GranularCrystal(atoms, paper_glass(g_b, g_t).linearize(2e-3))
