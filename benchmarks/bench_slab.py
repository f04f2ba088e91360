"""Benchmark: band structure of a 40-layer FCC (001) slab (40 beads x 6 DOF = 240).

Compares, in the same run, on the same 300 k-points of the surface path Gamma-X-M-Gamma:

* the floor: a bare batched ``numpy.linalg.eigvalsh`` of the prebuilt complex matrices
  ``crystal.dynamical_matrix(k)`` (building them is not timed);
* ``crystal.omega(k)`` (goal: within 1.3x of the floor);
* ``crystal.band_structure(path, 300)`` (eigenvectors, band connection by overlap,
  mode character: reported, no goal);
* the crystal's construction (contacts, force constants, the real-form setup of the
  dynamical matrix and the mechanism check), timed once.

Run:  python benchmarks/bench_slab.py [--layers 40] [--nk 300] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from timing import best_of

import granphon as gp
import granphon.kpaths
from granphon.lowdim import slab
from granphon.paper import paper_glass


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--layers", type=int, default=40)
    parser.add_argument("--nk", type=int, default=300)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    atoms = slab(gp.fcc(), (0, 0, 1), args.layers)
    t0 = time.perf_counter()
    crystal = gp.GranularCrystal(atoms, paper_glass())
    t_build = time.perf_counter() - t0
    bs = crystal.band_structure("GXMG", args.nk)  # also warms up
    k = bs.kpts
    size = 6 * crystal.n_beads
    print(
        f"FCC (001) slab, {args.layers} layers: {crystal.n_beads} beads, {size} DOF, "
        f"{len(k)} k-points (Gamma-X-M-Gamma); crystal built in {t_build:.2f} s"
    )

    D = crystal.dynamical_matrix(k)
    t_floor = best_of(lambda: np.linalg.eigvalsh(D), args.repeat)
    t_omega = best_of(lambda: crystal.omega(k), args.repeat)
    t_bands = best_of(lambda: crystal.band_structure("GXMG", args.nk), args.repeat)

    floor = np.sqrt(np.clip(np.linalg.eigvalsh(D), 0, None))
    err = np.abs(np.sort(crystal.omega(k), axis=1) - floor).max() / floor.max()
    print(f"  bare eigvalsh of D(k)    {t_floor:8.3f} s   (floor)")
    print(
        f"  crystal.omega            {t_omega:8.3f} s   {t_omega / t_floor:5.2f}x the floor "
        f"(goal 1.3x; max rel. diff {err:.1e})"
    )
    print(
        f"  crystal.band_structure   {t_bands:8.3f} s   {t_bands / t_floor:5.2f}x the floor "
        "(eigenvectors, connection, character)"
    )


if __name__ == "__main__":
    main()
