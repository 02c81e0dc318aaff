# The scaling model of docs/scaling.md as a figure: /usr/bin/python3 bench/plot_scaling.py [OUT.png]
# Its inputs are the fit's (docs/scaling.md, Inputs, 2026-12-25): one thread at 100,000 balls,
# the serial fraction's bracket, the measured 2-thread speed-ups, the node's bandwidth ceiling.
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import sys

R1 = 2.89e6                        # particle-steps/s, one thread, 100,000 balls
FITS = [(0.13, "-o", "f = 0.13 (profile)"), (0.20, "--s", "f = 0.20 (two-point fit, 20,000 balls)")]
MEASURED = {"5,000 balls": [1.33, 1.35, 1.29], "20,000 balls": [1.70, 1.67, 1.63]}  # S2, three runs each
CEILING = 300e9 / 3.4e3            # B_node / b: 300 GB/s over 3.4 kB per particle-step

p = np.array([1, 2, 4, 8, 16, 32, 64])
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for f, style, lab in FITS:
    S = 1 / (f + (1 - f) / p)
    ax[0].plot(p, S, style, label=lab)
    ax[1].plot(p, np.minimum(R1 * S, CEILING), style, label=lab)
ax[0].plot(p, p, ":", color="grey", label="linear")
for (name, s2), mark in zip(MEASURED.items(), ["k^", "kv"]):
    ax[0].plot([2] * len(s2), s2, mark, label="measured, " + name)
ax[1].axhline(CEILING, color="orange", lw=3, alpha=0.5, label="bandwidth ceiling B/b (2-socket node)")
for a in ax:
    a.set_xscale("log", base=2); a.set_xlabel("cores p"); a.grid(True, alpha=0.3); a.legend(fontsize=8)
ax[0].set_ylabel("speed-up over 1 thread"); ax[0].set_yscale("log", base=2)
ax[1].set_ylabel("particle-steps/s (100,000 balls)"); ax[1].set_yscale("log")
ax[0].set_title("Amdahl bracket fitted to 1 and 2 threads")
ax[1].set_title("R(p) = min(R1 / (f + (1-f)/p), B/b)")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "docs/scaling-model.png", dpi=110)
