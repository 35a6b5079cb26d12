#!/usr/bin/python3
"""Error against run time for a swim scene: one scene and seed at a ladder of
one accuracy knob, each key observable's deviation from the reference run.

    /usr/bin/python3 scripts/convergence.py SCENE --knob KEY --values V1,V2,...
        [--reference V] [--set key=value ...] [--out DIR] [--sandfish build/sandfish]
        [--threads N]

KEY is any scene key: time.steps_per_contact (the time step: dt = t_c / KEY),
swimmer.active_margin (the active region), swimmer.coupling_substeps. The
reference is --reference if given, else the last value (list the finest
last). Observables: mean forward speed, wave efficiency, mean head drag,
mean actuator power (relative deviation) and the y_RMS profile along the body
(largest deviation over the largest y_RMS). Writes DIR/convergence.md (table,
with the observed order of convergence where the knob is a step size) and
DIR/convergence.png (error against wall time, log-log).

Examples (docs/swimming.md):
    /usr/bin/python3 scripts/convergence.py tests/golden/swim.yaml \\
        --set bed.file=runs/golden_bed/bed.h5 \\
        --knob swimmer.active_margin --values 0.005,0.01,0.015 --reference 0
    /usr/bin/python3 scripts/convergence.py tests/golden/swim.yaml \\
        --set bed.file=runs/golden_bed/bed.h5 \\
        --knob time.steps_per_contact --values 12.5,25,50,100
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_swim  # noqa: E402
import sandfish_tools as sf  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCALARS = ["mean_forward_speed_m_s", "wave_efficiency", "mean_head_drag_n",
           "mean_actuator_power_w"]


def run(a, value, out):
    s = sf.run(a.scene, out, sets=[f"{a.knob}={value}"] + (a.set or []), threads=a.threads,
               sandfish=a.sandfish, reuse=not a.rerun, echo=True).summary
    prof = plot_swim.analyse(out)["prof"]
    return {"value": value, "wall_s": s["performance"]["wall_s"], "swim": s["swim"],
            "y_rms": np.array(prof["y_rms_m"])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--knob", required=True)
    ap.add_argument("--values", required=True)
    ap.add_argument("--reference")
    ap.add_argument("--set", action="append")
    ap.add_argument("--out")
    ap.add_argument("--sandfish", default="build/sandfish")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rerun", action="store_true", help="run again even if a result exists")
    a = ap.parse_args()
    values = [float(v) for v in a.values.split(",")]
    ref = float(a.reference) if a.reference is not None else values[-1]
    if a.reference is None:
        values = values[:-1]
    stem = os.path.splitext(os.path.basename(a.scene))[0]
    out = a.out or os.path.join("runs", f"convergence_{stem}_{a.knob.replace('.', '_')}")
    os.makedirs(out, exist_ok=True)
    R = run(a, ref, os.path.join(out, f"{ref:g}"))
    rows = [run(a, v, os.path.join(out, f"{v:g}")) for v in values]
    for r in rows:
        r["err"] = {k: abs(r["swim"][k] / R["swim"][k] - 1) for k in SCALARS}
        r["err"]["y_rms_profile"] = float(np.abs(r["y_rms"] - R["y_rms"]).max() / R["y_rms"].max())
    keys = SCALARS + ["y_rms_profile"]
    lines = [f"# Convergence of `{a.scene}` in `{a.knob}`", "",
             f"Reference: `{a.knob} = {ref:g}` (wall {R['wall_s']:.1f} s; "
             + ", ".join(f"{k} {R['swim'][k]:.4g}" for k in SCALARS) + ").", "",
             "| " + a.knob + " | wall (s) | " + " | ".join(keys) + " |",
             "|---:|---:|" + "---:|" * len(keys)]
    for r in rows:
        lines.append(f"| {r['value']:g} | {r['wall_s']:.1f} | "
                     + " | ".join(f"{r['err'][k]:.2e}" for k in keys) + " |")
    # Observed order for step-size knobs: error ~ h^p with h ~ 1/steps_per_contact
    # or h ~ coupling_substeps.
    if a.knob in ("time.steps_per_contact", "swimmer.coupling_substeps") and len(rows) >= 2:
        h = np.array([(1 / r["value"]) if a.knob == "time.steps_per_contact" else r["value"]
                      for r in rows])
        lines += ["", "Observed order p (least-squares slope of log error against log step):", ""]
        for k in keys:
            e = np.array([r["err"][k] for r in rows])
            ok = e > 0
            if ok.sum() >= 2:
                p = np.polyfit(np.log(h[ok]), np.log(e[ok]), 1)[0]
                lines.append(f"- {k}: p = {p:.2f}")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "convergence.md.partial"), "w") as f:
        f.write(text)
    os.replace(os.path.join(out, "convergence.md.partial"), os.path.join(out, "convergence.md"))
    print(text)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k in keys:
        w = [r["wall_s"] for r in rows]
        e = [max(r["err"][k], 1e-16) for r in rows]
        ax.loglog(w, e, "o-", label=k)
        for r, x, y in zip(rows, w, e):
            ax.annotate(f"{r['value']:g}", (x, y), fontsize=7)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("relative deviation from the reference")
    ax.set_title(f"{stem}: {a.knob} (reference {ref:g})", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "convergence.png"), dpi=120)
    print("wrote", os.path.join(out, "convergence.md"), "and convergence.png")


if __name__ == "__main__":
    main()
