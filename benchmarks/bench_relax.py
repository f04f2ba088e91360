"""Static relaxation of a polydisperse FCC (the paper's beads at 2 mN) against one
evaluation of the Hertz enthalpy gradient of the same packing, measured in the same run.

    python benchmarks/bench_relax.py [--cells 10] [--spread 1e-5] [--rattlers remove]

``--cells n`` builds n^3 conventional cubes (4 n^3 beads: 10 -> 4000, 14 -> 10976,
29 -> 97556).  The ratio "relax / gradient" is the cost of the relaxation in gradient
evaluations: it stays in the thousands when L-BFGS and the Newton polish behave, and
grows with the number of rattler-removal rounds that large spreads need.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np
from ase.build import make_supercell
from timing import best_of

import granphon as gp
from granphon.build import polydisperse
from granphon.hertz_network import enthalpy_gradient, make_network
from granphon.statics import pressure_for_force, relax


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cells", type=int, default=10)
    p.add_argument("--spread", type=float, default=1e-5)
    p.add_argument("--rattlers", default="remove", choices=["keep", "pin", "remove"])
    args = p.parse_args()
    glass = gp.paper_glass()
    cube = np.array([[-1, 1, 1], [1, -1, 1], [1, 1, -1]])
    lattice = make_supercell(gp.fcc(orientation="cubic"), cube).repeat(args.cells)
    pressure = pressure_for_force(lattice, glass)
    packing = polydisperse(lattice, args.spread, seed=1)
    r = packing.arrays["diameter"] / 2
    net = make_network(packing.positions, np.array(packing.cell), r, glass.effective_modulus, 4e-4)
    u = np.zeros((len(packing), 3))
    t_grad = best_of(lambda: enthalpy_gradient(net, u, np.zeros(6), pressure), 5)
    t0 = time.perf_counter()
    eq = relax(packing, glass, pressure, rattlers=args.rattlers)
    t_relax = time.perf_counter() - t0
    memory = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # KiB -> GiB
    print(
        f"polydisperse FCC, {len(packing)} beads, spread {args.spread:g}, "
        f"p = {pressure:.1f} Pa (2 mN), rattlers={args.rattlers!r}"
    )
    print(f"  one enthalpy gradient  {t_grad:9.4f} s")
    print(
        f"  relax                  {t_relax:9.2f} s   (relax / gradient = {t_relax / t_grad:.0f})"
    )
    print(
        f"  balance {eq.balance:.2e} of the mean force, {len(eq.rattlers)} rattlers, "
        f"{2 * len(eq.contacts['i']) / len(eq.atoms):.2f} contacts per bead, "
        f"peak memory {memory:.2f} GiB"
    )


if __name__ == "__main__":
    main()
