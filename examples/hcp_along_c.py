"""HCP packing: 12 branches, and the dispersion along the c axis (Gamma-A).

Run: python examples/hcp_along_c.py   (writes hcp_gamma_a.png)
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import granphon as gp  # noqa: E402
from granphon.plotting import plot_bands  # noqa: E402

law = gp.HertzMindlin(69e9, 0.3, 2e-3).linearize(2e-3)
crystal = gp.GranularCrystal(gp.hcp(2e-3, 2000.0), law)
print(gp.symmetry(crystal.atoms), "-", crystal.n_branches, "branches")

bs = crystal.band_structure("GA", 200)  # c along z
fig, ax = plt.subplots(figsize=(6, 4.5))
plot_bands(bs, ax, unit="kHz", color_by="label")
ax.set_title("HCP glass beads along c")
fig.savefig("hcp_gamma_a.png", dpi=150, bbox_inches="tight")
print("wrote hcp_gamma_a.png")
