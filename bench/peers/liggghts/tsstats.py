"""95 % intervals for the mean of a correlated time series, standard library only.

Two estimates, both for equally spaced samples x[0..n-1]:

- `sokal`: the integrated autocorrelation time tau (in samples) with Sokal's
  self-consistent window (the smallest W with W >= c tau(W), c = 5), floored at 1;
  n_eff = n / tau; interval mean +- t(0.975, n_eff - 1) sd / sqrt(n_eff). The same
  rule as millsim measure's "correlated" intervals (docs/measurands.md).
- `batch`: batch means over B equal consecutive batches (default 10; the remainder at
  the start is dropped); interval mean +- t(0.975, B - 1) sd(batch means) / sqrt(B).

`interval` returns the wider of the two as the one used for decisions, with both
kept for the report.
"""
import math


def _tq(df):
    """0.975 quantile of Student's t (Cornish-Fisher expansion; exact table below 11)."""
    table = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365,
             8: 2.306, 9: 2.262, 10: 2.228}
    if df < 1:
        return float("inf")
    if df < 11:
        return table[int(df)] if df == int(df) else table[max(1, int(df))]
    z = 1.959963984540054
    return (z + (z ** 3 + z) / (4 * df) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * df ** 2)
            + (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / (384 * df ** 3))


def mean_sd(x):
    n = len(x)
    m = sum(x) / n
    v = sum((a - m) ** 2 for a in x) / (n - 1) if n > 1 else float("nan")
    return m, math.sqrt(v)


def autocorr(x, kmax):
    n = len(x)
    m = sum(x) / n
    d = [a - m for a in x]
    c0 = sum(a * a for a in d) / n
    if c0 == 0:
        return [1.0] + [0.0] * kmax
    return [sum(d[i] * d[i + k] for i in range(n - k)) / n / c0 for k in range(kmax + 1)]


def sokal(x, c=5.0):
    n = len(x)
    m, sd = mean_sd(x)
    kmax = min(n - 1, max(10, n // 2))
    rho = autocorr(x, kmax)
    tau = 1.0
    for w in range(1, kmax + 1):
        tau = 1.0 + 2.0 * sum(rho[1:w + 1])
        if w >= c * tau:
            break
    tau = max(tau, 1.0)
    neff = n / tau
    h = _tq(max(neff - 1, 1)) * sd / math.sqrt(neff)
    return dict(mean=m, sd=sd, n=n, tau=tau, n_eff=neff, half=h)


def batch(x, nb=10):
    n = len(x)
    nb = max(2, min(nb, n // 2))
    size = n // nb
    off = n - size * nb
    bm = [sum(x[off + k * size: off + (k + 1) * size]) / size for k in range(nb)]
    m = sum(bm) / nb
    s = math.sqrt(sum((b - m) ** 2 for b in bm) / (nb - 1))
    return dict(mean=sum(x) / n, batches=nb, batch_size=size, half=_tq(nb - 1) * s / math.sqrt(nb))


def interval(x, nb=10):
    s = sokal(x)
    b = batch(x, nb)
    return dict(mean=s["mean"], half=max(s["half"], b["half"]), sokal=s, batch=b)
