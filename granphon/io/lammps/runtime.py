"""The optional LAMMPS dependency: finding and importing it, and its MPI environment.

The PyPI ``lammps`` wheel's ``liblammps.so`` and ``lmp`` link ``libmpi.so.12`` of the
``mpich`` wheel, which lives in the environment's ``lib/`` and is not on the loader's
path unless ``LD_LIBRARY_PATH`` says so: :func:`import_lammps` preloads it for the
in-process route, :func:`lammps_env` puts it on ``LD_LIBRARY_PATH`` for the ``lmp``
binary (docs/lammps.md, "Shared libraries").
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path
from types import ModuleType
from typing import Protocol

from ...errors import GranphonError

__all__ = [
    "INSTALL_HINT",
    "lammps_available",
    "import_lammps",
    "lammps_env",
    "lammps_binary",
    "mpi_launcher",
    "run_in_process",
    "run_subprocess",
]

#: How to get the optional LAMMPS dependency.
INSTALL_HINT = 'pip install "granphon[lammps]"   (or: pip install "lammps[mpi]")'


def _mpich_library_dir() -> Path | None:
    """Directory holding ``libmpi.so`` of the ``mpich`` wheel, if installed."""
    try:
        from importlib import metadata

        files = metadata.files("mpich") or []
    except Exception:  # PackageNotFoundError and broken metadata alike
        return None
    for f in files:
        if "libmpi.so" in str(f):
            return Path(str(f.locate())).resolve().parent
    return None


def _lammps_package_dir() -> Path:
    """Directory of the installed ``lammps`` Python package (without importing it)."""
    import importlib.util

    spec = importlib.util.find_spec("lammps")
    if spec is None or spec.origin is None:
        raise GranphonError(f"the LAMMPS extra is not installed: {INSTALL_HINT}")
    return Path(spec.origin).resolve().parent


def import_lammps() -> ModuleType:
    """Import the ``lammps`` module, preloading the mpich wheel's ``libmpi``.

    Loading ``libmpi`` globally first (ctypes, ``RTLD_GLOBAL``) satisfies
    ``liblammps.so``'s dependency without touching the environment.

    Raises
    ------
    GranphonError
        The ``lammps`` module is not installed (the message says how to install it).
    """
    try:
        import lammps  # noqa: F401  (the optional extra)
    except ImportError:
        raise GranphonError(f"the LAMMPS extra is not installed: {INSTALL_HINT}") from None
    libdir = _mpich_library_dir()
    if libdir is not None:
        import ctypes

        for name in ("libmpi.so.12", "libmpi.so"):
            path = libdir / name
            if path.exists():
                try:
                    ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
                except OSError:
                    continue
                break
    return lammps


def lammps_available() -> bool:
    """True when the ``lammps`` module imports and has the GRANULAR package."""
    try:
        lammps = import_lammps()
        lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    except Exception:
        return False
    try:
        return bool(lmp.has_package("GRANULAR"))
    finally:
        lmp.close()


def lammps_env() -> dict[str, str]:
    """Environment for the ``lmp`` binary: the mpich wheel's lib/ on LD_LIBRARY_PATH."""
    env = dict(os.environ)
    libdir = _mpich_library_dir()
    if libdir is not None:
        old = env.get("LD_LIBRARY_PATH", "")
        env["LD_LIBRARY_PATH"] = f"{libdir}:{old}" if old else str(libdir)
    return env


def lammps_binary() -> str:
    """Path of the LAMMPS executable: the wheel's ``lammps/lmp``, else ``lmp`` on PATH."""
    try:
        binary = _lammps_package_dir() / "lmp"
    except GranphonError:
        binary = None
    if binary is not None and binary.exists():
        return str(binary)
    found = shutil.which("lmp")
    if found is None:
        raise GranphonError(f"no LAMMPS executable 'lmp' found: {INSTALL_HINT}")
    return found


def mpi_launcher(mpirun: str | None, ranks: int) -> str:
    """The MPI launcher for ``ranks`` ranks: ``mpirun`` if given, else ``mpirun`` or
    ``mpiexec`` on PATH (e.g. the mpich wheel's)."""
    launcher = mpirun or shutil.which("mpirun") or shutil.which("mpiexec")
    if launcher is None:
        raise GranphonError(
            f"no MPI launcher (mpirun/mpiexec) on PATH for {ranks} ranks: install "
            f"{INSTALL_HINT} or pass mpirun='/path/to/mpirun'"
        )
    return launcher


def run_in_process(directory: Path, arguments: list[str], input_name: str, log: str) -> None:
    """Run the LAMMPS input ``directory / input_name`` through the ``lammps`` Python
    module, on one rank, with command-line ``arguments``.

    Relative paths (an input's ``${dir}`` defaults to ".") resolve against ``directory``:
    LAMMPS cannot take a path with blanks through a variable.  A failure is a
    :class:`~granphon.errors.GranphonError` naming the log ``directory / log``.
    """
    lammps = import_lammps()
    cwd = os.getcwd()
    os.chdir(directory)
    try:
        try:
            lmp = lammps.lammps(cmdargs=arguments)
        except Exception as exc:
            raise GranphonError(
                f"LAMMPS could not start: {exc}; reinstall with {INSTALL_HINT}"
            ) from exc
        try:
            lmp.file(input_name)
        except Exception as exc:
            raise GranphonError(
                f"LAMMPS stopped with an error: {exc} (see {Path(directory) / log})"
            ) from exc
        finally:
            lmp.close()
    finally:
        os.chdir(cwd)


class _Job(Protocol):
    directory: Path

    def command(self, ranks: int = 1, lmp: str = "lmp", mpirun: str = "mpirun") -> list[str]: ...


def run_subprocess(
    job: _Job, ranks: int, mpirun: str | None, timeout: float | None, log: str, hint: str
) -> None:
    """Run ``job.command(ranks)`` with the wheel's ``lmp`` (and an MPI launcher when
    ``ranks > 1``) in ``job.directory``, at most ``timeout`` s; a timeout (message ending
    in ``hint``, what to change) or a non-zero exit (the last lines of the output, and
    the ``log`` file to read) raises :class:`~granphon.errors.GranphonError`."""
    launcher = {"mpirun": mpi_launcher(mpirun, ranks)} if ranks > 1 else {}
    cmd = job.command(ranks, lmp=lammps_binary(), **launcher)
    try:
        proc = subprocess.run(
            cmd, cwd=job.directory, env=lammps_env(), capture_output=True, text=True,
            timeout=timeout,
        )  # fmt: skip
    except subprocess.TimeoutExpired:
        raise GranphonError(f"LAMMPS did not finish within {timeout} s: {hint}") from None
    if proc.returncode != 0:
        tail = (proc.stdout + proc.stderr).strip().splitlines()[-5:]
        raise GranphonError(
            f"LAMMPS failed (exit {proc.returncode}): {' | '.join(tail)} "
            f"(see {Path(job.directory) / log})"
        )
