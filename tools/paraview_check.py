"""Opens a revsph XDMF series in ParaView's own reader and prints, for every
time step, the particle count and the range of each field. Run with
pvbatch (Debian's paraview package):

    pvbatch tools/paraview_check.py OUTPUT/CASE.xmf
"""
import sys

from paraview import simple  # noqa: E402 (pvbatch provides it)

path = sys.argv[1]
reader = simple.Xdmf3ReaderS(FileName=[path])
times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
print(f"{path}: {len(times)} time steps, point arrays {list(reader.PointData.keys())}")
for time in times:
    reader.UpdatePipeline(time)
    data = simple.servermanager.Fetch(reader)
    ranges = {name: reader.PointData[name].GetRange(-1 if reader.PointData[name].GetNumberOfComponents() > 1 else 0)
              for name in reader.PointData.keys()}
    text = ", ".join(f"{k} {v[0]:.4g}..{v[1]:.4g}" for k, v in ranges.items())
    print(f"t = {time:.6g} s: {data.GetNumberOfPoints()} particles; {text}")
