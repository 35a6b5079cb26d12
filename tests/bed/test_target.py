#!/usr/bin/python3
"""pour.target_volume_fraction end to end (docs/physics.md, 'Preparing a bed
at a chosen packing'), on tests/bed/target.yaml:

- two seeds x two targets above the natural pour (0.630, 0.634; the pour
  lands at 0.621-0.624): the rested bed's interior
  volume fraction is within pour.target_tolerance (0.003) of the target, and
  so is every sample of the 0.15 s rest (the working law holds it);
- the deposit before annealing is looser than the target, the anneal ends at
  or below the working friction (else the bed could not hold);
- a target the paper law cannot hold (interior 0.60 with mu_pp = 0.1) is
  refused before any step, naming the key and the range;
- a target below what the deposit already has is refused after the pour,
  naming pour.preparation_friction, and leaves no bed.h5.

    /usr/bin/python3 tests/bed/test_target.py SANDFISH SRC OUT
"""
import json
import os
import shutil
import subprocess
import sys
import time

exe, src, out = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
scene = os.path.join(src, "tests/bed/target.yaml")
failures = []
TOL = 0.003


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def start(name, *sets):
    args = [exe, "run", scene, "-q", "-o", os.path.join(out, name)]
    for s in sets:
        args += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)


# Two runs at a time on two cores (each on one thread), the next one started
# as soon as one ends: the four beds, and the pour of the refusal after the
# pour (below; in a 4 x 4 x 3 cm box, since only its deposit matters).
cases = [(seed, target) for seed in (1, 2) for target in (0.630, 0.634)]
jobs = [(c, (f"seed{c[0]}_phi{c[1]}", f"seed={c[0]}", f"pour.target_volume_fraction={c[1]}"))
        for c in cases]
jobs.append(("dense", ("dense", "pour.target_volume_fraction=0.622",
                       "pour.preparation_friction=0", "container.size=[0.04,0.04,0.03]")))
results, running = {}, {}
while jobs or running:
    while jobs and len(running) < 2:
        key, args = jobs.pop(0)
        running[key] = start(*args)
    done = None
    while done is None:
        for key, p in running.items():
            if p.poll() is not None:
                done = key
                break
        else:
            time.sleep(0.2)
    p = running.pop(done)
    _, err = p.communicate()
    results[done] = (p.returncode, err)
dense = results.pop("dense")

for (seed, target), (rc, err) in results.items():
    tag = f"seed {seed}, target {target}"
    expect(rc == 0, f"{tag}: the run succeeds ({rc}: {err.strip()[-300:]})")
    if rc != 0:
        continue
    b = json.load(open(os.path.join(out, f"seed{seed}_phi{target}", "summary.json")))["bed"]
    phi = b["volume_fraction_interior"]
    expect(abs(phi - target) <= TOL, f"{tag}: rested interior {phi:.4f} within {TOL} of target")
    rest = b["rest_volume_fraction"]
    worst = max(abs(x - target) for x in rest)
    expect(len(rest) >= 4 and worst <= TOL,
           f"{tag}: all {len(rest)} samples of the rest within {TOL} (worst {worst:.4f})")
    expect(b["volume_fraction_deposited"] < target,
           f"{tag}: deposited looser ({b['volume_fraction_deposited']:.4f}) than the target")
    expect(b["anneal_end_friction"] <= 0.1 + 1e-12,
           f"{tag}: the anneal ended at friction {b['anneal_end_friction']:.3g} <= mu_pp")

# Refused before any step: looser than the paper law holds.
p = subprocess.run([exe, "run", scene, "-q", "-o", os.path.join(out, "loose"), "--set",
                    "pour.target_volume_fraction=0.60"], capture_output=True, text=True)
expect(p.returncode == 65 and "pour.target_volume_fraction" in p.stderr and "0.62" in p.stderr,
       f"a target of 0.60 is refused with the key and the range ({p.returncode}: {p.stderr})")
expect(not os.path.exists(os.path.join(out, "loose", "checkpoint.h5")),
       "the refused target took no step")

# Refused after the pour: the deposit (at friction 0) is already denser than
# the target.
rc, err = dense
expect(rc == 65 and "pour.preparation_friction" in err,
       f"a target below the deposit is refused naming preparation_friction ({rc}: {err})")
expect(not os.path.exists(os.path.join(out, "dense", "bed.h5")), "and leaves no bed.h5")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("all passed")
