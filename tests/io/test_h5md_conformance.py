#!/usr/bin/python3
"""Every HDF5 file a bed, a swim and a drag run write (run.h5, bed.h5, a
checkpoint) checked against the rules of H5MD 1.1 (https://nongnu.org/h5md/,
"H5MD specification" and its units module), written here from the
specification's text, not from sandfish's writer:

  - the root holds a group `h5md` with an integer attribute `version` of two
    elements, (1, 1);
  - `h5md/author` and `h5md/creator` are groups with a string attribute
    `name`; `creator` also has a string `version`;
  - a group `particles` holds particles groups; each has a `box` group with
    an integer attribute `dimension` and a string array `boundary` of that
    length, each "periodic" or "none", and, for "none", `edges` optional;
  - a time-dependent element is a group with datasets `step` (integers) and
    `time` (reals) of one dimension, or scalars, and `value` whose first
    dimension is the number of samples; `step` strictly increases;
  - a time-independent element is a dataset;
  - `observables` holds elements (time-dependent groups or datasets), and
    subgroups of elements;
  - with the units module (`h5md/modules/units`, `version` (1, 0), a
    `system` attribute), every `unit` attribute is a variable-length string
    in the unit grammar: an optional number, then unit symbols separated by
    single spaces, each with an optional signed integer power ("m s-1",
    "kg m+2 s-1"); a bare power without a sign ("m2") is not in the grammar;
  - the author name is not a placeholder.

    /usr/bin/python3 tests/io/test_h5md_conformance.py SANDFISH SRC OUT
"""
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

exe, src, out = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
problems = []
UNIT = re.compile(r"^([0-9.eE+-]+ )?[A-Za-z]+([+-][0-9]+)?( [A-Za-z]+([+-][0-9]+)?)*$")


def bad(path, what):
    problems.append(f"{path}: {what}")


def is_vlen_string(attr_id):
    t = attr_id.get_type()
    return isinstance(t, h5py.h5t.TypeStringID) and t.is_variable_str()


def check_units(f, path):
    def visit(name, obj):
        if "unit" in obj.attrs:
            aid = h5py.h5a.open(obj.id, b"unit")
            v = obj.attrs["unit"]
            v = v.decode() if isinstance(v, bytes) else str(v)
            if not is_vlen_string(aid):
                bad(f"{path}:/{name}", "unit attribute is not a variable-length string")
            if v and not UNIT.match(v):
                bad(f"{path}:/{name}", f"unit '{v}' is not in the unit grammar")
    f.visititems(visit)


def check_element(f, path, name):
    obj = f[name]
    if isinstance(obj, h5py.Dataset):
        return  # time-independent
    keys = set(obj.keys())
    if {"step", "time", "value"} <= keys:
        step, time, value = obj["step"], obj["time"], obj["value"]
        if step.dtype.kind not in "iu":
            bad(f"{path}:/{name}", "step is not integer")
        if time.dtype.kind != "f":
            bad(f"{path}:/{name}", "time is not real")
        if step.shape != () and (step.ndim != 1 or step.shape[0] != value.shape[0]):
            bad(f"{path}:/{name}", f"step {step.shape} does not match value {value.shape}")
        if time.shape != () and (time.ndim != 1 or time.shape[0] != value.shape[0]):
            bad(f"{path}:/{name}", f"time {time.shape} does not match value {value.shape}")
        if step.shape != () and step.shape[0] > 1 and not np.all(np.diff(step[()]) > 0):
            bad(f"{path}:/{name}", "step does not increase")
        return
    return "group"


def check(path):
    with h5py.File(path, "r") as f:
        if "h5md" not in f:
            return bad(path, "no /h5md group")
        v = f["h5md"].attrs.get("version")
        if v is None or list(np.asarray(v)) != [1, 1] or np.asarray(v).dtype.kind not in "iu":
            bad(path, f"/h5md version is {v}, not the integers (1, 1)")
        for g, attrs in (("author", ["name"]), ("creator", ["name", "version"])):
            if f"h5md/{g}" not in f:
                bad(path, f"no /h5md/{g}")
                continue
            for a in attrs:
                if a not in f[f"h5md/{g}"].attrs:
                    bad(path, f"/h5md/{g} has no {a}")
        name = f["h5md/author"].attrs.get("name", b"")
        name = name.decode() if isinstance(name, bytes) else str(name)
        if name in ("", "sandfish user"):
            bad(path, f"author '{name}' is a placeholder")
        if "h5md/modules/units" in f:
            u = f["h5md/modules/units"]
            if list(np.asarray(u.attrs.get("version", []))) != [1, 0]:
                bad(path, "units module version is not (1, 0)")
            if "system" not in u.attrs or not is_vlen_string(h5py.h5a.open(u.id, b"system")):
                bad(path, "units module 'system' is not a variable-length string")
            check_units(f, path)
        if "particles" in f:
            for pg in f["particles"]:
                g = f[f"particles/{pg}"]
                if "box" not in g:
                    bad(path, f"/particles/{pg} has no box")
                    continue
                box = g["box"]
                dim = box.attrs.get("dimension")
                bnd = box.attrs.get("boundary")
                if dim is None or bnd is None or len(bnd) != int(dim):
                    bad(path, f"/particles/{pg}/box: dimension {dim}, boundary {bnd}")
                elif any((b.decode() if isinstance(b, bytes) else b) not in ("periodic", "none")
                         for b in bnd):
                    bad(path, f"/particles/{pg}/box boundary {bnd}")
                for e in g:
                    if e != "box":
                        check_element(f, path, f"particles/{pg}/{e}")
        if "observables" in f:
            def walk(name):
                if check_element(f, path, name) == "group":
                    for k in f[name]:
                        walk(f"{name}/{k}")
            for k in f["observables"]:
                walk(f"observables/{k}")
    print(f"checked {path}")


def sandfish(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True,
                       env=dict(os.environ, OMP_NUM_THREADS="2", SANDFISH_AUTHOR="H5MD Conformance"))
    if p.returncode not in (0, 130):
        sys.exit(f"sandfish {' '.join(args)} failed ({p.returncode}): {p.stderr[-2000:]}")


bed = f"{out}/bed"
sandfish("run", f"{src}/tests/golden/bed.yaml", "-o", bed, "-q")
swim, drag, stop = f"{out}/swim", f"{out}/drag", f"{out}/stopped"
sandfish("run", f"{src}/tests/golden/swim.yaml", "-o", swim, "-q", "--set", f"bed.file={bed}/bed.h5",
         "--set", "time.duration=0.02", "--set", "output.snapshot_interval=0.01")
drag_sets = ["--set", f"bed.file={bed}/bed.h5", "--set", "drag.scale=0.0005",
             "--set", "drag.position=[0.05,0.025,0]", "--set", "drag.depth=0.015",
             "--set", "time.impact_speed=0.5", "--set", "time.steps_per_contact=25",
             "--set", "time.duration=0.02", "--set", "drag.start_time=0.005",
             "--set", "output.snapshot_interval=0.01"]
sandfish("run", f"{src}/scenes/drag_rod.yaml", "-o", drag, "-q", *drag_sets)
sandfish("run", f"{src}/scenes/drag_rod.yaml", "-o", stop, "-q", *drag_sets, "--stop-after-step", "300")
for p in (f"{bed}/run.h5", f"{bed}/bed.h5", f"{swim}/run.h5", f"{drag}/run.h5",
          f"{stop}/checkpoint.h5"):
    check(p)
with h5py.File(f"{swim}/run.h5", "r") as f:
    name = f["h5md/author"].attrs["name"]
    if (name.decode() if isinstance(name, bytes) else name) != "H5MD Conformance":
        bad(swim, f"author '{name}' is not $SANDFISH_AUTHOR")
    for e in ("position", "orientation", "velocity", "force", "torque"):
        if f"particles/swimmer/{e}/value" not in f:
            bad(swim, f"no /particles/swimmer/{e}")

for p in problems:
    print("FAIL", p)
print(f"{0 if problems else 1} passed, {len(problems)} failed")
sys.exit(1 if problems else 0)
