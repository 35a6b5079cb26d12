#!/usr/bin/python3
"""scripts/paper_report.py (docs/paper.md) on a study folder of known numbers.

The folder holds the plan and summaries a paper study would write, their
numbers made from closed forms, so what the report must find is known:

- Table 2: rod forces at seven angles from eq. 3 with each bed's own
  constants (Table 2 scaled by 0.97, 1, 1.03): the per-bed fits recover
  them, the mean +/- interval is Student's over the three beds, and Table
  2 lies within;
- Fig. 12: actuator power exactly 0.39 f (uniform) and 0.25 f (tapered)
  at five frequencies: the slopes through the origin are recovered, the
  tapered one is outside (0.32 +/- 10 %) and its cause from --causes is
  printed; a cost of transport flat in f gives a slope whose interval holds 0;
- Fig. 9: tapered speeds 1.19, 1.20, 1.21 x the uniform, bed by bed: the
  paired ratio and its t interval; the same for the cause test's denser
  beds (the oscillation 0.79-0.81 x the natural bed's);
- Fig. 8: rise fractions of three cases: the Welch interval of their
  difference, computed here independently;
- speed against A/lambda from a parabola with its top at 0.21: the
  optimum is found there;
- the rod at both packings from a second study (paper_beds.yaml's):
  against eq. 3 at 90 degrees, and dense against natural bed by bed;
- a stage the study lacks (rft_along), swims without run.h5 (the
  profiles) and a seed not yet finished: "not run", and "n" counts only
  the finished beds.

    /usr/bin/python3 tests/cli/test_paper_report.py SRC OUT
"""
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
from scipy import stats

src, out = sys.argv[1], sys.argv[2]
shutil.rmtree(out, ignore_errors=True)
study = os.path.join(out, "study")
os.makedirs(study)
failures = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


TABLE2 = {"body": (5.57, 2.30, -1.74, 1.93), "head": (19.52, 1.24, -0.99, 0.14)}


def f_perp(psi, C_S, g):
    return C_S * math.sin(math.atan(g * math.sin(psi)))


def f_par(psi, C_F, C_L):
    return C_F * math.cos(psi) + C_L * (1 - math.sin(psi))


runs = []


def add(stage, params, seed, summary, finished=True, into=None):
    """A run of the study (or of the study folder `into`, with its own run list)."""
    folder, runs_ = into or (study, runs)
    rid = f"{stage}/{len(runs_)}" + (f"/seed{seed}" if seed else "")
    d = os.path.join(folder, rid)
    os.makedirs(d)
    r = {"id": rid, "stage": stage, "point": str(len(runs_)), "parameters": params, "dir": d,
         "threads": 2, "needs": [], "estimated_s": 60.0}
    if seed:
        r["seed"] = seed
    runs_.append(r)
    summary.setdefault("performance", {"wall_s": 30.0})
    if finished:
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump(summary, f)


# Table 2: each bed's constants, forces from eq. 3 (the head law's angle is 90 - psi, its
# "perpendicular" along the rod's axis).
scale = {1: 0.97, 2: 1.00, 3: 1.03}
for seed, k in scale.items():
    B = [c * k for c in TABLE2["body"]]
    H = [c * k for c in TABLE2["head"]]
    for psi in (0, 15, 30, 45, 60, 75, 90):
        p = math.radians(psi)
        q = math.pi / 2 - p
        add("rods", {"drag.angle_deg": str(psi)}, seed, {"kind": "drag", "drag": {
            "long_faces": {"F_perp_n": f_perp(p, B[0], B[3]), "F_par_n": f_par(p, B[1], B[2])},
            "end_caps": {"F_perp_n": f_par(q, H[1], H[2]), "F_par_n": f_perp(q, H[0], H[3])}}})


def swim(body, a, f, speed, power, cot, seed, extra=None, stage="swims", finished=True):
    s = {"kind": "swim",
         "scene": {"seed": seed, "swimmer": {"body": body, "a_over_lambda": a, "frequency": f,
                                             "incline_deg": 0, "actuation_start": 0.3}},
         "swim": {"mean_forward_speed_m_s": speed, "mean_actuator_power_w": power,
                  "cost_of_transport_j_per_kg_m": cot, "whole_cycles": 3,
                  "cost_of_transport_dimensionless": cot / 9.81,
                  "mean_head_drag_n": 1.0 if body == "uniform" else 0.8}}
    s["swim"].update(extra or {})
    params = {"swimmer.body": body, "swimmer.a_over_lambda": str(a), "swimmer.incline_deg": "0"}
    if stage == "frequency":
        params = {"swimmer.body": body, "swimmer.frequency": str(f)}
    add(stage, params, seed, s, finished)


# Fig. 9 / 12: the paper swims at 4 Hz in three beds (seed 4 unfinished), power = k f.
u_speed = {1: 0.10, 2: 0.11, 3: 0.12}
ratio = {1: 1.19, 2: 1.20, 3: 1.21}
cot_noise = {0.5: 1.0, 1: -1.0, 2: 0.5, 3: -0.5, 4: 0.0}
dense = {1: 0.79, 2: 0.80, 3: 0.81}
for seed in (1, 2, 3, 4):
    done = seed != 4
    swim("uniform", 0.22, 4, u_speed.get(seed, 0.1), 0.39 * 4, 300 + cot_noise[4], seed,
         extra={"speed_oscillation_p2p_over_mean": 1 + 0.1 * seed}, finished=done)
    if done:  # the cause test's denser beds: the oscillation 0.79-0.81 x the natural bed's
        swim("uniform", 0.22, 4, 0.1, 1.0, 300, seed, stage="swims_dense",
             extra={"speed_oscillation_p2p_over_mean": (1 + 0.1 * seed) * dense[seed]})
    swim("tapered", 0.22, 4, u_speed.get(seed, 0.1) * ratio.get(seed, 1), 0.25 * 4,
         400 + cot_noise[4], seed, finished=done)
for f in (0.5, 1, 2, 3):
    swim("uniform", 0.22, f, 0.1, 0.39 * f, 300 + cot_noise[f], 1, stage="frequency")
    swim("tapered", 0.22, f, 0.1, 0.25 * f, 400 + cot_noise[f], 1, stage="frequency")
# Speed against A/lambda (seed 1): v = 0.1001 - (a - 0.21)^2 at the amplitude stage's points
# and the swims' 0.05 and 0.22 (above: 0.10 in bed 1).
for a in (0.05, 0.1, 0.16, 0.3, 0.4):
    v = 0.1001 - (a - 0.21) ** 2
    if a == 0.05:
        swim("uniform", a, 4, v, 1.0, 300, 1)
    else:
        add("amplitude", {"swimmer.a_over_lambda": str(a)}, 1,
            {"kind": "swim", "scene": {"seed": 1, "swimmer": {"body": "uniform",
                                                              "a_over_lambda": a}},
             "swim": {"mean_forward_speed_m_s": v}})
# Fig. 8: rise fractions per half-cycle, one bed.
rise = {(4, 0.0159): [0.20, 0.22, 0.18, 0.21], (1, 0.0159): [0.19, 0.23, 0.20],
        (4, 0.002): [0.40, 0.45, 0.38, 0.42]}
for (f, A), x in rise.items():
    add("oscillate", {"drag.frequency": str(f), "drag.amplitude": str(A)}, 1,
        {"kind": "drag", "drag": {"rise_fraction_of_half_cycle": x}})

with open(os.path.join(study, "plan.json"), "w") as f:
    json.dump({"name": "paper", "study": "paper.yaml", "seeds": [1, 2, 3, 4], "runs": runs}, f)
with open(os.path.join(out, "causes.yaml"), "w") as f:
    f.write("slope_tapered: the tapered power is made 0.25 f by this test.\n")

# The rod at both packings (a paper_beds study): broadside faces 4.94, 4.95,
# 4.96 N in the natural beds (eq. 3 with Table 2: 4.945 N), 5 % more in the dense.
beds, bed_runs = os.path.join(out, "beds"), []
broad = {1: 4.94, 2: 4.95, 3: 4.96}
for pack, k in (("natural", 1.0), ("dense", 1.05)):
    for seed, F in broad.items():
        for psi in (90, 0):
            add(f"drags_{pack}", {"drag.angle_deg": str(psi)}, seed, {"kind": "drag", "drag": {
                "long_faces": {"F_perp_n": F * k, "F_par_n": 0.5},
                "end_caps": {"F_perp_n": 0.0, "F_par_n": 2.7}}}, into=(beds, bed_runs))
with open(os.path.join(beds, "plan.json"), "w") as f:
    json.dump({"name": "paper_beds", "study": "paper_beds.yaml", "seeds": [1, 2, 3],
               "runs": bed_runs}, f)

md = os.path.join(out, "paper.md")
p = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/paper_report.py"), study,
                    "--out", md, "--figures", os.path.join(out, "img"), "--causes",
                    os.path.join(out, "causes.yaml"), "--beds", beds],
                   capture_output=True, text=True)
expect(p.returncode == 0, f"the report is written (exit {p.returncode}: {p.stderr[-2000:]})")
if p.returncode:
    sys.exit(1)
rows = json.load(open(os.path.join(out, "paper.json")))["rows"]
text = open(md).read()


def close(a, b, rel=1e-6):
    return a is not None and b is not None and abs(a - b) <= rel * max(abs(b), 1e-12)


def t95(x):
    x = np.asarray(x, float)
    return stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x))


# Table 2: the fits recover each bed's constants.
for law in ("body", "head"):
    for j, name in enumerate(("C_S", "C_F", "C_L", "gamma")):
        per = [TABLE2[law][j] * k for k in scale.values()]
        r = rows[f"{law}_{j}"]
        expect(close(r["mean"], np.mean(per), 1e-4) and close(r["half_95"], t95(per), 1e-3)
               and r["n"] == 3 and r["verdict"] == "within",
               f"Table 2 {law} {name}: {r['mean']} +/- {r['half_95']} (n {r['n']}) against the "
               f"beds' {np.mean(per):.4g} +/- {t95(per):.4g}, {r['verdict']}")
# Fig. 12: slopes through the origin (the swims' seed 1 at 4 Hz and the four frequencies).
r = rows["slope_uniform"]
expect(close(r["mean"], 0.39) and r["half_95"] < 1e-9 and r["n"] == 5 and
       r["verdict"] == "within", f"uniform power / f = {r['mean']} over {r['n']} f, within")
r = rows["slope_tapered"]
expect(close(r["mean"], 0.25) and r["verdict"] == "outside",
       f"tapered power / f = {r['mean']}: outside 0.32 +/- 10 % ({r['verdict']})")
expect("`slope_tapered`: the tapered power is made 0.25 f by this test." in text,
       "the cause of an outside row is printed from --causes")
fs = np.array([0.5, 1, 2, 3, 4])
c = 300 + np.array([cot_noise[f] for f in fs])
lr = stats.linregress(fs, c / c.mean())
r = rows["cot_f_uniform"]
expect(close(r["mean"], lr.slope) and close(r["half_95"], stats.t.ppf(0.975, 3) * lr.stderr)
       and r["verdict"] == "within", f"d CoT / d f = {r['mean']:+.4f} +/- {r['half_95']:.4f} "
       "(1/Hz) holds 0: within")
# Fig. 9: the paired ratio over the three finished beds.
x = np.array(list(ratio.values())) - 1
r = rows["speed_taper"]
expect(close(r["mean"], x.mean()) and close(r["half_95"], t95(x)) and r["n"] == 3 and
       r["verdict"] == "within", f"tapered speed / uniform - 1 = {r['mean']:.4f} +/- "
       f"{r['half_95']:.4f} over {r['n']} beds (the fourth unfinished), within 20 +/- 2 %")
# The cause test: paired by bed, 0.79-0.81 x the natural bed's oscillation.
x = np.array(list(dense.values())) - 1
r = rows["dense_speed_oscillation"]
expect(close(r["mean"], x.mean()) and close(r["half_95"], t95(x)) and
       r["verdict"] == "denser: smaller", f"denser beds' oscillation {r['ours']}, "
       f"{r['verdict']}")
# The rod at both packings: eq. 3 at 90 degrees over Table 2's constants +/- 0.005.
lo = min(f_perp(math.pi / 2, 5.57 + a, 1.93 + b) for a in (-0.005, 0.005) for b in (-0.005, 0.005))
hi = max(f_perp(math.pi / 2, 5.57 + a, 1.93 + b) for a in (-0.005, 0.005) for b in (-0.005, 0.005))
r = rows["rod_broadside_natural"]
expect(close(r["mean"], 4.95) and r["mean"] - r["half_95"] <= hi and
       r["mean"] + r["half_95"] >= lo and r["verdict"] == "within", f"broadside faces {r['ours']} against eq. 3's "
       f"[{lo:.4f}, {hi:.4f}] N: {r['verdict']}")
r = rows["rod_broadside_phi"]
expect(close(r["mean"], 0.05) and r["half_95"] < 1e-9 and r["verdict"] == "denser: larger",
       f"dense / natural broadside - 1 = {r['ours']}, {r['verdict']}")
# Fig. 8: Welch's interval of a difference, here by hand.
a, b = np.array(rise[(4, 0.002)]), np.array(rise[(4, 0.0159)])
va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
r = rows["rise_amp"]
expect(close(r["mean"], a.mean() - b.mean()) and
       close(r["half_95"], stats.t.ppf(0.975, dof) * math.sqrt(va + vb)) and
       r["verdict"] == "within", f"smaller amplitude rises over {r['mean']:+.3f} +/- "
       f"{r['half_95']:.3f} more of the half-cycle (Welch): within 'larger'")
r = rows["rise_freq"]
expect(r["verdict"] == "within", f"1 Hz against 4 Hz: {r['ours']}, no significant change")
r = rows["rise_4hz"]
expect(close(r["mean"], np.mean(rise[(4, 0.0159)])) and r["verdict"] == "within",
       f"rise fraction at 4 Hz {r['ours']}: within 1/5 +/- 10 %")
# Speed against A/lambda: the parabola's top.
r = rows["opt_dem"]
expect(r["ours"] == "0.210" and r["verdict"].startswith("within"),
       f"the fastest amplitude {r['ours']} (parabola top 0.21), {r['verdict']}")
# A stage the study lacks; profiles without run.h5.
for rid in ("thrust_05", "rft_net_U22", "settle_U22"):
    expect(rows[rid]["verdict"] == "not run", f"{rid}: not run ({rows[rid]['verdict']})")

# Caps whose law is straight to 0.003 % (C_S 273 N, gamma 0.01: C_S gamma 2.73 N, as our
# beds' caps give, whose fit runs gamma to 0.002): only C_S gamma is fixed by such data,
# so C_S and gamma alone are 'not identified' while C_S gamma is judged.
for r in runs:
    if r["stage"] == "rods":
        q = math.pi / 2 - math.radians(float(r["parameters"]["drag.angle_deg"]))
        sp = os.path.join(r["dir"], "summary.json")
        sm = json.load(open(sp))
        sm["drag"]["end_caps"]["F_par_n"] = f_perp(q, 273.0, 0.01)
        json.dump(sm, open(sp, "w"))
p = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts/paper_report.py"), study,
                    "--out", os.path.join(out, "straight.md"), "--figures",
                    os.path.join(out, "img_straight"), "--beds", beds],
                   capture_output=True, text=True)
expect(p.returncode == 0,
       f"the straight-caps report is written (exit {p.returncode}: {p.stderr[-1500:]})")
srows = json.load(open(os.path.join(out, "straight.json")))["rows"] if p.returncode == 0 else {}
for rid in ("head_0", "head_3"):
    v = srows.get(rid, {}).get("verdict")
    expect(v == "not identified", f"straight caps: {rid} not identified ({v})")
r = srows.get("head_CSg", {})
expect(close(r.get("mean"), 2.73, 1e-3) and r.get("verdict") == "within",
       f"straight caps: C_S gamma {r.get('mean')} against 2.73, {r.get('verdict')}")
expect(rows["body_0"]["verdict"] == "within" and srows.get("body_0", {}).get("verdict") ==
       "within", "the body law (gamma 1.93, curved) is judged in both")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
