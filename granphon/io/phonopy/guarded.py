"""The guarded :class:`phonopy.Phonopy` subclass that holds a granular crystal.

:class:`GranularPhonopy` refuses what would silently give wrong answers for 6-DOF
beads (see :mod:`granphon.io.phonopy`): force-constant symmetrisation and
displacements, seekpath's automatic band path, irreducible representations, a
changed unit factor, thermal properties, saving to phonopy.yaml, and phonopy's
length-based meshes (which assume Angstrom).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from phonopy import Phonopy

from ...errors import GranphonError

__all__ = ["GranularPhonopy"]


def _refuse(what: str, why: str, instead: str) -> Callable[..., Any]:
    def method(self: Phonopy, *args: Any, **kwargs: Any) -> Any:
        raise GranphonError(f"{what} is disabled for a granular crystal: {why}; {instead}")

    method.__name__ = what
    method.__doc__ = f"Disabled: {why}."
    return method


_NO_SYM = (
    "the force constants are exact from the contact law, and phonopy's symmetrisation "
    "imposes a translational sum rule on the rotation pseudo-atoms and treats rotations "
    "as polar vectors (they are axial)"
)
_THZ = (
    "phonopy's thermal and amplitude routines assume THz, eV and Angstrom, while this "
    "object works in SI with frequencies in Hz"
)


class GranularPhonopy(Phonopy):
    """A :class:`phonopy.Phonopy` holding a granular crystal (SI in, Hz out).

    Built by :func:`to_phonopy`; methods that would silently give wrong answers for
    6-DOF beads raise :class:`GranphonError`.  See :mod:`granphon.io.phonopy`.
    """

    symmetrize_force_constants = _refuse(
        "symmetrize_force_constants", _NO_SYM, "use the force constants as set"
    )
    symmetrize_force_constants_by_space_group = _refuse(
        "symmetrize_force_constants_by_space_group", _NO_SYM, "use the force constants as set"
    )
    produce_force_constants = _refuse(
        "produce_force_constants",
        "the force constants come from the contact law",
        "build the object with granphon.io.phonopy.to_phonopy(crystal)",
    )
    generate_displacements = _refuse(
        "generate_displacements",
        "the force constants come from the contact law, no displaced supercells are needed",
        "use ph.force_constants as set",
    )
    auto_band_structure = _refuse(
        "auto_band_structure",
        "seekpath standardises (re-orients) the pseudo-atom cell, "
        "so its labels do not match the crystal's orientation",
        "use crystal.band_structure(path) or ph.run_band_structure with paths from "
        "granphon.io.phonopy.k_to_q",
    )
    run_irreps = _refuse(
        "run_irreps",
        "phonopy's characters treat the rotation pseudo-atoms as polar "
        "vectors, but rotations are axial",
        "classify modes with crystal.modes(k)",
    )
    set_irreps = run_irreps
    run_thermal_properties = _refuse("run_thermal_properties", _THZ, "not available")
    run_thermal_displacements = _refuse("run_thermal_displacements", _THZ, "not available")
    run_thermal_displacement_matrices = _refuse(
        "run_thermal_displacement_matrices", _THZ, "not available"
    )
    run_modulations = _refuse("run_modulations", _THZ, "use crystal.modes(k)")
    init_random_displacements = _refuse("init_random_displacements", _THZ, "not available")
    init_dynamic_structure_factor = _refuse("init_dynamic_structure_factor", _THZ, "not available")
    save = _refuse(
        "save",
        "phonopy.yaml would not keep the SI unit factor nor these guards "
        "(phonopy.load would reload a plain Phonopy)",
        "save the packing with granphon.io.ase.write_extxyz and rebuild with to_phonopy",
    )

    def _search_symmetry(self) -> None:
        # The supercell's space group only serves force-constant symmetrisation and
        # displacements, both refused; spglib on the whole supercell costs seconds.
        saved = self._is_symmetry
        self._is_symmetry = False
        try:
            super()._search_symmetry()
        finally:
            self._is_symmetry = saved

    def _search_primitive_symmetry(self) -> None:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*Point group symmetries of supercell")
            super()._search_primitive_symmetry()

    @property
    def unit_conversion_factor(self) -> float:
        """``1 / (2 pi)``: frequencies in Hz, group velocities in m/s (fixed)."""
        return self._unit_conversion_factor

    @unit_conversion_factor.setter
    def unit_conversion_factor(self, value: float) -> None:
        if getattr(self, "_granphon_ready", False):
            raise GranphonError(
                "the unit factor of a granular phonopy object is fixed to 1/(2 pi) (SI in, "
                "Hz out); convert the results instead"
            )
        Phonopy.unit_conversion_factor.fset(self, value)

    def init_mesh(self, mesh: ArrayLike | None = None, *args: Any, **kwargs: Any) -> Any:
        if mesh is None or np.ndim(mesh) == 0:
            raise GranphonError(
                "give the mesh as three integers: phonopy's length-based mesh assumes "
                "Angstrom, and on a cell in metres it would create billions of q-points"
            )
        return super().init_mesh(mesh, *args, **kwargs)

    def run_mesh(self, mesh: ArrayLike | None = None, *args: Any, **kwargs: Any) -> Any:
        if mesh is None or np.ndim(mesh) == 0:
            self.init_mesh(mesh)
        return super().run_mesh(mesh, *args, **kwargs)
