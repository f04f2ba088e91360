import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import granphon as gp  # noqa: E402

A = 2e-3  # paper's bead diameter (m)
RHO = 2000.0  # paper's glass density (kg/m^3)
#: The paper's linearised glass contact (Sec. IV): k_n = 2.051e5 N/m, k_s = 1.689e5 N/m.
PAPER_LAW = gp.HertzMindlin(69e9, 0.3, 2e-3).linearize(A)
KN, KS = PAPER_LAW.k_n, PAPER_LAW.k_s


@pytest.fixture(scope="session")
def paper_contact():
    """The paper's linearised glass contact, frictional (k_n, k_s from Hertz-Mindlin)."""
    return PAPER_LAW


@pytest.fixture(scope="session")
def fcc_crystal(paper_contact):
    return gp.GranularCrystal(gp.fcc(A, RHO), paper_contact)


@pytest.fixture(scope="session")
def fcc_rolling(paper_contact):
    c = paper_contact
    law = gp.LinearContact(c.k_n, c.k_s, c.k_n * A**2 / 10, c.k_s * A**2 / 10)
    return gp.GranularCrystal(gp.fcc(A, RHO), law)


@pytest.fixture(scope="session")
def hcp_crystal(paper_contact):
    return gp.GranularCrystal(gp.hcp(A, RHO), paper_contact)


def random_rotation(seed=0):
    from scipy.spatial.transform import Rotation

    return Rotation.random(random_state=seed).as_matrix()


@pytest.fixture
def rng():
    return np.random.default_rng(1234)
