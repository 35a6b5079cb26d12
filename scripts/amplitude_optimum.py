#!/usr/bin/python3
"""How far the fastest amplitude of the paper study's DEM swims is fixed.

    /usr/bin/python3 scripts/amplitude_optimum.py [runs/studies/paper] [--draws 20000]

Row opt_dem of docs/paper.md takes the vertex of the parabola through the
fastest DEM swim and its two neighbours (paper_report.vertex). This prints,
for the uniform body in bed 1 (stages amplitude and swims):
- the DEM speeds and that vertex, and cubic fits through four or five points;
- the estimator's bias on this grid, measured on the RFT curves (stage rft),
  whose finer grid fixes their optimum: the vertex on the full RFT grid
  against the vertex on the DEM's amplitudes only;
- the vertex's spread when each DEM speed is perturbed by the relative
  standard deviation of the four beds' speeds at A/lambda = 0.22 (95 %).
docs/paper-causes.yaml (`opt_dem`) quotes these numbers.
"""
import argparse

import numpy as np

from paper_report import Study, vertex


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", nargs="?", default="runs/studies/paper")
    ap.add_argument("--draws", type=int, default=20000)
    a = ap.parse_args()
    S = Study(a.folder)
    runs = S.select("amplitude") + S.select("swims", swimmer__body="uniform",
                                            swimmer__incline_deg=0)
    bed1 = [r for r in Study.done(runs) if r.get("seed") == 1]
    dem = dict(sorted((float(S.value(r, "swimmer.a_over_lambda")),
                       r["summary"]["swim"]["mean_forward_speed_m_s"]) for r in bed1))
    x = np.array(list(dem)), np.array(list(dem.values()))
    print("DEM, bed 1: " + ", ".join(f"{k:g}: {v:.4f}" for k, v in dem.items()) + " m/s")
    print(f"  vertex {vertex(*x):.4f}")
    fine = np.linspace(x[0].min(), x[0].max(), 20001)
    for deg, lo, hi in ((3, 1, 6), (3, 2, 6), (3, 1, 5)):
        if hi <= len(x[0]):
            p = np.polyfit(x[0][lo:hi], x[1][lo:hi], deg)
            m = (fine >= x[0][lo]) & (fine <= x[0][hi - 1])
            print(f"  cubic through {', '.join(f'{v:g}' for v in x[0][lo:hi])}: "
                  f"{fine[m][np.argmax(np.polyval(p, fine[m]))]:.4f}")
    for model in ("forward", "3dof"):
        pts = {float(r["summary"]["rft"]["a_over_lambda"]): r["summary"]["rft"]["speed_m_s"]
               for r in Study.done(S.select("rft", swimmer__body="uniform", rft__model=model))}
        on = [k for k in sorted(pts) if any(abs(k - d) < 1e-9 for d in dem)]
        full = vertex(sorted(pts), [pts[k] for k in sorted(pts)])
        coarse = vertex(on, [pts[k] for k in on])
        print(f"RFT ({model}): vertex {full:.4f} on its {len(pts)} amplitudes, {coarse:.4f} on "
              f"the DEM's {len(on)}: bias {coarse - full:+.4f}")
    at22 = [r["summary"]["swim"]["mean_forward_speed_m_s"] for r in Study.done(
        S.select("swims", swimmer__body="uniform", swimmer__a_over_lambda=0.22,
                 swimmer__incline_deg=0))]
    sd = np.std(at22, ddof=1) / np.mean(at22)
    rng = np.random.default_rng(1)
    v = [vertex(x[0], x[1] * (1 + sd * rng.standard_normal(len(x[1])))) for _ in range(a.draws)]
    lo, hi = np.percentile(v, [2.5, 97.5])
    print(f"four beds at 0.22: {len(at22)} speeds, relative s.d. {100 * sd:.2f} %; "
          f"the vertex with each speed perturbed so: {lo:.4f} to {hi:.4f} (95 %)")


if __name__ == "__main__":
    main()
