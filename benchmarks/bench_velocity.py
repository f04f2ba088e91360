"""Group velocities on a 32-bead FCC supercell (192 branches) against omega and a bare
eigensolve of the same matrices, measured in the same run.

    python benchmarks/bench_velocity.py [--kpoints 20] [--repeat 3]

The exact velocity needs the eigenvectors and one derivative matrix per k; its cost
should stay a small multiple of an eigensolve with eigenvectors (the former
degenerate-set projection, of order nb^4, took over 1000 times omega).
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import best_of

import granphon as gp
from granphon.velocity import group_velocity


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--kpoints", type=int, default=20)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    fcc = gp.paper_crystal()
    big = gp.GranularCrystal(fcc.atoms.repeat((2, 4, 4)), fcc.contact)
    k = np.random.default_rng(5).uniform(-1, 1, (args.kpoints, 3)) * np.pi / 2e-3
    matrices = big.dynamical_matrix(k)
    t_v = best_of(lambda: group_velocity(big, k), args.repeat)
    t_w = best_of(lambda: big.omega(k), args.repeat)
    t_e = best_of(lambda: np.linalg.eigh(matrices), args.repeat)
    print(f"32-bead FCC supercell, {args.kpoints} k-points, best of {args.repeat}")
    print(f"  group_velocity        {t_v:8.4f} s")
    print(f"  omega                 {t_w:8.4f} s   (velocity / omega = {t_v / t_w:.2f}x)")
    print(f"  bare eigh (vectors)   {t_e:8.4f} s   (velocity / eigh  = {t_v / t_e:.2f}x)")


if __name__ == "__main__":
    main()
