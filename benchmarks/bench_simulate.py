"""Benchmark: the paper-size wave-propagation run against a plain scipy.sparse baseline.

    python benchmarks/bench_simulate.py              # 3200 beads, 2048 samples (paper)
    python benchmarks/bench_simulate.py --layers 64 --samples 512   # quick look

Runs, in the same process and on the same supercell and time step:

1. granphon's integrator (:func:`granphon.simulate.wave_propagation`, "T" excitation);
2. a plain velocity-Verlet loop on the assembled scipy.sparse CSR stiffness matrix
   (``a = -(K @ q) / M`` every step, half kicks, one matrix-vector product per step),
   recording the same layer averages;
3. LAMMPS through :mod:`granphon.lammps` (``write_lammps``/``run_lammps``), when the
   ``granphon[lammps]`` extra works (skipped with a message otherwise).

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
    K = sp.coo_array(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    ).tocsr()
    K.sum_duplicates()
    return K


def sparse_verlet(sc, q0, v0, dt, substeps, n_samples):
    """Plain velocity Verlet with a CSR matrix-vector product per step."""
    import scipy.sparse as sp

    K = sparse_stiffness(sc)
    minv = 1.0 / sc.mass_vector.ravel()
    L = sp.csr_array(
        (1.0 / sc.beads_per_layer[sc.layer], (sc.layer, np.arange(sc.n_beads))),
        shape=(sc.n_layers, sc.n_beads),
    )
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


def lammps_run(res, excitation):
    """The same supercell, step and sampling in LAMMPS, through granphon's one LAMMPS code
    path (:mod:`granphon.lammps`): ``write_lammps`` (``pair_style granular`` with the
    crystal's contact law, the packing pre-compressed by 1e-5 so that every contact stays
    closed, ``fix nve/sphere``: velocity Verlet for translations and rotations) and
    ``run_lammps`` (in-process, one rank).  LAMMPS kicks layer 0 where granphon kicks
    layer 1; the lattice translation by one layer maps one run onto the other, so LAMMPS's
    layer ``l - 1`` is held against granphon's layer ``l``, both per unit kick (the runs
    are linear).  Velocity kicks only (granphon's "R" also sets a rotation angle).

    Returns (LAMMPS's loop time in s, relative difference of the layer velocities and of
    the layer angular velocities) or raises."""
    import tempfile

    from granphon import lammps

    if excitation.upper() not in ("L", "T"):
        raise RuntimeError(f"only velocity kicks (L, T) compare with LAMMPS, not {excitation!r}")
    sc = res.supercell
    with tempfile.TemporaryDirectory() as tmp:
        job = lammps.write_lammps(
            sc.crystal,
            tmp,
            n_layers=sc.n_layers,
            cross_section=sc.cross_section,
            n_samples=res.n_samples,
            sample_every=res.substeps,
            timestep=res.dt,
            excitation=excitation,
        )
        samples = lammps.run_lammps(job)
    ours_amplitude = np.abs(res.velocity[0]).max()
    diffs = []
    for theirs, ours in (
        (samples.velocity, res.velocity),
        (samples.angular_velocity, res.angular_velocity),
    ):
        theirs = np.roll(theirs, 1, axis=1) / job.amplitude
        ours = ours / ours_amplitude
        diffs.append(np.abs(theirs - ours).max() / np.abs(ours).max())
    return samples.loop_time, diffs[0], diffs[1]


def try_lammps(res, excitation, bead_steps):
    try:
        elapsed, dv, dw = lammps_run(res, excitation)
    except Exception as exc:  # ImportError, a library failing to load, an unsupported case
        return f"LAMMPS    : skipped ({type(exc).__name__}: {exc})"
    return (
        f"LAMMPS    : granphon.lammps (pair_style granular + nve/sphere), 1 rank: "
        f"{elapsed:7.2f} s wall ({bead_steps / elapsed:.3g} bead-steps/s); granphon is "
        f"{elapsed / res.elapsed:.2f}x faster; layer velocities differ by {dv:.1e}, "
        f"angular velocities by {dw:.1e} (relative, per unit kick; LAMMPS's packing is "
        "pre-compressed by 1e-5)"
    )


_DOF = {"L": 0, "T": 1, "R": 3}


def ridge_agreement(n_layers=200, cross_section=(4, 4), n_samples=2048):
    """Ridges of paper-size runs against the discrete branches, in frequency bins (the
    check of tests/test_simulate.py::test_ridges_lie_on_discrete_branches_within_one_bin)."""
    import granphon
    from granphon.simulate import wave_propagation

    x = np.array([1.0, 0.0, 0.0])
    base = granphon.paper_crystal()
    a = float(base.diameter[0])
    c = base.contact
    cases = [
        ("frictional", base),
        (
            "rolling/twisting (G_B = K_N a^2/10, G_T = K_S a^2/10)",
            granphon.paper_crystal(g_b=c.k_n * a**2 / 10, g_t=c.k_s * a**2 / 10),
        ),
    ]
    for name, crystal in cases:
        for exc in "LTR":
            res = wave_propagation(crystal, exc, n_layers, cross_section, n_samples, progress=False)
            rd = res.ridges(threshold=0.05)
            modes = crystal.modes(rd.k[:, None] * x, direction=x)
            weight = np.abs(modes.eigenvectors[:, _DOF[exc], :]) ** 2
            fed = weight >= 0.01 * weight.max(axis=1, keepdims=True)
            worst = {"refined": 0.0, "bin": 0.0, "verlet": 0.0}
            checked = 0
            shifted = 2 / res.dt * np.arcsin(modes.omega * res.dt / 2)
            for q in range(1, len(rd.k)):
                want = np.unique(np.round(modes.omega[q][fed[q]], 3))
                if len(want) > 1 and np.min(np.diff(want)) < 8 * rd.resolution:
                    continue
                checked += 1
                for key, arr, ref in (
                    ("refined", rd.omega, modes.omega),
                    ("bin", rd.bin_omega, modes.omega),
                    ("verlet", rd.omega, shifted),
                ):
                    p = arr[q][np.isfinite(arr[q])]
                    d1 = np.min(np.abs(p[:, None] - ref[q][None]), axis=1).max()
                    worst[key] = max(worst[key], d1 / rd.resolution)
            print(
                f"{name:55s} {exc}: {checked}/{len(rd.k) - 1} k, ridges per k "
                f"{np.mean(rd.count[1:]):.2f}; max |ridge - branch| {worst['refined']:.3f} "
                f"bin (raw FFT bin {worst['bin']:.3f}); vs Verlet-shifted branches "
                f"{worst['verlet']:.3f} bin (bin = {rd.resolution:.0f} rad/s)"
            )


def main(argv=None):
    import granphon
    from granphon.simulate import initial_state, wave_propagation

    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--layers", type=int, default=200)
    p.add_argument("--cross-section", type=int, nargs=2, default=(4, 4))
    p.add_argument("--samples", type=int, default=2048)
    p.add_argument("--sample-dt", type=float, default=1e-6, help="s")
    p.add_argument("--excitation", default="T")
    p.add_argument(
        "--agreement",
        action="store_true",
        help="also print the ridge-vs-branch agreement of the six paper runs",
    )
    args = p.parse_args(argv)

    crystal = granphon.paper_crystal()
    t0, c0 = time.perf_counter(), time.process_time()
    res = wave_propagation(
        crystal,
        args.excitation,
        args.layers,
        tuple(args.cross_section),
        args.samples,
        args.sample_dt,
        progress=False,
    )
    total, cpu = time.perf_counter() - t0, time.process_time() - c0
    sc = res.supercell
    steps = (args.samples - 1) * res.substeps
    bead_steps = sc.n_beads * steps
    print(
        f"system: paper FCC, {sc.n_beads} beads ({sc.n_layers} layers x "
        f"{sc.beads_per_layer[0]} beads), {args.samples} samples every {args.sample_dt:g} s, "
        f"dt = {res.dt:.4g} s ({res.substeps} steps/sample, dt*omega_max = "
        f"{res.dt * res.omega_max:.3f}), {steps} steps = {bead_steps:.3g} bead-steps"
    )
    print(
        f"granphon  : integration {res.elapsed:7.2f} s wall ({bead_steps / res.elapsed:.3g} "
        f"bead-steps/s); whole call incl. setup {total:.2f} s wall, {cpu:.2f} s CPU"
    )

    # the same initial state as wave_propagation's default amplitude
    q0, v0 = initial_state(args.excitation, sc, 1e-5, None, res.omega_max)
    qb, vb, recb, tb, cb, nnz = sparse_verlet(sc, q0, v0, res.dt, res.substeps, args.samples)
    print(
        f"baseline  : scipy.sparse CSR velocity Verlet ({nnz} non-zeros) {tb:7.2f} s wall "
        f"({bead_steps / tb:.3g} bead-steps/s), {cb:.2f} s CPU"
    )
    print(
        f"speed-up  : {tb / res.elapsed:.2f}x wall-clock integration "
        f"({cb / cpu:.2f}x in CPU time, granphon's whole call against the baseline loop)"
    )
    dq = np.max(np.abs(qb - res.final_displacement)) / np.max(np.abs(qb))
    dv = np.max(np.abs(recb[:, :, :3] - res.velocity)) / np.max(np.abs(recb[:, :, :3]))
    print(f"agreement : final state max rel. difference {dq:.2e}, layer velocities {dv:.2e}")
    print(
        f"energy    : leapfrog invariant drift {res.energy.drift('shadow'):.1e}, synchronous "
        f"total energy {res.energy.drift('total'):.1e} (bound (omega_max dt)^2/4 = "
        f"{(res.omega_max * res.dt) ** 2 / 4:.1e})"
    )
    print(try_lammps(res, args.excitation, bead_steps))
    if args.agreement:
        ridge_agreement(args.layers, tuple(args.cross_section), args.samples)


if __name__ == "__main__":
    main()
