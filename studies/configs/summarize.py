#!/usr/bin/python3
"""Tables for docs/2d-vs-3d.md from a compare-configs report folder.

usage: /usr/bin/python3 studies/configs/summarize.py STUDY/report

For each pair (a 2D model, the 3D charge it stands for) and each quantity: the ratio
2D / 3D of the seeds' means, averaged over the speeds below 100 % (cascading and
cataracting) and from 100 % up (centrifuging sets in), and whether the 95 % intervals
overlap at each speed (the thesis's acceptance rule, section 4.2.8).
"""
import csv
import json
import math
import sys

PAIRS = [("planar-disks", "short-3d-cylinders", "planar disks vs the same cylinders in 3D (end walls, tilt)"),
         ("planar-balls", "slice-3d-balls", "planar balls vs a 3D slice (the third dimension)"),
         ("slice-3d-balls", "full-3d-balls", "3D slice, frictionless ends vs the full mill (end-wall friction, length)"),
         ("planar-balls", "full-3d-balls", "planar balls vs the full 3D mill (everything)"),
         ("planar-disks", "full-3d-balls", "the thesis's 2D DEM vs the full 3D ball mill")]
KEYS = ["E_mean", "E_sd", "E_entropy", "Ep_mean", "Ek_mean", "Er_mean", "power_W_per_kg", "centrifuged",
        "shoulder_deg", "toe_deg"]


def load(report):
    pts = {}
    with open(report + "/points.csv") as f:
        for r in csv.DictReader(f):
            pts.setdefault(r["config"], {})[float(r["speed_percent"])] = r
    return pts


def num(r, k):
    v = r.get(k, "")
    return float(v) if v not in ("", None) else math.nan


def main():
    report = sys.argv[1]
    pts = load(report)
    out = []
    for a, b, what in PAIRS:
        if a not in pts or b not in pts:
            continue
        speeds = sorted(set(pts[a]) & set(pts[b]))
        out.append(f"\n### {what}: {a} / {b} ({len(speeds)} common speeds)\n")
        out.append("| quantity | 2D/3D below 100 % | 2D/3D from 100 % | intervals overlap |")
        out.append("|---|---|---|---|")
        for k in KEYS:
            lo, hi, ov, n = [], [], 0, 0
            for s in speeds:
                ra, rb = pts[a][s], pts[b][s]
                x, y = num(ra, k), num(rb, k)
                if math.isnan(x) or math.isnan(y):
                    continue
                if k not in ("shoulder_deg", "toe_deg", "centrifuged") and y != 0:
                    (lo if s < 100 else hi).append(x / y)
                elif k in ("shoulder_deg", "toe_deg", "centrifuged"):
                    (lo if s < 100 else hi).append(x - y)
                xl, xh, yl, yh = (num(ra, k + ".lo"), num(ra, k + ".hi"), num(rb, k + ".lo"), num(rb, k + ".hi"))
                if not any(math.isnan(v) for v in (xl, xh, yl, yh)):
                    n += 1
                    ov += xl <= yh and yl <= xh
            diff = k in ("shoulder_deg", "toe_deg", "centrifuged")
            fmt = (lambda v: f"{sum(v) / len(v):+.3g}") if diff else (lambda v: f"{sum(v) / len(v):.3g}")
            out.append(f"| {k}{' (2D - 3D)' if diff else ''} | {fmt(lo) if lo else '-'} | {fmt(hi) if hi else '-'} | "
                       f"{ov} of {n} |")
    j = json.load(open(report + "/report.json"))
    out.append("\n### Transition speeds (% critical, 95 % bootstrap over seeds)\n")
    out.append("| configuration | entropy | mean energy | fluctuation | half centrifuged |")
    out.append("|---|---|---|---|---|")
    for c in j["configs"]:
        cells = []
        for k in ("entropy", "mean_energy", "fluctuation", "half_centrifuged"):
            t = c["transitions"][k]
            s, (l, h) = t["speed_percent"], t["ci95"]
            cells.append("-" if s is None else (f"{s:.0f}" + ("" if l is None else f" [{l:.0f}, {h:.0f}]")))
        out.append(f"| {c['name']} ({c['runs']} runs) | " + " | ".join(cells) + " |")
    print("\n".join(out))


if __name__ == "__main__":
    main()
