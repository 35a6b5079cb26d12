#!/usr/bin/python3
"""Write the golden summary of the swim regression test (tests/run/test_swim.cpp).

Runs tests/golden/bed.yaml and tests/golden/swim.yaml for several bed seeds
with the built `sandfish`, and writes tests/golden/swim_summary.json: the
seed-1 value of each compared key and its tolerance, `K` times the
seed-to-seed standard deviation (floored at 1 % of the value).

Why the spread: a swim run is chaotic, so a change of floating-point rounding
(another compiler, -march, a library update) moves the result as far as a
different bed of the same statistics does; a band of K standard deviations of
that spread accepts such changes and flags physics changes larger than it.
The test itself checks physics separately (momentum and energy balance).

    /usr/bin/python3 scripts/golden_swim.py [--seeds 6] [--sandfish build/sandfish]
"""
import argparse
import json
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402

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


def run(exe, seed, tmp):
    bed = os.path.join(tmp, f"bed{seed}")
    swim = os.path.join(tmp, f"swim{seed}")
    sf.run("tests/golden/bed.yaml", bed, sets=[f"seed={seed}"], threads=1, sandfish=exe)
    s = sf.run("tests/golden/swim.yaml", swim, sets=[f"bed.file={bed}/bed.h5"], threads=1,
               sandfish=exe).summary
    return s["swim"], s["performance"]["wall_s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--sandfish", default="build/sandfish")
    ap.add_argument("--out", default="tests/golden/swim_summary.json")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(1, a.seeds + 1):
            sw, wall = run(a.sandfish, seed, tmp)
            rows.append(sw)
            print(f"seed {seed}: " + ", ".join(f"{k} {sw[k]:.4g}" for k in KEYS[:4]) +
                  f"; swim wall {wall:.1f} s", flush=True)
    golden = {"about": "tests/run/test_swim.cpp; written by scripts/golden_swim.py "
              f"from {a.seeds} bed seeds: value = seed 1, tolerance = {K:g} x seed-to-seed "
              "standard deviation (at least 1 % of the value)",
              "keys": {}}
    print(f"{'key':34s} {'seed 1':>11s} {'mean':>11s} {'std':>10s} {'tolerance':>10s}")
    for k in KEYS:
        v = [r[k] for r in rows]
        sd = statistics.stdev(v)
        tol = max(K * sd, 0.01 * abs(v[0]))
        golden["keys"][k] = {"value": v[0], "tolerance": tol, "seed_mean": statistics.mean(v),
                             "seed_std": sd}
        print(f"{k:34s} {v[0]:11.4g} {statistics.mean(v):11.4g} {sd:10.3g} {tol:10.3g}")
    tmp = a.out + ".partial"
    with open(tmp, "w") as f:
        json.dump(golden, f, indent=2)
        f.write("\n")
    os.replace(tmp, a.out)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
