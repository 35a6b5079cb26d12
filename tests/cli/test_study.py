#!/usr/bin/python3
"""`sandfish study` end to end on tests/study/tiny.yaml (2 beds, then 2 bodies
x 2 seeds of a short swim), on this machine and through a real single-node
Slurm (scripts/slurm-local.sh: munged, slurmctld, slurmd from slurm-wlm):

- the local run finishes; study.h5's means and 95 % intervals equal those
  computed here from the runs' summary.json files (scipy's t quantiles), and
  the tapered - uniform difference its Welch interval computed here;
- scripts/settings_verdict.py's paired differences, "inside today's interval"
  verdicts and y_RMS count equal those computed here; a copy of the
  reference passes with no difference;
- a second call runs nothing and keeps every result;
- Ctrl-C in the middle leaves checkpoints, exit 130; the next call resumes
  and its results are bit-identical to the uninterrupted run's;
- a changed study is refused (exit 65) naming the key;
- scripts/study_archive.py packs the study and restores it: the restored study
  runs nothing and reports the same; swims in restored beds are
  bit-identical; a damaged archive is refused; granular temperature survives,
  also read over one cycle of a two-cycle swim (plot_swim.analyse's window);
- --only runs the runs a pattern picks (and their beds) and nothing else;
- --archive restores the archive first and packs every run as it finishes;
  a dry run with --archive counts the archived runs finished, restoring none;
- the same study submitted to Slurm (a job array per stage, afterok, an
  aggregating job) gives bit-identical run results and the same study.h5
  numbers.

    /usr/bin/python3 tests/cli/test_study.py SANDFISH SRC OUT
"""
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
from scipy import stats

exe, src, out = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
study = os.path.join(src, "tests/study/tiny.yaml")
failures = []
KEYS = ["swim.mean_forward_speed_m_s", "swim.mean_head_drag_n", "swim.mean_actuator_power_w",
        "swim.wave_efficiency"]


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def sandfish(*args, env=None):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([exe, *args], capture_output=True, text=True, env=e)


def swim_values(folder):
    """{run id: {key: value}} from the swims' summary.json files."""
    vals = {}
    for f in sorted(glob.glob(os.path.join(folder, "swims/*/seed*/summary.json"))):
        s = json.load(open(f))
        rid = os.path.relpath(os.path.dirname(f), folder)
        vals[rid] = {k: s[k.split(".")[0]][k.split(".")[1]] for k in KEYS}
    return vals


# 1. Local: two runs at a time, one thread each.
t0 = time.time()
p = sandfish("study", study, "-o", f"{out}/local", "--jobs", "2")
local_wall = time.time() - t0
expect(p.returncode == 0, f"local study finishes (exit {p.returncode}, {local_wall:.0f} s)")
if p.returncode != 0:
    sys.exit(p.stdout[-3000:] + p.stderr[-3000:])
for f in ["report.md", "study.h5", "study.csv", "runs.csv", "plan.json"]:
    expect(os.path.exists(f"{out}/local/{f}"), f"{f} written")
local = swim_values(f"{out}/local")
expect(len(local) == 4, f"4 swim runs finished ({len(local)})")

# Means and intervals recomputed here.
with h5py.File(f"{out}/local/study.h5", "r") as f:
    labels = list(f["stages/swims/points"].attrs["labels"])
    labels = [x.decode() if isinstance(x, bytes) else x for x in labels]
    for k in KEYS:
        g = f[f"stages/swims/scalars/{k}"]
        for i, lab in enumerate(labels):
            x = np.array([v[k] for rid, v in local.items() if rid.split("/")[1] == lab])
            m, sd = x.mean(), x.std(ddof=1)
            h = stats.t.ppf(0.975, len(x) - 1) * sd / np.sqrt(len(x))
            ok = (np.isclose(g["mean"][i], m, rtol=1e-12, atol=0)
                  and np.isclose(g["ci95_high"][i] - g["ci95_low"][i], 2 * h, rtol=1e-9))
            expect(ok, f"{k} at {lab}: mean {g['mean'][i]:.6g} [{g['ci95_low'][i]:.6g}, "
                   f"{g['ci95_high'][i]:.6g}] = here {m:.6g} +- {h:.6g}")
        unit = g["mean"].attrs.get("unit", b"")
        unit = unit.decode() if isinstance(unit, bytes) else unit
        if k.endswith("_m_s"):
            expect(unit == "m s-1", f"{k} has unit 'm s-1' ({unit!r})")
    # Welch: tapered - uniform.
    c = f["compare/0/swim.mean_forward_speed_m_s"]
    a = np.array([v[KEYS[0]] for rid, v in local.items() if "tapered" in rid])
    b = np.array([v[KEYS[0]] for rid, v in local.items() if "uniform" in rid])
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    h = stats.t.ppf(0.975, df) * np.sqrt(va + vb)
    d = a.mean() - b.mean()
    expect(np.isclose(c["difference"][0], d, rtol=1e-12) and
           np.isclose(c["ci95_high"][0], d + h, rtol=1e-9) and
           np.isclose(c["df"][0], df, rtol=1e-9),
           f"tapered - uniform speed {c['difference'][0]:.4g} [{c['ci95_low'][0]:.4g}, "
           f"{c['ci95_high'][0]:.4g}], df {c['df'][0]:.3g} = here {d:.4g} +- {h:.4g}, "
           f"df {df:.3g}")
pngs = glob.glob(f"{out}/local/figures/*.png")
expect(len(pngs) >= 2, f"figures written ({len(pngs)} PNG)")

# The paper report (scripts/paper_report.py) on these swims (both bodies at
# A/lambda 0.22): its means are the study's, its profiles come from run.h5.
p = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/paper_report.py"),
                    f"{out}/local", "--out", f"{out}/paper/paper.md", "--figures",
                    f"{out}/paper/img"], capture_output=True, text=True)
expect(p.returncode == 0, f"paper_report.py on the study (exit {p.returncode}: "
       f"{p.stderr[-1500:]})")
if p.returncode == 0:
    rows = json.load(open(f"{out}/paper/paper.json"))["rows"]
    with h5py.File(f"{out}/local/study.h5", "r") as f:
        g = f["stages/swims/scalars/swim.wave_efficiency"]
        for i, lab in enumerate(labels):
            r = rows["eta_U22" if "uniform" in lab else "eta_T22"]
            expect(np.isclose(r["mean"], g["mean"][i], rtol=1e-12) and
                   np.isclose(2 * r["half_95"], g["ci95_high"][i] - g["ci95_low"][i], rtol=1e-9),
                   f"paper report's eta at {lab} = the study's ({r['ours']})")
    expect(rows["ymin0_U22"]["n"] == 2 and rows["tau_max_T22"]["n"] == 2,
           "profile rows from both beds' run.h5")
    expect(len(glob.glob(f"{out}/paper/img/*.png")) >= 5, "paper figures written")

# The settings verdict (scripts/settings_verdict.py, the performance issue's
# criterion) with the uniform body as "today's" and the tapered as the other
# setting: its paired differences and "inside" verdicts are those computed
# here from the summaries (scipy's t), its y_RMS count the one computed here
# from the profiles; and a hard-linked copy of the reference passes with no
# difference at all.
sys.path.insert(0, os.path.join(src, "scripts"))
import plot_swim  # noqa: E402

shutil.copytree(f"{out}/local/swims", f"{out}/verdict/swims", copy_function=os.link)
ref_label = [lab for lab in labels if "uniform" in lab][0]
arm_label = [lab for lab in labels if "tapered" in lab][0]
shutil.copytree(f"{out}/verdict/swims/{ref_label}", f"{out}/verdict/swims/zz_copy",
                copy_function=os.link)
p = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/settings_verdict.py"),
                    f"{out}/verdict", "--reference", ref_label, "--json", f"{out}/verdict.json",
                    "--out", f"{out}/verdict.md"], capture_output=True, text=True)
expect(p.returncode == 0, f"settings_verdict.py on the study (exit {p.returncode}: "
       f"{p.stderr[-1500:]})")
if p.returncode == 0:
    v = json.load(open(f"{out}/verdict.json"))["settings"]

    def per_seed(label, key):
        return np.array([local[f"swims/{label}/seed{s}"][key] for s in (1, 2)])

    for key in KEYS[:3]:
        r, a = per_seed(ref_label, key), per_seed(arm_label, key)
        d = a - r
        dh = stats.t.ppf(0.975, 1) * d.std(ddof=1) / np.sqrt(2)
        rh = stats.t.ppf(0.975, 1) * r.std(ddof=1) / np.sqrt(2)
        got = v[arm_label][key.split(".")[1]]
        expect(np.isclose(got["d"], d.mean(), rtol=1e-12) and
               np.isclose(got["d_half"], dh, rtol=1e-9) and
               got["inside"] == bool(abs(a.mean() - r.mean()) <= rh),
               f"verdict {key}: paired {got['d']:.4g} +- {got['d_half']:.3g}, inside "
               f"{got['inside']} = here {d.mean():.4g} +- {dh:.3g}")
        same = v["zz_copy"][key.split(".")[1]]
        expect(same["d"] == 0 and same["inside"], f"the reference's copy: {key} difference 0")
    prof = {lab: np.array([plot_swim.analyse(f"{out}/local/swims/{lab}/seed{s}",
                                             temperature=False)["prof"]["y_rms_m"]
                           for s in (1, 2)]) for lab in (ref_label, arm_label)}
    rh = stats.t.ppf(0.975, 1) * prof[ref_label].std(axis=0, ddof=1) / np.sqrt(2)
    n_out = int((np.abs(prof[arm_label].mean(axis=0) - prof[ref_label].mean(axis=0)) > rh).sum())
    expect(v[arm_label]["y_rms"]["outside"] == n_out,
           f"verdict y_RMS: {v[arm_label]['y_rms']['outside']} segments outside = here {n_out}")
    expect(v["zz_copy"]["y_rms"]["outside"] == 0 and v["zz_copy"]["passes"],
           "the reference's copy passes, no segment outside")

# 2. Again: nothing runs, nothing changes.
mt = {f: os.path.getmtime(f) for f in glob.glob(f"{out}/local/*/*/seed*/summary.json")}
p = sandfish("study", study, "-o", f"{out}/local", "--no-plots")
expect(p.returncode == 0 and "0 run(s) to do" in p.stdout, "a second call runs nothing")
expect(all(os.path.getmtime(f) == t for f, t in mt.items()), "and keeps every summary")

# 3. Ctrl-C while the swims run, then resume.
proc = subprocess.Popen([exe, "study", study, "-o", f"{out}/resume", "--jobs", "2", "--no-plots"],
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
deadline = time.time() + 300
while time.time() < deadline and not glob.glob(f"{out}/resume/swims/*/seed*/log.txt"):
    time.sleep(0.2)
time.sleep(1)
proc.send_signal(signal.SIGINT)
text, _ = proc.communicate(timeout=120)
ckpt = glob.glob(f"{out}/resume/swims/*/seed*/checkpoint.h5")
expect(proc.returncode == 130 and len(ckpt) >= 1,
       f"Ctrl-C: exit {proc.returncode}, {len(ckpt)} checkpoint(s) left")
p = sandfish("study", study, "-o", f"{out}/resume", "--jobs", "2", "--no-plots")
expect(p.returncode == 0, f"the next call resumes and finishes (exit {p.returncode})")
resumed = swim_values(f"{out}/resume")
expect(resumed == local, "resumed runs are bit-identical to the uninterrupted ones")

# 4. A changed study is refused, naming the key.
changed = open(study).read().replace("time.duration: 0.0835", "time.duration: 0.09")
changed = changed.replace("../golden/", os.path.join(src, "tests/golden/"))
open(f"{out}/changed.yaml", "w").write(changed)
p = sandfish("study", f"{out}/changed.yaml", "-o", f"{out}/local", "--no-plots")
expect(p.returncode == 65 and "time.duration = 0.0835" in p.stderr,
       f"a changed study is refused naming the key (exit {p.returncode}): {p.stderr.strip()[:160]}")

# 5. The archive (scripts/study_archive.py): pack the finished study, restore
# it into a folder of its own, and the study there runs nothing and gives the
# same numbers; a folder given only the archived beds runs the swims again
# bit-identically (the beds' grains came back exactly); a damaged archive is
# refused; a swim's granular-temperature maps survive the snapshots' loss.
archive_py = os.path.join(src, "scripts/study_archive.py")


def archive(*args):
    return subprocess.run(["/usr/bin/python3", archive_py, *args], capture_output=True,
                          text=True)


p = archive("pack", f"{out}/local", f"{out}/archive")
expect(p.returncode == 0 and "6 run(s) packed" in p.stdout,
       f"pack: {p.stdout.strip().splitlines()[-1:]} {p.stderr.strip()[-300:]}")
p = archive("pack", f"{out}/local", f"{out}/archive")
expect(p.returncode == 0 and "6 already packed" in p.stdout, "packing again packs nothing")
any_swim = sorted(glob.glob(f"{out}/archive/swims/*/seed1/run.h5"))[0]
with h5py.File(any_swim, "r") as a, \
        h5py.File(any_swim.replace(f"{out}/archive", f"{out}/local"), "r") as b:
    expect("particles" in b and "particles" not in a, "the archive leaves the snapshots out")
    names = []
    b["observables"].visit(lambda n: names.append(n) if isinstance(b["observables"][n],
                                                                   h5py.Dataset) else None)
    expect(len(names) > 20 and all(np.array_equal(a["observables"][n][()],
                                                   b["observables"][n][()]) for n in names),
           f"and keeps every observable exactly ({len(names)} datasets)")
text = open(any_swim.replace("run.h5", "summary.json")).read()
expect(f"{out}/local" not in text and "{study}/beds/base/seed1/bed.h5" in text,
       "its summary names the study folder as {study}")
p = archive("restore", f"{out}/archive", f"{out}/restored")
expect(p.returncode == 0 and "6 run(s) restored" in p.stdout, f"restore: {p.stdout.strip()[:120]}")
p = sandfish("study", study, "-o", f"{out}/restored", "--no-plots")
expect(p.returncode == 0 and "0 run(s) to do" in p.stdout,
       f"the study takes the restored runs as finished (exit {p.returncode}): "
       f"{p.stderr.strip()[-200:]}")
expect(open(f"{out}/restored/study.csv").read() == open(f"{out}/local/study.csv").read(),
       "and its study.csv is the original's")
reports = []
for d in ("local", "restored"):
    q = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/paper_report.py"),
                        f"{out}/{d}", "--out", f"{out}/{d}-paper/paper.md", "--figures",
                        f"{out}/{d}-paper/img"], capture_output=True, text=True)
    reports.append(json.load(open(f"{out}/{d}-paper/paper.json"))["rows"]
                   if q.returncode == 0 else None)
expect(reports[0] is not None and reports[0] == reports[1],
       "the paper report on the restored runs is the original's, row for row")
# A restored study packs again. A swim packed with granular-temperature
# maps (these small swims have none: the paper swims' maps, from the
# committed archive, stand in) comes back holding them and no snapshots,
# and is packed as it is, the same bytes (it was refused: h5py 'name
# already exists').
paper_swim = glob.glob(os.path.join(src, "results/swim_paper_settings/swims/*/seed1/run.h5"))[0]
restored_swim = any_swim.replace(f"{out}/archive", f"{out}/restored")
with h5py.File(paper_swim, "r") as a, h5py.File(restored_swim, "a") as b:
    a.copy("archive", b)
p = archive("pack", f"{out}/restored", f"{out}/archive-again")
again = any_swim.replace(f"{out}/archive", f"{out}/archive-again")
expect(p.returncode == 0 and "6 run(s) packed" in p.stdout and os.path.exists(again) and
       open(again, "rb").read() == open(restored_swim, "rb").read(),
       f"a restored study packs again, a swim with its maps as it is: "
       f"{p.stderr.strip()[-300:]}")
os.makedirs(f"{out}/archive-beds")
shutil.copytree(f"{out}/archive/beds", f"{out}/archive-beds/beds")
p = archive("restore", f"{out}/archive-beds", f"{out}/beds-only")
p = sandfish("study", study, "-o", f"{out}/beds-only", "--jobs", "2", "--no-plots",
             "--only", "swims/body=uniform/*")
part = swim_values(f"{out}/beds-only")
expect(p.returncode == 0 and "--only picks 4 of 6 run(s) with what they read: 2 to run" in
       p.stdout and sorted(part) == sorted(k for k in local if "uniform" in k),
       f"--only runs the uniform swims alone ({sorted(part)})")
p = sandfish("study", study, "-o", f"{out}/beds-only", "--jobs", "2", "--no-plots")
expect(p.returncode == 0 and "2 run(s) to do" in p.stdout and
       swim_values(f"{out}/beds-only") == local,
       "swims run in the restored beds are bit-identical to the original swims")
# --archive: the study packs each run as it finishes and restores first.
p = sandfish("study", study, "-o", f"{out}/keeps", "--only", "beds/*", "--archive",
             f"{out}/kept", "--no-plots")
kept = sorted(os.path.relpath(os.path.dirname(x), f"{out}/kept")
              for x in glob.glob(f"{out}/kept/*/*/*/ARCHIVED.json"))
expect(p.returncode == 0 and kept == ["beds/base/seed1", "beds/base/seed2"],
       f"--archive packs the beds as they finish ({kept})")
p = sandfish("study", study, "-o", f"{out}/keeps-elsewhere", "--archive", f"{out}/kept",
             "--dry-run")
expect(p.returncode == 0 and "2 run(s) not in the study folder are in the archive" in p.stdout
       and "4 run(s) to do" in p.stdout and not os.path.exists(f"{out}/keeps-elsewhere/beds"),
       "a dry run with --archive counts the archived beds finished and restores nothing")
p = sandfish("study", study, "-o", f"{out}/keeps-elsewhere", "--archive", f"{out}/kept",
             "--jobs", "2", "--no-plots")
kept = glob.glob(f"{out}/kept/*/*/*/ARCHIVED.json")
expect(p.returncode == 0 and "4 run(s) to do" in p.stdout and len(kept) == 6 and
       swim_values(f"{out}/keeps-elsewhere") == local,
       f"and another folder restores them, runs the 4 swims bit-identically and packs them "
       f"({len(kept)} archived)")
bad = glob.glob(f"{out}/archive-beds/beds/base/seed2/bed.h5")[0]
data = bytearray(open(bad, "rb").read())
data[len(data) // 2] ^= 0xFF
open(bad, "wb").write(bytes(data))
p = archive("restore", f"{out}/archive-beds", f"{out}/damaged")
expect(p.returncode != 0 and "bed.h5" in p.stderr and "damaged" in p.stderr,
       f"a damaged archive is refused naming the file: {p.stderr.strip()[-160:]}")
snap = open(study).read().replace("output.observables_interval: 0.002",
                                  "output.observables_interval: 0.002, "
                                  "output.snapshot_interval: 0.02")
snap = snap.replace("../golden/", os.path.join(src, "tests/golden/"))
snap = snap.replace("seeds: [1, 2]", "seeds: [1]").replace("[uniform, tapered]", "[uniform]")
# Two cycles (0.02 s held, 16 Hz), so that a window of one cycle can be read.
snap = snap.replace("time.duration: 0.0835", "time.duration: 0.146")
snap = snap[:snap.index("compare:")]
open(f"{out}/snapshots.yaml", "w").write(snap)
p = sandfish("study", f"{out}/snapshots.yaml", "-o", f"{out}/snap", "--no-plots")
expect(p.returncode == 0, f"a swim with grain snapshots while it swims (exit {p.returncode}: "
       f"{p.stderr.strip()[-200:]})")
archive("pack", f"{out}/snap", f"{out}/snap-archive")
archive("restore", f"{out}/snap-archive", f"{out}/snap-restored")
sys.path.insert(0, os.path.join(src, "scripts"))
import plot_swim  # noqa: E402

runs = [glob.glob(f"{out}/{d}/swims/*/seed1")[0] for d in ("snap", "snap-restored")]
a, b = (plot_swim.analyse(r)["prof"] for r in runs)
temps = a.get("granular_temperature_max_m2_s2", [])
expect(len(temps) >= 2 and temps == b.get("granular_temperature_max_m2_s2") and
       a["granular_temperature_times_s"] == b["granular_temperature_times_s"],
       f"its granular temperature at {len(temps)} snapshots is the same from the archive "
       f"({temps[:2]})")
# plot_swim.analyse over a window of whole cycles: both cycles are the whole run; one
# cycle's maps are those of the snapshots inside it, from the snapshots or the archive.
whole = plot_swim.analyse(runs[0])
both = plot_swim.analyse(runs[0], (0, 2))
expect(whole["cycles"] == 2 and both["prof"] == whole["prof"],
       "analyse over cycles 0..1 of a two-cycle swim is its whole-run analysis")
times = whole["prof"]["granular_temperature_times_s"]
split = []
for w in ((0, 1), (1, 2)):
    a, b = (plot_swim.analyse(r, w)["prof"] for r in runs)
    t0, t1 = a["window_s"]
    tw = a.get("granular_temperature_times_s", [])
    split += tw
    same = all(a[k] == b[k] for k in a if k != "run") and a.keys() == b.keys()
    expect(same and abs(t1 - t0 - 1 / 16) < 1e-12 and all(t0 < t <= t1 + 1e-9 for t in tw),
           f"cycle {w[0]}: its window {t0:.4f}..{t1:.4f} s, its maps at {tw} s, the same "
           f"from the archive")
expect(split == times, f"the two cycles' maps are the whole run's ({times})")

# 6. Slurm: a real single-node cluster started here.
cluster = f"{out}/slurm-cluster"
env = dict(os.environ, SANDFISH_SLURM_DIR=cluster, SANDFISH_SLURMCTLD_PORT="6917",
           SANDFISH_SLURMD_PORT="6918", SLURM_CONF=f"{cluster}/slurm.conf")
script = os.path.join(src, "scripts/slurm-local.sh")
if shutil.which("slurmctld") is None:
    expect(False, "slurm-wlm is installed (bash scripts/install-deps.sh installs it)")
    sys.exit(1)
t0 = time.time()
up = subprocess.run(["bash", script, "start"], capture_output=True, text=True, env=env)
expect(up.returncode == 0, f"single-node Slurm starts ({time.time() - t0:.1f} s): "
       f"{(up.stdout + up.stderr).strip()[-300:]}")
try:
    if up.returncode == 0:
        t0 = time.time()
        p = sandfish("study", study, "-o", f"{out}/slurm", "--executor", "slurm", env=env)
        expect(p.returncode == 0 and "swims=" in p.stdout,
               f"submitted: {p.stdout.strip()} {p.stderr.strip()[-300:]}")
        done = False
        while time.time() - t0 < 400:
            s = sandfish("study", study, "-o", f"{out}/slurm", "--status", env=env).stdout
            if "aggregate" in s and "1 COMPLETED" in s.split("aggregate")[1].splitlines()[0]:
                done = True
                break
            time.sleep(2)
        slurm_wall = time.time() - t0
        print(s)
        expect(done, f"every job completed ({slurm_wall:.0f} s after submission)")
        via = swim_values(f"{out}/slurm")
        expect(via == local, "Slurm runs are bit-identical to the local ones")
        with h5py.File(f"{out}/slurm/study.h5", "r") as a, h5py.File(f"{out}/local/study.h5") as b:
            same = all(np.array_equal(a[f"stages/swims/scalars/{k}/mean"][()],
                                      b[f"stages/swims/scalars/{k}/mean"][()]) for k in KEYS)
        expect(same, "and the aggregating job's study.h5 means equal the local ones")
        arrays = sorted(glob.glob(f"{out}/slurm/slurm/*.sbatch"))
        expect(len(arrays) == 3, f"sbatch scripts: {[os.path.basename(x) for x in arrays]}")
finally:
    subprocess.run(["bash", script, "stop"], capture_output=True, text=True, env=env)

print(f"local study {local_wall:.0f} s")
if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all study checks passed")
