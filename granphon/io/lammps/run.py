"""Running a written LAMMPS job: in this process, or ``mpirun -np N lmp``."""

from __future__ import annotations

import time
from pathlib import Path

from ...errors import GranphonError, check_int
from .job import INPUT, LOG, SAMPLES, LammpsJob, read_job
from .readback import LayerSamples, read_layer_samples
from .runtime import run_in_process, run_subprocess

__all__ = ["run_lammps"]


def _run_in_process(job: LammpsJob) -> None:
    """Run ``job`` through the ``lammps`` Python module, on one rank, in its directory
    (:func:`granphon.io.lammps.runtime.run_in_process`)."""
    run_in_process(job.directory, job.lammps_arguments(), INPUT, LOG)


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
        hint = "raise the timeout or shorten the run (n_samples)"
        run_subprocess(job, ranks, mpirun, timeout, LOG, hint)
    elapsed = time.perf_counter() - start
    samples = read_layer_samples(job.directory)
    samples.elapsed = elapsed
    samples.ranks = ranks
    return samples
