#!/usr/bin/python3
"""Cheaper swim settings against today's: the verdict of the performance
issue's criterion (target 1) from a study such as
scenes/studies/swim_paper_settings.yaml.

    /usr/bin/python3 scripts/settings_verdict.py STUDY_FOLDER [--stage swims]
        [--reference LABEL] [--out FILE.md] [--json FILE.json] [--figure FILE.png]

A cheaper setting may become the default only where the ensemble mean of
speed, head drag, power and the y_RMS profile stays within the seed 95 %
interval of today's settings (Student t over the reference's beds, n - 1
degrees of freedom). For each point of the stage (each setting) this
prints, beside the reference: n, the wall time per run, each number's mean
with its interval, the paired difference from the reference over the beds
both ran (mean and 95 % interval, % of the reference mean), and whether
the mean lies inside the reference's interval; for the y_RMS profile (60
segments, from scripts/plot_swim.py over the run's whole cycles) the
number of segments whose mean lies outside the reference's interval there
and the largest deviation in units of that interval's half-width. A
setting passes where all four are inside.

Only finished runs count (a summary.json and a run.h5 beside it). The
reference defaults to the stage's first point in the study's plan.json
(today's settings, by the study's convention). It reads run folders, so it
works on a study folder or on its archive (results/<study>, which keeps
each run's run.h5 without the grain snapshots).
"""
import argparse
import json
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_study  # noqa: E402  (interval: the study figures' mean and t interval)
import plot_swim  # noqa: E402

KEYS = [("mean_forward_speed_m_s", "speed (m/s)"), ("mean_head_drag_n", "head drag (N)"),
        ("mean_actuator_power_w", "power (W)")]


def half_width(x):
    """The 95 % Student-t half-width of the mean of the rows of x (NaN for n < 2)."""
    m, _, _, hi = plot_study.interval(x)
    return hi - m if len(x) >= 2 else np.full(np.shape(m), np.nan)


def finished_runs(point_dir):
    """seed number -> run folder, for the finished runs of one point."""
    out = {}
    for name in sorted(os.listdir(point_dir)):
        d = os.path.join(point_dir, name)
        if (name.startswith("seed") and name[4:].isdigit()
                and os.path.exists(os.path.join(d, "summary.json"))
                and os.path.exists(os.path.join(d, "run.h5"))):
            out[int(name[4:])] = d
    return out


def point_order(folder, stage):
    """The stage's point labels in plan order (plan.json), else sorted."""
    plan = os.path.join(folder, "plan.json")
    found = sorted(p for p in os.listdir(os.path.join(folder, stage))
                   if os.path.isdir(os.path.join(folder, stage, p)))
    if not os.path.exists(plan):
        return found
    order = []
    for r in json.load(open(plan))["runs"]:
        if r["stage"] == stage and r["point"] not in order:
            order.append(r["point"])
    return [p for p in order if p in found] + [p for p in found if p not in order]


def load(folder, stage):
    points = {}
    for label in point_order(folder, stage):
        runs = finished_runs(os.path.join(folder, stage, label))
        if not runs:
            continue
        rows = {}
        for seed, d in runs.items():
            an = plot_swim.analyse(d, temperature=False)
            sw = an["summary"]
            rows[seed] = {
                "wall": float(sw["performance"]["wall_s"]),
                **{k: float(sw["swim"][k]) for k, _ in KEYS},
                "y_rms": np.asarray(an["prof"]["y_rms_m"], float),
                "s": np.asarray(an["prof"]["s_segment"], float),
            }
        points[label] = rows
    return points


def judge(ref, arm):
    """The arm against the reference: per key (mean, half, paired d, d_half,
    inside) and the y_RMS profile's (segments outside, worst |dev|/half)."""
    out = {}
    common = sorted(set(ref) & set(arm))
    for k, _ in KEYS:
        r = np.array([ref[s][k] for s in sorted(ref)])
        a = np.array([arm[s][k] for s in sorted(arm)])
        rm, rh = r.mean(), float(half_width(r))
        am, ah = a.mean(), float(half_width(a))
        d = np.array([arm[s][k] - ref[s][k] for s in common])
        dm = d.mean() if len(d) else np.nan
        dh = float(half_width(d)) if len(d) else np.nan
        out[k] = {"mean": am, "half": ah, "ref_mean": rm, "ref_half": rh, "d": dm, "d_half": dh,
                  "n_paired": len(common), "inside": bool(abs(am - rm) <= rh)}
    ry = np.array([ref[s]["y_rms"] for s in sorted(ref)])
    ay = np.array([arm[s]["y_rms"] for s in sorted(arm)])
    rh = half_width(ry)
    diff = np.abs(ay.mean(axis=0) - ry.mean(axis=0))
    dev = diff / rh
    i = int(dev.argmax())
    out["y_rms"] = {"outside": int((dev > 1).sum()), "segments": len(dev),
                    "worst": float(dev[i]), "worst_s": float(ref[sorted(ref)[0]]["s"][i]),
                    "worst_m": float(diff[i]), "worst_relative": float(diff[i] / ry.mean(axis=0)[i]),
                    "largest_relative": float((diff / ry.mean(axis=0)).max()),
                    "inside": bool((dev <= 1).all())}
    return out


def pm(mean, half, digits=".4g", hdigits=".2g"):
    """mean ± half, or the mean alone where one bed gives no interval."""
    return f"{mean:{digits}} ± {half:{hdigits}}" if np.isfinite(half) else f"{mean:{digits}}"


def table(points, reference):
    ref = points[reference]
    head = ("| setting | n | wall per run (min) | " +
            " | ".join(f"{lab}: mean ± 95 %; paired Δ [95 %]; in today's interval" for _, lab in KEYS) +
            " | y_RMS: segments outside today's interval; worst (× half-width, its difference, "
            "% of today's there; the largest % anywhere) | passes |")
    out = [head, "|---|---|---|" + "---|" * len(KEYS) + "---|---|"]
    verdicts = {}
    for label, rows in points.items():
        wall = np.array([r["wall"] for r in rows.values()]) / 60
        cells = []
        if label == reference:
            for k, _ in KEYS:
                v = np.array([r[k] for r in rows.values()])
                cells.append(f"{v.mean():.4g} ± {float(half_width(v)):.2g} (today)")
            cells.append("(today)")
            cells.append("reference")
        else:
            j = judge(ref, rows)
            verdicts[label] = j
            for k, _ in KEYS:
                c = j[k]
                rel = 100 * c["d"] / c["ref_mean"]
                lo = 100 * (c["d"] - c["d_half"]) / c["ref_mean"]
                hi = 100 * (c["d"] + c["d_half"]) / c["ref_mean"]
                iv = f"[{lo:+.1f}, {hi:+.1f}]" if np.isfinite(c["d_half"]) else "(one bed)"
                if c["n_paired"] != len(rows):
                    iv += f" over the {c['n_paired']} beds both ran"
                cells.append(f"{pm(c['mean'], c['half'])}; {rel:+.1f} % {iv}; "
                             f"{'yes' if c['inside'] else 'no'}")
            y = j["y_rms"]
            cells.append(f"{y['outside']} of {y['segments']}; {y['worst']:.2f} at s = "
                         f"{y['worst_s']:.2f} ({1e3 * y['worst_m']:.2f} mm, "
                         f"{100 * y['worst_relative']:.1f} %; largest {100 * y['largest_relative']:.1f} %)")
            ok = all(j[k]["inside"] for k, _ in KEYS) and y["inside"]
            j["passes"] = ok
            cells.append("yes" if ok else "no")
        out.append(f"| {label} | {len(rows)} | {pm(wall.mean(), float(half_width(wall)), '.1f', '.1f')} | "
                   + " | ".join(cells) + " |")
    return "\n".join(out), verdicts


def figure(points, reference, path):
    fig, ax = plt.subplots(figsize=(6.4, 4))
    ref = points[reference]
    s = ref[sorted(ref)[0]]["s"]
    ry = np.array([r["y_rms"] for r in ref.values()])
    m, h = ry.mean(axis=0), half_width(ry)
    ax.fill_between(s, 1e3 * (m - h), 1e3 * (m + h), color="0.8", label=f"{reference} (95 %)")
    ax.plot(s, 1e3 * m, color="k", lw=1)
    for label, rows in points.items():
        if label == reference:
            continue
        ay = np.array([r["y_rms"] for r in rows.values()])
        ax.plot(s, 1e3 * ay.mean(axis=0), lw=1.2, label=f"{label} (n = {len(rows)})")
    ax.set_xlabel("s / L (tail 0, snout 1)")
    ax.set_ylabel("y_RMS (mm)")
    ax.legend(fontsize=7)
    ax.set_title("y_RMS along the body: each setting's mean against today's interval", fontsize=9)
    fig.tight_layout()
    tmp = path + ".partial.png"
    fig.savefig(tmp, dpi=200)
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--stage", default="swims")
    ap.add_argument("--reference", help="the label of today's settings (default: the first point)")
    ap.add_argument("--out", help="write the table here too (Markdown)")
    ap.add_argument("--json", help="write each setting's numbers and verdict here (JSON)")
    ap.add_argument("--figure", help="the y_RMS profiles against today's interval (PNG)")
    a = ap.parse_args()
    if not os.path.isdir(os.path.join(a.folder, a.stage)):
        sys.exit(f"{a.folder}: no stage folder '{a.stage}' (pass --stage)")
    points = load(a.folder, a.stage)
    if not points:
        sys.exit(f"{a.folder}/{a.stage}: no finished run (a summary.json beside a run.h5)")
    if a.reference is None and not os.path.exists(os.path.join(a.folder, "plan.json")):
        sys.exit(f"{a.folder}: no plan.json (an archive keeps none), so the first point is not "
                 "known; name today's settings with --reference, one of: " + ", ".join(points))
    reference = a.reference or next(iter(points))
    if reference not in points:
        sys.exit(f"--reference {reference}: not a point with finished runs; those are: "
                 + ", ".join(points))
    if len(points[reference]) < 2:
        sys.exit(f"{reference}: {len(points[reference])} finished run(s); the reference's "
                 "interval needs two beds or more")
    text, verdicts = table(points, reference)
    print(text)
    for path, body in ((a.out, text + "\n"),
                       (a.json, json.dumps({"reference": reference, "settings": verdicts},
                                           indent=1) + "\n")):
        if path:
            tmp = path + ".partial"
            with open(tmp, "w") as f:
                f.write(body)
            os.replace(tmp, path)
    if a.figure:
        figure(points, reference, a.figure)
        print(f"figure: {a.figure}")


if __name__ == "__main__":
    main()
