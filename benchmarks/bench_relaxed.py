"""Relaxed constitutive tensors (Born's method of long waves) on a polydisperse HCP
supercell, against the affine lattice sums of the same crystal, measured in the same run.

    python benchmarks/bench_relaxed.py [--beads 2048] [--repeat 2]

The internal relaxation is a sparse LU of the bordered Gamma-point stiffness (6n + 6
unknowns, 12 right-hand sides) or projected conjugate gradients (method="iterative",
the default above 1024 beads); for comparison the dense eigen pseudo-inverse is timed
on a 256-bead cell (it grows as n^3).
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import best_of

import granphon as gp
from granphon.continuum import tensors
from granphon.continuum.relaxation import internal_relaxation

A = 2e-3


def supercell(beads: int, seed: int = 0) -> gp.GranularCrystal:
    """HCP repeated to about ``beads`` beads, diameters spread by 1e-4 (Hertz-Mindlin)."""
    m = max(1, round((beads / 4) ** (1 / 3)))
    atoms = gp.hcp(A, 2000.0).repeat((m, m, max(1, beads // (2 * m * m))))
    rng = np.random.default_rng(seed)
    atoms.set_array("diameter", A * (1 + 1e-4 * rng.normal(size=len(atoms))))
    return gp.GranularCrystal(atoms, gp.HertzMindlin(63e9, 0.2, 1.0))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--beads", type=int, default=2048)
    p.add_argument("--repeat", type=int, default=2)
    args = p.parse_args()
    big = supercell(args.beads)
    t_aff = best_of(lambda: tensors(big), args.repeat)
    t_rel = best_of(lambda: internal_relaxation(big, method="sparse"), args.repeat)
    t_cg = best_of(lambda: internal_relaxation(big, method="iterative"), args.repeat)
    print(f"{big.n_beads}-bead polydisperse HCP supercell, best of {args.repeat}")
    print(f"  affine tensors (lattice sums)   {t_aff:8.3f} s")
    print(
        f"  internal relaxation (CG)        {t_cg:8.3f} s   (relaxation / affine = "
        f"{t_cg / t_aff:.2f}x)"
    )
    print(
        f"  internal relaxation (sparse LU) {t_rel:8.3f} s   (relaxation / affine = "
        f"{t_rel / t_aff:.2f}x)"
    )
    small = supercell(256)
    t_s = best_of(lambda: internal_relaxation(small, method="sparse"), args.repeat)
    t_d = best_of(lambda: internal_relaxation(small, method="dense"), args.repeat)
    print(
        f"{small.n_beads} beads: sparse {t_s:.3f} s, dense {t_d:.3f} s "
        f"(dense / sparse = {t_d / t_s:.1f}x)"
    )


if __name__ == "__main__":
    main()
