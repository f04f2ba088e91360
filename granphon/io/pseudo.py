"""Each bead as two pseudo-atoms: the layout shared by phonopy and ``band.yaml``.

phonopy knows three degrees of freedom per atom, so bead ``b`` becomes two
pseudo-atoms on its site: ``2 b`` (element symbol ``U``, after the paper's ``u``)
carries the translations with mass ``m`` (kg), ``2 b + 1`` (``W``, after ``w``)
the rotations with "mass" ``I`` (kg m^2).  Beads of a second, third ... species
(:func:`granphon.spacegroup.species`) get further pairs of element symbols.  This
module needs only numpy and ASE's element table, never phonopy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..spacegroup import species

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

__all__ = ["PSEUDO_SYMBOLS", "pseudo_atom_arrays"]

#: Element symbols of the (translation, rotation) pseudo-atoms of the first species.
PSEUDO_SYMBOLS = ("U", "W")


def _symbol_pairs(n: int) -> list[tuple[str, str]]:
    from ase.data import chemical_symbols

    pairs = [PSEUDO_SYMBOLS]
    pool = [s for s in chemical_symbols[1:] if s not in PSEUDO_SYMBOLS]
    for s in range(n - 1):
        pairs.append((pool[2 * s], pool[2 * s + 1]))
    return pairs


def pseudo_atom_arrays(crystal: GranularCrystal) -> tuple[list[str], np.ndarray, np.ndarray]:
    """The 2 n pseudo-atoms of the crystal's cell as plain arrays.

    Returns
    -------
    symbols : list of str (2 n,)
        ``U``/``W`` (then further pairs for further species).
    scaled_positions : ndarray (2 n, 3)
        Fractional coordinates (unwrapped), each bead's twice.
    masses : ndarray (2 n,)
        ``m`` (kg) for ``2 b``, ``I`` (kg m^2) for ``2 b + 1``.
    """
    numbers = species(crystal.atoms) - 1  # same species as granphon.symmetry
    pairs = _symbol_pairs(int(numbers.max()) + 1)
    symbols = [s for sp in numbers for s in pairs[sp]]
    masses = np.stack([crystal.mass, crystal.inertia], axis=1).ravel()
    frac = np.repeat(crystal.atoms.get_scaled_positions(wrap=False), 2, axis=0)
    return symbols, frac, masses
