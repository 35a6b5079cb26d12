#!/usr/bin/python3
"""The forward-speed oscillation of the paper study's swims, smoothed several ways.

    /usr/bin/python3 scripts/speed_oscillation.py [runs/studies/paper]

Row p2p_U22 of docs/paper.md finds the forward speed swinging 1.3 times its
mean peak to peak, the paper about 0.6 (Fig. 4). One candidate cause is that
the paper's curve is smoother than ours: an average over beds, or fewer
harmonics. This reads each swim's centre-of-mass velocity
(observables/swimmer/com_velocity, every 1 ms) over the window its summary
averages (the whole cycles after the actuation starts), projects it on the
summary's forward direction and prints, per bed and for the mean curve of
the beds (the beds start together, so their samples share times):
- p2p H: the peak-to-peak over the mean speed of the Fourier series in
  harmonics of f up to H f (H = 10 is the summary's
  speed_oscillation_p2p_over_mean; the recorded samples are coarser than the
  summary's own, so the two agree to 0.3 %);
- 2f alone: twice the 2 f harmonic's amplitude over the mean;
- raw: (max - min) / mean of the samples themselves.
The mean curve's p2p is that of the beds' averaged samples, so it is what a
four-bed average like the paper's would show. Last, the same for RFT's 3dof
swims at A/lambda = 0.22 (stage rft: the paper's laws, rate-independent, no
inertia, no grains; observables/rft/com_velocity over their whole cycles),
the oscillation the gait alone makes in a smooth frictional medium.
"""
import argparse
import os

import h5py
import numpy as np

import plot_swim
from paper_report import SWIMS, Study

HARMONICS = (2, 4, 6, 10)


def forward_speed(r):
    """The summary's window and forward direction, as plot_swim.analyse takes them."""
    a = plot_swim.analyse(r["dir"], temperature=False)
    return a["freq"], a["t"], a["vx"]


def rft_forward_speed(r):
    sc = r["summary"]["scene"]
    f, cycles = float(sc["swimmer"]["frequency"]), float(sc["rft"]["cycles"])
    with h5py.File(os.path.join(r["dir"], "run.h5"), "r") as h:
        t = h["observables/rft/com_velocity/time"][:]
        v = h["observables/rft/com_velocity/value"][:]
    w = t < cycles / f - 1e-9  # the last sample repeats the first phase
    ex = v[w].mean(axis=0) / np.linalg.norm(v[w].mean(axis=0))
    return f, t[w] - t[0], v[w] @ ex


def measures(f, t, v):
    mean = v.mean()
    coef = {h: 2 * np.mean(v * np.exp(-2j * np.pi * h * f * t)) for h in range(1, 11)}
    ph = 2 * np.pi * np.arange(1000) / 1000
    out = {}
    for H in HARMONICS:
        x = mean + sum((coef[h] * np.exp(1j * h * ph)).real for h in range(1, H + 1))
        out[f"p2p {H}"] = (x.max() - x.min()) / mean
    out["2f alone"] = 2 * abs(coef[2]) / mean
    out["raw"] = (v.max() - v.min()) / mean
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", nargs="?", default="runs/studies/paper")
    a = ap.parse_args()
    S = Study(a.folder)
    sets = [("uniform, natural beds", S.select("swims", **SWIMS["U22"])),
            ("tapered, natural beds", S.select("swims", **SWIMS["T22"])),
            ("uniform, denser beds", S.select("swims_dense"))]
    cols = [f"p2p {H}" for H in HARMONICS] + ["2f alone", "raw"]
    print("| swims | bed | summary | " + " | ".join(cols) + " |")
    print("|---|---|---:|" + "---:|" * len(cols))
    for label, runs in sets:
        runs = sorted(Study.done(runs), key=lambda r: r.get("seed"))
        if not runs:
            continue
        series = []
        for r in runs:
            f, t, v = forward_speed(r)
            series.append(v)
            m = measures(f, t, v)
            s = r["summary"]["swim"]["speed_oscillation_p2p_over_mean"]
            print(f"| {label} | {r.get('seed')} | {s:.3f} | "
                  + " | ".join(f"{m[c]:.3f}" for c in cols) + " |")
        n = min(len(x) for x in series)
        m = measures(f, t[:n], np.mean([x[:n] for x in series], axis=0))
        print(f"| {label} | mean curve of {len(runs)} | — | "
              + " | ".join(f"{m[c]:.3f}" for c in cols) + " |")
    for body in ("uniform", "tapered"):
        for r in Study.done(S.select("rft", swimmer__body=body, rft__model="3dof",
                                     swimmer__a_over_lambda=0.22)):
            m = measures(*rft_forward_speed(r))
            print(f"| {body}, RFT 3dof | — | — | " + " | ".join(f"{m[c]:.3f}" for c in cols)
                  + " |")


if __name__ == "__main__":
    main()
