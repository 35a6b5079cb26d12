"""The one place the scripts run sandfish and read what it writes.

    import sandfish_tools as sf
    r = sf.run("scenes/falling_grains.yaml", "runs/x", sets=["time.duration=0.1"])
    r.summary["time"]["steps"]            # summary.json as a dict
    t, v = r.series("kinetic_energy")     # /observables/<name>: time and value
    sf.read_summary("runs/x")             # a finished run folder
    runs = sf.study({"stages": [...]}, "runs/studies/x")   # a study: its runs and summaries

Every script under scripts/ imports this module (it sits beside them, so
`import sandfish_tools` works when a script is run from anywhere). Runs go
through the command line, exactly as a user runs them; a failed run raises
RunFailed with its exit code and the last lines it printed.
"""
import json
import math
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class RunFailed(RuntimeError):
    def __init__(self, cmd, code, tail):
        super().__init__(f"{' '.join(cmd)} exited {code}:\n{tail}")
        self.code = code
        self.tail = tail


def exe(path=None):
    """The sandfish executable: `path`, $SANDFISH, or build/sandfish of this checkout."""
    p = path or os.environ.get("SANDFISH") or os.path.join(ROOT, "build", "sandfish")
    if not os.path.exists(p):
        raise FileNotFoundError(f"{p}: no sandfish executable; build it first (bash scripts/test.sh)")
    return p


def scene_path(scene):
    """A scene path as given, or relative to the repository root."""
    return scene if os.path.exists(scene) or os.path.isabs(scene) else os.path.join(ROOT, scene)


class Run:
    """A finished run folder: its summary, series and snapshots."""

    def __init__(self, out, wall=None):
        self.dir = out
        self.wall = wall  # s, the whole process
        self.summary = read_summary(out)

    def series(self, name, group="/observables"):
        return read_series(self.dir, name, group)

    @property
    def h5(self):
        return os.path.join(self.dir, "run.h5")


def command(scene, out, sets=(), threads=None, resume=False, extra=(), sandfish=None):
    cmd = [exe(sandfish), "run", scene_path(scene), "-o", out, "-q"]
    for s in sets:
        cmd += ["--set", s]
    if threads:
        cmd += ["--threads", str(threads)]
    if resume:
        cmd.append("--resume")
    elif "--overwrite" not in extra:
        cmd.append("--overwrite")  # a script's run replaces what its folder held
    return cmd + list(extra)


def run(scene, out, sets=(), threads=None, resume=False, extra=(), sandfish=None, env=None,
        check=True, reuse=False, echo=False):
    """Run a scene into `out` (-q); returns a Run. With check, a failure raises
    RunFailed (without, it returns None). With reuse, a folder that already
    holds a summary.json is read instead of run again. With echo, the command
    line is printed first."""
    import time

    if reuse and os.path.exists(os.path.join(out, "summary.json")):
        print(f"reusing {out}", flush=True)
        return Run(out)
    cmd = command(scene, out, sets, threads, resume, extra, sandfish)
    if echo:
        print(" ".join(cmd), flush=True)
    e = dict(os.environ)
    e.update(env or {})
    if threads:
        e.setdefault("OMP_NUM_THREADS", str(threads))
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=e)
    wall = time.time() - t0
    if p.returncode != 0:
        if check:
            raise RunFailed(cmd, p.returncode, (p.stdout + p.stderr)[-3000:])
        return None
    return Run(out, wall)


def text(x):
    """An HDF5 string attribute or dataset value as str (h5py gives bytes or str)."""
    return x.decode() if isinstance(x, bytes) else str(x)


def read_summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def read_series(out, name, group="/observables"):
    """(time, value) arrays of an H5MD time series in out/run.h5."""
    import h5py
    import numpy as np

    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        g = f[f"{group}/{name}"]
        return np.asarray(g["time"][()]), np.asarray(g["value"][()])


class StudyRun:
    """One run of a finished study: its parameters (scene key -> value as
    text), seed, folder and summary."""

    def __init__(self, rec):
        self.id = rec["id"]
        self.stage = rec["stage"]
        self.params = rec["parameters"]
        self.seed = rec.get("seed")
        self.dir = rec["dir"]
        path = os.path.join(self.dir, "summary.json")
        self.summary = read_summary(self.dir) if os.path.exists(path) else None


def study(spec, out, threads=None, jobs=None, sandfish=None, plots=False, check=True, echo=True):
    """Run a study given as a dict (the study file's keys; scene paths
    relative to the repository root or absolute) into `out` with `sandfish
    study`, and return its runs (StudyRun) in plan order. Finished runs are
    kept: calling it again runs only what is missing (a changed study is
    refused, as on the command line)."""
    import yaml

    spec = dict(spec)
    spec.setdefault("name", os.path.basename(os.path.normpath(out)))
    for st in spec["stages"]:
        st["scene"] = scene_path(st["scene"])
        if not os.path.isabs(st["scene"]):
            st["scene"] = os.path.abspath(st["scene"])
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "study.input.yaml")
    with open(path + ".partial", "w") as f:
        f.write("# Written by scripts/sandfish_tools.study\n")
        yaml.safe_dump(spec, f, sort_keys=False)
    os.replace(path + ".partial", path)
    cmd = [exe(sandfish), "study", path, "-o", out]
    if threads:
        cmd += ["--threads", str(threads)]
    if jobs:
        cmd += ["--jobs", str(jobs)]
    if not plots:
        cmd.append("--no-plots")
    if echo:
        print(" ".join(cmd), flush=True)
    p = subprocess.run(cmd, text=True, capture_output=not echo)
    if p.returncode != 0 and check:
        raise RunFailed(cmd, p.returncode, (p.stdout or "")[-3000:] + (p.stderr or "")[-3000:])
    with open(os.path.join(out, "plan.json")) as f:
        return [StudyRun(r) for r in json.load(f)["runs"]]


def round_order(items, r):
    """The order of round r's runs: forward in even rounds, reversed in odd
    ones, so a drift within a round does not favour the first or the last."""
    return list(items) if r % 2 == 0 else list(items)[::-1]


def paired_ratio(a, b):
    """Round-by-round ratios b[i] / a[i] of two timings taken in the same rounds:
    (median, low, high, n), where [low, high] is the distribution-free 95 %
    interval for the median ratio (order statistics of the binomial
    sign test; it needs 6 rounds or more: with fewer, low and high are None).
    A speed-up a/b is 1/ratio; the interval excludes 1 only where the rounds
    resolve the change against the host's drift."""
    r = sorted(y / x for x, y in zip(a, b))
    n = len(r)
    m = r[n // 2] if n % 2 else 0.5 * (r[n // 2 - 1] + r[n // 2])
    # The largest k with P(X < k) <= 2.5 % for X ~ Binomial(n, 1/2): the
    # k-th smallest and k-th largest ratios bound the median (>= 95 %).
    k, tail = 0, 0.0
    while True:
        p = math.comb(n, k) / 2**n
        if tail + p > 0.025:
            break
        tail += p
        k += 1
    if k == 0:
        return m, None, None, n
    return m, r[k - 1], r[n - k], n


def ratio_text(a, b):
    """paired_ratio(a, b) as the speed-up a/b: '1.077× [1.020, 1.110], 8 rounds'."""
    m, lo, hi, n = paired_ratio(a, b)
    if lo is None:
        return f"{1 / m:.3f}× (median of {n} rounds; 6 or more give an interval)"
    return f"{1 / m:.3f}× [{1 / hi:.3f}, {1 / lo:.3f}], {n} rounds"
