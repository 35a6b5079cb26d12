#!/usr/bin/python3
"""A real ParaView (Debian's pvpython, headless under an Xvfb this test
starts itself) opens a swim run and a drag run through run.xmf, with the
reader ParaView picks by default and with the legacy XDMF reader, and
scripts/paraview_state.py renders each: the grain points, body cells,
container walls and time steps must be what run.h5 holds, and the image must
not be blank. The same runs exported as VTK files (`sandfish export run.h5
run.pvd`) read through ParaView's PVD reader with the same counts.

    /usr/bin/python3 tests/cli/test_paraview.py SANDFISH SRC OUT
"""
import json
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

exe, src, out = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
failures = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def sandfish(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True,
                       env=dict(os.environ, OMP_NUM_THREADS="2"))
    if p.returncode != 0:
        sys.exit(f"sandfish {' '.join(args)} failed ({p.returncode}):\n{p.stderr[-2000:]}")


# A display: Xvfb on the first free number, waited for. -noreset: by default
# Xvfb resets itself each time its last client disconnects, and a pvpython that
# connects while it does gets no display ("bad X server connection", then
# abort). Each pvpython here is the only client, so without -noreset each races
# the reset the one before it left (and, it seems, its own: the first pvpython
# on a fresh Xvfb aborted so once too). Of 40 back-to-back pvpython renders, 12
# and then 15 aborted so on the host of 2026-12-21 (two runs), 0 of 40 with -noreset.
display, xvfb = None, None
for n in range(91, 120):
    if os.path.exists(f"/tmp/.X11-unix/X{n}") or os.path.exists(f"/tmp/.X{n}-lock"):
        continue
    xvfb = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "1600x1000x24", "-nolisten", "tcp",
                             "-noreset"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(100):
        if os.path.exists(f"/tmp/.X11-unix/X{n}"):
            display = f":{n}"
            break
        if xvfb.poll() is not None:
            break
        time.sleep(0.1)
    if display:
        break
if not display:
    sys.exit("could not start Xvfb")

def pvpython(args):
    """pvpython under the display. Should its window probe (vtkXOpenGLRenderWindow::
    CreateAWindow, before any file is read) still find no X server, that abort and
    only that is retried, after a pause, at most twice, and said so: it is the
    display's failure, not the file's. Anything else is returned at once."""
    for attempt in range(3):
        p = subprocess.run(["pvpython", *args], capture_output=True, text=True, timeout=600,
                           env=dict(os.environ, DISPLAY=display))
        if p.returncode != -6 or "bad X server connection" not in p.stderr:
            return p
        alive = "running" if xvfb.poll() is None else f"exited ({xvfb.returncode})"
        print(f"note: pvpython found no X server at {display}, Xvfb {alive} "
              f"(try {attempt + 1} of 3)")
        if attempt < 2:
            time.sleep(2)
    return p


def vtk_errors(stderr):
    """VTK's own error lines (ERR| or FATL|, which come before a stack trace that
    would hide them), then the end of stderr (a Python traceback)."""
    lines = [ln for ln in stderr.splitlines() if "ERR|" in ln or "FATL|" in ln]
    return "\n".join(lines[:4] + ["..."]) + "\n" + stderr[-800:]


try:
    bed = f"{out}/bed"
    sandfish("run", f"{src}/tests/golden/bed.yaml", "-o", bed, "-q")
    swim, drag = f"{out}/swim", f"{out}/drag"
    sandfish("run", f"{src}/tests/golden/swim.yaml", "-o", swim, "-q", "--set", f"bed.file={bed}/bed.h5",
             "--set", "time.duration=0.03", "--set", "output.snapshot_interval=0.01")
    sandfish("run", f"{src}/scenes/drag_rod.yaml", "-o", drag, "-q", "--set", f"bed.file={bed}/bed.h5",
             "--set", "drag.scale=0.0005", "--set", "drag.position=[0.05,0.025,0]",
             "--set", "drag.depth=0.015", "--set", "time.impact_speed=0.5",
             "--set", "time.steps_per_contact=25", "--set", "drag.active_margin=0.02",
             "--set", "time.duration=0.03", "--set", "drag.start_time=0.01",
             "--set", "output.snapshot_interval=0.01")
    for run, body in ((swim, "swimmer"), (drag, "rod")):
        with h5py.File(f"{run}/run.h5", "r") as f:
            n = f["particles/grains/radius"].shape[0]
            steps = f["particles/grains/position/step"].shape[0]
            tri = f[f"visual/{body}/triangles"].shape[0]
            segs = f[f"particles/{body}/orientation/value"].shape[1]
            q = f[f"particles/{body}/orientation/value"][()]
            expect(np.allclose(np.linalg.norm(q, axis=-1), 1, atol=1e-12),
                   f"{body}: orientations are unit quaternions ({segs} segments)")
        for reader in ("default", "legacy"):
            report, png = f"{run}/{reader}.json", f"{run}/{reader}.png"
            p = pvpython([f"{src}/scripts/paraview_state.py", run, "--reader", reader,
                          "--png", png, "--report", report, "--size", "800", "500"])
            if p.returncode != 0 or not os.path.exists(report):
                expect(False, f"{body}/{reader}: pvpython ran ({p.returncode}): {vtk_errors(p.stderr)}")
                continue
            r = json.load(open(report))
            expect(r["grain_points"] == n, f"{body}/{reader}: {r['grain_points']} grain points, run.h5 has {n}")
            expect(r["body_cells"] == tri, f"{body}/{reader}: {r['body_cells']} body cells, run.h5 has {tri}")
            expect(r["wall_cells"] == 5, f"{body}/{reader}: the container's 5 walls")
            expect(r["times"] == steps, f"{body}/{reader}: {r['times']} time steps, run.h5 has {steps}")
            import matplotlib.image as mpimg
            img = mpimg.imread(png)[..., :3]
            drawn = np.mean(np.any(np.abs(img - 1.0) > 0.05, axis=-1))  # not the white background
            expect(drawn > 0.05 and img.std() > 0.05,
                   f"{body}/{reader}: the image is not blank ({100 * drawn:.0f}% of pixels drawn)")
    # VTK files (sandfish export run.h5 run.pvd) through ParaView's PVD reader.
    counter = f"{out}/count_pvd.py"
    open(counter, "w").write(
        "import json, sys\n"
        "from paraview.simple import PVDReader\n"
        "from paraview import servermanager\n"
        "r = PVDReader(FileName=sys.argv[1])\n"
        "times = list(r.TimestepValues)\n"
        "r.UpdatePipeline(times[-1])\n"
        "d = servermanager.Fetch(r)\n"
        "blocks = [d.GetBlock(i) for i in range(d.GetNumberOfBlocks())]\n"
        "json.dump({'times': len(times), 'points': [b.GetNumberOfPoints() for b in blocks],\n"
        "           'cells': [b.GetNumberOfCells() for b in blocks]}, open(sys.argv[2], 'w'))\n")
    for run, body in ((swim, "swimmer"), (drag, "rod")):
        p = subprocess.run([exe, "export", f"{run}/run.h5", f"{run}/run.pvd"], capture_output=True,
                           text=True)
        expect(p.returncode == 0, f"{body}: sandfish export run.h5 run.pvd ({p.stdout.strip()})")
        p = pvpython([counter, f"{run}/run.pvd", f"{run}/pvd.json"])
        if p.returncode != 0:
            expect(False, f"{body}/pvd: pvpython ran ({p.returncode}): {vtk_errors(p.stderr)}")
            continue
        r = json.load(open(f"{run}/pvd.json"))
        with h5py.File(f"{run}/run.h5", "r") as f:
            n = f["particles/grains/radius"].shape[0]
            steps = f["particles/grains/position/step"].shape[0]
            tri = f[f"visual/{body}/triangles"].shape[0]
            verts = f[f"visual/{body}/vertices/value"].shape[1]
        expect(r["times"] == steps, f"{body}/pvd: {r['times']} time steps, run.h5 has {steps}")
        expect(r["points"] == [n, verts, 8] and r["cells"] == [n, tri, 5],
               f"{body}/pvd: blocks of {r['points']} points and {r['cells']} cells: grains "
               f"{n}, body {verts} vertices and {tri} triangles, container 8 corners, 5 walls")
finally:
    xvfb.terminate()
    xvfb.wait()

print(f"{0 if failures else 1} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
