#!/usr/bin/python3
"""The tracked ball as a lab-data folder (docs/lab-data-format.md), so that both codes'
series go through the same `millsim measure` / `millsim compare`.

    track_to_lab.py liggghts LIGGGHTS_DIR RUN.h5 OUT [--from S]
        LIGGGHTS_DIR/track.dump (one atom, every step: make_input.py --track NAME
        --track-every 1) -> OUT/meta.toml, gyro.csv, track.csv. The gyro and camera sample
        on the same steps as the millsim run's instruments (their spacing in steps is read
        from RUN.h5: gyro every 10 steps, camera every 329 at lab-3d's dt).
        gyro.csv holds LIGGGHTS' world-frame omega: for a solid sphere (isotropic inertia,
        what LIGGGHTS has) E_r = 1/2 I |w|^2 does not depend on the frame. track.csv: x, y
        of the centre (mill cross-section, origin on the axis, y up, x positive on the
        rising side for millsim's counter-clockwise turn seen from +z, as millsim writes it).
        --gyro-noise SD --gyro-range R --seed N: the gyro series through a gyro model (white
        noise, then saturation at +-R per axis, in LIGGGHTS' world frame: it has no
        orientations), so the folder reads like an instrument's and not like the truth.
        OUT/torque.csv: the motor's torque per part and in all, minus the charge's torque about
        the axis on each mesh (log.liggghts' tz_avg_PART, the same sign as millsim's /mill/torque).
    track_to_lab.py trim IN OUT --from S
        copies a lab folder (e.g. from millsim export-lab) keeping rows with t >= S.
Rows with t < S are left out of both (the spin-up).
"""
import argparse
import json
import os
import random
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import h5text  # noqa: E402


def read_dump(path):
    """[(step, [id x y z vx vy vz wx wy wz])] for a one-atom custom dump."""
    out = []
    with open(path) as f:
        it = iter(f)
        for line in it:
            if line.startswith("ITEM: TIMESTEP"):
                step = int(next(it))
            elif line.startswith("ITEM: ATOMS"):
                out.append((step, [float(x) for x in next(it).split()]))
    return out


def spacing(run, ds, dt):
    t = h5text.dataset(run, ds, [0], [2])
    return max(1, round((t[1] - t[0]) / dt))


def liggghts(a):
    setup = json.load(open(os.path.join(a.dir, "setup.json")))
    tr = setup["track"]
    dt = setup["dt"]
    name = tr["name"]
    g_every = spacing(a.run, "/instruments/%s/gyro/time" % name, dt)
    c_every = spacing(a.run, "/instruments/%s/camera/time" % name, dt)
    rows = read_dump(os.path.join(a.dir, "track.dump"))
    if tr["every"] != 1 and (g_every % tr["every"] or c_every % tr["every"]):
        raise SystemExit("dump every %d steps does not hit the gyro (%d) and camera (%d) steps"
                         % (tr["every"], g_every, c_every))
    os.makedirs(a.out, exist_ok=True)
    m, r = tr["mass"], tr["radius"]
    inertia = 0.4 * m * r * r
    with open(os.path.join(a.out, "meta.toml"), "w") as f:
        f.write("# LIGGGHTS 3.8 track of %s (%s), written by bench/peers/liggghts/track_to_lab.py\n"
                % (name, a.dir))
        f.write('body = "%s"\nmass = %.17g\n' % (name, m))
        f.write("inertia = [[%.17g, 0.0, 0.0], [0.0, %.17g, 0.0], [0.0, 0.0, %.17g]]\n"
                % (inertia, inertia, inertia))
        f.write("mill_radius = %.17g\n" % setup["mill_radius"])
        f.write("mill_speed_percent = %.17g\n" % a.speed_percent)
        f.write("lifters = %d\n" % a.lifters)
        f.write("camera_rate = %.17g\n" % (1.0 / (c_every * dt)))
    ng = nc = 0
    rng = random.Random(a.seed)

    def gyro(w):
        if a.gyro_noise > 0:
            w = [x + rng.gauss(0.0, a.gyro_noise) for x in w]
        if a.gyro_range > 0:
            w = [max(-a.gyro_range, min(a.gyro_range, x)) for x in w]
        return w
    with open(os.path.join(a.out, "gyro.csv"), "w") as fg, open(os.path.join(a.out, "track.csv"), "w") as fc:
        fg.write("t,wx,wy,wz\n")
        fc.write("t,x,y\n")
        for step, v in rows:
            t = step * dt
            if t < a.start - 1e-9:
                continue
            if step % g_every == 0:
                w = gyro([v[7], v[8], v[9]])
                fg.write("%.17g,%.10g,%.10g,%.10g\n" % (t, w[0], w[1], w[2]))
                ng += 1
            if step % c_every == 0:
                fc.write("%.17g,%.10g,%.10g\n" % (t, v[1], v[2]))
                nc += 1
    nt = 0
    if os.path.exists(os.path.join(a.dir, "log.liggghts")):
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from summarize import read_liggghts  # noqa: E402
        _setup, rows, _loop = read_liggghts(a.dir)
        parts = [m["name"] for m in setup["meshes"]]
        with open(os.path.join(a.out, "torque.csv"), "w") as ft:
            ft.write("t,torque," + ",".join("torque_" + n for n in parts) + "\n")
            for r in rows:
                if r["time"] < a.start - 1e-9 or r["step"] == 0:
                    continue   # step 0: the average over no interval
                tz = [-r["tz_avg_" + n] for n in parts]
                ft.write("%.17g,%.10g,%s\n" % (r["time"], sum(tz), ",".join("%.10g" % x for x in tz)))
                nt += 1
    print("track_to_lab: %s -> %s: %d gyro, %d camera, %d torque samples from t = %g s"
          % (a.dir, a.out, ng, nc, nt, a.start))


def trim(a):
    os.makedirs(a.out, exist_ok=True)
    for fn in sorted(os.listdir(a.dir)):
        src = os.path.join(a.dir, fn)
        if fn == "meta.toml":
            shutil.copy(src, os.path.join(a.out, fn))
        elif fn.endswith(".csv"):
            with open(src) as f, open(os.path.join(a.out, fn), "w") as g:
                head = None
                kept = 0
                for line in f:
                    if line.lstrip().startswith("#") or not line.strip():
                        continue
                    if head is None:
                        head = line
                        g.write(line)
                        continue
                    if float(line.split(",", 1)[0]) >= a.start - 1e-9:
                        g.write(line)
                        kept += 1
            if kept < 2:
                os.remove(os.path.join(a.out, fn))
    print("track_to_lab: %s -> %s: rows with t >= %g s" % (a.dir, a.out, a.start))


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("liggghts")
    p.add_argument("dir")
    p.add_argument("run")
    p.add_argument("out")
    p.add_argument("--from", dest="start", type=float, default=0.0)
    p.add_argument("--speed-percent", type=float, default=60.0)
    p.add_argument("--lifters", type=int, default=12)
    p.add_argument("--gyro-noise", type=float, default=0.0)
    p.add_argument("--gyro-range", type=float, default=0.0)
    p.add_argument("--seed", type=int, default=1)
    q = sub.add_parser("trim")
    q.add_argument("dir")
    q.add_argument("out")
    q.add_argument("--from", dest="start", type=float, default=0.0)
    a = ap.parse_args()
    (liggghts if a.cmd == "liggghts" else trim)(a)


if __name__ == "__main__":
    main()
