"""granphon: lattice dynamics of granular crystals.

Periodic packings of elastic beads with six degrees of freedom each (three
translations, three rotations), their dispersion relations on any k-path, the
continuum theories that approximate them, and time-domain simulations that check
them.  SI units throughout: m, kg/m^3, N/m, N m/rad, rad/m, rad/s.

Reference: A. Merkel and S. Luding, "Enhanced micropolar model for wave
propagation in ordered granular materials"; its beads and crystal are
:func:`paper_glass` and :func:`paper_crystal` (:mod:`granphon.paper`).
"""

from .build import bcc, fcc, hcp, lattice, sc
from .contacts import HertzMindlin, LinearContact
from .crystal import GranularCrystal
from .errors import GranphonError, GranphonWarning, MechanismWarning
from .packing import make_packing
from .paper import paper_crystal, paper_glass
from .spacegroup import symmetry
from .substrate import ElasticHalfSpace
from .transmission import transmission
from .walls import Wall

__version__ = "0.1.0"

__all__ = [
    "GranularCrystal",
    "GranphonError",
    "GranphonWarning",
    "MechanismWarning",
    "HertzMindlin",
    "LinearContact",
    "Wall",
    "ElasticHalfSpace",
    "bcc",
    "fcc",
    "hcp",
    "lattice",
    "make_packing",
    "sc",
    "symmetry",
    "paper_glass",
    "paper_crystal",
    "transmission",
]
