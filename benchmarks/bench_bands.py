"""Benchmark: omega(k) for 10^5 wave vectors on FCC and HCP.

Compares, in the same run, granphon's ``GranularCrystal.omega`` with
(a) the floor: a bare batched ``numpy.linalg.eigvalsh`` of the same, prebuilt
    dynamical matrices, and
(b) phonopy's own ``run_qpoints`` on the same 6-DOF model (two pseudo-atoms per bead,
    see ``granphon.io.phonopy.to_phonopy``).

Run:  python benchmarks/bench_bands.py [--nk 100000] [--repeat 3] [--memory]
Goal: granphon within 1.2x of the floor and faster than phonopy; memory bounded
for 10^6 k-points (``--memory`` measures the peak with tracemalloc).
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import best_of

import granphon as gp


def random_k(crystal, nk, seed=0):
    frac = np.random.default_rng(seed).uniform(-0.5, 0.5, size=(nk, 3))
    return frac @ crystal.reciprocal_cell


def phonopy_time(crystal, k, repeat):
    try:
        from granphon.io.phonopy import to_phonopy
    except ImportError:
        return None, "granphon.io.phonopy not available"
    from granphon.io.phonopy import k_to_q

    ph = to_phonopy(crystal)
    q = k_to_q(ph, k)  # through ph.primitive.cell: phonopy may re-choose the primitive basis
    t = best_of(lambda: ph.run_qpoints(q, with_eigenvectors=False), repeat)
    freq = ph.qpoints.frequencies[:1000] * 2 * np.pi  # Hz -> rad/s
    err = np.abs(freq - crystal.omega(k[:1000])).max() / freq.max()
    return t, f"(max rel. diff {err:.1e})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nk", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument(
        "--memory",
        action="store_true",
        help="also measure the peak memory of omega for 10^6 k-points (FCC)",
    )
    args = parser.parse_args()
    contact = gp.paper_glass().linearize(2e-3)
    print(f"omega(k) for {args.nk} random k-points, best of {args.repeat}")
    print(
        f"{'lattice':8s} {'granphon':>10s} {'eigvalsh':>10s} {'ratio':>7s} "
        f"{'phonopy':>10s} {'phonopy/granphon':>17s}"
    )
    for name, atoms in (("fcc", gp.fcc()), ("hcp", gp.hcp())):
        crystal = gp.GranularCrystal(atoms, contact)
        k = random_k(crystal, args.nk)
        crystal.omega(k[:10])  # warm up
        t_gp = best_of(lambda crystal=crystal, k=k: crystal.omega(k), args.repeat)
        D = crystal.dynamical_matrix(k)
        t_floor = best_of(lambda D=D: np.linalg.eigvalsh(D), args.repeat)
        del D
        t_ph, why = phonopy_time(crystal, k, args.repeat)
        ph = f"{t_ph:10.3f}" if t_ph is not None else f"{'n/a':>10s}"
        ratio_ph = f"{t_ph / t_gp:17.2f} {why}" if t_ph is not None else f"{why:>17s}"
        print(f"{name:8s} {t_gp:10.3f} {t_floor:10.3f} {t_gp / t_floor:7.2f} {ph} {ratio_ph}")
    if args.memory:
        import tracemalloc

        crystal = gp.GranularCrystal(gp.fcc(), contact)
        k = random_k(crystal, 1_000_000)
        tracemalloc.start()
        base = tracemalloc.get_traced_memory()[0]
        w = crystal.omega(k)
        peak = tracemalloc.get_traced_memory()[1] - base
        tracemalloc.stop()
        print(
            f"10^6 k-points (FCC): peak extra memory {peak / 2**20:.0f} MiB "
            f"(result alone {w.nbytes / 2**20:.0f} MiB; full D would be "
            f"{len(k) * 36 * 16 / 2**20:.0f} MiB)"
        )


if __name__ == "__main__":
    main()
