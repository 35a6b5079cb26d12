#!/usr/bin/python3
"""Hash the physics outputs of every shipped small scene, to prove that a
refactoring changed no bit of them.

Runs a fixed list of cases (the small shipped scenes, the regression bed
with each contact law, the regression swim, a swim with coupling substeps
and an active region, rod drag at a constant speed and oscillating, RFT
along a swim's kinematics) with one thread (--threads N: N; the hashes must be the same), then hashes each case:
  - every dataset of run.h5 and bed.h5 outside /h5md, /parameters and a bed
    file's /scene (those hold the version, the command line and the scene
    text, which lists every key, new ones included), byte for byte;
  - every number and string of summary.json outside `performance`,
    `sandfish_version` and `scene` (wall times, the build's version), with
    the work folder, this repository and a mesh's assets folder (the
    executable's own checkout) written as <work>, <repo> and <assets>, so
    that builds from two checkouts compare.
Prints one line per case and a combined hash; --check FILE compares with a
list written earlier by --write FILE and exits 1 on any difference, naming
the case and the first dataset or summary key that differs.

--paper-bed BED adds a paper-scale case, `paper_window`: 0.012 s of
scenes/swim_uniform.yaml in that bed (181k grains, the 2 cm active region,
the body swimming from the first step, a snapshot every 0.004 s; about
5,000 steps and 46 neighbour rebuilds, 15 s on 2 threads), where the
engine's threaded paths run at the size they are tuned for.

--diff RUN_A RUN_B runs nothing: it lists the datasets of the two run
folders' run.h5 (the ones the hashes cover) that differ, with the largest
difference and the largest value, counts those that are the same, and lists
the summary keys that differ (outside those the hashes skip).

    /usr/bin/python3 scripts/hash_outputs.py [--sandfish build/sandfish] [--work DIR] [--threads N]
                                             [--write FILE | --check FILE] [--only NAME ...]
                                             [--paper-bed runs/studies/paper/beds/base/seed1/bed.h5]
    /usr/bin/python3 scripts/hash_outputs.py --diff RUN_A RUN_B
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SKIP_SUMMARY = {"performance", "sandfish_version", "scene"}
ASSETS = re.compile(r'[^"]*/assets/')


def cases(work, paper_bed=None):
    bed = f"{work}/golden_bed/bed.h5"
    swim = ["bed.file=" + bed]
    drag = ["bed.file=" + bed, "drag.scale=0.0005", "drag.position=[0.05,0.025,0]",
            "drag.depth=0.015", "time.impact_speed=0.5", "time.steps_per_contact=25",
            "drag.active_margin=0.02"]
    return [
        ("falling_grains", "scenes/falling_grains.yaml", []),
        ("vacuum_uniform", "scenes/vacuum_uniform.yaml", []),
        ("vacuum_tapered", "scenes/vacuum_tapered.yaml", []),
        ("rft_uniform", "scenes/rft_uniform.yaml", []),
        ("rft_tapered", "scenes/rft_tapered.yaml", []),
        ("bed_demo", "scenes/bed_demo.yaml", []),
        ("golden_bed", "tests/golden/bed.yaml", []),
        # The law with memory and rolling resistance: its own paths in the
        # pair and wall kernels.
        ("golden_bed_mindlin", "tests/golden/bed.yaml",
         ["material.contact_law=hertz_mindlin", "material.rolling_friction=0.05"]),
        ("golden_swim", "tests/golden/swim.yaml", swim),
        ("swim_substeps_region", "tests/golden/swim.yaml",
         swim + ["swimmer.coupling_substeps=10", "swimmer.active_margin=0.02",
                 "time.duration=0.08"]),
        ("swim_tapered", "tests/golden/swim.yaml",
         swim + ["swimmer.body=tapered", "time.duration=0.08"]),
        ("rft_along", "scenes/rft_along_uniform.yaml",
         [f"rft.kinematics={work}/golden_swim/run.h5", "swimmer.scale=0.0005",
          "swimmer.mass=0.00175", "swimmer.frequency=8"]),
        ("drag_constant", "scenes/drag_rod.yaml", drag + ["time.duration=0.08"]),
        ("drag_oscillate", "scenes/drag_oscillate.yaml",
         drag + ["drag.amplitude=0.004", "drag.frequency=8", "time.duration=0.1"]),
    ] + ([("paper_window", "scenes/swim_uniform.yaml",
           ["bed.file=" + os.path.abspath(paper_bed), "time.duration=0.012",
            "swimmer.actuation_start=0", "output.snapshot_interval=0.004"])] if paper_bed else [])


def hash_h5(path, h):
    import h5py
    import numpy as np

    names = []
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
        for n in sorted(names):
            if n.startswith(("h5md", "parameters")) or n == "scene":
                continue
            d = f[n][()]
            h.update(n.encode())
            h.update(np.ascontiguousarray(d).tobytes() if isinstance(d, np.ndarray) else repr(d).encode())
    return sorted(n for n in names if not n.startswith(("h5md", "parameters")) and n != "scene")


def diff_runs(a, b):
    """Print what differs between run folders a and b (run.h5 and summary)."""
    import h5py
    import numpy as np

    same = 0
    with h5py.File(f"{a}/run.h5", "r") as fa, h5py.File(f"{b}/run.h5", "r") as fb:
        names = []
        fa.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
        for n in sorted(names):
            if n.startswith(("h5md", "parameters")) or n == "scene":
                continue
            if n not in fb:
                print(f"only in {a}: {n}")
                continue
            x, y = fa[n][()], fb[n][()]
            if isinstance(x, np.ndarray) and x.dtype.kind == "f" and np.shape(x) == np.shape(y):
                if np.array_equal(x, y, equal_nan=True):
                    same += 1
                else:
                    print(f"dataset {n}: largest difference {np.nanmax(np.abs(x - y)):.3g}, "
                          f"largest value {np.nanmax(np.abs(x)):.3g}")
            elif np.array_equal(x, y):
                same += 1
            else:
                print(f"dataset {n}: differs")
    print(f"{same} datasets the same")
    sa, sb = dict(flatten(sf.read_summary(a))), dict(flatten(sf.read_summary(b)))
    for k in sorted(set(sa) | set(sb)):
        if sa.get(k) != sb.get(k) and not k.startswith("output."):
            print(f"summary {k}: {sa.get(k)} / {sb.get(k)}")


def flatten(x, prefix=""):
    if isinstance(x, dict):
        for k in sorted(x):
            if prefix == "" and k in SKIP_SUMMARY:
                continue
            yield from flatten(x[k], f"{prefix}{k}.")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from flatten(v, f"{prefix}{i}.")
    else:
        yield prefix.rstrip("."), json.dumps(x)


def case_hashes(out, work):
    """{part: hash} for one run folder: each HDF5 file's datasets and the summary
    (the work folder's path and the repository's, which the summary may name,
    written as <work> and <repo>; a mesh's folder, which is the executable's own
    source tree's assets/ and so another checkout's for a build from one, as
    <assets>: the file's name stays, and its triangles are in run.h5)."""
    parts = {}
    for f in ("run.h5", "bed.h5"):
        p = os.path.join(out, f)
        if os.path.exists(p):
            h = hashlib.sha256()
            hash_h5(p, h)
            parts[f] = h.hexdigest()[:16]
    h = hashlib.sha256()
    for k, v in flatten(sf.read_summary(out)):
        v = ASSETS.sub("<assets>/", v.replace(work, "<work>").replace(REPO, "<repo>"))
        h.update(f"{k}={v}\n".encode())
    parts["summary"] = h.hexdigest()[:16]
    return parts


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sandfish", default=None)
    ap.add_argument("--work", default="runs/hash")
    ap.add_argument("--write")
    ap.add_argument("--check")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--paper-bed", help="a paper-scale bed.h5: adds the case paper_window")
    ap.add_argument("--threads", type=int, default=1,
                    help="threads per run (the hashes must not depend on it)")
    ap.add_argument("--diff", nargs=2, metavar=("RUN_A", "RUN_B"),
                    help="list what differs between two run folders; runs nothing")
    a = ap.parse_args()
    if a.diff:
        diff_runs(*a.diff)
        return
    work = os.path.abspath(a.work)
    result = {}
    only = set(a.only or [])
    # The cases that run in the regression bed need it, and RFT-along the swim.
    if only & {"golden_swim", "swim_substeps_region", "swim_tapered", "rft_along", "drag_constant",
               "drag_oscillate"}:
        only.add("golden_bed")
    if "rft_along" in only:
        only.add("golden_swim")
    for name, scene, sets in cases(work, a.paper_bed):
        if only and name not in only:
            continue
        out = f"{work}/{name}"
        shutil.rmtree(out, ignore_errors=True)
        r = sf.run(scene, out, sets=sets, threads=a.threads, sandfish=a.sandfish)
        result[name] = case_hashes(out, work)
        print(f"{name:22s} " + " ".join(f"{k}:{v}" for k, v in result[name].items()),
              f"({r.wall:.1f} s)", flush=True)
    total = hashlib.sha256(json.dumps(result, sort_keys=True).encode()).hexdigest()[:16]
    print(f"combined {total}")
    if a.write:
        with open(a.write, "w") as f:
            json.dump(result, f, indent=1, sort_keys=True)
            f.write("\n")
    if a.check:
        with open(a.check) as f:
            ref = json.load(f)
        bad = [(n, p) for n in result for p in result[n] if ref.get(n, {}).get(p) != result[n][p]]
        for n, p in bad:
            print(f"DIFFERS: {n} {p}")
        if bad:
            sys.exit(1)
        print(f"all {len(result)} cases match {a.check}")


if __name__ == "__main__":
    main()
