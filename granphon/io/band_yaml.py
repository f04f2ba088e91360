"""phonopy's ``band.yaml``, written from and read into plain granphon data.

Needs only numpy and PyYAML (never phonopy): a band structure in SI
(``kpts``, ``distance`` in rad/m, ``omega`` in rad/s) is written with cyclic
frequencies (Hz by default), q-points fractional in the reciprocal basis of the
cell, and distances in 1/m *without* the 2 pi, which is phonopy's convention, so
``phonopy-bandplot band.yaml`` draws it.  With a crystal, the structure is the
pseudo-atom cell of :mod:`granphon.io.pseudo` (two pseudo-atoms per bead).
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from ..errors import GranphonError
from ..units import CYCLIC_UNITS, frequency_factor
from . import check_output_path
from .pseudo import pseudo_atom_arrays

if TYPE_CHECKING:
    from ..crystal import GranularCrystal

#: A granphon band structure (granphon.bands.BandStructure: not imported here, so that
#: bands -> io.band_yaml is the only edge between the two modules).
BandStructure = Any

__all__ = ["write_band_yaml", "read_band_yaml"]


def _segments(bs: BandStructure) -> list[tuple[np.ndarray, str, str]]:
    """Split a band structure into phonopy segments: (indices, start label, end label).

    A jump is a change of k-point without a change of distance (ASE's convention for
    ``","`` in a path); within a jump-free run, segments end at the special points,
    whose k-point is shared by the two segments (as in phonopy's files).
    """
    d = np.asarray(bs.distance, float)
    k = np.asarray(bs.kpts, float)
    ticks = np.asarray(bs.ticks, float)
    labels = [str(x) for x in bs.tick_labels]
    N = len(d)
    tol = 1e-9 * max(1.0, float(np.max(np.abs(d))) if N else 1.0)
    ktol = 1e-9 * max(1.0, float(np.max(np.abs(k))) if N else 1.0)
    jumps = [
        i
        for i in range(1, N)
        if abs(d[i] - d[i - 1]) <= tol and np.linalg.norm(k[i] - k[i - 1]) > ktol
    ]
    bounds = [0, *jumps, N]
    segs = []
    t = 0
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        run = np.arange(lo, hi)
        mine = []
        if t < len(ticks) and abs(ticks[t] - d[lo]) > tol and t > 0:
            mine.append(t - 1)  # a single "X|U" tick shared by two runs
        while t < len(ticks) and ticks[t] <= d[hi - 1] + tol:
            mine.append(t)
            t += 1
            if abs(ticks[t - 1] - d[hi - 1]) <= tol:
                break
        if len(mine) < 2:
            first = labels[mine[0]] if mine else ""
            segs.append((run, first.split("|")[-1], first.split("|")[-1]))
            continue
        for a, b in zip(mine[:-1], mine[1:], strict=True):
            ia = lo + int(np.argmin(np.abs(d[run] - ticks[a])))
            ib = lo + int(np.argmin(np.abs(d[run] - ticks[b])))
            if ib <= ia:
                continue
            segs.append((np.arange(ia, ib + 1), labels[a].split("|")[-1], labels[b].split("|")[0]))
    return segs


def _join(values: np.ndarray, fmt: str) -> str:
    return ", ".join(format(float(v), fmt) for v in values)


def _vector_lines(key: str, vectors: np.ndarray, names, fmt: str) -> list[str]:
    """``key:`` then one ``- [ x, y, z ] # name`` line per row of ``vectors`` (3, 3)."""
    lines = [f"{key}:"]
    for vec, name in zip(vectors, names, strict=True):
        lines.append(f"- [ {_join(vec, fmt)} ] # {name}")
    return lines


def _check_request(bs: BandStructure, unit: str, crystal: GranularCrystal | None) -> np.ndarray:
    """Validate the band structure and unit; return the cell (3, 3) in m."""
    frequency_factor(unit, CYCLIC_UNITS)  # validates: band.yaml holds cyclic frequencies
    for attr in ("kpts", "distance", "ticks", "tick_labels", "omega"):
        if not hasattr(bs, attr):
            raise GranphonError(
                f"write_band_yaml needs a granphon BandStructure (missing {attr!r}); make one "
                "with crystal.band_structure(path)"
            )
    if crystal is not None:
        if not hasattr(crystal, "n_beads"):
            raise GranphonError(
                f"crystal= must be the GranularCrystal of the band structure, got "
                f"{type(crystal).__name__}: pass crystal=granphon.GranularCrystal(atoms, contact)"
            )
        return crystal.cell
    if getattr(bs, "path", None) is not None:
        return np.asarray(bs.path.cell)
    raise GranphonError("the band structure carries no cell: pass crystal=...")


def _header_lines(segs: list, unit: str, cell: np.ndarray) -> list[str]:
    """Units, segment counts and labels, and the reciprocal lattice (1/m, no 2 pi)."""
    lines = [
        "# written by granphon: a granular crystal (each bead = 2 pseudo-atoms, 6 bands per bead)",
        f"# frequency unit: {unit} (cyclic, omega / 2 pi); distance and reciprocal_lattice in "
        "1/m without 2 pi; q-position fractional",
        "frequency_unit: " + unit,
        f"nqpoint: {sum(len(s[0]) for s in segs)}",
        f"npath: {len(segs)}",
        "segment_nqpoint:",
    ]
    lines += [f"- {len(s[0])}" for s in segs]
    lines.append("labels:")
    lines += [f"- [ '{s}', '{e}' ]" for _, s, e in segs]
    rec = np.linalg.inv(cell).T  # rows: reciprocal vectors without 2 pi, 1/m
    lines += _vector_lines("reciprocal_lattice", rec, ("a*", "b*", "c*"), ".12e")
    return lines


def _structure_lines(cell: np.ndarray, natom: int, crystal: GranularCrystal | None) -> list[str]:
    """``natom``, the lattice (m) and, with a crystal, the pseudo-atoms (kg, kg m^2)."""
    lines = [f"natom: {natom}"]
    lines += _vector_lines("lattice", cell, "abc", ".15e")
    if crystal is not None:
        lines.append("points:")
        for i, (sym, pos, mass) in enumerate(zip(*pseudo_atom_arrays(crystal), strict=True)):
            lines.append(f"- symbol: {sym} # {i + 1}")
            lines.append("  coordinates: [ " + _join(pos, ".15f") + " ]")
            lines.append(f"  mass: {mass:.15e}")
    return lines


def _phonon_lines(
    segs: list, frac: np.ndarray, dist: np.ndarray, freq: np.ndarray, vecs: np.ndarray | None
) -> list[str]:
    """The ``phonon:`` list: per q-point its position, distance and bands (and vectors)."""
    lines = ["", "phonon:"]
    for idx, _, _ in segs:
        for i in idx:
            lines.append("- q-position: [ " + _join(frac[i], ".10f") + " ]")
            lines.append(f"  distance: {dist[i]:.10e}")
            lines.append("  band:")
            for b, f in enumerate(freq[i]):
                lines.append(f"  - # {b + 1}")
                lines.append(f"    frequency: {f:.12e}")
                if vecs is not None:
                    lines.append("    eigenvector:")
                    for atom, e in enumerate(vecs[i, :, b].reshape(-1, 3)):
                        lines.append(f"    - # atom {atom + 1}")
                        lines += [f"      - [ {c.real:.14e}, {c.imag:.14e} ]" for c in e]
        lines.append("")
    return lines


def write_band_yaml(
    band_structure: BandStructure,
    filename: str | os.PathLike = "band.yaml",
    force: bool = False,
    unit: str = "Hz",
    crystal: GranularCrystal | None = None,
    eigenvectors: bool = False,
) -> None:
    """Write a granphon band structure as phonopy's ``band.yaml``.

    ``phonopy-bandplot band.yaml`` (and ``phonopy-bandplot --gnuplot``) read it.

    Parameters
    ----------
    band_structure : granphon.bands.BandStructure
        ``kpts`` (N, 3) rad/m, ``distance`` (N,) rad/m, ``ticks``, ``tick_labels``,
        ``omega`` (N, nb) rad/s, and ``path`` (an ASE BandPath with the cell in m).
    filename : str or path
        Output file; its directory must exist.
    force : bool
        Overwrite an existing file.
    unit : {"Hz", "kHz", "THz"}
        Unit of the written frequencies (cyclic, ``omega / 2 pi``); phonopy-bandplot's
        axis label says THz regardless (use its ``--ylabel``).
    crystal : GranularCrystal, optional
        If given, the pseudo-atom cell (:func:`granphon.io.pseudo.pseudo_atom_arrays`)
        is written as the structure (``natom`` = 2 n, masses in kg and kg m^2).
    eigenvectors : bool
        Also write the mass-weighted eigenvectors (``band_structure.eigenvectors``,
        (N, 6 n, nb)): granphon's DOF order ``(u, w)`` per bead is phonopy's order for
        the pseudo-atoms ``(U_b, W_b)``, and the phase convention is the same, so
        phonopy tools read them as they are.

    Notes
    -----
    q-positions are fractional in the reciprocal basis of the cell; ``distance`` is
    phonopy's, in 1/m *without* the 2 pi (granphon's rad/m divided by 2 pi);
    ``reciprocal_lattice`` rows are in 1/m without 2 pi.  Segments are split at the
    special points; a jump (``"X|U"``) ends one segment and starts the next.

    Raises
    ------
    GranphonError
        Unknown unit, missing directory, existing file without ``force``.
    """
    bs = band_structure
    cell = _check_request(bs, unit, crystal)
    path = check_output_path(filename, force)
    vecs = None
    if eigenvectors:
        vecs = getattr(bs, "eigenvectors", None)
        if vecs is None:
            raise GranphonError(
                "this band structure carries no eigenvectors: pass eigenvectors=False"
            )
        vecs = np.asarray(vecs)
    freq = np.asarray(bs.omega, float) * frequency_factor(unit, CYCLIC_UNITS)
    frac = np.asarray(bs.kpts, float) @ cell.T / (2 * np.pi)
    dist = np.asarray(bs.distance, float) / (2 * np.pi)
    segs = _segments(bs)
    natom = 2 * crystal.n_beads if crystal is not None else freq.shape[1] // 3
    lines = _header_lines(segs, unit, cell)
    lines += _structure_lines(cell, natom, crystal)
    lines += _phonon_lines(segs, frac, dist, freq, vecs)
    path.write_text("\n".join(lines) + "\n")


def _load_yaml(name: str, filename: str | os.PathLike) -> dict:
    """The top-level mapping of a band.yaml, or a GranphonError naming the file."""
    fix = "give the path of a band.yaml written by phonopy or granphon"
    if not isinstance(filename, str | os.PathLike):
        raise GranphonError(
            f"read_band_yaml needs a file name (str or path), got {type(filename).__name__}; {fix}"
        )
    try:
        with open(filename) as fh:
            text = fh.read()
    except FileNotFoundError:
        raise GranphonError(f"cannot read {name!r}: no such file; {fix}") from None
    except IsADirectoryError:
        raise GranphonError(f"cannot read {name!r}: it is a directory; {fix}") from None
    except OSError as exc:
        raise GranphonError(f"cannot read {name!r}: {exc.strerror}; {fix}") from None
    except UnicodeDecodeError:
        raise GranphonError(f"cannot read {name!r}: it is not a text (YAML) file; {fix}") from None
    try:
        data = yaml.load(text, Loader=getattr(yaml, "CLoader", yaml.Loader))
    except yaml.YAMLError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "syntax error"
        raise GranphonError(
            f"cannot read {name!r}: it is not valid YAML ({first}); {fix}"
        ) from None
    if data is None:
        raise GranphonError(f"cannot read {name!r}: the file is empty; {fix}")
    if not isinstance(data, dict) or not isinstance(data.get("phonon"), list):
        raise GranphonError(
            f"cannot read {name!r}: it is not a band.yaml (no 'phonon' list of q-points); {fix}"
        )
    if not data["phonon"]:
        raise GranphonError(f"cannot read {name!r}: its 'phonon' list holds no q-points; {fix}")
    return data


def _array(name: str, what: str, build, shape_ok) -> np.ndarray:
    """``np.array(build())`` or a GranphonError saying which part of the file is bad."""
    try:
        out = build()
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        missing = f"missing {exc}" if isinstance(exc, KeyError) else "entries of unequal length"
        raise GranphonError(
            f"cannot read {name!r}: its {what} are incomplete ({missing}); the file is not a "
            "complete band.yaml (rewrite it with phonopy or write_band_yaml)"
        ) from None
    if not shape_ok(out):
        size = f"sum {int(out.sum())}" if out.dtype.kind == "i" else f"shape {out.shape}"
        raise GranphonError(
            f"cannot read {name!r}: its {what} ({size}) do not fit its q-points and bands "
            "(inconsistent shapes); the file is not a complete band.yaml"
        )
    return out


def _eigenvectors(name: str, phonon: list) -> np.ndarray | None:
    """(N, 3 natom, nb) complex, or None if the file has no eigenvectors."""
    if not (isinstance(phonon[0].get("band"), list) and phonon[0]["band"]):
        return None
    if not isinstance(phonon[0]["band"][0], dict) or "eigenvector" not in phonon[0]["band"][0]:
        return None

    def build():
        return np.array([[b["eigenvector"] for b in p["band"]] for p in phonon], float)

    raw = _array(
        name, "eigenvectors", build, lambda r: r.ndim == 5 and r.shape[3:] == (3, 2)
    )  # (N, nb, natom, 3, 2) -> (N, 3 natom, nb) complex
    vecs = (raw[..., 0] + 1j * raw[..., 1]).reshape(len(phonon), raw.shape[1], -1)
    return vecs.transpose(0, 2, 1)


def read_band_yaml(filename: str | os.PathLike) -> dict:
    """Read a ``band.yaml`` (phonopy's or granphon's) into plain arrays: ``qpoints``
    (N, 3) fractional, ``distance`` (N,), ``frequency`` (N, nb) in the file's units,
    ``segment_nqpoint``, ``labels``, ``frequency_unit`` (None for phonopy's THz), and
    ``eigenvectors`` (N, 3 natom, nb) complex if the file has them (else None).

    Raises
    ------
    GranphonError
        A missing, empty or non-YAML file, or one that is not a complete band.yaml
        (no ``phonon`` list, q-points without position, distance or frequencies,
        shapes or segment counts that disagree); the message names the file.
    """
    name = str(filename)
    data = _load_yaml(name, filename)
    phonon = data["phonon"]
    N = len(phonon)
    qpoints = _array(
        name,
        "q-positions",
        lambda: np.array([p["q-position"] for p in phonon], float),
        lambda a: a.shape == (N, 3),
    )
    distance = _array(
        name,
        "distances",
        lambda: np.array([p["distance"] for p in phonon], float),
        lambda a: a.shape == (N,),
    )
    frequency = _array(
        name,
        "band frequencies",
        lambda: np.array([[b["frequency"] for b in p["band"]] for p in phonon], float),
        lambda a: a.ndim == 2 and a.shape[0] == N and a.shape[1] > 0,
    )
    segments = _array(
        name,
        "segment_nqpoint counts",
        lambda: np.array(data.get("segment_nqpoint", [N]), int).reshape(-1),
        lambda a: int(a.sum()) == N and np.all(a > 0),
    )
    return {
        "eigenvectors": _eigenvectors(name, phonon),
        "qpoints": qpoints,
        "distance": distance,
        "frequency": frequency,
        "segment_nqpoint": segments,
        "labels": data.get("labels", []),
        "frequency_unit": data.get("frequency_unit"),
    }
