"""``granphon bands`` with dashpots or a restitution coefficient (issue 12)."""

import argparse

import numpy as np
import pytest

import granphon as gp
from granphon.cli import main
from granphon.cli.crystal import contact_law_from_args
from granphon.damping import WithDashpots


def test_bands_with_dashpots_colour_by_quality_factor(tmp_path, monkeypatch):
    seen = {}
    import granphon.plotting.losses as losses

    real = losses.plot_damped_bands

    def spy(crystal, bs, ax, **kwargs):
        seen["crystal"] = crystal
        out = real(crystal, bs, ax, **kwargs)
        seen["label"] = ax.figure.axes[-1].get_ylabel()
        seen["scale"] = ax.figure.axes[-1].get_yscale()
        return out

    monkeypatch.setattr(losses, "plot_damped_bands", spy)
    out = tmp_path / "b.png"
    args = ["bands", "fcc", "--eta-n", "0.05", "--eta-s", "0.05", "--points", "40"]
    assert main([*args, "--models", "none", "--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    crystal = seen["crystal"]
    assert isinstance(crystal.contact, WithDashpots) and crystal.damped
    np.testing.assert_array_equal(crystal.contacts.eta_n, 0.05)
    # the springs are the material's Hertz-Mindlin law, unchanged
    np.testing.assert_allclose(crystal.contacts.k_n, gp.paper_crystal().contacts.k_n)
    assert seen["label"] == "quality factor Q" and seen["scale"] == "log"


def test_bands_with_restitution(tmp_path):
    out = tmp_path / "r.png"
    cmd = ["bands", "fcc", "--restitution", "0.9", "--points", "30", "--models", "none"]
    assert main([*cmd, "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000


def _namespace(**kw):
    base = dict(
        young=69e9,
        poisson=0.3,
        static_force=2e-3,
        k_n=None,
        k_s=None,
        g_b=None,
        g_t=None,
        g_b_rel=None,
        g_t_rel=None,
        eta_n=None,
        eta_s=None,
        eta_b=None,
        eta_t=None,
        restitution=None,
        tangential_damping=1.0,
    )
    base.update(kw)
    return argparse.Namespace(**base)


def test_damping_options_make_the_law():
    law = contact_law_from_args(_namespace(restitution=0.8, tangential_damping=0.5))
    assert isinstance(law, gp.HertzMindlin) and law.restitution == 0.8
    assert law.tangential_damping == 0.5
    law = contact_law_from_args(_namespace(k_n=1e5, eta_n=0.01, eta_t=1e-9))
    assert isinstance(law, gp.LinearContact) and (law.eta_n, law.eta_t) == (0.01, 1e-9)
    relative = contact_law_from_args(_namespace(eta_n=0.02, g_b_rel=0.1))
    eta = relative.dashpots(1e-3, 1e-3, 1e-5, 1e-5)
    assert float(eta[0]) == 0.02  # the relative-resistance wrapper keeps the dashpots
    assert contact_law_from_args(_namespace()) == gp.HertzMindlin(69e9, 0.3, 2e-3)


@pytest.mark.parametrize(
    "args, match",
    [
        (["--eta-n", "-1"], "--eta-n"),
        (["--eta-s", "nan"], "--eta-s"),
        (["--eta-b", "x"], "--eta-b"),
        (["--restitution", "0"], "--restitution"),
        (["--restitution", "1.5"], "--restitution"),
        (["--restitution", "0.9", "--eta-n", "0.1"], "not both"),
        (["--k-n", "1e5", "--restitution", "0.9"], "Hertz-Mindlin"),
    ],
)
def test_bad_damping_options_are_usage_errors(args, match, tmp_path, capsys):
    assert main(["bands", *args, "--out", str(tmp_path / "x.png")]) == 2
    assert match in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
