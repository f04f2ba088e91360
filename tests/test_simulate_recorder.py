"""The recorder of a leapfrog run and the frozen result (granphon.simulate.recorder/result)."""

import dataclasses

import numpy as np
import pytest

from granphon.simulate import layered_supercell, wave_propagation
from granphon.simulate.integrate import LinearKernel
from granphon.simulate.recorder import Recorder

TINY = dict(n_layers=8, cross_section=(2, 2), n_samples=16)


def test_wave_propagation_result_is_frozen(fcc_crystal):
    res = wave_propagation(fcc_crystal, "L", **TINY)
    assert dataclasses.is_dataclass(res)
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.dt = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.energy.kinetic = None


def _direct_layer_mean(sc, x):
    """(N, 6) -> (n_layers, 6), a plain mean over the beads of each layer."""
    return np.array([x[sc.layer == layer].mean(axis=0) for layer in range(sc.n_layers)])


@pytest.mark.parametrize(
    "fixture, direction, n_layers",
    [("fcc_crystal", (1, 0, 0), 8), ("hcp_crystal", (0, 0, 1), 8)],  # contiguous, sparse
)
def test_recorder_layer_means_equal_direct_means_of_the_saved_states(
    fixture, direction, n_layers, request
):
    crystal = request.getfixturevalue(fixture)
    sc = layered_supercell(crystal, n_layers, (2, 2), direction)
    dt, n_samples, substeps = 2e-7, 12, 3
    kernel = LinearKernel(sc, dt**2)
    rng = np.random.default_rng(1)
    state = np.zeros((3, sc.n_beads, 6))
    q, s, a = state
    q[...] = 1e-9 * rng.standard_normal(q.shape)
    kernel(q, a)
    s[...] = dt * 1e-5 * rng.standard_normal(s.shape) + 0.5 * a
    recorder = Recorder(sc, n_samples, dt, state)
    step = kernel.stepper(q, s, a)
    saved_q, saved_v = [], []
    for n in range(n_samples):
        if n:
            for _ in range(substeps):
                step()
        recorder.record(n)
        saved_q.append(q.copy())
        saved_v.append((s - 0.5 * a) / dt)  # the synchronous velocity v_n
    M = sc.mass_vector
    for n in range(n_samples):
        np.testing.assert_allclose(
            recorder.layer_q[n], _direct_layer_mean(sc, saved_q[n]), rtol=1e-12, atol=1e-24
        )
        np.testing.assert_allclose(
            recorder.layer_v[n], _direct_layer_mean(sc, saved_v[n]), rtol=1e-10, atol=1e-18
        )
        kinetic = 0.5 * np.sum(M * saved_v[n] ** 2)
        assert recorder.kinetic[n] == pytest.approx(kinetic, rel=1e-10)
    # the linear leapfrog conserves its shadow energy
    shadow = recorder.shadow
    assert np.max(np.abs(shadow - shadow[0])) < 1e-10 * abs(shadow[0])
