#!/usr/bin/python3
"""Reads an .xmf with ParaView's "XDMF Reader" (VTK's vtkXdmfReader, XDMF 2, from
Debian's python3-paraview) and prints what tests/test_xdmf.cpp checks against
the HDF5 file.

usage: /usr/bin/python3 tests/read_xdmf.py FILE.xmf TIME_INDEX POINT_INDEX

Output, one line per block and reader at the time step TIME_INDEX:
  READER BLOCK time T points N point X Y Z [array NAME C V0 ...]
Exit status 3 when the readers are missing (Debian package python3-paraview).
"""
import sys

try:
    from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
except ImportError as e:
    print(f"read_xdmf.py: no XDMF reader ({e}); install python3-paraview", file=sys.stderr)
    sys.exit(3)


def leaves(data, name="root"):
    """(name, dataset) for every non-composite block."""
    if data is None:
        return
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            block_name = it.GetCurrentMetaData().Get(data.NAME()) if it.HasCurrentMetaData() else None
            yield block_name or name, it.GetCurrentDataObject()
            it.GoToNextItem()
    else:
        yield name, data


def report(label, reader, path, k, i):
    reader.SetFileName(path)
    reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    times = info.Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS()) or [0.0]
    t = times[k]
    reader.UpdateTimeStep(t)
    print(f"{label} steps {len(times)}")
    for name, block in leaves(reader.GetOutputDataObject(0)):
        n = block.GetNumberOfPoints()
        line = f"{label} {name} time {t!r} points {n}"
        if n > i:
            x, y, z = block.GetPoint(i)
            line += f" point {x!r} {y!r} {z!r}"
            pd = block.GetPointData()
            for a in range(pd.GetNumberOfArrays()):
                arr = pd.GetArray(a)
                values = [arr.GetComponent(i, c) for c in range(arr.GetNumberOfComponents())]
                line += f" array {arr.GetName()} {len(values)} " + " ".join(repr(v) for v in values)
        print(line)


def main():
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    path, k, i = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    report("xdmf2", vtkXdmfReader(), path, k, i)
    return 0


if __name__ == "__main__":
    sys.exit(main())
