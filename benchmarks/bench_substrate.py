"""Bound surface waves of a one-bead monolayer on an elastic substrate for 300 k-points
(target: under 10 s on 2 cores), beside one ``omega`` call on the rigid wall.

    python benchmarks/bench_substrate.py [--kpoints 300] [--repeat 3]

The crystal is the microsphere monolayer of docs/substrates.md (1 um silica spheres on
silica, triangular, one bead per cell) along Gamma-M; ``surface_waves`` brackets and
bisects every bound root on its own monotone eigenvalue (60 batched eigensolves of
9 x 9 matrices at most), ``omega`` is one batched eigensolve of 6 x 6 matrices.
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import best_of

from granphon.figures.substrates import microsphere_monolayer, rigid_twin


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--kpoints", type=int, default=300)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    crystal = microsphere_monolayer()
    rigid = rigid_twin(crystal)
    m_point = crystal.reciprocal_cell[0] / 2
    k = np.linspace(0, 1, args.kpoints)[:, None] * m_point
    t_s = best_of(lambda: crystal.surface_waves(k), args.repeat)
    t_w = best_of(lambda: rigid.omega(k), args.repeat)
    roots = int(crystal.surface_waves(k).count.sum())
    print(
        f"1-bead monolayer on silica, {args.kpoints} k-points along Gamma-M, best of {args.repeat}"
    )
    print(f"  surface_waves (elastic)  {t_s:8.4f} s   ({roots} bound roots; target < 10 s)")
    print(f"  omega (rigid wall)       {t_w:8.4f} s   (surface_waves / omega = {t_s / t_w:.0f}x)")


if __name__ == "__main__":
    main()
