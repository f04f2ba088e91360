"""The paper's FCC crystal of glass beads: band structure along Gamma-X and the full path.

Run: python examples/fcc_paper.py   (writes fcc_gamma_x.png and fcc_full_path.png)
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granphon as gp  # noqa: E402
from granphon.plotting import plot_bands  # noqa: E402

law = gp.HertzMindlin(young=69e9, poisson=0.3, normal_force=2e-3).linearize(2e-3)
crystal = gp.GranularCrystal(gp.fcc(2e-3, 2000.0, orientation="layers"), law)
print(crystal)
print(f"k_n = {law.k_n:.4g} N/m, k_s = {law.k_s:.4g} N/m")

m = crystal.mass[0]
print("rotational Gamma frequency sqrt(40 k_s / m) =", np.sqrt(40 * law.k_s / m), "rad/s")

bs = crystal.band_structure("GX", 300)
fig, ax = plt.subplots(figsize=(6, 4.5))
plot_bands(bs, ax, unit="normalized", color_by="label")
fig.savefig("fcc_gamma_x.png", dpi=150, bbox_inches="tight")

bs = crystal.band_structure("GXWKGLUWLK", 600)
fig, ax = plt.subplots(figsize=(8, 4.5))
plot_bands(bs, ax, unit="kHz")
fig.savefig("fcc_full_path.png", dpi=150, bbox_inches="tight")
print("wrote fcc_gamma_x.png, fcc_full_path.png")
