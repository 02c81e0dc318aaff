# The scaling model of docs/scaling.md as a figure: /usr/bin/python3 bench/plot_scaling.py [OUT.png]
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import sys
R1 = 1.29e6
p = np.array([1, 2, 4, 8, 16, 32, 64])
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for f, style, lab in [(0.06, "-o", "f = 0.06 (profile)"), (0.40, "--s", "f = 0.40 (two-point fit)")]:
    S = 1 / (f + (1 - f) / p)
    ax[0].plot(p, S, style, label=lab)
    ax[1].plot(p, R1 * S, style, label=lab)
ax[0].plot(p, p, ":", color="grey", label="linear")
ax[0].plot([2, 2, 2], [1.40, 1.46, 1.60], "k^", label="measured, 5k and 20k balls")
ax[1].axhspan(5e7, 7.5e7, color="orange", alpha=0.3, label="bandwidth ceiling B/b (2-socket node)")
for a in ax:
    a.set_xscale("log", base=2); a.set_xlabel("cores p"); a.grid(True, alpha=0.3); a.legend(fontsize=8)
ax[0].set_ylabel("speed-up over 1 thread"); ax[0].set_yscale("log", base=2)
ax[1].set_ylabel("particle-steps/s (100,000 balls)"); ax[1].set_yscale("log")
ax[0].set_title("Amdahl bracket fitted to 1 and 2 threads")
ax[1].set_title("R(p) = min(R1 / (f + (1-f)/p), B/b)")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "docs/scaling-model.png", dpi=110)
