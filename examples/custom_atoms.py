"""A custom packing from plain ase.Atoms: rock salt of big and small beads.

Only unlike beads touch (6 contacts each). In the frictional case the packing has
three "gear" modes at zero frequency at Gamma (big and small beads counter-rotate with
r_big w_big = -r_small w_small, so no contact slips); rolling resistance lifts them.

Run: python examples/custom_atoms.py
"""

import numpy as np
from ase import Atoms

import granphon as gp

d_big, d_small, density = 2.4e-3, 1.6e-3, 2500.0
a = (d_big + d_small) / 2  # centre distance of touching beads (m)
cell = a * np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]])
atoms = Atoms("NaCl", positions=[[0, 0, 0], [a, 0, 0]], cell=cell, pbc=True)
packing = gp.make_packing(atoms, diameter=[d_big, d_small], density=density)

for g in (0.0, 1e-2):
    law = gp.HertzMindlin(69e9, 0.3, 2e-3, g_b=g, g_t=g)
    crystal = gp.GranularCrystal(packing, law)
    w = crystal.omega(np.zeros(3))
    print(f"g_b = g_t = {g} N m/rad: zero modes at Gamma: {np.sum(w < 1e-6 * w.max())}")
    print("  contact stiffness k_n (effective radius of the pair):", crystal.contacts.k_n[0])
