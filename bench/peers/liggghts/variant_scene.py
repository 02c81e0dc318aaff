#!/usr/bin/python3
"""Write a variant of a scene file for the side-by-side runs (text edit of the TOML; the
original is not touched), with absolute mesh paths so the file can live anywhere.

    variant_scene.py SCENE.toml OUT.toml [--length L --mesh-dir DIR] [--balls N] [--no-instrumented]

--length L --mesh-dir DIR: the mill lengthened or shortened to L m along z, with the meshes
    that `millsim mill-mesh --length L --out DIR` wrote (the project's own generator, the
    lab-3d defaults otherwise: the same mesh then goes to both codes); the 30 % fill stays,
    so the ball count scales with L (as `millsim bench`'s "lab-3d xN" cases do).
--balls N: charge.count = N instead of the fill fraction.
--no-instrumented: drop the [[instrumented]] body and its sub-tables.
"""
import argparse
import os
import re

ap = argparse.ArgumentParser()
ap.add_argument("scene")
ap.add_argument("out")
ap.add_argument("--length", type=float)
ap.add_argument("--mesh-dir")
ap.add_argument("--balls", type=int)
ap.add_argument("--no-instrumented", action="store_true")
a = ap.parse_args()
sdir = os.path.dirname(os.path.abspath(a.scene))
out, section, skip = [], None, False
for line in open(a.scene):
    m = re.match(r"\s*\[\[?([^\]]+)\]\]?", line)
    if m:
        section = m.group(1).strip()
        skip = a.no_instrumented and (section == "instrumented" or section.startswith("instrumented."))
    if skip:
        continue
    mm = re.match(r'(\s*mesh\s*=\s*")([^"]+)(".*)', line)
    if mm and section == "mill.parts":
        path = mm.group(2)
        if a.mesh_dir:
            path = os.path.join(os.path.abspath(a.mesh_dir), os.path.basename(path))
        elif not os.path.isabs(path):
            path = os.path.normpath(os.path.join(sdir, path))
        line = mm.group(1) + path + mm.group(3) + "\n"
    if section == "mill" and a.length is not None and re.match(r"\s*length\s*=", line):
        line = "length = %.10g\n" % a.length
    if section == "charge" and a.balls is not None and re.match(r"\s*packing\s*=", line):
        continue
    if section == "charge" and a.balls is not None and re.match(r"\s*fill_fraction\s*=", line):
        line = "count = %d\n" % a.balls
    out.append(line)
open(a.out, "w").write("".join(out))
print("wrote %s" % a.out)
