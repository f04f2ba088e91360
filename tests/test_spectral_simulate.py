"""The time-domain simulator on a disordered supercell agrees with S(k, omega).

The supercell itself is the simulator's "primitive" crystal: one box of its own
layers (``n_layers`` = the supercell's layers along x, cross section 1 x 1), so the
simulated beads are exactly the supercell's, masses and contacts included.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import RHO, A

import granphon
from granphon import GranularCrystal
from granphon.paper import paper_contact
from granphon.simulate import wave_propagation
from granphon.spectral import lattice_wavevectors, structure_factor


def disordered(spread):
    """16 x 2 x 2 layer cells of the paper's FCC (rolling case a), densities +-spread."""
    atoms = granphon.fcc(A, RHO).repeat((16, 2, 2))
    rng = np.random.default_rng(7)
    atoms.set_array("density", RHO * (1 + spread * rng.uniform(-1, 1, len(atoms))))
    return GranularCrystal(atoms, paper_contact(rel=0.1))


@pytest.mark.parametrize(("excitation", "spread"), [("L", 0.2), ("T", 0.2), ("R", 0.05)])
def test_fft_map_ridges_agree_with_the_structure_factor(excitation, spread):
    """Per k of the supercell, the maximum of the simulated 2D-FFT map (kinetic energy,
    Verlet frequency shift removed) and that of S(k, omega) coincide within two
    frequency bins.  The simulator's map averages the velocities of a layer without
    mass weights, the probes weight them by sqrt(m) (sqrt(I)); on the nearly flat R
    band, whose local frequencies sqrt(g / I_i) spread with the inertia, the two
    observables weight the same modes differently, so R is checked at 5 % mass
    disorder (the paper's polydispersity, <= 1e-3 in diameter, changes masses by
    <= 3e-3)."""
    crystal = disordered(spread)
    res = wave_propagation(crystal, excitation, n_layers=16, cross_section=(1, 1), n_samples=512)
    k, omega, magnitude = res.dispersion(correct_verlet=True)
    probes = lattice_wavevectors(crystal, [1, 0, 0], 8)
    np.testing.assert_allclose(k[1:9], probes[:, 0], rtol=1e-12)
    bin_ = omega[1] - omega[0]
    S = structure_factor(crystal, probes, omega, excitation, broadening=bin_, steps=150)
    simulated = omega[np.argmax(magnitude[:, 1:9], axis=0)]
    lanczos = omega[np.argmax(S, axis=1)]
    assert np.abs(simulated - lanczos).max() <= 2 * bin_
