#!/usr/bin/python3
"""Hostile inputs: every case must end with its expected exit code and a
message naming the file and the key or dataset, with no crash (no signal),
no hang (a per-case timeout) and no complete result file.

Cases:
  - every scene in tests/hostile/scenes/ (first line: `# expect: CODE | text | text`,
    each text must appear in stderr; meshes they name are in tests/hostile/meshes/);
  - bed files made here with h5py (a NaN position, a negative radius, positions
    as strings, 200 million declared rows, a density that is not the scene's, ...);
  - inputs that are not files (a FIFO as `base:`, /dev/zero as the scene);
  - a checkpoint whose `time` is a string, resumed;
  - a full disk (RLIMIT_FSIZE): the run fails naming the file, run.h5 is not
    marked complete, no summary.json, no crash at exit;
  - an earlier run's folder (refused without --overwrite, cleared with it), and a
    study archive's run folder (refused even with --overwrite);
  - a fuzz run: random mutations of the shipped scenes and meshes through
    `sandfish check` for a bounded time, which must never crash or hang.

    /usr/bin/python3 tests/hostile/run_hostile.py SANDFISH SRC OUT [--fuzz-seconds 60]
"""
import argparse
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("exe")
ap.add_argument("src")
ap.add_argument("out")
ap.add_argument("--fuzz-seconds", type=float, default=60)
ap.add_argument("--timeout", type=float, default=60)
a = ap.parse_args()
exe, src, out = a.exe, a.src, a.out
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
failures = []
cases = 0


def limits(fsize=None):
    def f():
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))  # 4 GB, as the trials
        if fsize is not None:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # writes fail with EFBIG instead
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    return f


def sandfish(*args, fsize=None, timeout=None):
    try:
        p = subprocess.run([exe, *args], capture_output=True, text=True, errors="replace",
                           timeout=timeout or a.timeout, preexec_fn=limits(fsize),
                           env=dict(os.environ, OMP_NUM_THREADS="1"))
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return "timeout", "", ""


def complete_results(folder):
    """A result that looks whole: summary.json, or a run.h5/bed.h5 marked complete."""
    if os.path.exists(os.path.join(folder, "summary.json")):
        return "summary.json"
    for f in ("run.h5", "bed.h5"):
        p = os.path.join(folder, f)
        if os.path.exists(p):
            try:
                with h5py.File(p, "r") as h:
                    if f == "bed.h5" or h.attrs.get("sandfish_status") in (b"complete", "complete"):
                        return f
            except OSError:
                pass
    return None


def check(name, args, code, texts, folder=None, fsize=None):
    global cases
    cases += 1
    rc, _, err = sandfish(*args, fsize=fsize)
    why = []
    if rc == "timeout":
        why.append(f"hung (> {a.timeout:g} s)")
    elif rc < 0:
        why.append(f"crashed with signal {-rc}")
    elif rc != code:
        why.append(f"exit {rc}, expected {code}")
    for t in texts:
        if t not in err:
            why.append(f"message lacks {t!r}")
    if folder and (c := complete_results(folder)):
        why.append(f"left a complete-looking {c}")
    if why:
        failures.append(name)
        print(f"FAIL {name}: {'; '.join(why)}\n  stderr: {err.strip()[:600]}")
    else:
        print(f"ok   {name}: exit {rc}: {err.strip().splitlines()[-1][:160] if err.strip() else ''}")


# --- the committed scenes ---------------------------------------------------
scene_dir = os.path.join(src, "tests/hostile/scenes")
for f in sorted(os.listdir(scene_dir)):
    path = os.path.join(scene_dir, f)
    first = open(path, errors="replace").readline()
    assert first.startswith("# expect: "), f"{path}: no '# expect:' line"
    parts = [p.strip() for p in first[len("# expect: "):].split("|")]
    code, texts = int(parts[0]), [t for t in parts[1:] if t]
    # A scene error names the file (and line); an I/O error names its file.
    texts = texts + ([path] if code == 65 else [])
    folder = os.path.join(out, "scenes", f[:-5])
    check(f"scene {f}", ["run", path, "-o", folder, "-q"], code, texts, folder)

# --- bed files --------------------------------------------------------------
beds = os.path.join(out, "beds")
os.makedirs(beds)


def good_bed(n=50):
    pos = np.zeros((n, 3))
    k = 0
    for i in range(5):
        for j in range(5):
            for l in range(2):
                if k < n:
                    pos[k] = [0.004 + 0.0035 * i, 0.004 + 0.0035 * j, 0.0016 + 0.0035 * l]
                    k += 1
    return {"position": pos, "velocity": np.zeros((n, 3)), "angular_velocity": np.zeros((n, 3)),
            "radius": np.full(n, 1.5e-3), "id": np.arange(n, dtype=np.int64)}


def write_bed(name, change=None, attrs=None, raw=None):
    p = os.path.join(beds, name + ".h5")
    d = good_bed()
    if change:
        change(d)
    with h5py.File(p, "w") as f:
        f.attrs["format"] = "sandfish-bed-1"
        f.attrs["time"] = 0.0
        f.attrs["step"] = np.int64(0)
        f.attrs["phase"] = "bed"
        f.attrs["density"] = 2470.0
        for k, v in (attrs or {}).items():
            f.attrs[k] = v
        f["container"] = np.array([0.025, 0.025, 0.02])
        f["scene"] = "kind: bed"
        g = f.create_group("grains")
        for k, v in d.items():
            g[k] = v
        if raw:
            raw(f)
    return p


def nan_pos(d): d["position"][3, 1] = np.nan
def neg_radius(d): d["radius"][7] = -1.5e-3
def fast(d): d["velocity"][2, 0] = 1e20
def outside(d): d["position"][4] = [0.5, 0.01, 0.01]
def overlap(d): d["position"][1] = d["position"][0] + [1e-4, 0, 0]
def flat(d): d["position"] = d["position"][:, :2]
def ints(d): d["position"] = np.round(d["position"] * 1000).astype(np.int64)


def strings(f):
    del f["grains/position"]
    f["grains/position"] = np.array([["a", "b", "c"]] * 50, dtype="S1")


def huge(f):
    for k in ("position", "velocity", "angular_velocity"):
        del f[f"grains/{k}"]
        f["grains"].create_dataset(k, shape=(200_000_000, 3), dtype="f8", chunks=(65536, 3))
    for k in ("radius", "id"):
        del f[f"grains/{k}"]
        f["grains"].create_dataset(k, shape=(200_000_000,), dtype="f8" if k == "radius" else "i8",
                                   chunks=(65536,))


bed_cases = [
    ("nan_position", write_bed("nan_position", nan_pos), 74, ["nan_position.h5", "non-finite"]),
    ("negative_radius", write_bed("negative_radius", neg_radius), 74, ["negative_radius.h5", "radius"]),
    ("velocity_1e20", write_bed("velocity_1e20", fast), 1, ["moves"]),
    ("grain_outside", write_bed("grain_outside", outside), 74, ["grain_outside.h5", "outside"]),
    ("overlapping_pair", write_bed("overlapping_pair", overlap), 74, ["overlapping_pair.h5", "overlap"]),
    ("positions_n_by_2", write_bed("positions_n_by_2", flat), 74, ["positions_n_by_2.h5", "/grains/position must be 50 x 3"]),
    ("positions_as_integers_mm", write_bed("positions_as_integers_mm", ints), 74, ["outside"]),
    ("positions_as_strings", write_bed("positions_as_strings", raw=strings), 74, ["positions_as_strings.h5", "does not hold numbers"]),
    ("declares_200M_rows", write_bed("declares_200M_rows", raw=huge), 65, ["bed.file", "GB"]),
    ("density_zero", write_bed("density_zero", attrs={"density": 0.0}), 74, ["density_zero.h5", "density"]),
    ("density_1000", write_bed("density_1000", attrs={"density": 1000.0}), 65, ["material.density", "1000"]),
    ("time_string", write_bed("time_string", attrs={"time": "soon"}), 74, ["time_string.h5", "attribute time is not a number"]),
]
not_hdf5 = os.path.join(beds, "not_hdf5.h5")
open(not_hdf5, "w").write("plain text\n")
bed_cases.append(("not_hdf5", not_hdf5, 74, ["not_hdf5.h5", "HDF5"]))
bed_cases.append(("a_directory", beds, 65, ["bed.file", "not a regular file"]))
for name, bed, code, texts in bed_cases:
    scene = os.path.join(beds, f"{name}.yaml")
    open(scene, "w").write(f"kind: grains\ntime: {{duration: 0.002}}\nbed: {{file: {bed}}}\n")
    folder = os.path.join(out, "bedruns", name)
    check(f"bed {name}", ["run", scene, "-o", folder, "-q"], code, texts, folder)

# --- not regular files ------------------------------------------------------
fifo = os.path.join(out, "fifo.yaml")
os.mkfifo(fifo)
child = os.path.join(out, "child_of_fifo.yaml")
open(child, "w").write(f"base: {fifo}\nkind: grains\n")
check("base is a FIFO", ["run", child, "-o", os.path.join(out, "x1"), "-q"], 65,
      [child, "is not a regular file"])
check("scene /dev/zero", ["run", "/dev/zero", "-o", os.path.join(out, "x2"), "-q"], 65,
      ["/dev/zero", "not a regular file"])
check("scene is a FIFO", ["check", fifo], 65, [fifo, "not a regular file"])

# --- a run to damage: falling grains with snapshots ---------------------------
falling = os.path.join(src, "scenes/falling_grains.yaml")
run_dir = os.path.join(out, "falling")
rc, _, err = sandfish("run", falling, "-o", run_dir, "-q", "--set", "time.duration=0.05",
                      "--stop-after-step", "300")
assert rc == 130, (rc, err)
with h5py.File(os.path.join(run_dir, "checkpoint.h5"), "a") as f:
    del f.attrs["time"]
    f.attrs["time"] = "later"
check("checkpoint time is a string", ["run", falling, "-o", run_dir, "-q", "--set",
      "time.duration=0.05", "--resume"], 74, ["checkpoint.h5", "attribute time is not a number"],
      run_dir)

# --- a full disk -------------------------------------------------------------
disk = os.path.join(out, "full_disk")
check("full disk (file size limit 200 KB)",
      ["run", falling, "-o", disk, "-q", "--set", "time.duration=0.2", "--set",
       "output.snapshot_interval=0.0005", "--set", "output.observables_interval=0.0001"],
      74, ["run.h5", "File too large"], disk, fsize=200 * 1024)

# --- an earlier run's folder ---------------------------------------------------
again = os.path.join(out, "again")
rc, _, err = sandfish("run", falling, "-o", again, "-q", "--set", "time.duration=0.01")
assert rc == 0, err
open(os.path.join(again, "bed.h5"), "w").write("stale")
cases += 1
rc, _, err = sandfish("run", falling, "-o", again, "-q", "--set", "time.duration=0.01")
if rc != 64 or "--overwrite" not in err or again not in err:
    failures.append("earlier results refused")
    print(f"FAIL earlier results refused: exit {rc}: {err}")
else:
    print(f"ok   earlier results refused: {err.strip()[:160]}")
cases += 1
rc, _, err = sandfish("run", falling, "-o", again, "-q", "--set", "time.duration=0.01",
                      "--overwrite")
if rc != 0 or os.path.exists(os.path.join(again, "bed.h5")):
    failures.append("--overwrite clears the folder")
    print(f"FAIL --overwrite clears the folder: exit {rc}, stale bed.h5 "
          f"{os.path.exists(os.path.join(again, 'bed.h5'))}: {err}")
else:
    print("ok   --overwrite replaced the run and removed the stale bed.h5")
# A study archive's run (ARCHIVED.json, scripts/study_archive.py) is never
# written into, not even with --overwrite: an archived scene's output.dir.
open(os.path.join(again, "ARCHIVED.json"), "w").write("{}")
before = open(os.path.join(again, "summary.json")).read()
cases += 1
rc, _, err = sandfish("run", falling, "-o", again, "-q", "--set", "time.duration=0.01",
                      "--overwrite")
if rc != 64 or "study archive" not in err or "-o DIR" not in err or \
        open(os.path.join(again, "summary.json")).read() != before:
    failures.append("an archive's run is kept")
    print(f"FAIL an archive's run is kept: exit {rc}: {err}")
else:
    print(f"ok   an archive's run is kept: {err.strip()[:160]}")

# --- fuzz ------------------------------------------------------------------------
rng = random.Random(12345)
seeds = [os.path.join(src, "scenes", f) for f in sorted(os.listdir(os.path.join(src, "scenes")))
         if f.endswith(".yaml")]
meshes = [os.path.join(src, "assets", f) for f in sorted(os.listdir(os.path.join(src, "assets")))
          if f.endswith(".obj")]
extremes = ["1e300", "-1e300", "nan", "inf", "0", "-1", "1e-300", "[]", "{}", "''", "*x", "&x",
            "\x00", "99999999999999999999", "[1, 2", "~", "!!binary AAAA"]
fuzz_dir = os.path.join(out, "fuzz")
os.makedirs(fuzz_dir)
for m in meshes:  # the scenes name the meshes by relative path
    shutil.copy(m, fuzz_dir)
os.makedirs(os.path.join(fuzz_dir, "..", "assets"), exist_ok=True)


def mutate(text):
    b = bytearray(text, "utf-8", errors="replace")
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(5)
        if op == 0 and b:  # flip a byte
            b[rng.randrange(len(b))] = rng.randrange(256)
        elif op == 1 and b:  # delete a span
            i = rng.randrange(len(b))
            del b[i:i + rng.randint(1, 20)]
        elif op == 2 and b:  # duplicate a span
            i = rng.randrange(len(b))
            b[i:i] = b[i:i + rng.randint(1, 40)]
        elif op == 3:  # a number replaced by an extreme
            s = b.decode("utf-8", errors="replace")
            toks = [i for i, c in enumerate(s) if c.isdigit()]
            if toks:
                i = rng.choice(toks)
                s = s[:i] + rng.choice(extremes) + s[i + 1:]
            b = bytearray(s, "utf-8", errors="replace")
        else:  # swap two lines
            lines = b.split(b"\n")
            if len(lines) > 2:
                i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
                lines[i], lines[j] = lines[j], lines[i]
            b = bytearray(b"\n".join(lines))
    return bytes(b)


t0, runs, crashes = time.time(), 0, []
while time.time() - t0 < a.fuzz_seconds:
    if rng.random() < 0.7:
        seed = rng.choice(seeds)
        target = os.path.join(fuzz_dir, f"case{runs}.yaml")
        text = open(seed).read().replace("../assets/", "")
        open(target, "wb").write(mutate(text))
        args = ["check", target]
    else:
        mesh = rng.choice(meshes)
        target = os.path.join(fuzz_dir, f"case{runs}.obj")
        open(target, "wb").write(mutate(open(mesh).read()))
        scene = os.path.join(fuzz_dir, f"case{runs}_mesh.yaml")
        open(scene, "w").write(f"kind: vacuum\ntime: {{duration: 0.01}}\n"
                               f"swimmer: {{mesh: {target}, scale: 0.001}}\n")
        args = ["check", scene]
    rc, _, err = sandfish(*args, timeout=20)
    runs += 1
    if rc == "timeout" or rc < 0 or rc not in (0, 64, 65, 74):
        crashes.append((target, rc, err[-300:]))
    else:
        os.remove(target)
cases += 1
if crashes:
    failures.append("fuzz")
    for c in crashes[:10]:
        print(f"FAIL fuzz {c[0]}: exit {c[1]}: {c[2]}")
else:
    print(f"ok   fuzz: {runs} mutated scenes and meshes in {time.time() - t0:.0f} s, no crash or hang")

print(f"{cases - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
