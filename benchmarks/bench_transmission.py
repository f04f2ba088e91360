"""Transmission of 40 layers x 2000 frequencies (the paper's FCC along x) against
scipy.sparse.linalg.spsolve of the same stack, one frequency at a time, measured in the
same run on a subset of the frequencies and extrapolated.

    python benchmarks/bench_transmission.py [--layers 40] [--frequencies 2000] [--subset 100]

Goal: under 10 s for every lead model on 2 cores.  granphon solves the block-tridiagonal
stack by block elimination vectorised over omega (granphon.transmission.solve_stack),
timed alone against spsolve of the same system; the whole ``transmission()`` call adds
the layer blocks and the leads' Bloch waves (one batched QZ of the 12 x 12 pencils).
"""

from __future__ import annotations

import argparse

import numpy as np
import scipy.sparse.linalg as spla
from timing import best_of

import granphon as gp
from granphon.analytic import DiscreteFCC
from granphon.layers import layer_blocks
from granphon.transmission import LEADS, solve_stack, stack_system


def _spsolve_all(matrices, rhs) -> None:
    for A, b in zip(matrices, rhs, strict=True):
        spla.spsolve(A, b)


def _baseline(system, indices) -> float:
    """spsolve of the pre-assembled sparse stacks (assembly not timed), s."""
    n, s = system.n_layers, system.rhs.shape[1]
    matrices = [system.matrix(i) for i in indices]
    rhs = []
    for i in indices:
        b = np.zeros(n * s, complex)
        b[:s] = system.rhs[i]
        rhs.append(b)
    return best_of(lambda: _spsolve_all(matrices, rhs), 1)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--layers", type=int, default=40)
    p.add_argument("--frequencies", type=int, default=2000)
    p.add_argument("--subset", type=int, default=100)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    crystal = gp.paper_crystal()
    w_L = DiscreteFCC.from_crystal(crystal).cutoffs()["L"]
    omega = np.linspace(0.01, 2.5, args.frequencies) * w_L
    print(
        f"FCC along x, {args.layers} layers x {args.frequencies} frequencies, best of "
        f"{args.repeat} (baseline: spsolve of the assembled sparse stack per frequency on "
        f"{args.subset}, extrapolated; assembly not timed)"
    )
    layers = layer_blocks(crystal, (1, 0, 0), nearest=True)
    e = layers.polarisation("L")
    sub = np.linspace(0, args.frequencies - 1, args.subset).astype(int)
    for leads in LEADS:
        t_g = best_of(
            lambda leads=leads: gp.transmission(crystal, (1, 0, 0), args.layers, omega, "L", leads),
            args.repeat,
        )
        system = stack_system(layers, omega, args.layers, leads, e)
        t_solve = best_of(lambda system=system: solve_stack(system), args.repeat)
        t_s = _baseline(system, sub) * args.frequencies / args.subset
        print(
            f"  {leads:16s} transmission() {t_g:6.3f} s (goal < 10 s: "
            f"{'met' if t_g < 10 else 'MISSED'}); its stack solve {t_solve:6.3f} s against "
            f"spsolve {t_s:6.3f} s ({t_s / t_solve:5.1f}x faster)"
        )


if __name__ == "__main__":
    main()
