# The scaling model of docs/scaling.md as a figure: /usr/bin/python3 bench/plot_scaling.py [OUT.png]
# Its inputs are the fit's (docs/scaling.md, Inputs, 2026-12-25, fe5a2d0): one thread at 100,000 balls,
# the serial fraction's bracket, the measured 2-thread speed-ups, the node's bandwidth ceiling.
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import sys

R1 = 3.48e6                        # particle-steps/s, one thread, 100,000 balls
FITS = [(0.16, "-o", "f = 0.16 (two-point fit, 5,000 balls)"), (0.23, "--s", "f = 0.23 (two-point fit, 20,000 balls)")]
# S2 in the near placement (the vCPUs sharing a last-level cache) and the far one.
MEASURED = {"5,000 balls, near": [1.72], "20,000 balls, near": [1.62],
            "5,000 balls, far": [1.27], "20,000 balls, far": [1.42]}
CEILING = 300e9 / 3.44e3           # B_node / b: 300 GB/s over 3.44 kB per particle-step

p = np.array([1, 2, 4, 8, 16, 32, 64])
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for f, style, lab in FITS:
    S = 1 / (f + (1 - f) / p)
    ax[0].plot(p, S, style, label=lab)
    ax[1].plot(p, np.minimum(R1 * S, CEILING), style, label=lab)
ax[0].plot(p, p, ":", color="grey", label="linear")
for (name, s2), mark in zip(MEASURED.items(), ["k^", "kv", "r^", "rv"]):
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
