"""The numbers of the section "Relaxed tensors" of docs/long-wavelength.md.

    python docs/scripts/relaxed_hcp.py

HCP (the paper's glass beads: a = 2 mm, rho_b = 2000 kg/m^3, k_n = 2.051e5 N/m,
k_s = 1.689e5 N/m), 50 random directions plus the Cartesian axes and [0001],
[2-1-10], [10-10], [10-11]; frictional and G = K a^2/10.  Both sides by exact
perturbation theory, no fits:

* sound speeds: granphon.velocity.sound_speeds (the lattice) against
  granphon.continuum.continuum_sound_speeds (the enhanced model);
* curvature ``320 beta`` of the three rotational branches: second-order degenerate
  perturbation theory of D(q n) about the spin modes, against the same expansion of the
  enhanced model's plane-wave operator; for the affine tensors, the relaxed ones with Q
  relaxed statically (omega = 0, for comparison) and at the spin frequency (granphon's).
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

import granphon as gp
from granphon.continuum import EnhancedMicropolar, continuum_sound_speeds, model, tensors
from granphon.continuum.sound import _coefficients
from granphon.longwave import long_wave_expansion
from granphon.spacegroup import miller_direction
from granphon.velocity import sound_speeds

A, RHO, KN, KS = 2e-3, 2000.0, 2.051e5, 1.689e5


def directions(atoms):
    d = np.random.default_rng(4).normal(size=(50, 3))
    sym = [miller_direction(atoms, m) for m in ("0001", "2,-1,-1,0", "1,0,-1,0", "1,0,-1,1")]
    return np.vstack([d / np.linalg.norm(d, axis=1)[:, None], np.eye(3), sym])


def lattice_curvature(crystal, dirs):
    exp = long_wave_expansion(crystal)
    lam, vec = np.linalg.eigh(exp.d0)
    u = np.zeros((crystal.n_beads, 6))
    u[:, 3] = np.sqrt(crystal.inertia)
    u = u.ravel() / np.linalg.norm(u)
    w02 = u @ exp.d0 @ u
    spin = np.abs(lam - w02) < 1e-8 * w02
    P, Q = vec[:, spin], vec[:, ~spin]
    out = []
    for n in dirs:
        RP = Q.T @ np.einsum("c,cxy->xy", n, exp.r) @ P
        S = np.einsum("c,d,cdxy->xy", n, n, exp.s)
        m = -0.5 * P.T @ S @ P + RP.T @ (RP / (w02 - lam[~spin])[:, None])
        out.append(np.linalg.eigvalsh(0.5 * (m + m.T)))
    return 320 * np.array(out) / (2 * w02 * A**2)


def model_curvature(mod, dirs):
    H = _coefficients(mod, dirs, 1.0 / A)
    w02 = np.linalg.eigvals(H[0][:, 3:, 3:]).real.mean(axis=-1)
    m = H[2][:, 3:, 3:] + H[1][:, 3:, :3] @ H[1][:, :3, 3:] / w02[:, None, None]
    return 320 * np.sort(np.linalg.eigvals(m).real, axis=-1) / (2 * w02[:, None] * A**2)


def static_q(crystal, t):
    """Q relaxed at omega = 0 (what a static Born-Huang treatment would give)."""
    from granphon.continuum.relaxation import _constraints, gamma_stiffness
    from granphon.continuum.spin_relaxation import rotation_gradient_forces

    q, _ = np.linalg.qr(_constraints(crystal), mode="complete")
    B = q[:, 6:]
    G = B @ np.linalg.solve(B.T @ gamma_stiffness(crystal, sparse=False) @ B, B.T)
    Y = rotation_gradient_forces(crystal)
    X = -(Y.T @ G @ Y).reshape(3, 3, 3, 3) / crystal.volume
    affine = tensors(crystal)
    return replace(t, Q=affine.Q + np.einsum("ijkl->jikl", X))


def main() -> None:
    for case, g in {"frictional": 0.0, "G = K a^2/10": 0.1}.items():
        cr = gp.GranularCrystal(
            gp.hcp(A, RHO), gp.LinearContact(KN, KS, g * KN * A**2, g * KS * A**2)
        )
        dirs = directions(cr.atoms)
        c_lat = sound_speeds(cr, dirs)
        ref = lattice_curvature(cr, dirs)
        relaxed = tensors(cr, relaxed=True)
        print(f"HCP, {case}, {len(dirs)} directions")
        for name, mod in {
            "affine": model("enhanced", cr),
            "relaxed, Q static": EnhancedMicropolar(static_q(cr, relaxed)),
            "relaxed (granphon)": model("enhanced", cr, relaxed=True),
        }.items():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                dc = np.abs(continuum_sound_speeds(mod, dirs) / c_lat - 1).max()
                db = np.abs(model_curvature(mod, dirs) - ref).max()
            print(f"  {name:20s} max |c/c_lattice - 1| = {dc:.2e}   max |d(320 beta)| = {db:.3g}")
        print(f"  lattice 320 beta range {ref.min():.3f} ... {ref.max():.3f}")


if __name__ == "__main__":
    main()
