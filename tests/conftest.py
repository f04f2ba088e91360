import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import granphon as gp  # noqa: E402
from granphon import paper  # noqa: E402

A = paper.DIAMETER  # paper's bead diameter (m)
RHO = paper.DENSITY  # paper's glass density (kg/m^3)
#: The paper's linearised glass contact (Sec. IV): k_n = 2.051e5 N/m, k_s = 1.689e5 N/m.
PAPER_LAW = paper.paper_contact()
KN, KS = PAPER_LAW.k_n, PAPER_LAW.k_s


@pytest.fixture(scope="session")
def paper_contact():
    """The paper's linearised glass contact, frictional (k_n, k_s from Hertz-Mindlin)."""
    return PAPER_LAW


@pytest.fixture(scope="session")
def fcc_crystal(paper_contact):
    return gp.GranularCrystal(gp.fcc(A, RHO), paper_contact)


@pytest.fixture(scope="session")
def fcc_rolling():
    """The paper's rolling case (a): G_B = K_N a^2/10, G_T = K_S a^2/10."""
    return gp.paper_crystal(rel=0.1)


@pytest.fixture(scope="session")
def hcp_crystal(paper_contact):
    return gp.GranularCrystal(gp.hcp(A, RHO), paper_contact)


def random_rotation(seed=0):
    from scipy.spatial.transform import Rotation

    return Rotation.random(random_state=seed).as_matrix()


@pytest.fixture
def rng():
    return np.random.default_rng(1234)
