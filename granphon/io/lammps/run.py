"""Running a written LAMMPS job: in this process, or ``mpirun -np N lmp``."""

from __future__ import annotations

import subprocess
import time
from pathlib import Path

from ...errors import GranphonError, check_int
from .job import INPUT, LOG, SAMPLES, LammpsJob, read_job
from .readback import LayerSamples, read_layer_samples
from .runtime import lammps_binary, lammps_env, mpi_launcher, run_in_process

__all__ = ["run_lammps"]


def _run_in_process(job: LammpsJob) -> None:
    """Run ``job`` through the ``lammps`` Python module, on one rank, in its directory
    (:func:`granphon.io.lammps.runtime.run_in_process`)."""
    run_in_process(job.directory, job.lammps_arguments(), INPUT, LOG)


def _run_subprocess(job: LammpsJob, ranks: int, mpirun: str | None, timeout: float | None) -> None:
    """Run ``job.command(ranks)`` with the wheel's ``lmp`` (and an MPI launcher)."""
    launcher = {"mpirun": mpi_launcher(mpirun, ranks)} if ranks > 1 else {}
    cmd = job.command(ranks, lmp=lammps_binary(), **launcher)
    try:
        proc = subprocess.run(
            cmd,
            cwd=job.directory,
            env=lammps_env(),
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        raise GranphonError(
            f"LAMMPS did not finish within {timeout} s: raise the "
            "timeout or shorten the run (n_samples)"
        ) from None
    if proc.returncode != 0:
        tail = (proc.stdout + proc.stderr).strip().splitlines()[-5:]
        raise GranphonError(
            f"LAMMPS failed (exit {proc.returncode}): {' | '.join(tail)} "
            f"(see {job.directory / LOG})"
        )


def run_lammps(
    job: LammpsJob | str | Path,
    ranks: int = 1,
    in_process: bool | None = None,
    mpirun: str | None = None,
    timeout: float | None = None,
) -> LayerSamples:
    """Run a written job and read its per-layer samples back.

    Parameters
    ----------
    job : LammpsJob or str or Path
        What :func:`~granphon.io.lammps.write_lammps` returned, or its directory.
    ranks : int
        MPI ranks.  ``1`` runs in this process through the ``lammps`` Python module
        (unless ``in_process=False``); more runs ``job.command(ranks)``, i.e.
        ``mpirun -np ranks lmp -in in.granphon``, in the job's directory.
    in_process : bool, optional
        Force the in-process (True) or subprocess (False) route for one rank.
    mpirun : str, optional
        The MPI launcher (default: ``mpirun`` on PATH, e.g. the mpich wheel's).
    timeout : float, optional
        Seconds after which a subprocess run is killed.

    Returns
    -------
    LayerSamples
        With ``elapsed`` (s, wall time of LAMMPS), ``ranks``, ``loop_time`` and
        ``neighbor_builds`` set.
    """
    if not isinstance(job, LammpsJob):
        job = read_job(job)
    ranks = check_int("ranks", ranks, 1)
    if in_process is None:
        in_process = ranks == 1
    if in_process and ranks != 1:
        raise GranphonError("an in-process run uses one rank: pass ranks=1 or in_process=False")
    for stale in (SAMPLES, LOG):
        (job.directory / stale).unlink(missing_ok=True)
    start = time.perf_counter()
    if in_process:
        _run_in_process(job)
    else:
        _run_subprocess(job, ranks, mpirun, timeout)
    elapsed = time.perf_counter() - start
    samples = read_layer_samples(job.directory)
    samples.elapsed = elapsed
    samples.ranks = ranks
    return samples
