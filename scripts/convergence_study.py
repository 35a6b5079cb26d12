#!/usr/bin/python3
"""The swim's error against its run time, from the numerical-parameter
studies (scenes/studies/swim_timestep.yaml, swim_active_margin.yaml,
swim_coupling.yaml): for each setting, the ensemble mean's deviation from
the reference setting (paired by bed, 95 % interval) beside the mean wall
time of a run. Prints the Markdown tables of docs/stability.md and draws
docs/img/swim_error_vs_time.png (and .pdf).

    /usr/bin/python3 scripts/convergence_study.py STUDY_FOLDER [STUDY_FOLDER ...] \
        [--figure docs/img/swim_error_vs_time.png]
"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402

KEYS = [("swim.mean_forward_speed_m_s", "speed"), ("swim.mean_head_drag_n", "head drag"),
        ("swim.mean_actuator_power_w", "power"), ("swim.wave_efficiency", "η")]


def analyse(folder):
    f = h5py.File(os.path.join(folder, "study.h5"), "r")
    pts = f["stages/swims/points"]
    key = [k for k in pts.attrs if k != "labels"][0]
    values = [sf.text(v) for v in pts.attrs[key]]
    sc = f["stages/swims/scalars"]
    if "swim.mean_forward_speed_m_s/mean" not in sc:
        raise SystemExit(f"{folder}: the swims measured no whole cycle (no swim numbers in "
                         "their summaries); lengthen time.duration")
    wall = sc["performance.wall_s/mean"][()]
    wall_hw = 0.5 * (sc["performance.wall_s/ci95_high"][()] - sc["performance.wall_s/ci95_low"][()])
    n = sc["performance.wall_s/n"][()]
    comps = {}
    for c in f["compare"].values():
        comps[sf.text(c.attrs["a"])] = c
    ref = [v for v in values if v not in comps]
    rows = []
    for i, v in enumerate(values):
        row = {"value": v, "n": int(n[i]), "wall": wall[i], "wall_hw": wall_hw[i], "keys": {}}
        for k, _ in KEYS:
            m = sc[f"{k}/mean"][i]
            hw = 0.5 * (sc[f"{k}/ci95_high"][i] - sc[f"{k}/ci95_low"][i])
            d = None
            if v in comps and k in comps[v]:
                g = comps[v][k]
                d = (g["relative"][0], g["ci95_low"][0] / abs(m - g["difference"][0]),
                     g["ci95_high"][0] / abs(m - g["difference"][0]))
            row["keys"][k] = (m, hw, d)
        rows.append(row)
    return key, ref[0] if ref else values[-1], rows


def table(key, ref, rows):
    out = [f"`{key}` (reference {ref}; deviation = paired mean difference from it over the "
           "same beds, % of the reference mean, with its 95 % interval)", "",
           "| " + key.split(".")[-1] + " | n | wall per run (s) | " +
           " | ".join(f"{lab}: mean ± 95 %, deviation" for _, lab in KEYS) + " |",
           "|---|---|---|" + "---|" * len(KEYS)]
    for r in rows:
        cells = []
        for k, _ in KEYS:
            m, hw, d = r["keys"][k]
            s = f"{m:.4g} ± {hw:.2g}"
            if d is not None and d[1] == d[1]:  # an interval (two seeds or more)
                s += f", {100 * d[0]:+.1f} % [{100 * d[1]:+.1f}, {100 * d[2]:+.1f}]"
            elif d is not None:
                s += f", {100 * d[0]:+.1f} % (one seed: no interval)"
            else:
                s += ", (reference)"
            cells.append(s)
        out.append(f"| {r['value']} | {r['n']} | {r['wall']:.1f} ± {r['wall_hw']:.1f} | " +
                   " | ".join(cells) + " |")
    return "\n".join(out)


def figure(studies, path):
    """Each study's deviations (95 % interval bars) against wall time."""
    fig, axes = plt.subplots(1, len(KEYS), figsize=(4 * len(KEYS), 3.6), sharex=True)
    markers = "osd^v"
    for si, (key, ref, rows) in enumerate(studies):
        for ax, (k, lab) in zip(axes, KEYS):
            xs, ys, lo, hi, names = [], [], [], [], []
            for r in rows:
                d = r["keys"][k][2]
                if d is None:
                    continue
                xs.append(r["wall"])
                ys.append(100 * d[0])
                lo.append(100 * (d[0] - d[1]) if d[1] == d[1] else 0)
                hi.append(100 * (d[2] - d[0]) if d[2] == d[2] else 0)
                names.append(r["value"])
            if not xs:
                continue
            ax.errorbar(xs, ys, yerr=[lo, hi], fmt=markers[si % len(markers)], capsize=3,
                        label=key.split(".")[-1])
            for x, y, nm in zip(xs, ys, names):
                ax.annotate(nm, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
            ax.axhline(0, color="0.6", lw=0.8)
            ax.set_title(f"({'abcd'[KEYS.index((k, lab))]}) {lab}", loc="left", fontsize=10)
            ax.set_xlabel("wall time per run (s)")
    axes[0].set_ylabel("deviation from the reference (%)")
    if len(studies) > 1:
        axes[0].legend(fontsize=7)
    fig.suptitle("Ensemble-mean deviation (paired by bed, 95 % interval) against run time",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=200)
    fig.savefig(os.path.splitext(path)[0] + ".pdf")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+")
    ap.add_argument("--figure", default="docs/img/swim_error_vs_time.png")
    a = ap.parse_args()
    studies = [analyse(d) for d in a.folders]
    for key, ref, rows in studies:
        print(table(key, ref, rows))
        print()
    figure(studies, a.figure)
    print(f"figure: {a.figure}")


if __name__ == "__main__":
    main()
