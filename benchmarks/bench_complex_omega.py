"""Benchmark: complex frequencies of a damped FCC crystal at 10^4 k-points.

Compares, in the same run, on the same random k-points of the paper's FCC crystal with
dashpots (eta_n = eta_s = 0.05 N s/m):

* the floor: a bare batched ``numpy.linalg.eig`` of the prebuilt 12x12 companion
  matrices ``[[0, 1], [-D, -C]]`` (mass-scaled, in units of the frequency scale) that
  ``complex_omega`` diagonalises: the real ones of the crystal's real form (building them
  is not timed);
* the same for the complex companion matrices of ``crystal.dynamical_matrix(k)`` and
  ``crystal.damping_matrix(k)`` (what one would build by hand; reported);
* ``crystal.complex_omega(k)``: the matrices, the eigensolve, root selection,
  eigenvectors and mode character (goal: within 1.3x of the floor).

Run:  python benchmarks/bench_complex_omega.py [--nk 10000] [--repeat 3]
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import best_of

import granphon as gp
from granphon.complex_modes import companion


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nk", type=int, default=10_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    base = gp.paper_crystal().contact
    law = gp.LinearContact(base.k_n, base.k_s, eta_n=0.05, eta_s=0.05)
    crystal = gp.GranularCrystal(gp.paper_crystal().atoms, law)
    rng = np.random.default_rng(0)
    k = rng.uniform(-0.5, 0.5, (args.nk, 3)) @ crystal.reciprocal_cell
    dyn = crystal.dynamics
    s = np.sqrt(dyn.scale)
    real = companion(dyn.matrix(k, "solver"), dyn.damping_matrix(k, "solver"), s)
    cplx = companion(crystal.dynamical_matrix(k), crystal.damping_matrix(k), s)
    crystal.complex_omega(k[:10])  # warm up
    print(
        f"FCC (paper's glass, eta_n = eta_s = 0.05 N s/m), {args.nk} k-points, "
        f"{real.shape[1]}x{real.shape[2]} companion matrices (real form: {dyn.real_form})"
    )
    t_floor = best_of(lambda: np.linalg.eig(real), args.repeat)
    t_cplx = best_of(lambda: np.linalg.eig(cplx), args.repeat)
    t_ours = best_of(lambda: crystal.complex_omega(k), args.repeat)
    modes = crystal.complex_omega(k)
    roots = np.linalg.eigvals(cplx) * 1j * s  # 12 roots: +-Re pairs, keep the Re > 0 half
    top = np.sort(roots.real, axis=1)[:, -6:]
    err = np.abs(top - modes.omega.real).max() / top.max()
    print(f"  bare eig, real companion     {t_floor:8.3f} s   (floor)")
    print(f"  bare eig, complex companion  {t_cplx:8.3f} s   {t_cplx / t_floor:5.2f}x the floor")
    print(
        f"  crystal.complex_omega        {t_ours:8.3f} s   {t_ours / t_floor:5.2f}x the floor "
        f"(goal 1.3x; max rel. diff of Re omega vs the complex eig {err:.1e})"
    )


if __name__ == "__main__":
    main()
