#!/usr/bin/python3
"""Command-line behaviour: exit codes, `check`, `info`, and a run of the
falling-grains scene whose H5MD output h5py reads with the expected layout."""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

exe, src, out = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
failures = []


def run(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def expect(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


rc, _, err = run("check", f"{src}/tests/scenes/bad/unknown_key.yaml")
expect(rc == 65 and "did you mean 'duration'" in err, f"scene error exits 65 ({rc}: {err})")
rc, _, _ = run("run")
expect(rc == 64, f"missing argument exits 64 ({rc})")
rc, _, _ = run("frobnicate")
expect(rc == 64, f"unknown subcommand exits 64 ({rc})")
rc, outp, _ = run("info")
expect(rc == 0 and "grains" in outp and "bed" in outp, "info lists scene kinds")
rc, outp, _ = run("check", f"{src}/scenes/falling_grains.yaml")
expect(rc == 0 and "valid" in outp and "density: 2470" in outp, "check prints resolved scene")
rc, _, err = run("run", f"{src}/scenes/falling_grains.yaml", "-o", "/proc/forbidden/x")
expect(rc == 74, f"unwritable output exits 74 ({rc}: {err})")

d = f"{out}/falling"
rc, outp, err = run("run", f"{src}/scenes/falling_grains.yaml", "-o", d, "--set", "time.duration=0.05")
expect(rc == 0, f"falling grains run ({rc}: {err})")
expect("Loop time of" in outp and "Pair" in outp, "closing summary with phases")
expect("\r" not in err, "no progress line when stderr is not a terminal")
with h5py.File(f"{d}/run.h5", "r") as f:
    expect(tuple(f["h5md"].attrs["version"]) == (1, 1), "h5md version")
    pos = f["particles/grains/position"]
    n = f["particles/grains/radius"].shape[0]
    expect(pos["value"].shape[1:] == (n, 3), "position samples are N x 3")
    expect(pos["step"].shape[0] == pos["time"].shape[0] == pos["value"].shape[0], "step/time/value")
    expect(pos["value"].attrs["unit"] in (b"m", "m"), "position unit")
    expect(f["particles/grains/position/value"].compression == "gzip", "deflate")
    expect(f["particles/grains/position/value"].shuffle, "shuffle")
    z = pos["value"][:, :, 2]
    expect(np.all(z > 0) and np.all(z < 0.03), "grains stay in the box")
    expect("time.duration=0.05" in f["parameters/command_line"][()].decode(), "command line stored")
    ke = f["observables/kinetic_energy/value"][:]
    expect(ke[0] == 0 and ke.max() > 0, "grains start at rest and fall")
    expect(f.attrs["sandfish_status"] in (b"complete", "complete"), "status complete")
with open(f"{d}/summary.json") as fh:
    s = json.load(fh)
expect(s["grains"] == 4, "summary grains")
xmf = open(f"{d}/run.xmf").read()
expect("run.h5:/xdmf/grains/position_0" in xmf and "Temporal" in xmf, "xdmf sidecar")
with h5py.File(f"{d}/run.h5", "r") as f:  # its views are the snapshots, not copies
    v = f["particles/grains/position/value"]
    expect(all(np.array_equal(f[f"xdmf/grains/position_{k}"][()], v[k]) for k in range(v.shape[0]))
           and f["xdmf/grains/position_0"].is_virtual, "xdmf views map the snapshots")

# --stop-after-step stops as Ctrl-C does (exit 130, a checkpoint, results
# left partial); --resume finishes the run, the same as an uninterrupted one.
r = f"{out}/resumed"
rc, _, err = run("run", f"{src}/scenes/falling_grains.yaml", "-o", r, "--set", "time.duration=0.05",
                 "--stop-after-step", "200")
expect(rc == 130, f"--stop-after-step exits 130 ({rc}: {err})")
expect(os.path.exists(f"{r}/checkpoint.h5") and os.path.exists(f"{r}/run.h5.partial")
       and not os.path.exists(f"{r}/summary.json"), "stopped: checkpoint and partial results")
rc, _, err = run("run", f"{src}/scenes/falling_grains.yaml", "-o", r, "--set", "time.duration=0.05",
                 "--resume")
expect(rc == 0 and not os.path.exists(f"{r}/checkpoint.h5"), f"resumed to the end ({rc}: {err})")
with h5py.File(f"{d}/run.h5", "r") as a, h5py.File(f"{r}/run.h5", "r") as b:
    for k in ("particles/grains/position/value", "observables/total_energy/value"):
        expect(np.array_equal(a[k][()], b[k][()]), f"resumed {k} equals the uninterrupted run's")

passed = 0 if failures else 1
print(f"{passed} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
