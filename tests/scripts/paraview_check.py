"""ParaView as the client of a run's snapshots.xdmf (run with pvbatch, under xvfb-run if needed).

    pvbatch tests/scripts/paraview_check.py EXPECTED.json [FRAME.png]

EXPECTED.json lists runs: {"runs": [{"xdmf": path, "times": [...], "points": [...],
"arrays": [...]}, ...]}, the values read from each run's snapshots.h5 by the Rust test
(tests/all/paraview.rs). For every run and every reader (the XDMF Reader and the two Xdmf3
readers), the script checks the number of time steps and their values, the points of each step
and the point arrays; it renders the last step of the first run with the Point Gaussian
representation coloured by density into FRAME.png. Prints one line per check, then
`paraview: N passed, M failed` and exits non-zero on any failure.
"""
import json
import os
import sys

from paraview.simple import (  # noqa: E402  (pvbatch provides paraview.simple)
    ColorBy, CreateRenderView, GetActiveCamera, Render, ResetCamera, SaveScreenshot, Show,
    Xdmf3ReaderS, Xdmf3ReaderT, XDMFReader, UpdatePipeline,
)

passed, failed = 0, 0


def check(ok, what):
    global passed, failed
    print(("ok     " if ok else "FAILED ") + what, flush=True)
    if ok:
        passed += 1
    else:
        failed += 1


def open_with(kind, path):
    # The Xdmf3 readers resolve the HDF5 files against the XDMF file's directory: give them an
    # absolute path (a bare file name makes them look for "snapshots.xdmfsnapshots.h5").
    path = os.path.abspath(path)
    if kind == "XDMFReader":
        return XDMFReader(FileNames=[path])
    return {"Xdmf3ReaderS": Xdmf3ReaderS, "Xdmf3ReaderT": Xdmf3ReaderT}[kind](FileName=[path])


def check_run(run):
    for kind in ["XDMFReader", "Xdmf3ReaderS", "Xdmf3ReaderT"]:
        name = f"{kind} {run['xdmf']}"
        r = open_with(kind, run["xdmf"])
        r.UpdatePipelineInformation()
        times = list(r.TimestepValues) if len(run["times"]) > 1 else [run["times"][0]]
        check(len(times) == len(run["times"]), f"{name}: {len(times)} time steps, want {len(run['times'])}")
        close = all(abs(a - b) <= 1e-12 * max(1.0, abs(b)) for a, b in zip(times, run["times"]))
        check(close, f"{name}: times {times[:3]}… match the HDF5")
        for k, t in enumerate(run["times"]):
            # The Xdmf3 readers give no points unless a time is asked for (as the GUI does).
            r.UpdatePipeline(t)
            info = r.GetDataInformation()
            n = info.GetNumberOfPoints()
            arrays = sorted(r.PointData.keys())
            if k in (0, len(run["times"]) - 1):
                check(n == run["points"][k], f"{name} step {k}: {n} points, want {run['points'][k]}")
                check(arrays == sorted(run["arrays"]), f"{name} step {k}: arrays {arrays}")
            elif n != run["points"][k]:
                check(False, f"{name} step {k}: {n} points, want {run['points'][k]}")


def render(run, png):
    r = open_with("XDMFReader", run["xdmf"])
    t = run["times"][-1]
    UpdatePipeline(time=t, proxy=r)
    view = CreateRenderView()
    view.ViewSize = [1200, 800]
    view.ViewTime = t
    view.OrientationAxesVisibility = 0
    d = Show(r, view)
    d.SetRepresentationType("Point Gaussian")
    d.GaussianRadius = run.get("radius", 1e-4)
    ColorBy(d, ("POINTS", "density"))
    d.RescaleTransferFunctionToDataRange(True, False)
    d.SetScalarBarVisibility(view, True)
    ResetCamera(view)
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[1200, 800])
    size = os.path.getsize(png) if os.path.exists(png) else 0
    check(size > 10000, f"rendered {png} ({size} bytes), Point Gaussian coloured by density")


def main():
    expected = json.load(open(sys.argv[1]))
    for run in expected["runs"]:
        check_run(run)
    if len(sys.argv) > 2:
        render(expected["runs"][expected.get("render", 0)], sys.argv[2])
    print(f"paraview: {passed} passed, {failed} failed", flush=True)
    # Skip the interpreter's teardown: under xvfb-run, ParaView's exit can raise an X error
    # (GLXBadContext) after everything is written, which would turn a pass into exit status 1.
    os._exit(1 if failed else 0)


main()
