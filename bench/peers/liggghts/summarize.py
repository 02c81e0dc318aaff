#!/usr/bin/python3
"""Side by side: a millsim run (HDF5, read through h5dump) and the LIGGGHTS run made from it.

    summarize.py RUN.h5 LIGGGHTS_DIR [--millsim-log LOG] [--skip S]

Over the same driven window (output samples with skip < t <= end, t = 0 the drive start):
mean power per kg of charge (all bodies, the instrumented ball included), mean E_k
(translational), E_r (rotational), E_p (about y0 = -R) per ball (all bodies), and
particle-timesteps per second. Power: millsim /mill/torque x /mill/omega (torque = the
motor's, mean over each output interval); LIGGGHTS -(sum over parts of the torque about z
on the mesh from fix mesh/surface/stress, vector component 6, reference point 0 0 0),
averaged over each output interval by fix ave/time, x omega.
"""
import argparse
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import h5text  # noqa: E402
import tsstats  # noqa: E402

QUANT = (("p", "mean power per kg [W/kg]", "power_W_per_kg"),
         ("ek", "mean E_k per ball [J]", "E_k_per_ball"),
         ("er", "mean E_r per ball [J]", "E_r_per_ball"),
         ("ep", "mean E_p per ball [J]", "E_p_per_ball"))

# CI short form (--check; run_compare.sh --ci: settle 0, 0.2 s driven, 200 Hz output, seed 1). Both codes
# start from the same placement (no contact history on either side) and the series agree
# closely until the fall and the first collapse of the bed make them part. Checked:
#   ek, ep: max over samples 0 < t <= CHECK_T of |L - m| / (millsim's mean over that window)
#   p, er:  L / m - 1 of the window means over the whole run
# E_r has a known offset (LIGGGHTS' Coulomb rule leaves the dashpot uncapped while
# sticking: more spin at impacts; docs/validation.md), hence its one-sided band.
# Tolerances from measurements (docs/validation.md, "CI short form").
CHECK_T = 0.12
CHECK_TOL = {"ek": (-0.003, 0.003), "ep": (-0.0005, 0.0005), "p": (-0.03, 0.03), "er": (0.01, 0.10)}


def check_metrics(t, ms, lg_t, lg, tend):
    """CI metrics: see CHECK_TOL."""
    out = {}
    for key in ("ek", "ep"):
        pairs = []
        for i, ti in enumerate(t):
            if 1e-9 < ti <= CHECK_T + 1e-9:
                j = min(range(len(lg_t)), key=lambda k: abs(lg_t[k] - ti))
                if abs(lg_t[j] - ti) < 1e-6:
                    pairs.append((ms[key][i], lg[key][j]))
        ref = sum(m for m, _ in pairs) / len(pairs)
        dev = max(pairs, key=lambda ml: abs(ml[1] - ml[0]))
        out[key] = (dev[1] - dev[0]) / ref
    for key in ("p", "er"):
        a = [ms[key][i] for i in range(len(t)) if 1e-9 < t[i] <= tend + 1e-9]
        b = [lg[key][j] for j in range(len(lg_t)) if 1e-9 < lg_t[j] <= tend + 1e-9]
        out[key] = (sum(b) / len(b)) / (sum(a) / len(a)) - 1
    return out


def read_liggghts(d):
    setup = json.load(open(os.path.join(d, "setup.json")))
    rows, loop = [], None
    inrun = False
    for line in open(os.path.join(d, "log.liggghts")):
        s = line.split()
        if s and s[0] == "Step":
            inrun = True
            continue
        if line.startswith("Loop time of"):
            loop = (float(line.split()[3]), int(line.split()[8]), int(line.split()[11]))
            inrun = False
            continue
        if inrun and s:
            try:
                rows.append([float(x) for x in s])
            except ValueError:
                pass   # warnings interleaved with thermo
    cols = setup["thermo_columns"]
    return setup, [dict(zip(cols, r)) for r in rows], loop


def mean(v):
    return sum(v) / len(v) if v else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("lgdir")
    ap.add_argument("--millsim-log")
    ap.add_argument("--skip", type=float, default=0.0, help="s of the driven phase left out")
    ap.add_argument("--json", help="write the table, intervals and verdicts as JSON")
    ap.add_argument("--batches", type=int, default=10, help="batch-means batches")
    ap.add_argument("--check", action="store_true",
                    help="CI: exit 1 when a window mean differs beyond CHECK_TOL")
    a = ap.parse_args()
    setup, rows, loop = read_liggghts(a.lgdir)
    N, M, omega = setup["N"], setup["total_mass"], setup["omega"]
    parts = [m["name"] for m in setup["meshes"]]

    t = h5text.dataset(a.run, "/time")
    ms = dict(ek=h5text.dataset(a.run, "/energy/kinetic_translational"),
              er=h5text.dataset(a.run, "/energy/kinetic_rotational"),
              ep=h5text.dataset(a.run, "/energy/potential"))
    tq = h5text.dataset(a.run, "/mill/torque")
    om = h5text.dataset(a.run, "/mill/omega")
    ms["p"] = [x * w for x, w in zip(tq, om)]
    tend = min(t[-1], rows[-1]["time"])
    sel = [i for i in range(len(t)) if a.skip + 1e-9 < t[i] <= tend + 1e-9]
    m = {k: mean([v[i] for i in sel]) for k, v in ms.items()}

    lg_t = [r["time"] for r in rows]
    lg = dict(ek=[r["ke"] for r in rows], er=[r["erot"] for r in rows], ep=[r["pe"] for r in rows],
              p=[-sum(r["tz_avg_" + n] for n in parts) * omega for r in rows])
    lsel = [i for i in range(len(rows)) if a.skip + 1e-9 < lg_t[i] <= tend + 1e-9]
    l = {k: mean([v[i] for i in lsel]) for k, v in lg.items()}

    print("window: %.4g < t <= %.4g s driven; millsim %d samples, LIGGGHTS %d samples; "
          "%d bodies, %.4g kg, omega %.6g rad/s" % (a.skip, tend, len(sel), len(lsel), N, M, omega))
    scale = {"p": 1 / M, "ek": 1 / N, "er": 1 / N, "ep": 1 / N}
    result = dict(window=[a.skip, tend], samples=[len(sel), len(lsel)], bodies=N, mass=M, omega=omega,
                  quantities={})
    print("95 %% intervals: the wider of Sokal's (tau, c = 5) and batch means (%d batches); "
          "agree = |L - m| within the combined half-width sqrt(h_m^2 + h_L^2), or within 5 %% "
          "where that half-width exceeds 5 %% of the mean" % a.batches)
    print("%-28s %22s %22s %9s %8s %7s %7s  %s" % ("quantity", "millsim +- h", "LIGGGHTS 3.8 +- h", "L/m - 1",
                                                  "comb h", "tau_m", "tau_L", "verdict"))
    fails = []
    for key, name, jname in QUANT:
        k = scale[key]
        xm = [ms[key][i] * k for i in sel]
        xl = [lg[key][i] * k for i in lsel]
        im, il = tsstats.interval(xm, a.batches), tsstats.interval(xl, a.batches)
        d = il["mean"] - im["mean"]
        comb = (im["half"] ** 2 + il["half"] ** 2) ** 0.5
        rel = d / im["mean"]
        wide = comb > 0.05 * abs(im["mean"])
        agree = abs(rel) <= 0.05 if wide else abs(d) <= comb
        verdict = ("agree" if agree else "DIFFER") + (" (5 % rule: interval too wide)" if wide else "")
        print("%-28s %11.5g +- %-7.2g %11.5g +- %-7.2g %+8.2f%% %7.2f%% %7.1f %7.1f  %s" % (
            name, im["mean"], im["half"], il["mean"], il["half"], 100 * rel, 100 * comb / abs(im["mean"]),
            im["sokal"]["tau"], il["sokal"]["tau"], verdict))
        result["quantities"][jname] = dict(
            millsim=dict(mean=im["mean"], half95=im["half"], tau_samples=im["sokal"]["tau"],
                         half95_sokal=im["sokal"]["half"], half95_batch=im["batch"]["half"]),
            liggghts=dict(mean=il["mean"], half95=il["half"], tau_samples=il["sokal"]["tau"],
                          half95_sokal=il["sokal"]["half"], half95_batch=il["batch"]["half"]),
            rel_diff=rel, combined_half95=comb, too_wide=wide, agree=agree)
    print("start (t = 0) E_k, E_r, E_p whole charge [J]: millsim %.6g %.6g %.6g; LIGGGHTS %.6g %.6g %.6g"
          % (ms["ek"][0], ms["er"][0], ms["ep"][0], lg["ek"][0], lg["er"][0], lg["ep"][0]))
    print("time series (whole charge): t, millsim E_k E_r E_p P | LIGGGHTS E_k E_r E_p P")
    for tt in (0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0):
        if tt > tend + 1e-9:
            break
        i = min(range(len(t)), key=lambda k: abs(t[k] - tt))
        j = min(range(len(lg_t)), key=lambda k: abs(lg_t[k] - tt))
        print("  %5.2f  %9.4g %9.4g %9.4g %9.4g | %9.4g %9.4g %9.4g %9.4g" % (
            t[i], ms["ek"][i], ms["er"][i], ms["ep"][i], ms["p"][i],
            lg["ek"][j], lg["er"][j], lg["ep"][j], lg["p"][j]))
    # speed
    if loop:
        secs, steps, atoms = loop
        print("LIGGGHTS driven phase: Loop time %.4g s for %d steps, %d atoms: %.4g particle-steps/s (1 core)"
              % (secs, steps, atoms, atoms * steps / secs))
    if a.millsim_log and os.path.exists(a.millsim_log):
        txt = open(a.millsim_log).read()
        w = re.search(r"wall time\s+([0-9.eE+-]+) s, ([0-9.eE+-]+) particle-steps/s", txt)
        st = re.search(r"steps\s+(\d+) \(settling ([0-9.]+) s, driven ([0-9.]+) s", txt)
        if w:
            print("millsim whole run (settling + driven): wall %s s, %s particle-steps/s (1 core)%s"
                  % (w.group(1), w.group(2), "; %s steps" % st.group(1) if st else ""))
            result["millsim_wall_s"] = float(w.group(1))
    if loop:
        result["liggghts_loop_s"], result["liggghts_steps"] = loop[0], loop[1]
    if a.json:
        json.dump(result, open(a.json, "w"), indent=1)
    if a.check:
        cm = check_metrics(t, ms, lg_t, lg, tend)
        result["check"] = dict(metrics=cm, tolerances=CHECK_TOL, t_check=CHECK_T)
        for key, v in cm.items():
            lo, hi = CHECK_TOL[key]
            print("check %-3s %+8.3f %%  (allowed %+.2f .. %+.2f %%)%s" % (key, 100 * v, 100 * lo, 100 * hi,
                                                                    "" if lo <= v <= hi else "  FAIL"))
            if not lo <= v <= hi:
                fails.append("%s %+.3f %% outside %+.2f .. %+.2f %%" % (key, 100 * v, 100 * lo, 100 * hi))
        if a.json:
            json.dump(result, open(a.json, "w"), indent=1)
        if fails:
            print("CI CHECK FAILED: " + "; ".join(fails))
            sys.exit(1)
        print("CI check passed")


if __name__ == "__main__":
    main()
