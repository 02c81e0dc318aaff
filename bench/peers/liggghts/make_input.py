#!/usr/bin/python3
"""Write a LIGGGHTS 3.8 input for the millsim scene, starting from a millsim run's
state at the drive start (sample 0 of /time, t = 0).

    make_input.py SCENE.toml RUN.h5 OUTDIR --duration S [--output-interval S] [--rolling] [--track NAME]

Writes OUTDIR/in.mill, OUTDIR/start.data (positions, velocities, spins at t = 0),
OUTDIR/<part>.stl (ASCII copies of the scene's binary STL meshes) and
OUTDIR/setup.json (what was derived: types, masses, gammas, steps).
Standard library only (Debian /usr/bin/python3 >= 3.11 for tomllib); the run file is
read through h5dump (h5text.py).
"""
import argparse
import json
import math
import os
import struct
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import h5text  # noqa: E402


EXTENT = [0.0, float("inf"), -float("inf")]   # max radius from the z axis, z min, z max of the meshes


def stl_to_ascii(src, dst, name):
    data = open(src, "rb").read()
    n = struct.unpack_from("<I", data, 80)[0]
    if 84 + 50 * n != len(data):
        raise SystemExit("%s: not a binary STL (size mismatch)" % src)
    with open(dst, "w") as f:
        f.write("solid %s\n" % name)
        for i in range(n):
            v = struct.unpack_from("<12f", data, 84 + 50 * i)
            for k in range(3):
                x, y, z = v[3 + 3 * k:6 + 3 * k]
                EXTENT[0] = max(EXTENT[0], (x * x + y * y) ** 0.5)
                EXTENT[1] = min(EXTENT[1], z)
                EXTENT[2] = max(EXTENT[2], z)
        for i in range(n):
            v = struct.unpack_from("<12f", data, 84 + 50 * i)
            f.write(" facet normal %.9g %.9g %.9g\n  outer loop\n" % v[0:3])
            for k in range(3):
                f.write("   vertex %.9g %.9g %.9g\n" % v[3 + 3 * k:6 + 3 * k])
            f.write("  endloop\n endfacet\n")
        f.write("endsolid %s\n" % name)
    return n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("run")
    ap.add_argument("outdir")
    ap.add_argument("--duration", type=float, required=True, help="s driven")
    ap.add_argument("--output-interval", type=float, default=None,
                    help="s between thermo rows (default: the run's own output spacing)")
    ap.add_argument("--skin", type=float, default=0.005)
    ap.add_argument("--rolling", action="store_true",
                    help="rolling_friction cdt, coefficientRollingFriction = --mu-r unless the scene gives rolling_friction")
    ap.add_argument("--mu-r", type=float, default=0.0, help="rolling friction for pairs whose scene entry has none")
    ap.add_argument("--track", default="",
                    help="dump this instrumented body (name, as in /bodies/name) to track.dump")
    ap.add_argument("--track-every", type=int, default=10, help="steps between track.dump rows")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    scene = tomllib.load(open(a.scene, "rb"))
    sdir = os.path.dirname(os.path.abspath(a.scene))

    # --- run file: dt, drive, bodies at t = 0
    dt = h5text.attribute(a.run, "/dt")[0]
    omega = h5text.attribute(a.run, "/mill/omega_steady")[0]
    t0 = h5text.dataset(a.run, "/time", [0], [1])[0]
    if abs(t0) > 1e-12:
        raise SystemExit("sample 0 of /time is %g, not the drive start" % t0)
    mass = h5text.dataset(a.run, "/bodies/mass")
    radius = h5text.dataset(a.run, "/bodies/radius")
    shapes = h5text.strings(a.run, "/bodies/shape")
    mats = h5text.strings(a.run, "/bodies/material")
    N = len(mass)
    if any(s != "sphere" for s in shapes):
        raise SystemExit("only spheres are supported (LIGGGHTS side)")
    pos = h5text.dataset(a.run, "/bodies/position", [0, 0, 0], [1, N, 3])
    vel = h5text.dataset(a.run, "/bodies/velocity", [0, 0, 0], [1, N, 3])
    ang = h5text.dataset(a.run, "/bodies/angular_velocity", [0, 0, 0], [1, N, 3])
    assert len(pos) == 3 * N and len(vel) == 3 * N and len(ang) == 3 * N

    # --- atom types: one per (material, mass, radius) body group, then one per mesh part
    groups = []
    for i in range(N):
        key = (mats[i], mass[i], radius[i])
        if key not in groups:
            groups.append(key)
    btype = [groups.index((mats[i], mass[i], radius[i])) + 1 for i in range(N)]
    parts = scene["mill"]["parts"]
    ntypes = len(groups) + len(parts)
    tmat = [g[0] for g in groups] + [p["material"] for p in parts]
    tmass = [g[1] for g in groups] + [None] * len(parts)   # None = wall (infinite mass)

    inter = {}
    for it in scene["interactions"]:
        inter[tuple(sorted(it["materials"]))] = it
    used = {}

    def law(i, j):
        it = inter.get(tuple(sorted((tmat[i], tmat[j]))))
        if it is None:
            return None
        mi, mj = tmass[i], tmass[j]
        if mi is None and mj is None:
            return None
        meff = mj if mi is None else mi if mj is None else mi * mj / (mi + mj)
        zn = it["damping_n"]
        zt = it.get("damping_t", zn)
        return dict(kn=it["kn"], kt=it["kt"], mu=it["friction"], mur=it.get("rolling_friction", a.mu_r), meff=meff,
                    gn=2 * zn * math.sqrt(meff * it["kn"]),
                    gt=2 * zt * math.sqrt(meff * it["kt"]))

    mats_kn, mats_kt, mats_gn, mats_gt, mats_mu, mats_mur = [], [], [], [], [], []
    for i in range(ntypes):
        for j in range(ntypes):
            L = law(i, j)
            if L is None:   # pair that cannot touch or has no entry: harmless filler
                L = dict(kn=1e4, kt=1e4, mu=0.0, mur=0.0, gn=0.0, gt=0.0, meff=None)
            else:
                used["%d-%d" % (i + 1, j + 1)] = L
            mats_kn.append(L["kn"]); mats_kt.append(L["kt"])
            mats_gn.append(L["gn"]); mats_gt.append(L["gt"]); mats_mu.append(L["mu"])
            mats_mur.append(L["mur"])

    # --- meshes
    meshes = []
    for p in parts:
        src = os.path.join(sdir, p["mesh"])
        dst = os.path.join(a.outdir, p["name"] + ".stl")
        ntri = stl_to_ascii(src, dst, p["name"])
        meshes.append((p["name"], p["name"] + ".stl", ntri))
    m = scene["mill"]
    if m.get("axis", "z") != "z" or m.get("scale", 1.0) != 1.0 or any(m.get("offset", [0, 0, 0])):
        raise SystemExit("mesh axis/scale/offset other than z/1/0 not supported here")
    R, Lm = m["radius"], m["length"]

    # --- data file
    dens = [mass[i] / (4.0 / 3.0 * math.pi * radius[i] ** 3) for i in range(N)]
    pad = 0.05
    rb = max(R, EXTENT[0]) + pad   # the meshes turn: the box holds their swept disc
    with open(os.path.join(a.outdir, "start.data"), "w") as f:
        f.write("millsim state at the drive start, %s\n\n" % os.path.basename(a.run))
        f.write("%d atoms\n%d atom types\n\n" % (N, ntypes))
        f.write("%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\n"
                % (-rb, rb, -rb, rb, min(0.0, EXTENT[1]) - pad, max(Lm, EXTENT[2]) + pad))
        f.write("Atoms\n\n")
        for i in range(N):
            f.write("%d %d %.17g %.17g %.17g %.17g %.17g\n" % (
                i + 1, btype[i], 2 * radius[i], dens[i], pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]))
        f.write("\nVelocities\n\n")
        for i in range(N):
            f.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % (
                i + 1, vel[3 * i], vel[3 * i + 1], vel[3 * i + 2], ang[3 * i], ang[3 * i + 1], ang[3 * i + 2]))

    if a.output_interval is None:
        t01 = h5text.dataset(a.run, "/time", [0], [2])
        a.output_interval = t01[1] - t01[0]
    nout = max(1, round(a.output_interval / dt))
    nsteps = round(a.duration / dt)
    period = 2 * math.pi / omega
    g = scene.get("simulation", {}).get("gravity", [0.0, -9.81, 0.0])
    gmag = math.sqrt(sum(x * x for x in g))
    y0 = -R
    fmt = lambda v: " ".join("%.10g" % x for x in v)
    L = []
    L.append("# LIGGGHTS 3.8 input written by bench/peers/liggghts/make_input.py")
    L.append("# scene %s, start state %s (t = 0, the drive start)" % (a.scene, a.run))
    L.append("atom_style granular\natom_modify map array\nboundary f f f\nnewton off")
    L.append("communicate single vel yes\nunits si\nprocessors 1 1 1")
    L.append("read_data start.data")
    L.append("neighbor %g bin\nneigh_modify delay 0" % a.skin)
    L.append("fix m1 all property/global kn peratomtypepair %d %s" % (ntypes, fmt(mats_kn)))
    L.append("fix m2 all property/global kt peratomtypepair %d %s" % (ntypes, fmt(mats_kt)))
    L.append("fix m3 all property/global gamman_abs peratomtypepair %d %s" % (ntypes, fmt(mats_gn)))
    L.append("fix m4 all property/global gammat_abs peratomtypepair %d %s" % (ntypes, fmt(mats_gt)))
    L.append("fix m5 all property/global coefficientFriction peratomtypepair %d %s" % (ntypes, fmt(mats_mu)))
    # gamman/gammat (relative) also declared in case the model asks for them; unused with absolute_damping on
    roll = " rolling_friction cdt" if a.rolling else ""
    if a.rolling:
        L.append("fix m6 all property/global coefficientRollingFriction peratomtypepair %d %s"
                 % (ntypes, fmt(mats_mur)))
    L.append("pair_style gran model hooke/stiffness tangential history%s absolute_damping on" % roll)
    L.append("pair_coeff * *")
    L.append("timestep %.17g" % dt)
    L.append("fix gravi all gravity %.10g vector %s" % (gmag, fmt([x / gmag for x in g])))
    names = []
    for k, (name, fn, ntri) in enumerate(meshes):
        L.append("fix %s all mesh/surface/stress file %s type %d curvature_tolerant yes reference_point 0. 0. 0."
                 % (name, fn, len(groups) + 1 + k))
        names.append(name)
    L.append("fix walls all wall/gran model hooke/stiffness tangential history%s "
             "mesh n_meshes %d meshes %s absolute_damping on" % (roll, len(names), " ".join(names)))
    for name in names:
        L.append("fix mv_%s all move/mesh mesh %s rotate origin 0. 0. 0. axis 0. 0. 1. period %.17g"
                 % (name, name, period))
    L.append("fix integr all nve/sphere")
    L.append("compute ke all ke\ncompute erot all erotate/sphere")
    L.append("variable pe atom mass*%.10g*(y-(%.10g))" % (gmag, y0))
    L.append("compute pe all reduce sum v_pe")
    # torque about z on each part, averaged over each output interval (millsim's /mill/torque is the mean too)
    tz = " ".join("f_%s[6]" % n for n in names)
    L.append("fix avt all ave/time 1 %d %d %s" % (nout, nout, tz))
    cols = " ".join("f_avt[%d]" % (k + 1) for k in range(len(names)))
    inst = " ".join("f_%s[%d]" % (n, c) for n in names for c in (1, 2, 3, 4, 5, 6))
    track_id = None
    if a.track:
        names_b = h5text.strings(a.run, "/bodies/name")
        if a.track not in names_b:
            raise SystemExit("no body named %s in %s" % (a.track, a.run))
        track_id = names_b.index(a.track) + 1
        # one atom's state every track_every steps (the first row is step 0 = t 0)
        L.append("group trk id %d" % track_id)
        L.append("dump trk trk custom %d track.dump id x y z vx vy vz omegax omegay omegaz" % a.track_every)
        L.append('dump_modify trk format "%d %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g"')
    L.append("thermo_style custom step time atoms c_ke c_erot c_pe %s %s" % (cols, inst))
    L.append("thermo_modify norm no lost ignore")
    L.append("thermo %d" % nout)
    L.append("run %d" % nsteps)
    open(os.path.join(a.outdir, "in.mill"), "w").write("\n".join(L) + "\n")

    setup = dict(dt=dt, omega=omega, period=period, nsteps=nsteps, nout=nout, N=N,
                 rolling=a.rolling, track=dict(name=a.track, id=track_id, every=a.track_every,
                                               mass=mass[track_id - 1], radius=radius[track_id - 1])
                 if track_id else None, mill_radius=R, gravity=gmag,
                 types={i + 1: tmat[i] for i in range(ntypes)},
                 type_mass={i + 1: tmass[i] for i in range(ntypes)},
                 body_groups=[dict(type=k + 1, material=g_[0], mass=g_[1], radius=g_[2],
                                   count=btype.count(k + 1),
                                   density=g_[1] / (4.0 / 3.0 * math.pi * g_[2] ** 3),
                                   solid_inertia=0.4 * g_[1] * g_[2] ** 2)
                              for k, g_ in enumerate(groups)],
                 meshes=[dict(name=n, type=len(groups) + 1 + k, triangles=t)
                         for k, (n, _f, t) in enumerate(meshes)],
                 pairs=used, total_mass=sum(mass), thermo_columns=
                 ["step", "time", "atoms", "ke", "erot", "pe"] + ["tz_avg_" + n for n in names] +
                 ["%s_%d" % (n, c) for n in names for c in (1, 2, 3, 4, 5, 6)])
    json.dump(setup, open(os.path.join(a.outdir, "setup.json"), "w"), indent=1)
    print("wrote %s: %d bodies, %d types, dt %.6g s, %d steps, period %.6g s"
          % (a.outdir, N, ntypes, dt, nsteps, period))


if __name__ == "__main__":
    main()
