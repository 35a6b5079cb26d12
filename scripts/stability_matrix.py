#!/usr/bin/python3
"""The stability matrix: stiff and extreme swim cases, each run briefly; a
case either runs and reports its error, or is refused before it starts, or is
stopped by a guard, and this script records which, with the message.

    /usr/bin/python3 scripts/stability_matrix.py [--sandfish build/sandfish]
        [--out runs/stability] [--doc docs/stability.md] [--only NAME,...]

Cases vary tests/golden/swim.yaml (a half-size uniform body in a bed of 4 mm
grains; the bed is prepared once from tests/golden/bed.yaml). Each run lasts
the 0.02 s of held settling plus the shorter of one undulation cycle and
0.125 s (the stiff case: 5 ms of swimming). The table replaces the part of
--doc between the `stability-matrix` markers.
"""
import argparse
import json
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402

SCENE = "tests/golden/swim.yaml"

# name, what it probes, --set overrides, swimming time (s) or None for the default
CASES = [
    ("baseline", "the regression scene (A/λ 0.22, 8 Hz, 5 mm deep)", [], None),
    ("stiff", "the paper's experimental stiffness k = 5.7e9, G_n = 1500 (contacts ~6 µs)",
     ["material.k=5.7e9", "material.G_n=1500"], 0.005),
    ("amp_0.05", "A/λ = 0.05", ["swimmer.a_over_lambda=0.05"], None),
    ("amp_0.5", "A/λ = 0.5", ["swimmer.a_over_lambda=0.5"], None),
    ("f_0.5", "f = 0.5 Hz (quarter cycle)", ["swimmer.frequency=0.5"], 0.5),
    ("f_16", "f = 16 Hz", ["swimmer.frequency=16"], None),
    ("tapered", "the tapered body's light tips (tip segment 1/316 of a middle one)",
     ["swimmer.body=tapered"], None),
    ("near_surface", "body top 1 mm below the surface", ["swimmer.depth=0.001"], None),
    ("near_floor", "body bottom ~2 grain radii above the floor", ["swimmer.depth=0.019"], None),
    ("below_floor", "body placed through the floor", ["swimmer.depth=0.05"], None),
    ("mu_1", "μ = 1 for grain–grain, grain–wall and grain–body",
     ["material.mu_pp=1", "material.mu_pw=1", "material.mu_bp=1"], None),
    ("dt_small", "dt 4x below the default (100 steps per contact)",
     ["time.steps_per_contact=100"], 0.03),
    ("dt_large", "explicit dt 5e-5 s (4 steps per contact)", ["time.dt=5e-5"], None),
    ("dt_edge", "explicit dt at 10 steps per contact (the refusal limit)",
     ["time.dt=1.9e-5"], None),
]


def bed(a):
    path = os.path.join(a.out, "bed", "bed.h5")
    if not os.path.exists(path):
        sf.run("tests/golden/bed.yaml", os.path.dirname(path), threads=1, sandfish=a.sandfish)
    return path


def run_case(a, bed_file, name, sets, swim_time):
    out = os.path.join(a.out, name)
    f = 8.0
    for s in sets:
        if s.startswith("swimmer.frequency="):
            f = float(s.split("=")[1])
    T = swim_time if swim_time is not None else min(1 / f, 0.125)
    t0 = time.time()
    try:
        s = sf.run(SCENE, out, sets=[f"bed.file={bed_file}", f"time.duration={0.02 + T}"] + list(sets),
                   threads=1, sandfish=a.sandfish).summary
        rc, msg = 0, ""
    except sf.RunFailed as e:
        s, rc, msg = None, e.code, (e.tail.strip().splitlines() or [""])[-1]
    wall = time.time() - t0
    row = {"name": name, "rc": rc, "wall_s": wall, "message": msg}
    if s is not None:
        sw = s.get("swim", {})
        row.update(status="ran", overlap=s["error"]["max_overlap_over_diameter"],
                   body_overlap=sw.get("max_body_overlap_over_diameter"),
                   steps_per_contact=s["error"]["steps_per_contact"],
                   tracking=sw.get("max_tracking_error_rad"),
                   energy=sw.get("energy_balance_residual"),
                   medium=s.get("energy", {}).get("residual"),
                   momentum=sw.get("momentum_balance_residual"),
                   speed=sw.get("mean_forward_speed_m_s"))
    elif rc == 65:
        row["status"] = "refused"
    elif rc == 1:
        row["status"] = "stopped by a guard"
    else:
        row["status"] = f"failed (exit {rc})"
    return row


def fmt(x, f="{:.2e}"):
    return "–" if x is None else f.format(x)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sandfish", default="build/sandfish")
    ap.add_argument("--out", default="runs/stability")
    ap.add_argument("--doc", default="docs/stability.md")
    ap.add_argument("--only")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    bed_file = os.path.abspath(bed(a))
    only = set(a.only.split(",")) if a.only else None
    # Rows of earlier runs (--only reruns some cases and keeps the others).
    saved = os.path.join(a.out, "rows.json")
    old = {r["name"]: r for r in json.load(open(saved))} if os.path.exists(saved) else {}
    rows = []
    for name, what, sets, T in CASES:
        if only and name not in only:
            if name in old:
                rows.append(old[name])
            continue
        if only and name not in only:
            continue
        r = run_case(a, bed_file, name, sets, T)
        r["what"] = what
        rows.append(r)
        print(f"{name:14s} {r['status']:20s} {r['wall_s']:7.1f} s  {r['message'][:150]}", flush=True)
    with open(saved + ".partial", "w") as f:
        json.dump(rows, f, indent=1)
    os.replace(saved + ".partial", saved)
    lines = ["| case | what | outcome | wall (s) | steps/contact | max overlap/d (grains, body) | "
             "tracking (rad) | energy residual: whole run, grains only | momentum residual | "
             "message |",
             "|---|---|---|---:|---:|---|---:|---:|---:|---|"]
    for r in rows:
        msg = r["message"].replace("|", "/") if r["status"] != "ran" else ""
        lines.append(
            f"| {r['name']} | {r['what']} | {r['status']} | {r['wall_s']:.1f} | "
            f"{fmt(r.get('steps_per_contact'), '{:.0f}')} | "
            f"{fmt(r.get('overlap'), '{:.4f}')}, {fmt(r.get('body_overlap'), '{:.4f}')} | "
            f"{fmt(r.get('tracking'))} | {fmt(r.get('energy'))}, {fmt(r.get('medium'))} | "
            f"{fmt(r.get('momentum'))} | "
            f"{msg} |")
    table = "\n".join(lines)
    doc = open(a.doc).read()
    begin, end = "<!-- stability-matrix begin -->", "<!-- stability-matrix end -->"
    if begin in doc:
        doc = re.sub(re.escape(begin) + ".*?" + re.escape(end),
                     lambda m: begin + "\n" + table + "\n" + end, doc, flags=re.S)
    else:
        doc += "\n" + begin + "\n" + table + "\n" + end + "\n"
    with open(a.doc + ".partial", "w") as f:
        f.write(doc)
    os.replace(a.doc + ".partial", a.doc)
    print(table)
    print("wrote", a.doc)


if __name__ == "__main__":
    main()
