"""Parameter sweep over the rolling/twisting stiffness: FCC frequencies at X.

G_B = beta K_N a^2 and G_T = beta K_S a^2 for beta from 0 to 1 (the paper's cases are
beta = 0.1 and beta = 1). Writes sweep_rolling.png.

Run: python examples/sweep_rolling.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granphon as gp  # noqa: E402

a = 2e-3
base = gp.HertzMindlin(69e9, 0.3, 2e-3).linearize(a)
X = np.array([np.pi * np.sqrt(2) / a, 0, 0])
beta = np.linspace(0, 1, 41)
modes = []
for b in beta:
    law = gp.LinearContact(base.k_n, base.k_s, b * base.k_n * a**2, b * base.k_s * a**2)
    modes.append(gp.GranularCrystal(gp.fcc(a, 2000.0), law).modes(X))
omega = np.array([m.omega for m in modes])
labels = np.array([m.labels for m in modes])
omega_L = np.sqrt(8 * (base.k_n + base.k_s) / gp.GranularCrystal(gp.fcc(a), base).mass[0])

fig, ax = plt.subplots(figsize=(6, 4.5))
colors = {"L": "C0", "TR": "C2", "RT": "C3", "R": "C4"}
for lab, c in colors.items():
    sel = labels == lab
    ax.scatter(
        np.broadcast_to(beta[:, None], sel.shape)[sel],
        omega[sel] / omega_L,
        s=8,
        color=c,
        label=lab,
    )
ax.set_xlabel(r"$\beta$ ($G_B = \beta K_N a^2$, $G_T = \beta K_S a^2$)")
ax.set_ylabel(r"$\omega(X) / \omega_L^c$")
ax.legend(title="mode at X")
fig.savefig("sweep_rolling.png", dpi=150, bbox_inches="tight")
print("wrote sweep_rolling.png")
