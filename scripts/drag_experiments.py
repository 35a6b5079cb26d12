#!/usr/bin/python3
"""The paper's rod-drag experiments (Figs. 2 and 8, Table 2) with kind `drag`.

    /usr/bin/python3 scripts/drag_experiments.py laws [--angles 0,15,30,45,60,75,90]
        [--speeds 0.05,0.1] [--check-angles 0,45,90] [--depth 0.076] [common options]
    /usr/bin/python3 scripts/drag_experiments.py depth [--depths 0.03,0.05,0.076]
        [--rods square_4cm,cylinder_4cm] [common options]
    /usr/bin/python3 scripts/drag_experiments.py oscillate
        [--cases 1:0.0159,4:0.0159,4:0.002] [--cycles 2] [common options]

common options: --bed BED.h5 (default runs/bed_paper/bed.h5), --out DIR,
--sandfish build/sandfish, --threads N, --set key=value (passed to every run).
The runs of an experiment are one study (`sandfish study`, docs/studies.md)
in DIR: runs at once where the threads allow, resumable, finished runs kept
(a changed study is refused: give another --out).

laws: drags the square rod (scenes/drag_rod.yaml) at each angle psi at the
last speed (and at --check-angles at the other speeds), takes the steady
F_perp and F_par of the long faces (the body law) and of the end caps (the head law: its "perpendicular" is the rod's axis, its
angle 90 deg - psi), fits paper eq. 3 (C_S, C_F, C_L, gamma) to each and
prints them beside Table 2; writes laws.md and laws.png (Fig. 2).
depth: broadside drag against depth with a linear fit per rod; depth.md,
depth.png.
oscillate: the 10 cm rod (scenes/drag_oscillate.yaml) oscillating at (f, A);
lateral force against time beside the empirical law's square wave, the
steady force of each half-cycle and the fraction of it needed to reach 90 %
of that force; oscillate.md, oscillate.png (Fig. 8).
"""
import argparse
import os
import sys

import h5py
import matplotlib
import numpy as np
from scipy.optimize import curve_fit

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402

TABLE2 = {"body": (5.57, 2.30, -1.74, 1.93), "head": (19.52, 1.24, -0.99, 0.14)}


def common_set(a):
    """The bed and every --set key=value, as a study stage's `set`."""
    import yaml

    out = {"bed.file": a.bed}
    for kv in a.set or []:
        k, v = kv.split("=", 1)
        out[k] = yaml.safe_load(v)
    return out


def runs_by(a, stages):
    """Run the stages as one study (sandfish study: two runs at a time where
    the threads allow, resumable, finished runs kept) in a.out; returns a
    function pick(stage, {key: value}) -> (summary, run folder)."""
    study = {"name": "drag_" + a.experiment, "threads": a.threads,
             "stages": [dict(st, per_seed=False) for st in stages]}
    runs = sf.study(study, a.out, sandfish=a.sandfish)
    for r in runs:
        if r.summary is None:
            raise SystemExit(f"{r.dir}: the run did not finish (see its study-run.log)")

    def same(text, value):
        try:
            return float(text) == float(value)
        except (TypeError, ValueError):
            return text == str(value)

    def pick(stage, values):
        for r in runs:
            if r.stage == stage and all(same(r.params[k], v) for k, v in values.items()):
                return r.summary, r.dir
        raise KeyError(f"no run of stage {stage} with {values}")
    return pick


def f_perp(psi, C_S, gamma):
    return C_S * np.sin(np.arctan(gamma * np.sin(psi)))


def f_par(psi, C_F, C_L):
    return C_F * np.cos(psi) + C_L * (1 - np.sin(psi))


def fit(psi, perp, par):
    (C_S, gamma), _ = curve_fit(f_perp, psi, perp, p0=(max(perp.max(), 1e-6), 2.0), maxfev=20000)
    (C_F, C_L), _ = curve_fit(f_par, psi, par, p0=(max(par.max(), 1e-6), 0.0))
    return C_S, C_F, C_L, gamma


def write(path, text):
    with open(path + ".partial", "w") as f:
        f.write(text)
    os.replace(path + ".partial", path)
    print(text)


def laws(a):
    angles = [float(x) for x in a.angles.split(",")]
    speeds = [float(x) for x in a.speeds.split(",")]
    rows = []
    check = [float(x) for x in a.check_angles.split(",")] if a.check_angles else angles
    stages = [{"name": f"v{v:g}", "scene": "scenes/drag_rod.yaml",
               "set": dict(common_set(a), **{"drag.speed": v, "drag.depth": a.depth,
                                             "time.duration": 0.02 + a.distance / v}),
               "grid": {"drag.angle_deg": angles if v == speeds[-1] else check}}
              for v in speeds]
    done = runs_by(a, stages)
    for v in speeds:
        for psi in (angles if v == speeds[-1] else check):
            s, _ = done(f"v{v:g}", {"drag.angle_deg": psi})
            d = s["drag"]
            rows.append((v, psi, d["long_faces"]["F_perp_n"], d["long_faces"]["F_par_n"],
                         d["end_caps"]["F_perp_n"], d["end_caps"]["F_par_n"], d["drag_n"],
                         d["drag_std_n"], s["performance"]["wall_s"]))
    R = np.array(rows)
    lines = [f"# Rod drag: steady forces against psi (square 1.6 x 1.6 x 4 cm rod, {a.depth:g} m "
             "deep)", "",
             "| speed (m/s) | psi (deg) | long F_perp (N) | long F_par (N) | caps F_perp (N) | "
             "caps F_par (N) | drag (N) | drag std (N) | wall (s) |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append("| " + " | ".join(f"{x:.4g}" for x in r) + " |")
    fits = {}
    for v in speeds:
        m = R[:, 0] == v
        if m.sum() < 4:  # a speed-dependence check at a few angles: no fit
            continue
        psi = np.radians(R[m, 1])
        fits[("body", v)] = fit(psi, R[m, 2], R[m, 3])
        # Head law: perpendicular = along the rod's axis, angle 90 - psi.
        fits[("head", v)] = fit(np.pi / 2 - psi, R[m, 5], R[m, 4])
    lines += ["", "Eq. 3 fitted (C_S, C_F, C_L in N; gamma), beside Table 2:", "",
              "| law | speed (m/s) | C_S | C_F | C_L | gamma |", "|---|---:|---:|---:|---:|---:|"]
    for (law, v), c in fits.items():
        lines.append(f"| {law} (sandfish) | {v:g} | " + " | ".join(f"{x:.3g}" for x in c) + " |")
    for law, c in TABLE2.items():
        lines.append(f"| {law} (paper, Table 2) | | " + " | ".join(f"{x:.3g}" for x in c) + " |")
    # With gamma sin(psi) << 1 (the head law) F_perp ~ C_S gamma sin(psi): only the
    # product is measurable; C_F + C_L = F_par at psi = 0.
    lines += ["", "Measurable combinations: C_S gamma (the slope of F_perp at small angles) "
              "and C_F + C_L (F_par at psi = 0):", "",
              "| law | C_S gamma (N) | C_F + C_L (N) |", "|---|---:|---:|"]
    for (law, v), c in fits.items():
        lines.append(f"| {law} (sandfish, {v:g} m/s) | {c[0] * c[3]:.3g} | {c[1] + c[2]:.3g} |")
    for law, c in TABLE2.items():
        lines.append(f"| {law} (paper) | {c[0] * c[3]:.3g} | {c[1] + c[2]:.3g} |")
    if len(speeds) >= 2:
        # At the angles run at both the slowest and the fastest speed.
        both = [p for p in angles if any((R[:, 0] == speeds[0]) & (R[:, 1] == p)) and
                any((R[:, 0] == speeds[-1]) & (R[:, 1] == p))]
        at = {(r[0], r[1]): r[6] for r in R}
        ratio = [at[(speeds[-1], p)] / at[(speeds[0], p)] for p in both]
        lines += ["", f"Speed dependence: drag at {speeds[-1]:g} m/s over drag at {speeds[0]:g} "
                  f"m/s: {', '.join(f'{x:.3f}' for x in ratio)} (psi = "
                  f"{', '.join(f'{p:g}' for p in both)} deg)"]
    write(os.path.join(a.out, "laws.md"), "\n".join(lines) + "\n")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for v in speeds:
        m = R[:, 0] == v
        ax[0].plot(R[m, 1], R[m, 2], "o", label=f"F_perp {v:g} m/s")
        ax[0].plot(R[m, 1], R[m, 3], "s", label=f"F_par {v:g} m/s")
        ax[1].plot(90 - R[m, 1], R[m, 5], "o", label=f"F_perp {v:g} m/s")
        ax[1].plot(90 - R[m, 1], R[m, 4], "s", label=f"F_par {v:g} m/s")
    x = np.linspace(0, np.pi / 2, 100)
    for k, law in enumerate(("body", "head")):
        c = fits[(law, speeds[-1])]
        ax[k].plot(np.degrees(x), f_perp(x, c[0], c[3]), "-", label="fit F_perp")
        ax[k].plot(np.degrees(x), f_par(x, c[1], c[2]), "--", label="fit F_par")
        P = TABLE2[law]
        ax[k].plot(np.degrees(x), f_perp(x, P[0], P[3]), ":", color="0.4",
                   label="Table 2 F_perp")
        ax[k].plot(np.degrees(x), f_par(x, P[1], P[2]), "-.", color="0.6",
                   label="Table 2 F_par")
        ax[k].set_xlabel("psi (deg)" if law == "body" else "90 - psi (deg): the head law's angle")
        ax[k].set_ylabel("force (N)")
        ax[k].legend(fontsize=7)
    ax[0].set_title("long faces (body law)")
    ax[1].set_title("end caps (head law)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "laws.png"), dpi=200)


def depth(a):
    depths = [float(x) for x in a.depths.split(",")]
    lines = ["# Broadside drag against depth", "", "| rod | depth (m) | drag (N) | std (N) |",
             "|---|---:|---:|---:|"]
    fig, ax = plt.subplots(figsize=(6, 4))
    fits = []
    rods = a.rods.split(",")
    done = runs_by(a, [{"name": "depth", "scene": "scenes/drag_rod.yaml",
                        "set": dict(common_set(a), **{"drag.angle_deg": 90,
                                                      "time.duration": 0.02 + a.distance / 0.1}),
                        "grid": {"drag.rod": rods, "drag.depth": depths}}])
    for rod in rods:
        F = []
        for dep in depths:
            s, _ = done("depth", {"drag.rod": rod, "drag.depth": dep})
            F.append(s["drag"]["drag_n"])
            lines.append(f"| {rod} | {dep:g} | {s['drag']['drag_n']:.4g} | "
                         f"{s['drag']['drag_std_n']:.3g} |")
        k, b = np.polyfit(depths, F, 1)
        fits.append(f"- {rod}: F = {k:.4g} N/m x depth + {b:.3g} N")
        ax.plot(100 * np.array(depths), F, "o", label=rod)
        ax.plot(100 * np.array(depths), k * np.array(depths) + b, "-")
    lines += ["", "Linear fits:", ""] + fits
    write(os.path.join(a.out, "depth.md"), "\n".join(lines) + "\n")
    ax.set_xlabel("depth of the axis (cm)")
    ax.set_ylabel("broadside drag (N)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "depth.png"), dpi=200)


def oscillate(a):
    # The empirical law's broadside force on the 10 cm rod: Table 2's body law
    # (measured on the 4 cm rod at this depth) scaled by the long faces' area.
    C_S, _, _, gamma = TABLE2["body"]
    law = f_perp(np.pi / 2, C_S, gamma) * 0.10 / 0.04
    lines = ["# Oscillating rod (10 cm, broadside)", "",
             f"Empirical law (Table 2 body law, broadside, scaled 10/4 by area): {law:.3g} N", "",
             "| f (Hz) | A (m) | half-cycles | steady force (N) | rise fraction (mean) | "
             "rise fractions | wall (s) |", "|---:|---:|---:|---:|---:|---|---:|"]
    cases = [tuple(float(x) for x in c.split(":")) for c in a.cases.split(",")]
    done = runs_by(a, [{"name": "oscillate", "scene": "scenes/drag_oscillate.yaml",
                        "set": common_set(a),
                        "zip": {"drag.frequency": [f for f, _ in cases],
                                "drag.amplitude": [A for _, A in cases],
                                "time.duration": [0.02 + a.cycles / f for f, _ in cases],
                                "output.observables_interval": [min(0.0005, 0.005 / f)
                                                                for f, _ in cases]}}])
    fig, ax = plt.subplots(len(cases), 1, figsize=(7, 2.6 * len(cases)), squeeze=False)
    for k, (f, A) in enumerate(cases):
        s, out = done("oscillate", {"drag.frequency": f, "drag.amplitude": A})
        d = s["drag"]
        steady = np.mean(d["steady_lateral_force_n"]) if d["steady_lateral_force_n"] else 0
        rise = d.get("mean_rise_fraction", float("nan"))
        lines.append(f"| {f:g} | {A:g} | {d['half_cycles']} | {steady:.4g} | {rise:.3f} | "
                     + ", ".join(f"{x:.2f}" for x in d["rise_fraction_of_half_cycle"])
                     + f" | {s['performance']['wall_s']:.0f} |")
        with h5py.File(os.path.join(out, "run.h5"), "r") as h:
            t = h["observables/rod/lateral_force/time"][:]
            F = h["observables/rod/lateral_force/value"][:]
            v = h["observables/rod/velocity/value"][:, 1]
        x = ax[k][0]
        x.plot(t, F, lw=0.8, label="DEM lateral force")
        x.plot(t, steady * np.sign(v), "k--", lw=1, label="square wave at the DEM's steady force")
        x.plot(t, law * np.sign(v), ":", color="0.5", lw=1,
               label="empirical law (Table 2, scaled to 10 cm)")
        x.set_ylabel("force (N)")
        x.set_title(f"f = {f:g} Hz, A = {100 * A:g} cm", fontsize=9)
        x.legend(fontsize=7)
    ax[-1][0].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "oscillate.png"), dpi=200)
    write(os.path.join(a.out, "oscillate.md"), "\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiment", choices=["laws", "depth", "oscillate"])
    ap.add_argument("--bed", default="runs/bed_paper/bed.h5")
    ap.add_argument("--out")
    ap.add_argument("--sandfish", default="build/sandfish")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--set", action="append")
    ap.add_argument("--angles", default="0,15,30,45,60,75,90")
    ap.add_argument("--speeds", default="0.05,0.1", help="the last is fitted")
    ap.add_argument("--check-angles", default="0,45,90",
                    help="angles run at the other speeds (the speed-dependence check)")
    ap.add_argument("--depth", type=float, default=0.076)
    ap.add_argument("--distance", type=float, default=0.02, help="m dragged (constant motion)")
    ap.add_argument("--depths", default="0.03,0.05,0.076")
    ap.add_argument("--rods", default="square_4cm,cylinder_4cm")
    ap.add_argument("--cases", default="1:0.0159,4:0.0159,4:0.002")
    ap.add_argument("--cycles", type=float, default=2)
    a = ap.parse_args()
    a.bed = os.path.abspath(a.bed)
    a.out = a.out or os.path.join("runs", "drag_" + a.experiment)
    os.makedirs(a.out, exist_ok=True)
    {"laws": laws, "depth": depth, "oscillate": oscillate}[a.experiment](a)


if __name__ == "__main__":
    main()
