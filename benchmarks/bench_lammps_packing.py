"""LAMMPS relaxation of a polydisperse packing, read back and made a crystal.

A polydisperse FCC (4 n^3 beads, diameters with relative spread 1e-3 around 2 mm glass
beads) is compressed by 1e-3 and relaxed in LAMMPS (granphon.io.lammps.write_packing,
in-process, one rank), read back (read_packing) and built into a crystal
(GranularCrystal.from_contacts).  Prints the times of each step for a small and a large
packing and the per-bead time ratio large / small of the LAMMPS run (goal: close to 1,
i.e. linear in the number of beads; the relaxation steps grow with the packing's
longest wavelength, so somewhat above 1 is expected).

Run: ``python benchmarks/bench_lammps_packing.py [--ranks 2]``
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings

import numpy as np
from ase import Atoms

import granphon as gp
from granphon.io.lammps import lammps_available, read_packing, run_packing, write_packing

GLASS = gp.HertzMindlin(63e9, 0.2, 1.0)
D = 2e-3


def packing(n: int, spread: float = 1e-3) -> Atoms:
    c = D * np.sqrt(2)
    frac = [[0, 0, 0], [0, 0.5, 0.5], [0.5, 0, 0.5], [0.5, 0.5, 0]]
    base = Atoms("X4", scaled_positions=frac, cell=np.eye(3) * c, pbc=True).repeat(n)
    d = D * (1 + spread * np.random.default_rng(0).normal(size=len(base)))
    return gp.make_packing(base, d, 2500.0)


def run(n: int, ranks: int) -> dict[str, float]:
    atoms = packing(n)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        job = write_packing(atoms, GLASS, tmp, strain=1e-3)
        t1 = time.perf_counter()
        job = run_packing(job, ranks=ranks)
        t2 = time.perf_counter()
        relaxed, table = read_packing(tmp, GLASS)
        t3 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", gp.MechanismWarning)
            crystal = gp.GranularCrystal.from_contacts(relaxed, table)
        t4 = time.perf_counter()
        log = (job.directory / "log.granphon-packing").read_text()
    steps = sum(int(line.split()[-5]) for line in log.splitlines() if line.startswith("Loop time"))
    return {
        "beads": len(atoms),
        "contacts": crystal.contacts.n_undirected,
        "steps": steps,
        "write": t1 - t0,
        "lammps": t2 - t1,
        "read": t3 - t2,
        "crystal": t4 - t3,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks of the LAMMPS runs")
    parser.add_argument("--small", type=int, default=4, help="n of the small packing (4 n^3)")
    parser.add_argument("--large", type=int, default=10, help="n of the large packing (4 n^3)")
    args = parser.parse_args()
    if not lammps_available():
        raise SystemExit('LAMMPS is not installed: pip install "granphon[lammps]"')
    rows = [run(n, args.ranks) for n in (args.small, args.large)]
    for r in rows:
        print(
            f"{r['beads']:7d} beads {r['contacts']:8d} contacts {r['steps']:7d} steps: "
            f"write {r['write']:.2f} s, LAMMPS {r['lammps']:.2f} s, read {r['read']:.2f} s, "
            f"crystal {r['crystal']:.2f} s"
        )
    small, large = rows
    per_bead = (large["lammps"] / large["beads"]) / (small["lammps"] / small["beads"])
    per_step = per_bead * small["steps"] / large["steps"]
    print(f"LAMMPS time per bead, large / small: {per_bead:.2f} (per bead-step: {per_step:.2f})")


if __name__ == "__main__":
    main()
