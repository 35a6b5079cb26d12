#!/usr/bin/python3
"""Figures and profiles of a study folder (written by `sandfish study`, which
runs this script after aggregating; run it again by hand at any time).

    /usr/bin/python3 scripts/plot_study.py STUDY_FOLDER

Writes into STUDY_FOLDER:
  figures/<stage>_<key>.png/.pdf   each headline number against the varied
                                   parameter, mean with its 95 % interval
                                   (Student t over the seeds) as error bars
  profiles.h5                      for swim stages, per point over its seeds:
                                   y_RMS along the body, tau_RMS, mean power
                                   per joint and per segment, and head drag
                                   and net forward force against the phase of
                                   the cycle (20 bins, fewer where a cycle has fewer than
                                   60 samples): mean, sd, n, 95 %
                                   interval (the per-run profiles are those of
                                   scripts/plot_swim.py)
  figures/<stage>_profiles.png/.pdf  those profiles, mean and interval band
"""
import json
import os
import sys

import h5py
import matplotlib
import numpy as np
from scipy import stats

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_swim  # noqa: E402
import sandfish_tools as sf  # noqa: E402

HEADLINE = {
    "swim": ["swim.mean_forward_speed_m_s", "swim.wave_efficiency", "swim.mean_head_drag_n",
             "swim.mean_actuator_power_w", "swim.head_power_share", "swim.max_yaw_deg"],
    "bed": ["bed.volume_fraction_interior", "bed.coordination", "bed.surface_height_m"],
    "drag": ["drag.drag_n", "drag.steady_lateral_force_n", "drag.mean_rise_fraction"],
}
PHASE_BINS = 20


def interval(x):
    """mean, sd, lo, hi of the rows of x (runs along axis 0)."""
    x = np.asarray(x, float)
    n = x.shape[0]
    m = x.mean(axis=0)
    if n < 2:
        return m, np.full_like(m, np.nan), m, m
    sd = x.std(axis=0, ddof=1)
    h = stats.t.ppf(0.975, n - 1) * sd / np.sqrt(n)
    return m, sd, m - h, m + h


def number_plots(f, stage, kind, plan, out):
    pts = f[f"stages/{stage}/points"]
    labels = [sf.text(x) for x in pts.attrs["labels"]]
    if len(labels) < 2:
        return []
    params = [k for k in pts.attrs if k != "labels"]
    numeric = [k for k in params if k in pts]
    written = []
    for key in HEADLINE.get(kind, []):
        if f"stages/{stage}/scalars/{key}" not in f:
            continue
        g = f[f"stages/{stage}/scalars/{key}"]
        m, lo, hi = g["mean"][()], g["ci95_low"][()], g["ci95_high"][()]
        unit = sf.text(g["mean"].attrs.get("unit", ""))
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        if len(numeric) >= 1:
            x_key = numeric[-1]
            x = pts[x_key][()]
            others = [k for k in params if k != x_key]
            groups = {}
            for i in range(len(labels)):
                tag = ", ".join(f"{k.split('.')[-1]} = {sf.text(pts.attrs[k][i])}" for k in others)
                groups.setdefault(tag, []).append(i)
            for tag, idx in groups.items():
                idx = sorted(idx, key=lambda i: x[i])
                ax.errorbar(x[idx], m[idx], yerr=[m[idx] - lo[idx], hi[idx] - m[idx]], marker="o",
                            capsize=3, label=tag or None)
            ax.set_xlabel(x_key)
            if len(groups) > 1:
                ax.legend(fontsize=8)
        else:
            ax.errorbar(np.arange(len(labels)), m, yerr=[m - lo, hi - m], fmt="o", capsize=4)
            ax.set_xticks(np.arange(len(labels)))
            ax.set_xticklabels([lab.replace(",", "\n") for lab in labels], fontsize=8)
        ax.set_ylabel(key.split(".")[-1] + (f" ({unit})" if unit else ""))
        n = f[f"stages/{stage}/points/runs"][()]
        ax.set_title(f"{stage}: mean and 95 % interval over {n.min()}–{n.max()} seeds"
                     if n.min() != n.max() else
                     f"{stage}: mean and 95 % interval over {n.min()} seeds", fontsize=9)
        fig.tight_layout()
        base = os.path.join(out, "figures", f"{stage}_{key.split('.')[-1]}")
        fig.savefig(base + ".png", dpi=200)
        fig.savefig(base + ".pdf")
        plt.close(fig)
        written.append(base + ".png")
    return written


def run_profiles(run_dir):
    """The profiles of one swim run (plot_swim.analyse) and its phase-binned forces."""
    a = plot_swim.analyse(run_dir)
    p = a["prof"]
    phase = (a["t"] * a["freq"]) % 1.0
    # PHASE_BINS bins, fewer where a cycle holds fewer than 3 samples per bin.
    per_cycle = len(a["t"]) / max(1.0, a["t"][-1] * a["freq"]) if len(a["t"]) else 0
    nb = int(max(4, min(PHASE_BINS, per_cycle // 3)))
    b = np.minimum((phase * nb).astype(int), nb - 1)
    drag = np.array([a["drag"][b == k].mean() if (b == k).any() else np.nan for k in range(nb)])
    net = np.array([a["netx"][b == k].mean() if (b == k).any() else np.nan for k in range(nb)])
    centres = (np.arange(nb) + 0.5) / nb
    return {
        "y_rms_m": (np.array(p["s_segment"]), np.array(p["y_rms_m"])),
        "tau_rms_n_m": (np.array(p["s_joint"]), np.array(p["tau_rms_n_m"])),
        "joint_power_mean_w": (np.array(p["s_joint"]), np.array(p["joint_power_mean_w"])),
        "segment_power_mean_w": (np.array(p["s_segment"]), np.array(p["segment_power_mean_w"])),
        "head_drag_vs_phase_n": (centres, drag),
        "net_forward_force_vs_phase_n": (centres, net),
    }


UNITS = {"y_rms_m": "m", "tau_rms_n_m": "N m", "joint_power_mean_w": "W",
         "segment_power_mean_w": "W", "head_drag_vs_phase_n": "N",
         "net_forward_force_vs_phase_n": "N"}


def profiles(stage, plan, folder, h5):
    runs = [r for r in plan["runs"] if r["stage"] == stage]
    by_point = {}
    for r in runs:
        if os.path.exists(os.path.join(r["dir"], "summary.json")) and \
                os.path.exists(os.path.join(r["dir"], "run.h5")):
            s = json.load(open(os.path.join(r["dir"], "summary.json")))
            if s.get("swim", {}).get("whole_cycles", 0) >= 1:
                by_point.setdefault(r["point"], []).append(r["dir"])
    if not by_point:
        return None
    result = {}
    for point, dirs in by_point.items():
        per = [run_profiles(d) for d in dirs]
        result[point] = {}
        for name in per[0]:
            x = per[0][name][0]
            ys = np.array([q[name][1] for q in per])
            m, sd, lo, hi = interval(ys)
            result[point][name] = (x, m, sd, lo, hi, len(per))
            g = h5.require_group(f"stages/{stage}/{point}/{name}")
            for k, v in [("s" if "phase" not in name else "phase", x), ("mean", m), ("sd", sd),
                         ("ci95_low", lo), ("ci95_high", hi)]:
                if k in g:
                    del g[k]
                d = g.create_dataset(k, data=v)
                if k not in ("s", "phase"):
                    d.attrs["unit"] = UNITS[name]
            g.attrs["n"] = len(per)
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    titles = {"y_rms_m": ("y_RMS along the body (0 tail, 1 snout)", 100, "cm"),
              "tau_rms_n_m": ("tau_RMS along the body", 1e3, "mN m"),
              "joint_power_mean_w": ("mean actuator power per joint", 1e3, "mW"),
              "segment_power_mean_w": ("mean power to the medium per segment", 1e3, "mW"),
              "head_drag_vs_phase_n": ("head drag against the phase of the cycle", 1, "N"),
              "net_forward_force_vs_phase_n": ("net forward force against phase", 1, "N")}
    for ax, (name, (title, scale, unit)) in zip(axes.flat, titles.items()):
        for point, res in sorted(result.items()):
            x, m, sd, lo, hi, n = res[name]
            line, = ax.plot(x, scale * m, label=f"{point} (n = {n})")
            ax.fill_between(x, scale * lo, scale * hi, color=line.get_color(), alpha=0.2, lw=0)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(unit)
        ax.set_xlabel("phase" if "phase" in name else "s / L")
    if len(result) > 1:
        axes.flat[0].legend(fontsize=7)
    fig.suptitle(f"{stage}: mean over seeds, band = 95 % interval (Student t)", fontsize=10)
    fig.tight_layout()
    base = os.path.join(folder, "figures", f"{stage}_profiles")
    fig.savefig(base + ".png", dpi=200)
    fig.savefig(base + ".pdf")
    plt.close(fig)
    return base + ".png"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    h5path = os.path.join(folder, "study.h5")
    if not os.path.exists(h5path):
        sys.exit(f"{h5path}: not found; run `sandfish study STUDY.yaml` (or --aggregate-only)")
    os.makedirs(os.path.join(folder, "figures"), exist_ok=True)
    plan = json.load(open(os.path.join(folder, "plan.json")))
    kinds = {}
    for r in plan["runs"]:
        s = os.path.join(r["dir"], "summary.json")
        if r["stage"] not in kinds and os.path.exists(s):
            kinds[r["stage"]] = json.load(open(s)).get("kind", "")
    written = []
    with h5py.File(h5path, "r") as f:
        for stage in f["stages"]:
            written += number_plots(f, stage, kinds.get(stage, ""), plan, folder)
    tmp = os.path.join(folder, "profiles.h5.partial")
    with h5py.File(tmp, "w") as h5:
        h5.attrs["about"] = ("profiles of the swim stages per point over seeds: "
                             "scripts/plot_study.py")
        for stage in sorted(set(r["stage"] for r in plan["runs"])):
            if kinds.get(stage) == "swim":
                png = profiles(stage, plan, folder, h5)
                if png:
                    written.append(png)
    os.replace(tmp, os.path.join(folder, "profiles.h5"))
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
