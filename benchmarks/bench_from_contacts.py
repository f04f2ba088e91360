"""GranularCrystal.from_contacts on large supercells, against GranularCrystal(atoms, law).

An FCC supercell of 4 n^3 beads is built once from a contact law (the baseline: contact
detection with ASE's neighbour list, the law's stiffnesses, the force constants); its
contact table (each contact once, with a normal force) is then fed to
``GranularCrystal.from_contacts`` (validation, lever arms, prestress, force constants).
Prints both times and their ratio (from_contacts / law crystal; goal: below 1, the
table needs no neighbour search).

Run: ``python benchmarks/bench_from_contacts.py [--n 30]``   (n = 30: 108 000 beads)
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np
from ase import Atoms
from timing import best_of

import granphon as gp


def supercell(n: int) -> Atoms:
    c = 2e-3 * np.sqrt(2)
    frac = [[0, 0, 0], [0, 0.5, 0.5], [0.5, 0, 0.5], [0.5, 0.5, 0]]
    base = Atoms("X4", scaled_positions=frac, cell=np.eye(3) * c, pbc=True).repeat(n)
    return gp.make_packing(base, 2e-3, 2500.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=30, help="4 n^3 beads (default 30: 108 000)")
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    atoms = supercell(args.n)
    law = gp.paper.paper_contact()
    warnings.simplefilter("ignore", gp.MechanismWarning)
    crystal = gp.GranularCrystal(atoms, law)
    c = crystal.contacts
    keep = np.arange(len(c)) < c.reverse
    table = {name: getattr(c, name)[keep] for name in ("i", "j", "shift", "k_n", "k_s")}
    table["force"] = np.full(int(keep.sum()), 1.0)
    t_law = best_of(lambda: gp.GranularCrystal(atoms, law), args.repeat)
    t_table = best_of(lambda: gp.GranularCrystal.from_contacts(atoms, table), args.repeat)
    print(f"{len(atoms)} beads, {len(table['i'])} contacts")
    print(f"GranularCrystal(atoms, law): {t_law:.2f} s")
    print(f"GranularCrystal.from_contacts(atoms, table): {t_table:.2f} s")
    print(f"ratio from_contacts / law crystal: {t_table / t_law:.2f}")


if __name__ == "__main__":
    main()
