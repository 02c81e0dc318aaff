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
    print("%-34s %14s %14s %10s" % ("quantity", "millsim", "LIGGGHTS 3.8", "L/m - 1"))
    for key, name, scale in (("p", "mean power per kg [W/kg]", 1 / M),
                             ("ek", "mean E_k per ball [J]", 1 / N),
                             ("er", "mean E_r per ball [J]", 1 / N),
                             ("ep", "mean E_p per ball [J]", 1 / N)):
        print("%-34s %14.6g %14.6g %+10.3f" % (name, m[key] * scale, l[key] * scale, l[key] / m[key] - 1))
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


if __name__ == "__main__":
    main()
