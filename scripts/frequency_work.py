#!/usr/bin/python3
"""Work per cycle against frequency in the paper study, and the rate law's share of it.

    /usr/bin/python3 scripts/frequency_work.py [runs/studies/paper] [--rate 1.39]

Rows cot_f_uniform and cot_f_tapered of docs/paper.md ask whether the
cost of transport is independent of the frequency, as the paper finds
(Fig. 12, Table 3: power through the origin, speed proportional to f). For
each body in bed 1 (stage frequency, and the 4 Hz swim of stage swims) this
prints, over the summary's whole cycles:
- actuator power, forward speed, work per cycle P/f, stride (distance per
  cycle) v/f, wave efficiency, cost of transport, head drag;
- the rate law's factor: the medium's power, segment by segment and sample by
  sample (observables/swimmer/segment_power), weighted by 1 + RATE |v| with v
  the segment's speed (link_velocity). Granular drag measured at constant speed
  grows as 1 + RATE v (docs/drag.md, 'Speed'; 1.39 s/m broadside), so a
  medium obeying it exactly, with the same kinematics per cycle at every f,
  would make the work per cycle proportional to the factor
  <P> / <P / (1 + RATE |v|)>: the work per cycle divided by it is then
  what a rate-independent medium would need, and constant in f if the rate
  law is the whole story;
- the head's rate: the c for which 1 + c v, v the forward speed, carries the
  head drag from the lowest frequency to the highest (the rate an RFT head
  law needs to match it: scenes/studies/rft_sweep.yaml, stage rate).
The changes are quoted from the lowest frequency (or --from F) to the highest.
docs/paper-causes.yaml (`cot_f_uniform`) quotes these numbers.
"""
import argparse
import os

import h5py
import numpy as np

from paper_report import SWIMS, Study, swim_window


def rate_factor(r, rate):
    _, t0, t1 = swim_window(r["summary"])
    with h5py.File(os.path.join(r["dir"], "run.h5"), "r") as h:
        t = h["observables/swimmer/segment_power/time"][:]
        P = h["observables/swimmer/segment_power/value"][:]
        V = h["observables/swimmer/link_velocity/value"][:]
    w = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    P, speed = P[w], np.linalg.norm(V[w], axis=2)
    return P.sum() / (P / (1 + rate * speed)).sum(), np.sqrt((P * speed ** 2).sum() / P.sum())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", nargs="?", default="runs/studies/paper")
    ap.add_argument("--rate", type=float, default=1.39, help="the rate law's slope (s/m)")
    ap.add_argument("--from", dest="start", type=float, default=None,
                    help="quote the changes from this frequency (Hz; default the lowest)")
    a = ap.parse_args()
    S = Study(a.folder)
    for body, key in (("uniform", "U22"), ("tapered", "T22")):
        runs = S.select("frequency", swimmer__body=body) + \
            [r for r in S.select("swims", **SWIMS[key]) if r.get("seed") == 1]
        runs = sorted(Study.done(runs), key=lambda r: swim_window(r["summary"])[0])
        print(f"{body} body, bed 1, A/lambda = 0.22: {len(runs)} frequencies")
        if not runs:
            continue
        print(f"  {'f (Hz)':>6} {'P (W)':>7} {'v (m/s)':>8} {'W/cyc (J)':>9} {'stride (mm)':>11} "
              f"{'eta':>6} {'CoT':>6} {'head (N)':>8} {'speed* (m/s)':>12} {'factor':>7} "
              f"{'W/factor':>8}")
        rows = []
        for r in runs:
            f = swim_window(r["summary"])[0]
            s = r["summary"]["swim"]
            P, v = s["mean_actuator_power_w"], s["mean_forward_speed_m_s"]
            k, vs = rate_factor(r, a.rate)
            rows.append((f, P / f, v / f, s["cost_of_transport_dimensionless"], k, v,
                         s["mean_head_drag_n"]))
            print(f"  {f:6g} {P:7.4f} {v:8.4f} {P / f:9.4f} {1000 * v / f:11.2f} "
                  f"{s['wave_efficiency']:6.3f} {s['cost_of_transport_dimensionless']:6.1f} "
                  f"{s['mean_head_drag_n']:8.3f} {vs:12.3f} {k:7.3f} {P / f / k:8.4f}")
        if len(rows) >= 2:
            R = np.array(rows)
            lo, hi = R[0], R[-1]
            if a.start is not None:
                lo = R[np.argmin(np.abs(R[:, 0] - a.start))]
            print(f"  from {lo[0]:g} to {hi[0]:g} Hz: work per cycle {100 * (hi[1] / lo[1] - 1):+.1f} %, "
                  f"stride {100 * (hi[2] / lo[2] - 1):+.1f} %, CoT {100 * (hi[3] / lo[3] - 1):+.1f} %; "
                  f"the rate law's factor {100 * (hi[4] / lo[4] - 1):+.1f} %, work per cycle "
                  f"divided by it {100 * (hi[1] / hi[4] / (lo[1] / lo[4]) - 1):+.1f} %")
            r = hi[6] / lo[6]
            print(f"  head drag {lo[6]:.3f} to {hi[6]:.3f} N ({100 * (r - 1):+.1f} %) while the speed "
                  f"grows {hi[5] / lo[5]:.2f} times: 1 + c v with c = {(r - 1) / (hi[5] - r * lo[5]):.2f} s/m")
            q = R[:, 1] / R[:, 4]
            print(f"  work per cycle over the factor: spread (max - min) / min {100 * (q.max() / q.min() - 1):.1f} % "
                  f"(the work per cycle itself: {100 * (R[:, 1].max() / R[:, 1].min() - 1):.1f} %)")
    print("speed*: the power-weighted RMS segment speed")


if __name__ == "__main__":
    main()
