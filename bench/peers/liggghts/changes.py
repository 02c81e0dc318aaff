#!/usr/bin/python3
"""The change from one pair of runs to another (e.g. rolling resistance off -> on), per code,
from two summarize.py --json files: delta = mean_B - mean_A with the 95 % half-width
sqrt(h_A^2 + h_B^2), in each code, and whether the two codes' changes agree in sign and size
(the difference of the deltas inside its combined half-width).

    changes.py SUMMARY_A.json SUMMARY_B.json
"""
import json
import sys

A, B = (json.load(open(f)) for f in sys.argv[1:3])
print("%-16s %26s %26s %9s %9s  %s" % ("quantity", "millsim change +- h", "LIGGGHTS change +- h",
                                       "m rel", "L rel", "verdict"))
for q in A["quantities"]:
    row = []
    d = {}
    for code in ("millsim", "liggghts"):
        a, b = A["quantities"][q][code], B["quantities"][q][code]
        delta = b["mean"] - a["mean"]
        h = (a["half95"] ** 2 + b["half95"] ** 2) ** 0.5
        d[code] = (delta, h, delta / a["mean"])
    (dm, hm, rm), (dl, hl, rl) = d["millsim"], d["liggghts"]
    same_sign = (dm > 0) == (dl > 0)
    agree = abs(dl - dm) <= (hm ** 2 + hl ** 2) ** 0.5
    print("%-16s %14.5g +- %-9.2g %14.5g +- %-9.2g %+8.2f%% %+8.2f%%  %s, %s" % (
        q, dm, hm, dl, hl, 100 * rm, 100 * rl, "same sign" if same_sign else "OPPOSITE SIGN",
        "sizes agree" if agree else "sizes differ"))
