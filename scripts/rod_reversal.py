#!/usr/bin/python3
"""The oscillating rod around its reversals, from a drag run's run.h5.

    /usr/bin/python3 scripts/rod_reversal.py RUN.h5 [RUN.h5 ...] [--rate 1.39] [--steady N]
        [--series T0 T1 [--figure F.png]]

For each run (a `drag` scene with `motion: oscillate`), per half-cycle after
the first, between velocity reversals:
- the rise: the fraction of the half-cycle, and the travel, before the lateral
  force first reaches 50, 80, 90 and 95 % of its steady value (the mean over
  the half-cycle's second half, as `summary.json`'s `rise_fraction_of_half_cycle`
  takes it at 90 %);
- the force (N, positive in the new direction) 1 mm before the reversal,
  0.5, 1, 2 and 4 mm after it, and mid-stroke (16 mm);
- with --rate C: the 90 % rise again after dividing the force by 1 + C |v|
  (the constant-speed rate law, C in s/m; docs/drag.md, 'Speed').
Then, from the last grain snapshot (stop a run at a reversal with
`--set time.duration=...`): the grains' mean velocity along the rod's motion
and their packing fraction in slabs out from each long face, over the rod's
length and height; "+" is the direction the rod moved in before the snapshot;
and the force the grains put on each face of the rod, rebuilt from that
snapshot with the run's own contact law (normal, damping and friction:
docs/physics.md), checked against the force the run recorded at that step;
with --series T0 T1, the same for every snapshot in that window (a run with
`--set output.snapshot_interval=...`).
docs/paper-causes.yaml (`rise_freq`) quotes these numbers.
"""
import argparse
import json

import h5py
import numpy as np


def half_cycles(v):
    """Index ranges [a, b) between sign changes of the rod's lateral velocity."""
    k = np.where(np.sign(v[1:]) != np.sign(v[:-1]))[0]
    return [(k[i] + 1, k[i + 1]) for i in range(1, len(k) - 1) if k[i + 1] - k[i] > 10]


def series(h, rate):
    t = h["observables/rod/lateral_force/time"][:]
    F = h["observables/rod/lateral_force/value"][:]
    P = h["observables/rod/position/value"][:]
    V = h["observables/rod/velocity/value"][:]
    ax = int(np.argmax(P.std(0)))  # the axis the rod oscillates along
    x, v = P[:, ax], V[:, ax]
    print(f"  peak rod speed {np.abs(v).max():.3f} m/s")
    for a, b in half_cycles(v):
        half = t[b] - t[a]
        sgn = np.sign(F[a + (b - a) // 2:b].mean())
        G = F * sgn
        level = G[a + (b - a) // 2:b].mean()
        travel = np.abs(x[a:b] - x[a])
        rise = []
        for thr in (0.5, 0.8, 0.9, 0.95):
            j = int(np.argmax(G[a:b] >= thr * level))
            rise.append(f"{100 * thr:.0f} %: {(t[a + j] - t[a]) / half:.3f} ({1000 * travel[j]:.1f} mm)")
        before = a - 1 - int(np.argmax(np.abs(x[a - 1::-1] - x[a - 1]) >= 0.001))
        after = [G[a + min(int(np.searchsorted(travel, d)), b - a - 1)] for d in (0.0005, 0.001, 0.002, 0.004, 0.016)]
        line = (f"  t {t[a]:.4f} s, steady {level:.2f} N; rise to {'; '.join(rise)}\n"
                f"    force 1 mm before {G[before]:+.2f} N; after 0.5, 1, 2, 4, 16 mm: "
                + ", ".join(f"{f:+.2f}" for f in after) + " N")
        if rate:
            Gc = G / (1 + rate * np.abs(v))
            lc = Gc[a + (b - a) // 2:b].mean()
            j = int(np.argmax(Gc[a:b] >= 0.9 * lc))
            line += f"\n    divided by 1 + {rate} |v|: 90 % rise {(t[a + j] - t[a]) / half:.3f}"
        print(line)
    return ax


def beside(h, ax):
    if "particles/grains/position" not in h:
        print("  no grain snapshot (an archived run keeps only its observables)")
        return
    P = h["particles/grains/position/value"][-1]
    V = h["particles/grains/velocity/value"][-1]
    R = h["particles/grains/radius"][:]
    tt = h["particles/grains/position/time"][-1]
    vert = h["visual/rod/vertices/value"][-1]
    lo, hi = vert.min(0), vert.max(0)
    tr = h["observables/rod/velocity/time"][:]
    vr = h["observables/rod/velocity/value"][:, ax]
    s_old = np.sign(vr[np.searchsorted(tr, tt - 0.01)])
    other = [k for k in range(3) if k != ax]
    inside = np.ones(len(P), bool)
    area = 1.0
    for k in other:
        inside &= (P[:, k] > lo[k]) & (P[:, k] < hi[k])
        area *= hi[k] - lo[k]
    print(f"  last snapshot t = {tt:.4f} s, rod velocity {vr[-1]:+.4f} m/s")
    for name, side in (("ahead (the old front)", s_old), ("behind (the new front)", -s_old)):
        face = hi[ax] if side > 0 else lo[ax]
        d = (P[:, ax] - face) * side
        vel, phi = [], []
        for a, b in ((0.0, 0.003), (0.003, 0.006), (0.006, 0.01), (0.01, 0.02)):
            m = inside & (d > a) & (d <= b)
            vel.append(f"{1000 * a:.0f}-{1000 * b:.0f} mm {100 * (V[m, ax] * s_old).mean():+.2f}")
        for a, b in ((0.0015, 0.006), (0.006, 0.012), (0.012, 0.024)):
            m = inside & (d > a) & (d <= b)
            phi.append(f"{1000 * a:.1f}-{1000 * b:.0f} mm {(4 / 3 * np.pi * R[m] ** 3).sum() / (area * (b - a)):.3f}")
        print(f"    {name}: velocity (cm/s) {'; '.join(vel)}\n      packing {'; '.join(phi)}")


FACES = ("-x end cap", "+x end cap", "-y face", "+y face", "bottom", "top")


def law(h):
    """The run's summary, contact law and grain radii, read once per file."""
    s = json.loads(h["parameters/summary"][()])
    if s["drag"].get("motion") == "replay":
        raise SystemExit(f"{h.filename}: a replayed rod turns; the face rebuild takes a rod "
                         "that only translates (motion constant or oscillate)")
    m = s["scene"]["material"]
    k, G, mu, kappa, rho = (float(m[q]) for q in ("k", "G_n", "mu_bp", "slip_kappa", "density"))
    return dict(summary=s, k=k, G=G, mu=mu, kappa=kappa, rho=rho, dt=float(s["time"]["dt_s"]),
                R=h["particles/grains/radius"][:])


def box(vert):
    """The rod's box from its eight vertices: centre, unit axes (rows), half-sizes;
    None where the vertices are not a box."""
    o = vert[0]
    E = np.array([vert[4] - o, vert[1] - o, vert[3] - o])  # the box's three edges from vertex 0
    L = np.linalg.norm(E, axis=1)
    U = E / L[:, None]
    if abs(U @ U.T - np.eye(3)).max() > 1e-9:
        return None
    return o + E.sum(0) / 2, U, L / 2


def rebuild(h, i, lw):
    """The grains' contacts with the rod in snapshot i, with the run's law lw (law()).

    The rod is the box of its eight vertices; each grain's contact is with its
    nearest point on the box (a centre inside leaves through the nearest face),
    overlap d = r - distance, and the law is the run's (docs/physics.md):
    F_n = k d^1.5 - G_n v_n d^0.5, friction mu_bp F_n against the slip of the
    grain's contact point, capped at kappa (2/7) m / dt below the slip speed
    where that is smaller. A contact on an edge counts for the face whose
    normal is nearest its own. The faces are named in the rod's own frame
    (x along the edge from vertex 0 to vertex 4, its axis; for the oscillating
    rod at heading 90 degrees that frame is the world's). The rod is taken to
    translate only, as every drag motion but `replay` does. Returns None where
    the rod is not a box."""
    frame = box(h["visual/rod/vertices/value"][i])
    if frame is None:
        return None
    c, U, half = frame
    k, G, mu, kappa, rho, dt, R = (lw[q] for q in ("k", "G", "mu", "kappa", "rho", "dt", "R"))
    P = h["particles/grains/position/value"][i]
    V = h["particles/grains/velocity/value"][i]
    W = h["particles/grains/angular_velocity/value"][i]
    q = (P - c) @ U.T  # local coordinates
    near = np.all(np.abs(q) < half + R[:, None], axis=1)
    q, Vn, Wn, Rn = q[near], V[near], W[near], R[near]
    cl = np.clip(q, -half, half)
    out = np.any(np.abs(q) > half, axis=1)
    dvec = q - cl
    dist = np.linalg.norm(dvec, axis=1)
    nl = np.zeros_like(q)
    nl[out] = dvec[out] / dist[out, None]
    # a centre inside the box leaves through its nearest face
    ins = ~out
    gap = half - np.abs(q[ins])
    j = np.argmin(gap, axis=1)
    nl[ins, j] = np.sign(q[ins, j])
    dist[ins] = -gap[np.arange(len(j)), j]
    d = Rn - dist
    touch = d > 0
    nl, d, Vn, Wn, Rn = nl[touch], d[touch], Vn[touch], Wn[touch], Rn[touch]
    n = nl @ U  # world normal, from the rod towards the grain
    a = Rn - d / 2
    vrod = h["particles/rod/velocity/value"][i, 0]
    vc = Vn + np.cross(Wn, -a[:, None] * n) - vrod  # grain's contact point relative to the rod
    vn = (vc * n).sum(1)
    fn = np.maximum(0.0, (k * d - G * vn) * np.sqrt(d))
    vt = vc - vn[:, None] * n
    vts = np.linalg.norm(vt, axis=1)
    cmax = kappa * (2 / 7) * rho * 4 / 3 * np.pi * Rn ** 3 / dt
    cf = np.where(vts * cmax > mu * fn, mu * fn / np.maximum(vts, 1e-300), cmax)
    ka = np.argmax(np.abs(nl), axis=1)
    return dict(lab=ka * 2 + (nl[np.arange(len(nl)), ka] > 0), f_rod=cf[:, None] * vt - fn[:, None] * n,
                f_normal=-fn[:, None] * n, f_friction=cf[:, None] * vt, fn=fn,
                damping=G * vn * np.sqrt(d), recorded=h["particles/rod/force/value"][i, 0],
                t=h["particles/grains/position/time"][i])


def faces(h, ax, steady_given):
    """Each face's share of the grains' force on the rod, from the last snapshot."""
    if "particles/grains/position" not in h:
        return
    lw = law(h)
    r = rebuild(h, -1, lw)
    if r is None:
        print("  the rod is not a box: no face forces")
        return
    lab, f_rod = r["lab"], r["f_rod"]
    total = f_rod.sum(0)
    print(f"  face forces at t = {r['t']:.4f} s "
          f"({len(lab)} contacts; rebuilt total along the motion {total[ax]:+.3f} N, "
          f"recorded {r['recorded'][ax]:+.3f} N; normal part of it {r['f_normal'].sum(0)[ax]:+.3f} N)")
    own = lw["summary"]["drag"].get("steady_lateral_force_n")
    steady = steady_given or (np.mean(own) if own else np.nan)
    src = "given" if steady_given else ("its half-cycles' mean" if own else "none: give --steady")
    print(f"    the steady force {steady:.3f} N ({src}); the total is "
          f"{abs(total[ax]) / steady:.3f} of it")
    for i, name in enumerate(FACES):
        mm = lab == i
        if mm.any():
            print(f"    {name}: {mm.sum():5d} contacts, force along the motion {f_rod[mm, ax].sum():+.3f} N "
                  f"({abs(f_rod[mm, ax].sum()) / steady:.3f} of steady) "
                  f"(normal {r['f_normal'][mm].sum(0)[ax]:+.3f}, friction "
                  f"{r['f_friction'][mm].sum(0)[ax]:+.3f}); normal force {r['fn'][mm].sum():.3f} N, "
                  f"damping share {r['damping'][mm].sum():+.3f} N")


def face_series(h, ax, t0, t1, figure=None):
    """The two faces across the motion, snapshot by snapshot between t0 and t1."""
    if "particles/grains/position" not in h:
        return
    T = h["particles/grains/position/time"][:]
    x = h["particles/rod/position/value"][:, 0, ax]
    v = h["particles/rod/velocity/value"][:, 0, ax]
    frame = box(h["visual/rod/vertices/value"][0])
    if frame is None:
        print("  the rod is not a box: no face forces")
        return
    U = frame[1]
    kk = int(np.argmax(np.abs(U[:, ax])))  # the rod's own axis nearest the motion
    if U[kk, ax] < 0:
        print("  the rod's axes point against the world's: the faces' signs are swapped")
    lo, hi = FACES[2 * kk], FACES[2 * kk + 1]
    print(f"  face by face along axis {'xyz'[ax]}, force on the rod along it (N):\n"
          f"    {'t (s)':>8} {'x (mm)':>7} {'v (m/s)':>8} {lo:>9} {hi:>9} {'others':>7} "
          f"{'total':>7} {'recorded':>8}")
    lw = law(h)
    worst, count, rows = 0.0, 0, []
    for i in np.where((T >= t0) & (T <= t1))[0]:
        r = rebuild(h, i, lw)
        F = r["f_rod"][:, ax]
        a, b = F[r["lab"] == 2 * kk].sum(), F[r["lab"] == 2 * kk + 1].sum()
        print(f"    {T[i]:8.4f} {1000 * x[i]:7.2f} {v[i]:+8.4f} {a:+9.3f} {b:+9.3f} "
              f"{F.sum() - a - b:+7.3f} {F.sum():+7.3f} {r['recorded'][ax]:+8.3f}")
        worst, count = max(worst, abs(F.sum() - r["recorded"][ax])), count + 1
        rows.append((T[i], x[i], a, b, F.sum(), r["recorded"][ax]))
    print(f"  {count} snapshots; the rebuilt total is within {worst:.4f} N of the recorded force")
    if figure and rows:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        Rw = np.array(rows)
        t = h["observables/rod/lateral_force/time"][:]
        keep = (t >= t0) & (t <= t1)
        fig, (top, bot) = plt.subplots(2, 1, figsize=(6, 4.6), sharex=True,
                                       gridspec_kw={"height_ratios": [1, 2.2]})
        top.plot(t[keep], 1000 * h["observables/rod/position/value"][:, ax][keep], "k", lw=0.8)
        top.set_ylabel(f"rod {'xyz'[ax]} (mm)")
        bot.plot(t[keep], h["observables/rod/force/value"][:, ax][keep], color="0.7", lw=0.8,
                 label="recorded total")
        bot.plot(Rw[:, 0], Rw[:, 4], "k.", ms=3, label="rebuilt total (snapshots)")
        bot.plot(Rw[:, 0], Rw[:, 2], "o-", color="C0", ms=2.5, lw=0.8, label=lo)
        bot.plot(Rw[:, 0], Rw[:, 3], "s-", color="C3", ms=2.5, lw=0.8, label=hi)
        bot.axhline(0, color="0.5", lw=0.5)
        bot.set_xlabel("t (s)")
        bot.set_ylabel(f"force on the rod along {'xyz'[ax]} (N)")
        bot.legend(fontsize=7)
        top.set_title("The rod's two faces across the motion, rebuilt from grain snapshots",
                      fontsize=9)
        fig.tight_layout()
        fig.savefig(figure, dpi=130)
        print(f"  figure: {figure}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run.h5 of oscillating drag runs")
    ap.add_argument("--rate", type=float, default=0.0,
                    help="also the rise with the force divided by 1 + RATE |v| (s/m)")
    ap.add_argument("--steady", type=float, default=0.0,
                    help="the steady force (N) the face forces are given as fractions of; "
                    "default the run's own (a run stopped at its first reversals has none: "
                    "take the full run's steady_lateral_force_n mean)")
    ap.add_argument("--series", type=float, nargs=2, metavar=("T0", "T1"),
                    help="also the two faces across the motion in every snapshot from T0 to T1 "
                    "(s): run with output.snapshot_interval set")
    ap.add_argument("--figure", help="with --series: plot the faces and the totals into this file")
    a = ap.parse_args()
    for path in a.runs:
        print(path)
        with h5py.File(path, "r") as h:
            ax = series(h, a.rate)
            beside(h, ax)
            faces(h, ax, a.steady)
            if a.series:
                face_series(h, ax, *a.series, figure=a.figure)


if __name__ == "__main__":
    main()
