#!/usr/bin/python3
"""Whole-charge series of one LIGGGHTS run beside one or more millsim runs that start from the
same state (micro tests: the start must be identical, e.g. settle_time 0).

    series.py LIGGGHTS_DIR RUN.h5 [RUN2.h5 ...] [--times 0.01,0.05,...] [--upto S]

Prints E_k, E_r (whole charge, J) at the given times, and the means over 0 < t <= upto,
as ratios to LIGGGHTS.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import h5text  # noqa: E402
from summarize import read_liggghts  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("lgdir")
ap.add_argument("runs", nargs="+")
ap.add_argument("--times", default="0.01,0.02,0.05,0.1,0.2,0.3")
ap.add_argument("--upto", type=float, default=0.3)
a = ap.parse_args()
setup, rows, _ = read_liggghts(a.lgdir)
lt = [r["time"] for r in rows]
series = [("LIGGGHTS", lt, [r["ke"] for r in rows], [r["erot"] for r in rows])]
for run in a.runs:
    series.append((os.path.basename(run), h5text.dataset(run, "/time"),
                   h5text.dataset(run, "/energy/kinetic_translational"),
                   h5text.dataset(run, "/energy/kinetic_rotational")))
times = [float(x) for x in a.times.split(",")]
print("%-34s" % "t [s]" + "".join("%20.3g" % t for t in times) + "   mean(0<t<=%g)" % a.upto)
for name, t, ek, er in series:
    for lab, v in (("E_k", ek), ("E_r", er)):
        cells = []
        for tt in times:
            i = min(range(len(t)), key=lambda k: abs(t[k] - tt))
            cells.append("%20.5g" % v[i])
        sel = [v[i] for i in range(len(t)) if 1e-9 < t[i] <= a.upto + 1e-9]
        print("%-30s %s" % (name[:26], lab) + "".join(cells) + "   %.5g" % (sum(sel) / len(sel)))
