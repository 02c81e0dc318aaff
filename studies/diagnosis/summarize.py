#!/usr/bin/python3
"""Markdown tables of diagnose-blind results: the bars, per truth, what was confused.
    summarize.py BLIND_DIR [BLIND_DIR ...]"""
import collections
import json
import os
import sys

for d in sys.argv[1:]:
    p = os.path.join(d, "blind.json")
    if not os.path.exists(p):
        print("%s: no blind.json\n" % d)
        continue
    b = json.load(open(p))
    s = b["summary"]
    pct = lambda v: "-" if v is None else "%.0f %%" % (100 * v)
    print("### %s\n" % d)
    print("lab records %s s, chance of none %s\n" % (b.get("lab_duration_s"), b.get("p_none")))
    print("| cases | top-1 | top-3 | none right | interval holds | right with <= 1 failing after |")
    print("|---|---|---|---|---|---|")
    print("| %d (%d none) | %s | %s | %s | %s | %s |\n" % (
        s["cases"], s["none_cases"], pct(s["top1"]), pct(s["top3"]), pct(s["none_right"]),
        pct(s["interval_holds"]), pct(s["right_diagnoses_with_at_most_1_failing_after"])))
    if "top1_family" in s:
        print("By family (look-alikes as one): top-1 %s, top-3 %s. Effect cases beyond their weakest detectable "
              "strength: %d of %d, top-1 %s, top-3 %s.\n" % (
                  pct(s["top1_family"]), pct(s["top3_family"]), s.get("detectable_effect_cases", 0),
                  s["effect_cases"], pct(s.get("top1_detectable")), pct(s.get("top3_detectable"))))
    rows = [c for c in b["cases"] if "error" not in c]
    by = collections.defaultdict(list)
    for c in rows:
        by[c["truth"]].append(c)
    print("| truth | cases | said (rank of the truth) | strengths drawn (fitted, 95 %) |")
    print("|---|---|---|---|")
    for t in sorted(by):
        cs = by[t]
        said = ", ".join("%s (%d%s)" % (c["said"], c["truth_rank"], "" if c.get("detectable", True) else ", below detectable")
                         for c in cs)
        st = ", ".join("%.4g (%s)" % (c["strength"], "%.4g [%.4g, %.4g]" % (c["fitted"], c["ci95"][0], c["ci95"][1])
                                       if c.get("fitted") is not None else "-")
                       for c in cs if c.get("strength") is not None)
        print("| %s | %d | %s | %s |" % (t, len(cs), said, st))
    conf = collections.Counter((c["truth"], c["said"]) for c in rows if c["truth"] != c["said"])
    if conf:
        print("\nWrong calls: " + "; ".join("%s -> %s (%d)" % (a, b_, n) for (a, b_), n in conf.most_common()))
    w = [c["wall_s"] for c in rows]
    if w:
        print("\nWall time per diagnosis (fit, report, confirmation runs): median %.0f s, max %.0f s\n" %
              (sorted(w)[len(w) // 2], max(w)))
    # Which effects look alike: the cosine between two effects' signatures (each
    # measurand's change across the prior, in seed sd), from the first case's report.
    # Near +-1 the gap vector cannot tell them apart by direction, only by size.
    first = os.path.join(d, "cases", "case-000", "report.json")
    if os.path.exists(first):
        sig = json.load(open(first)).get("signatures_sd_per_prior_span", {})
        names = sorted(sig)
        if len(names) >= 2:
            meas = sorted(sig[names[0]])
            vec = {e: [sig[e].get(m, 0.0) for m in meas] for e in names}
            norm = {e: sum(v * v for v in vec[e]) ** 0.5 for e in names}
            pairs = []
            for i, a in enumerate(names):
                for b_ in names[i + 1:]:
                    if norm[a] > 0 and norm[b_] > 0:
                        c = sum(x * y for x, y in zip(vec[a], vec[b_])) / (norm[a] * norm[b_])
                        pairs.append((abs(c), c, a, b_))
            pairs.sort(reverse=True)
            print("Most alike signatures (cosine over %d measurands, in seed sd; length across the prior):\n" % len(meas))
            print("| effects | cosine | lengths |")
            print("|---|---|---|")
            for _, c, a, b_ in pairs[:8]:
                print("| %s, %s | %+.3f | %.1f, %.1f |" % (a, b_, c, norm[a], norm[b_]))
            print()
