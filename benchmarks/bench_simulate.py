"""Benchmark: the paper-size wave-propagation run against a plain scipy.sparse baseline.

    python benchmarks/bench_simulate.py              # 3200 beads, 2048 samples (paper)
    python benchmarks/bench_simulate.py --layers 64 --samples 512   # quick look

Runs, in the same process and on the same supercell and time step:

1. granphon's integrator (:func:`granphon.simulate.wave_propagation`, "T" excitation);
2. a plain velocity-Verlet loop on the assembled scipy.sparse CSR stiffness matrix
   (``a = -(K @ q) / M`` every step, half kicks, one matrix-vector product per step),
   recording the same layer averages;
3. LAMMPS, when ``import lammps`` works (skipped with a message otherwise).

Prints wall times, bead-steps per second, the speed ratio, and the largest
difference between the two final states (the two integrators are the same scheme,
so it must be at round-off level).  The machine may be shared: the ratio measured in
one run is what counts.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def sparse_stiffness(sc):
    """Assemble the supercell stiffness ``K`` (6N x 6N, CSR) from the crystal's blocks."""
    import scipy.sparse as sp

    cr = sc.crystal
    rows, cols, vals = [], [], []
    r6 = np.arange(6)
    for b in range(cr.n_beads):
        nb = sc.neighbours[b]  # (n_cells, 1 + C)
        blocks = np.concatenate([cr.onsite[b][None], cr.offsite[sc.contact_ids[b]]], 0)
        I = nb[:, :1]  # row bead
        R = (6 * I)[:, :, None, None] + r6[None, None, :, None]  # (n, 1, 6, 1)
        C = (6 * nb)[:, :, None, None] + r6[None, None, None, :]  # (n, 1+C, 1, 6)
        R = np.broadcast_to(R, (nb.shape[0], nb.shape[1], 6, 6))
        C = np.broadcast_to(C, R.shape)
        V = np.broadcast_to(blocks[None], R.shape)
        rows.append(R.ravel())
        cols.append(C.ravel())
        vals.append(V.ravel())
    n = 6 * sc.n_beads
    K = sp.coo_array((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                     shape=(n, n)).tocsr()
    K.sum_duplicates()
    return K


def sparse_verlet(sc, q0, v0, dt, substeps, n_samples):
    """Plain velocity Verlet with a CSR matrix-vector product per step."""
    import scipy.sparse as sp

    K = sparse_stiffness(sc)
    minv = 1.0 / sc.mass_vector.ravel()
    L = sp.csr_array((1.0 / sc.beads_per_layer[sc.layer], (sc.layer, np.arange(sc.n_beads))),
                     shape=(sc.n_layers, sc.n_beads))
    q = q0.ravel().copy()
    v = v0.ravel().copy()
    a = -(K @ q) * minv
    rec = np.empty((n_samples, sc.n_layers, 6))
    rec[0] = L @ v.reshape(-1, 6)
    t0, c0 = time.perf_counter(), time.process_time()
    for n in range(1, n_samples):
        for _ in range(substeps):
            v += 0.5 * dt * a
            q += dt * v
            a = -(K @ q) * minv
            v += 0.5 * dt * a
        rec[n] = L @ v.reshape(-1, 6)
    elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    return q.reshape(-1, 6), v.reshape(-1, 6), rec, elapsed, cpu, K.nnz


def try_lammps():
    """LAMMPS's time on the same packing, when the library loads; else why not."""
    try:
        import lammps

        lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])
    except Exception as exc:  # ImportError, or the shared library failing to load
        return f"LAMMPS    : skipped (cannot start LAMMPS: {type(exc).__name__}: {exc})"
    lmp.close()
    return ("LAMMPS    : the library loads, but no LAMMPS input for this packing is set up in "
            "this benchmark yet (granphon's linear 6-DOF contacts map onto pair_style "
            "granular only in the frictional case); skipped")


def main(argv=None):
    import granphon
    from granphon.simulate import initial_state, wave_propagation

    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--layers", type=int, default=200)
    p.add_argument("--cross-section", type=int, nargs=2, default=(4, 4))
    p.add_argument("--samples", type=int, default=2048)
    p.add_argument("--sample-dt", type=float, default=1e-6, help="s")
    p.add_argument("--excitation", default="T")
    args = p.parse_args(argv)

    crystal = granphon.paper_crystal()
    t0, c0 = time.perf_counter(), time.process_time()
    res = wave_propagation(crystal, args.excitation, args.layers, tuple(args.cross_section),
                           args.samples, args.sample_dt, progress=False)
    total, cpu = time.perf_counter() - t0, time.process_time() - c0
    sc = res.supercell
    steps = (args.samples - 1) * res.substeps
    bead_steps = sc.n_beads * steps
    print(f"system: paper FCC, {sc.n_beads} beads ({sc.n_layers} layers x "
          f"{sc.beads_per_layer[0]} beads), {args.samples} samples every {args.sample_dt:g} s, "
          f"dt = {res.dt:.4g} s ({res.substeps} steps/sample, dt*omega_max = "
          f"{res.dt * res.omega_max:.3f}), {steps} steps = {bead_steps:.3g} bead-steps")
    print(f"granphon  : integration {res.elapsed:7.2f} s wall ({bead_steps / res.elapsed:.3g} "
          f"bead-steps/s); whole call incl. setup {total:.2f} s wall, {cpu:.2f} s CPU")

    # the same initial state as wave_propagation's default amplitude
    q0, v0 = initial_state(args.excitation, sc, 1e-5, None, res.omega_max)
    qb, vb, recb, tb, cb, nnz = sparse_verlet(sc, q0, v0, res.dt, res.substeps, args.samples)
    print(f"baseline  : scipy.sparse CSR velocity Verlet ({nnz} non-zeros) {tb:7.2f} s wall "
          f"({bead_steps / tb:.3g} bead-steps/s), {cb:.2f} s CPU")
    print(f"speed-up  : {tb / res.elapsed:.2f}x wall-clock integration "
          f"({cb / cpu:.2f}x in CPU time, granphon's whole call against the baseline loop)")
    dq = np.max(np.abs(qb - res.final_displacement)) / np.max(np.abs(qb))
    dv = np.max(np.abs(recb[:, :, :3] - res.velocity)) / np.max(np.abs(recb[:, :, :3]))
    print(f"agreement : final state max rel. difference {dq:.2e}, layer velocities {dv:.2e}")
    print(try_lammps())


if __name__ == "__main__":
    main()
