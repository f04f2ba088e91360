"""Reading a finished LAMMPS run back: the per-layer samples and the log's counters."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...errors import GranphonError
from ...simulate import dispersion_map
from .components import COMPONENTS, resolve_component
from .job import INPUT, LOG, SAMPLES, read_job

__all__ = ["LayerSamples", "read_layer_samples"]


@dataclass
class LayerSamples:
    """Per-layer mean velocities and angular velocities of a LAMMPS run.

    Attributes
    ----------
    time : ndarray (n_samples,)
        Sample times, s (0 is the kick).
    velocity : ndarray (n_samples, n_layers, 3)
        Layer means of ``(vx, vy, vz)``, m/s.
    angular_velocity : ndarray (n_samples, n_layers, 3)
        Layer means of ``(omegax, omegay, omegaz)``, rad/s.
    layer_spacing : float
        m.
    sample_dt : float
        s.
    elapsed : float
        Wall time of the LAMMPS run, s (NaN when only read from files).
    neighbor_builds : int
        Neighbour-list rebuilds during the run (from the log; -1 if unknown).  0 means
        the contacts never changed: a linear run.
    ranks : int
        MPI ranks of the run (1 when only read from files).
    loop_time : float
        LAMMPS's own time of the ``run`` loop (the log's "Loop time"), s; NaN if
        unknown.  Unlike ``elapsed`` it leaves out start-up and reading the data file.
    frame : ndarray (3, 3)
        Rows ``l, t1, t2`` in which :meth:`component` resolves the names ``L T T2 R
        RT`` (:attr:`LammpsJob.frame`; default propagation along x).
    """

    time: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    layer_spacing: float
    sample_dt: float
    elapsed: float = float("nan")
    neighbor_builds: int = -1
    ranks: int = 1
    loop_time: float = float("nan")
    frame: np.ndarray = field(default_factory=lambda: np.eye(3))

    @property
    def n_layers(self) -> int:
        """Number of layers."""
        return self.velocity.shape[1]

    def component(self, name: str) -> np.ndarray:
        """Samples of one component, shape (n_samples, n_layers): ``vx vy vz`` (m/s),
        ``wx wy wz`` (rad/s) or a name ``L T T2 R RT`` of the simulation's vocabulary
        in :attr:`frame` (:func:`~granphon.io.lammps.job.resolve_component`)."""
        i = COMPONENTS.index(resolve_component(name, self.frame))
        return self.velocity[:, :, i] if i < 3 else self.angular_velocity[:, :, i - 3]

    def dispersion_map(self, component: str = "vy") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """2D FFT of one component with granphon's own analysis,
        :func:`granphon.simulate.dispersion_map`: returns ``(k, omega, magnitude)``
        (rad/m, rad/s, arbitrary)."""
        return dispersion_map(self.component(component), self.layer_spacing, self.sample_dt)


def _read_chunks(path: Path, n_layers: int) -> tuple[np.ndarray, np.ndarray]:
    """Steps (n_samples,) and values (n_samples, n_layers, 6) of a ``fix ave/chunk``
    file: per sample a line ``step n_chunks count``, then one line per layer ``chunk
    coord count vx vy vz wx wy wz``."""
    rows = []
    steps = []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or not line.strip():
                continue
            parts = line.split()
            if len(parts) == 3:
                steps.append(int(parts[0]))
                if int(parts[1]) != n_layers:
                    raise GranphonError(
                        f"{path}: {parts[1]} chunks per sample but the job has {n_layers} "
                        "layers (the binning along the axis does not match the layers)"
                    )
            else:
                rows.append([float(v) for v in parts[3:9]])
    data = np.asarray(rows, float)
    n_samples = len(steps)
    if n_samples == 0 or data.shape != (n_samples * n_layers, 6):
        raise GranphonError(f"{path} is incomplete or not a granphon samples file")
    return np.asarray(steps, float), data.reshape(n_samples, n_layers, 6)


def _read_log(path: Path) -> tuple[int, float]:
    """Neighbour-list builds (-1 if unknown) and loop time (s, NaN if unknown) of a log."""
    builds, loop = -1, float("nan")
    if path.is_file():
        for line in path.read_text(errors="replace").splitlines():
            if line.startswith("Neighbor list builds"):
                builds = int(line.split("=")[1])
            elif line.startswith("Loop time of"):
                loop = float(line.split()[3])
    return builds, loop


def read_layer_samples(directory: str | Path) -> LayerSamples:
    """Read the per-layer samples of a finished run in ``directory``.

    Parses the ``fix ave/chunk`` file (``samples.granphon``: per sample a line
    ``step n_chunks count`` then one line per layer ``chunk coord count vx vy vz
    wx wy wz``) and the neighbour-list builds and loop time from ``log.granphon``.
    """
    job = read_job(directory)
    path = job.directory / SAMPLES
    if not path.is_file():
        raise GranphonError(
            f"{path} does not exist: run the job first (granphon.lammps.run_lammps or "
            f"`lmp -in {INPUT}` in {job.directory})"
        )
    steps, data = _read_chunks(path, job.n_layers)
    builds, loop = _read_log(job.directory / LOG)
    return LayerSamples(
        time=steps * job.timestep,
        velocity=data[:, :, :3].copy(),
        angular_velocity=data[:, :, 3:].copy(),
        layer_spacing=job.layer_spacing,
        sample_dt=job.sample_dt,
        neighbor_builds=builds,
        loop_time=loop,
        frame=job.frame,
    )
