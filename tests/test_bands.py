"""k-paths, band connection and band-structure objects."""

import numpy as np
import pytest
from conftest import A

import granphon as gp
from granphon.bands import connect_bands


def test_gamma_x_of_the_layers_orientation_runs_along_x(fcc_crystal):
    bs = fcc_crystal.band_structure("GX", 21)
    X = bs.kpts[-1]
    # paper: X = (pi sqrt2 / a, 0, 0) (up to the equivalent -X)
    assert np.allclose(np.abs(X), [np.pi * np.sqrt(2) / A, 0, 0], atol=1e-9 / A)
    assert bs.distance[-1] == pytest.approx(np.pi * np.sqrt(2) / A)
    assert bs.tick_labels == ["G", "X"]


def test_longitudinal_branch_is_followed_through_its_crossing(fcc_crystal):
    # along Gamma-X the L branch crosses the RT branch just before X; sorting by value
    # would jump from L to RT there, eigenvector overlap does not
    bs = fcc_crystal.band_structure("GX", 201)
    first = bs.labels[1]
    b = list(first).index("L")
    assert np.all(bs.labels[1:, b] == "L")
    assert np.all(bs.longitudinal[1:, b] > 0.999)
    by_value = np.sort(bs.omega, axis=1)
    assert not np.allclose(by_value[:, b], bs.omega[:, b])  # there really is a crossing


def test_tr_branch_ends_as_a_rotation_at_x(fcc_crystal):
    # the character of TR and RT swaps between Gamma and X (paper, Sec. III)
    bs = fcc_crystal.band_structure("GX", 101)
    tr = [b for b in range(6) if bs.labels[1, b] == "TR"]
    assert len(tr) == 2
    assert np.all(bs.translational[-1, tr] < 0.5)
    assert np.all(bs.labels[-1, tr] == "RT")


def test_full_fcc_path_and_jumps(fcc_crystal):
    bs = fcc_crystal.band_structure("GXWKGLUWLK,UX", 200)
    assert bs.omega.shape == (200, 6)
    assert bs.tick_labels[0] == "G" and "U" in bs.tick_labels
    assert np.all(np.diff(bs.distance) >= 0)


def test_auto_path_and_explicit_points(hcp_crystal):
    auto = hcp_crystal.band_structure("auto", 60)
    assert auto.omega.shape == (60, 12)
    explicit = hcp_crystal.band_structure([("G", (0, 0, 0)), ("A", (0, 0, 0.5))], 30)
    same = hcp_crystal.band_structure("GA", 30)
    assert np.allclose(explicit.kpts, same.kpts)
    assert np.allclose(np.sort(explicit.omega, 1), np.sort(same.omega, 1), atol=1.0)


def test_band_structure_frequencies_equal_omega(hcp_crystal):
    bs = hcp_crystal.band_structure("GMKGA", 40)
    w = hcp_crystal.omega(bs.kpts)
    assert np.allclose(np.sort(bs.omega, 1) ** 2, w**2, rtol=1e-10, atol=1e-12 * w.max() ** 2)


def test_to_ase_band_structure(fcc_crystal, tmp_path):
    bs = fcc_crystal.band_structure("GXW", 30)
    ase_bs = bs.to_ase("kHz")
    assert ase_bs.energies.shape == (1, 30, 6)
    assert np.allclose(ase_bs.energies[0], np.sort(bs.omega, 1) / 2e3 / np.pi)
    ase_bs.write(tmp_path / "bs.json")
    from ase.io.jsonio import read_json

    back = read_json(tmp_path / "bs.json")
    assert np.allclose(back.energies, ase_bs.energies)


def test_connect_bands_undoes_a_permutation():
    rng = np.random.default_rng(3)
    N, nb = 12, 5
    base = np.linalg.qr(rng.normal(size=(nb, nb)))[0]
    vecs = np.empty((N, nb, nb))
    perms = [rng.permutation(nb) for _ in range(N)]
    for i in range(N):
        vecs[i] = base[:, perms[i]]
    order = connect_bands(vecs)
    for i in range(N):  # the same physical vector in each column after reordering
        assert np.allclose(np.abs(vecs[i][:, order[i]]), np.abs(vecs[0][:, order[0]]))


@pytest.mark.parametrize("path", ["GQ", "GXZ9"])
def test_unknown_special_point_raises(fcc_crystal, path):
    with pytest.raises(gp.GranphonError, match="unknown special point"):
        fcc_crystal.band_structure(path, 10)


@pytest.mark.parametrize("path", [[("G", (0, 0))], [("G", (0, 0, 0))], 42])
def test_bad_explicit_path_raises(fcc_crystal, path):
    with pytest.raises(gp.GranphonError):
        fcc_crystal.band_structure(path, 10)


def test_too_few_points_raise(fcc_crystal):
    with pytest.raises(gp.GranphonError, match="npoints"):
        fcc_crystal.band_structure("GX", 1)


def test_seekpath_path_keeps_the_users_orientation(fcc_crystal):
    # seekpath.get_path would re-orient the cell (its X lands on an L point of the paper's
    # orientation); the orig-cell path must put X on a true X point of the user's cell
    bs = fcc_crystal.band_structure("seekpath", 120)
    assert bs.tick_labels[:2] == ["G", "X"]
    X_seek = bs.kpts[np.argmin(np.abs(bs.distance - bs.ticks[1]))]
    X_ase = fcc_crystal.band_structure("GX", 2).kpts[-1]
    assert np.linalg.norm(X_seek) == pytest.approx(np.linalg.norm(X_ase), rel=1e-9)
    assert np.allclose(fcc_crystal.omega(X_seek), fcc_crystal.omega(X_ase), rtol=1e-9)
    L_ase = fcc_crystal.band_structure("GL", 2).kpts[-1]
    assert not np.allclose(fcc_crystal.omega(X_seek), fcc_crystal.omega(L_ase), rtol=1e-3)
