#!/usr/bin/python3
"""Write the golden summary of the swim regression test (tests/run/test_swim.cpp).

Runs the study tests/golden/ensemble.yaml (the golden bed and swim, twelve
bed seeds) with `sandfish study`, and writes tests/golden/swim_summary.json:
for each compared key the ensemble mean as the value and `K` standard
deviations of the seed spread as the tolerance (floored at 1 % of the
value), with n and the standard error.

Why the ensemble: a swim run is chaotic, so a change of floating-point
rounding (another compiler, -march, a library update, a reordered sum)
moves the result as far as a different bed of the same statistics does.
The old band (K sigma around seed 1's value, sigma from six seeds) failed a
pure rounding change: six seeds underestimate sigma, and seed 1 sat off
centre. Centred on the mean of twelve, a band of 4 sigma accepts every
member of the ensemble and flags physics changes larger than it. The test
checks physics separately (momentum and energy balance).

    /usr/bin/python3 scripts/golden_swim.py [--sandfish build/sandfish] [--study-dir DIR]
"""
import argparse
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KEYS = [
    "mean_forward_speed_m_s",
    "wave_efficiency",
    "mean_head_drag_n",
    "mean_actuator_power_w",
    "mean_power_to_medium_w",
    "head_power_share",
    "work_per_cycle_j",
    "cost_of_transport_j_per_kg_m",
    "max_yaw_deg",
    "speed_oscillation_p2p_over_mean",
]
K = 4.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sandfish", default=os.path.join(ROOT, "build/sandfish"))
    ap.add_argument("--study-dir", default=os.path.join(ROOT, "runs/studies/golden_ensemble"))
    ap.add_argument("--out", default=os.path.join(ROOT, "tests/golden/swim_summary.json"))
    a = ap.parse_args()
    study = os.path.join(ROOT, "tests/golden/ensemble.yaml")
    p = subprocess.run([a.sandfish, "study", study, "-o", a.study_dir, "--no-plots", "-q"])
    if p.returncode != 0:
        sys.exit(f"the study {study} failed (exit {p.returncode}); see {a.study_dir}")
    with h5py.File(os.path.join(a.study_dir, "study.h5"), "r") as f:
        sc = f["stages/swims/scalars"]
        runs = f["stages/swims/runs"]
        n = int(sc[f"swim.{KEYS[0]}/n"][0])
        golden = {"about": "tests/run/test_swim.cpp; written by scripts/golden_swim.py from the "
                  f"study tests/golden/ensemble.yaml ({n} bed seeds): value = ensemble mean, "
                  f"tolerance = {K:g} x seed-to-seed standard deviation (at least 1 % of the "
                  "value)", "keys": {}}
        print(f"{'key':34s} {'mean':>11s} {'std':>10s} {'seed 1':>11s} {'tolerance':>10s}")
        for k in KEYS:
            g = sc[f"swim.{k}"]
            m, sd, se = float(g["mean"][0]), float(g["sd"][0]), float(g["se"][0])
            v1 = float(runs[f"swim.{k}"][list(runs["seed"][()]).index(1)])
            tol = max(K * sd, 0.01 * abs(m))
            golden["keys"][k] = {"value": m, "tolerance": tol, "seed_std": sd, "standard_error": se,
                                 "n": n, "seed_1": v1}
            print(f"{k:34s} {m:11.4g} {sd:10.3g} {v1:11.4g} {tol:10.3g}")
            # Every member of the ensemble lies in the band (the test would
            # accept any of them).
            vals = np.asarray(runs[f"swim.{k}"][()])
            worst = np.max(np.abs(vals - m)) / tol
            if worst > 1:
                sys.exit(f"{k}: a seed lies {worst:.2f} tolerances from the mean; more seeds?")
    tmp = a.out + ".partial"
    with open(tmp, "w") as f:
        json.dump(golden, f, indent=2)
        f.write("\n")
    os.replace(tmp, a.out)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
