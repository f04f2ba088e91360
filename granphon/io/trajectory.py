"""A normal mode as an extended XYZ trajectory (:class:`granphon.modeshape.ModeShape`):
one frame per time step, read back by ``ase.io.read(path, index=":")`` and opened by
OVITO (``Lattice`` and ``Properties`` keys; ``radius`` is the column OVITO draws the
beads with).

Per frame: positions (m) displaced by the exaggerated ``u``, and per-bead columns
``displacement`` (m, exaggerated), ``rotation`` (rotation vector, rad, exaggerated),
``diameter`` (m), ``radius`` (m), ``density`` (kg/m^3), ``bead`` (index in the
crystal's cell); the comment line carries ``time`` (s), ``frame``, ``omega`` (rad/s),
``frequency_Hz``, ``k`` (rad/m), ``branch`` and ``mode`` (label and branch,
``"TR (branch 2)"``: a bare ``T`` would be read back by ASE as the boolean true;
``time`` is NaN for a zero-frequency mode).  Unlike ``ase.io.write`` (``%16.8f``,
i.e. 1e-8 m in metres) every number is written with 17 significant digits, so the
displacements read back exactly (ASE's own precision would be enough to look at
positions, not to analyse displacements of micrometres).
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from ..errors import check_int
from .output import check_output_path

if TYPE_CHECKING:
    from ..modeshape import ModeShape

__all__ = ["write_mode_trajectory"]

_NUMBER = "%.17g"


def _columns(shape: ModeShape, frame: int, n_frames: int) -> list[tuple[str, str, np.ndarray]]:
    u, w = shape.motion(frame, n_frames)
    a = shape.atoms
    return [
        ("pos", "R", shape.positions + u),
        ("displacement", "R", u),
        ("rotation", "R", w),
        ("diameter", "R", a.arrays["diameter"]),
        ("radius", "R", a.arrays["diameter"] / 2),
        ("density", "R", a.arrays["density"]),
        ("bead", "I", shape.bead),
    ]


def _frame_text(shape: ModeShape, frame: int, n_frames: int) -> str:
    from ase.io.extxyz import key_val_dict_to_str

    columns = _columns(shape, frame, n_frames)
    props = ":".join(
        f"{name}:{kind}:{1 if data.ndim == 1 else data.shape[1]}" for name, kind, data in columns
    )
    cell = np.asarray(shape.atoms.cell)
    info = {
        "time": shape.time(frame, n_frames),
        "frame": frame,
        "omega": shape.omega,
        "frequency_Hz": shape.frequency,
        "k": shape.k,
        "branch": shape.branch,
        "mode": f"{shape.label} (branch {shape.branch})",
        "pbc": shape.atoms.pbc,
    }
    header = (
        f'Lattice="{" ".join(_NUMBER % x for x in cell.ravel())}" '
        f"Properties=species:S:1:{props} {key_val_dict_to_str(info)}"
    )
    table = np.column_stack([data.reshape(len(data), -1) for _, _, data in columns])
    fmt = " ".join(["%s"] + [_NUMBER] * (table.shape[1] - 1) + ["%d"])
    rows = [
        fmt % (sym, *row[:-1], int(row[-1]))
        for sym, row in zip(shape.atoms.get_chemical_symbols(), table, strict=True)
    ]
    return f"{len(rows)}\n{header}\n" + "\n".join(rows) + "\n"


def write_mode_trajectory(
    shape: ModeShape, filename: str | os.PathLike, n_frames: int = 30, force: bool = False
) -> str:
    """Write ``n_frames`` frames of one period (frame ``j`` at ``t = j T / n_frames``)
    as extended XYZ; returns the path.

    Raises
    ------
    GranphonError
        ``n_frames`` < 1, missing directory, existing file without ``force``, a name
        not ending in ``.extxyz`` or ``.xyz``.
    """
    n_frames = check_int("n_frames", n_frames, 1)
    path = check_output_path(filename, force, ("extxyz", "xyz"))
    with open(path, "w") as fh:
        for frame in range(n_frames):
            fh.write(_frame_text(shape, frame, n_frames))
    return os.fspath(path)
