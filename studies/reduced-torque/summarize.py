#!/usr/bin/python3
"""The reduced-torque study's table (docs/reduced-torque.md) from its sweep catalogues.

One row per run: the model and its strength, the mill speed, E_r as the lab's gyro reports
it (range and noise) and as the body spins (unclipped), then the other energies' means with
their decision intervals (correlated where there is one) and the power. Usage: summarize.py OUT  (OUT holds the sweeps 2d-scaled, 2d-constant, ...).
"""
import json
import os
import sqlite3
import sys


def interval(entry, which="mean"):
    ci = entry["correlated"][which + "_ci95"] if "correlated" in entry else entry[which + "_ci95"]
    return entry[which], ci[0], ci[1]


def fmt(v):
    return "%.4g [%.4g, %.4g]" % v


def main(out):
    print("| sweep | strength | speed % | E_r mean, gyro [J] | E_r mean, unclipped [J] | E_r sd, gyro [J] | E_k mean [J] | E_p mean [J] | power [W/kg] | model order | overlaps |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in ["2d-scaled", "2d-constant", "2d-epsd", "3d-scaled", "3d-constant"]:
        db = os.path.join(out, name, "catalogue.sqlite")
        if not os.path.exists(db):
            continue
        con = sqlite3.connect(db)
        keys = json.loads(con.execute("SELECT value FROM meta WHERE key = 'factor_keys'").fetchone()[0])
        rows = con.execute("SELECT p.vals, r.measure, r.model_order, r.overlaps, r.status FROM runs r "
                           "JOIN points p USING(point) ORDER BY r.run").fetchall()
        for vals, measure, order, overlaps, status in rows:
            v = dict(zip(keys, json.loads(vals)))
            strength = v.get("contact.alpha", v.get("interactions.*.rolling_friction", ""))
            speed = v.get("drive.speed_percent_critical", 38.0)
            if status != "done":
                print("| %s | %s | %s | %s | | | | | | | |" % (name, strength, speed, status))
                continue
            m = json.loads(measure)
            print("| %s | %s | %g | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                name, strength, speed, fmt(interval(m["E_r"])), fmt(interval(m["E_r_unclipped"])),
                fmt(interval(m["E_r"], "sd")),
                fmt(interval(m["E_k"])), fmt(interval(m["E_p"])), fmt(interval(m["p_W_per_kg"])),
                "" if order is None else order, "" if overlaps is None else overlaps))


if __name__ == "__main__":
    main(sys.argv[1])
