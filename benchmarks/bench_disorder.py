"""Benchmark: S(k, omega) of a polydisperse FCC supercell of 10^4 and 10^5 beads.

Per size, the paper's FCC ("layers" orientation, 2 mm glass beads) as 64 layer cells
along x times a square-ish cross section, diameters spread by ``--spread`` (relative
standard deviation), then, timed stage by stage:

* packing: the polydisperse diameters;
* relax: ``granphon.statics.relax`` at the paper's mean contact force (rattlers
  removed) and its ``.crystal()``; with ``--no-relax`` the unrelaxed
  ``GranularCrystal(atoms, HertzMindlin)`` (per-contact stiffness from the radii);
* matrix: the sparse Gamma-point dynamical matrix (CSR);
* S(k, omega): 32 wave vectors along x (up to the zone boundary X) x 3 polarisations
  (L, T, R), ``--steps`` Lanczos steps per probe, on 2000 frequencies.

Baseline, measured in the same run: a dense ``numpy.linalg.eigh`` of the Gamma-point
matrix of a 216-bead cell (1296 DOF; what exact diagonalisation costs at a size where
it is still possible).  Prints per size the times, the peak memory (ru_maxrss of the
process so far), and the ratio of the end-to-end times 10^5 / 10^4 (goal <= 15; the
bead counts differ by 10).

Run:  python benchmarks/bench_disorder.py [--beads 10000 100000] [--nk 32] [--steps 200]
      [--no-relax]
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np
from timing import best_of

import granphon as gp
from granphon.build import polydisperse
from granphon.paper import DENSITY, DIAMETER, STATIC_FORCE, paper_glass
from granphon.sparse import sparse_dynamical_matrix
from granphon.spectral import lattice_wavevectors, spectral_measure
from granphon.statics import pressure_for_force, relax

LAYERS = 64  # layer cells along x: 32 wave vectors up to X


def peak_memory_gib() -> float:
    """Peak resident memory of this process so far, GiB (Linux: ru_maxrss in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20


def relaxed_crystal(atoms, relax_it: bool = True):
    """The crystal of the packing relaxed at the paper's mean contact force (rattlers
    removed), or with ``relax_it=False`` the unrelaxed network (per-contact Hertz-Mindlin
    stiffness from the radii), and how it was made."""
    law = paper_glass()
    if not relax_it:
        return gp.GranularCrystal(atoms, law, tolerance=1e-2), "unrelaxed (--no-relax)"
    eq = relax(atoms, law, pressure_for_force(atoms, law, STATIC_FORCE), rattlers="remove")
    how = f"statics.relax, {len(eq.rattlers)} rattlers removed, balance {eq.balance:.1e}"
    return eq.crystal(), how


def cross_section(beads: int) -> tuple[int, int]:
    """(ny, nz) with LAYERS * ny * nz close to ``beads``."""
    area = beads / LAYERS
    ny = max(1, int(round(np.sqrt(area))))
    return ny, max(1, int(round(area / ny)))


def run(beads: int, args) -> float:
    ny, nz = cross_section(beads)
    times = {}
    t0 = time.perf_counter()
    atoms = polydisperse(gp.fcc(DIAMETER, DENSITY).repeat((LAYERS, ny, nz)), args.spread, seed=0)
    times["packing"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    crystal, how = relaxed_crystal(atoms, not args.no_relax)
    times["relax + crystal"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    D = sparse_dynamical_matrix(crystal)
    times["sparse matrix"] = time.perf_counter() - t0
    k = lattice_wavevectors(crystal, (1, 0, 0), args.nk)
    t0 = time.perf_counter()
    measure = spectral_measure(crystal, k, ["L", "T", "R"], steps=args.steps, matrix=D)
    S = measure.evaluate(np.linspace(0, 1.05 * measure.omega.max(), 2000))
    times["S(k, omega)"] = time.perf_counter() - t0
    total = sum(times.values())
    print(
        f"{crystal.n_beads} beads (64 x {ny} x {nz} layer cells, spread {args.spread:g}, {how}), "
        f"{crystal.contacts.n_undirected} contacts, {D.nnz} non-zeros; S {S.shape}"
    )
    for name, t in times.items():
        print(f"  {name:18s} {t:9.2f} s")
    print(f"  {'total':18s} {total:9.2f} s   peak memory {peak_memory_gib():.2f} GiB")
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--beads", type=int, nargs="+", default=[10_000, 100_000])
    parser.add_argument("--nk", type=int, default=32)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--spread", type=float, default=1e-5)
    parser.add_argument("--no-relax", action="store_true", help="time the unrelaxed network")
    args = parser.parse_args()

    small = gp.GranularCrystal(gp.fcc(DIAMETER, DENSITY).repeat((6, 6, 6)), paper_glass())
    dense = sparse_dynamical_matrix(small).toarray()
    t_base = best_of(lambda: np.linalg.eigh(dense), 3)
    print(f"baseline: dense eigh of a 216-bead Gamma matrix (1296 DOF): {t_base:.3f} s")
    totals = [run(b, args) for b in args.beads]
    for b, t in zip(args.beads, totals, strict=True):
        print(f"  {b:>7d} beads: {t:8.1f} s = {t / t_base:8.0f} x the baseline")
    if len(totals) > 1:
        ratio = totals[-1] / totals[0]
        print(
            f"time ratio {args.beads[-1]} / {args.beads[0]} beads: {ratio:.1f} "
            f"(bead ratio {args.beads[-1] / args.beads[0]:.0f}; goal <= 15)"
        )


if __name__ == "__main__":
    main()
