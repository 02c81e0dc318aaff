"""Read millsim HDF5 run files through the `h5dump` text output (Debian hdf5-tools).

Standard library only: no h5py. Each call runs
    h5dump -y -w 0 -d DATASET [-s START -c COUNT] RUN.h5      (or -a ATTRIBUTE)
and parses the numbers (or quoted strings) after "DATA {".
"""
import re
import subprocess

H5DUMP = "h5dump"
_NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf|nan)", re.I)


def _run(args):
    out = subprocess.run([H5DUMP, "-y", "-w", "0", "-m", "%.17g"] + args, check=True,
                         capture_output=True, text=True).stdout
    i = out.find("DATA {")
    if i < 0:
        raise RuntimeError("h5dump: no DATA in output of %s" % " ".join(args))
    body = out[i + len("DATA {"):]
    return body[:body.rfind("}", 0, body.rfind("}"))]


def dataset(path, ds, start=None, count=None):
    args = ["-d", ds]
    if start is not None:
        args += ["-s", ",".join(map(str, start)), "-c", ",".join(map(str, count))]
    return [float(x) for x in _NUM.findall(_run(args + [path]))]


def strings(path, ds):
    raw = re.findall(r'"((?:[^"\\]|\\.)*)"', _run(["-d", ds, path]))
    return [x.split("\\000")[0] for x in raw]   # fixed-length strings, NUL padded


def attribute(path, name):
    return [float(x) for x in _NUM.findall(_run(["-a", name, path]))]


def shape(path, ds):
    out = subprocess.run([H5DUMP, "-H", "-d", ds, path], check=True,
                         capture_output=True, text=True).stdout
    m = re.search(r"DATASPACE\s+SIMPLE\s*\{\s*\(([^)]*)\)", out)
    if m:
        return [int(x) for x in m.group(1).split(",")]
    return []
