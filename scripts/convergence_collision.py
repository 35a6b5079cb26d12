#!/usr/bin/python3
"""Error against time step (and run time) for one head-on collision of two
3.0 mm grains at 0.1 m/s: restitution and contact duration from sandfish at a
ladder of time steps, against a tight scipy integration of
m* x'' = -k x^1.5 - G_n x' x^0.5. Prints a table with the observed order of
convergence and writes convergence_collision.png.

usage: /usr/bin/python3 scripts/convergence_collision.py [OUT_DIR] [--k K --G_n G]
"""
import argparse
import math
import os
import sys

import h5py
import matplotlib
import numpy as np
from scipy.integrate import solve_ivp

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402
R, RHO, V = 1.5e-3, 2470.0, 0.1


def reference(k, gn):
    m = 0.5 * RHO * 4 / 3 * math.pi * R ** 3

    def f(t, y):
        x, u = y
        if x <= 0:
            return [u, 0.0]
        return [u, -max(0.0, k * x ** 1.5 + gn * u * x ** 0.5) / m]

    def touch(t, y):
        return y[0] if t > 1e-9 else 1.0

    touch.terminal, touch.direction = True, -1
    s = solve_ivp(f, [0, 1e-2], [0.0, V], events=touch, rtol=1e-12, atol=1e-18, max_step=1e-7)
    return -s.y_events[0][0][1] / V, s.t_events[0][0]


def run(spc, k, gn, out):
    tc = 3.2180655 * (0.5 * RHO * 4 / 3 * math.pi * R ** 3 / k) ** 0.4 * V ** -0.2
    dt = tc / spc
    gap = 3 * V * dt  # touch after about three steps
    x0 = 0.01 - R - gap / 2
    d = os.path.join(out, f"spc{spc}")
    scene = os.path.join(out, "collision.yaml")
    with open(scene, "w") as f:
        f.write(f"""kind: grains
gravity: [0, 0, 0]
time: {{duration: {2.5 * tc + 4 * dt:.12g}, dt: {dt:.12g}, impact_speed: {V}, min_steps_per_contact: 2}}
material: {{k: {k}, G_n: {gn}}}
container: {{size: [0.02, 0.02, 0.02]}}
grains:
  positions: [[{x0:.15g}, 0.01, 0.01], [{0.02 - x0:.15g}, 0.01, 0.01]]
  velocities: [[{V / 2}, 0, 0], [{-V / 2}, 0, 0]]
output: {{snapshot_interval: {dt:.12g}, observables_interval: 1, thermo_interval: 1}}
""")
    s = sf.run(scene, d).summary
    with h5py.File(os.path.join(d, "run.h5"), "r") as h:
        x = h["particles/grains/position/value"][:, :, 0]
        vx = h["particles/grains/velocity/value"][:, :, 0]
        t = h["particles/grains/position/time"][:]
    g = (x[:, 1] - x[:, 0]) - 2 * R
    cross = [t[i - 1] + (t[i] - t[i - 1]) * g[i - 1] / (g[i - 1] - g[i])
             for i in range(1, len(g)) if (g[i - 1] > 0) != (g[i] > 0)]
    e = (vx[-1, 1] - vx[-1, 0]) / V
    return e, cross[1] - cross[0], s["performance"]["loop_s"], dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out", nargs="?", default=os.path.join(sf.ROOT, "runs", "convergence_collision"))
    ap.add_argument("--k", type=float, default=2e6)
    ap.add_argument("--G_n", type=float, default=15.0)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    e_ref, t_ref = reference(a.k, a.G_n)
    print(f"reference: e = {e_ref:.8f}, contact duration = {t_ref * 1e6:.4f} us (k = {a.k:g}, G_n = {a.G_n:g})")
    ladder = [5, 10, 20, 40, 80, 160, 320]
    rows = []
    print(f"{'steps/contact':>14} {'dt (s)':>10} {'e':>10} {'|de|/e':>10} {'duration err':>13} {'wall (s)':>9}")
    for spc in ladder:
        e, tcon, wall, dt = run(spc, a.k, a.G_n, a.out)
        rows.append((spc, dt, e, abs(e - e_ref) / e_ref, abs(tcon - t_ref) / t_ref, wall))
        print(f"{spc:14d} {dt:10.3g} {e:10.6f} {rows[-1][3]:10.2e} {rows[-1][4]:13.2e} {wall:9.3f}")
    dts = np.array([r[1] for r in rows])
    for col, name in ((3, "restitution"), (4, "contact duration")):
        err = np.array([r[col] for r in rows])
        ok = err > 1e-12
        p = np.polyfit(np.log(dts[ok][-4:]), np.log(err[ok][-4:]), 1)[0]
        print(f"observed order ({name}, 4 finest steps): {p:.2f}")
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    for col, name in ((3, "restitution"), (4, "contact duration")):
        ax[0].loglog(dts, [r[col] for r in rows], "o-", label=name)
        ax[1].loglog([r[5] for r in rows], [r[col] for r in rows], "o-", label=name)
    ax[0].set_xlabel("dt (s)")
    ax[1].set_xlabel("wall time (s)")
    for x in ax:
        x.set_ylabel("relative error")
        x.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "convergence_collision.png"), dpi=120)
    print(f"plot: {a.out}/convergence_collision.png")


if __name__ == "__main__":
    main()
