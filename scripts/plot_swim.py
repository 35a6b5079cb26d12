#!/usr/bin/python3
"""Figures and profiles of a swim run, as in the paper (Ding et al. 2012).

    /usr/bin/python3 scripts/plot_swim.py RUN_DIR [RUN_DIR2 ...]

For each run folder (with run.h5 and summary.json) writes into it, each as
PNG (200 dpi) and PDF, with panel letters, a caption line of the run's
parameters, cycle averages over the faint raw samples, and the paper's
values dashed where it states them:
  fig4_kinematics.png   COM trajectory, forward and lateral COM velocity, yaw
  fig5d_y_rms.png       y_RMS along the body, with the COM and yaw parts
  fig7_forces.png       head drag and net forward force against time
  fig10b_tau_rms.png    RMS actuator torque along the body
  fig11_power.png       mean actuator power per joint and power to the medium
                        per segment along the body
  granular_temperature.png  <(u - <u>)^2> in 0.3 x 0.3 x 1.6 cm cells at the
                        body's depth, at the grain snapshots during swimming
  profiles.json         the numbers behind the profiles
All quantities are taken over the whole cycles after actuation (the window
the summary uses). Definitions: DESIGN.md section 4 and docs/swimming.md.
"""
import json
import os
import sys

import h5py
import matplotlib
import numpy as np
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def series(f, name):
    g = f["observables/swimmer/" + name]
    return g["time"][:], g["value"][:]


ARCHIVED_TEMPERATURE = "archive/granular_temperature"


def granular_temperature_maps(f, t, links, w, ta, t1):
    """[(time, ix, iy, T, body xy)] at the grain snapshots inside the window
    (ta, t1]: <(u - <u>)^2> in 0.3 x 0.3 cm cells of the 1.6 cm band at the
    body's mean depth; [] without snapshots. From the stored maps where the
    run is an archived one."""
    temps = []
    if "particles/grains/velocity" not in f:
        if ARCHIVED_TEMPERATURE in f:
            g = f[ARCHIVED_TEMPERATURE]
            for k in sorted(g, key=int):
                m = g[k]
                if not (ta < float(m.attrs["time"]) <= t1 + 1e-9):
                    continue
                temps.append((float(m.attrs["time"]), m["ix"][:], m["iy"][:], m["T"][:],
                              m["body_xy"][:]))
        return temps
    gt = f["particles/grains/velocity/time"][:]
    zb = links[w][:, :, 2].mean()
    for k, tk in enumerate(gt):
        if not (ta < tk <= t1 + 1e-9):
            continue
        p = f["particles/grains/position/value"][k]
        u = f["particles/grains/velocity/value"][k]
        band = np.abs(p[:, 2] - zb) < 0.008
        p, u = p[band], u[band]
        cell = 0.003
        ix = np.floor(p[:, 0] / cell).astype(int)
        iy = np.floor(p[:, 1] / cell).astype(int)
        key = ix * 100000 + iy
        order = np.argsort(key)
        key, u, ix, iy = key[order], u[order], ix[order], iy[order]
        uniq, start, count = np.unique(key, return_index=True, return_counts=True)
        T = np.zeros(len(uniq))
        for q, (s0, c) in enumerate(zip(start, count)):
            uu = u[s0:s0 + c]
            T[q] = ((uu - uu.mean(axis=0)) ** 2).sum(axis=1).mean() if c > 1 else 0.0
        temps.append((float(tk), ix[start], iy[start], T,
                      links[np.argmin(np.abs(t - tk))][:, :2]))
    return temps


def analyse(run_dir, cycle_window=None, temperature=True):
    """The swim's series and profiles over its whole cycles after actuation,
    or over cycles c0 to c1 - 1 of them (0: the first) where cycle_window is
    (c0, c1); without the granular-temperature maps (read from the grain
    snapshots, the costly part) where temperature is False."""
    h5 = os.path.join(run_dir, "run.h5")
    if not os.path.exists(h5):
        sys.exit(f"{h5}: not found (an unfinished run leaves run.h5.partial)")
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    sw = summary["swim"]
    f = h5py.File(h5, "r")
    scene = yaml.safe_load(f["parameters/scene"][()].decode()
                           if isinstance(f["parameters/scene"][()], bytes)
                           else f["parameters/scene"][()])
    ta = float(scene["swimmer"]["actuation_start"])
    freq = float(scene["swimmer"]["frequency"])
    cycles = int(sw["whole_cycles"])
    if cycles < 1:
        sys.exit(f"{run_dir}: no whole cycle after actuation; nothing to plot")
    t0, t1 = ta, ta + cycles / freq
    if cycle_window is not None:
        c0, c1 = cycle_window
        if not 0 <= c0 < c1 <= cycles:
            sys.exit(f"{run_dir}: cycles {c0}..{c1} asked for; it has {cycles} whole cycle(s)")
        t0, t1, cycles = ta + c0 / freq, ta + c1 / freq, c1 - c0
    t, com = series(f, "com_position")
    _, vcom = series(f, "com_velocity")
    _, links = series(f, "link_position")  # [T, 60, 3]
    _, tau = series(f, "joint_torque")  # [T, 59]
    _, jp = series(f, "joint_power")
    _, sp = series(f, "segment_power")  # [T, 60]
    _, drag = series(f, "head_drag")
    _, net = series(f, "net_force")
    w = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    ex = np.array(sw["forward_direction"])
    nz = np.array([0, 0, 1.0])
    ey = np.cross(nz, ex)
    c0 = com[w][0]
    # Forward / lateral coordinates relative to the COM at actuation.
    X = (com[w] - c0) @ ex
    Y = (com[w] - c0) @ ey
    vx, vy = vcom[w] @ ex, vcom[w] @ ey
    tail_snout = links[w][:, -1, :] - links[w][:, 0, :]
    yaw = np.arctan2(tail_snout @ ey, tail_snout @ ex)
    yaw -= yaw.mean()
    # Segment lateral displacement about the mean straight path (the COM's
    # least-squares line along x), its RMS along the body, and the parts that
    # the COM's lateral motion and the yaw explain.
    lx = (links[w] - c0) @ ex  # [T, 60]
    ly = (links[w] - c0) @ ey
    y_path = np.polyval(np.polyfit(X, Y, 1), lx)
    yseg = ly - y_path
    yseg -= yseg.mean(axis=0)
    ycom = Y - np.polyval(np.polyfit(X, Y, 1), X)
    ycom -= ycom.mean()
    yyaw = (lx - X[:, None]) * yaw[:, None]
    y_rms = np.sqrt((yseg**2).mean(axis=0))
    corr_com = (yseg * ycom[:, None]).mean(axis=0) / np.maximum(y_rms**2, 1e-30)
    corr_yaw = (yseg * yyaw).mean(axis=0) / np.maximum(y_rms**2, 1e-30)
    n = links.shape[1]
    s_seg = (np.arange(n) + 0.5) / n  # 0 = tail, 1 = snout
    s_joint = np.arange(1, n) / n
    tau_rms = np.sqrt((tau[w] ** 2).mean(axis=0))
    jp_mean = jp[w].mean(axis=0)
    sp_mean = sp[w].mean(axis=0)
    prof = {
        "run": run_dir, "body": sw["body"], "window_s": [t0, t1], "samples": int(w.sum()),
        "s_segment": s_seg.tolist(), "y_rms_m": y_rms.tolist(),
        "corr_y_com": corr_com.tolist(), "corr_y_yaw": corr_yaw.tolist(),
        "s_joint": s_joint.tolist(), "tau_rms_n_m": tau_rms.tolist(),
        "joint_power_mean_w": jp_mean.tolist(), "segment_power_mean_w": sp_mean.tolist(),
        "yaw_amplitude_deg": float(np.degrees(np.abs(yaw).max())),
        "head_drag_mean_n": float(drag[w].mean()),
        "net_forward_force_mean_n": float((net[w] @ ex).mean()),
    }
    tw = t[w] - ta
    # Granular temperature at the body's depth from the grain snapshots, or,
    # in a run restored from a study archive (scripts/study_archive.py, which
    # keeps no snapshots), the maps the archive computed from them here.
    temps = granular_temperature_maps(f, t, links, w, t0, t1) if temperature else []
    if temps:
        prof["granular_temperature_max_m2_s2"] = [float(x[3].max()) for x in temps]
        prof["granular_temperature_times_s"] = [x[0] for x in temps]
    return dict(t=tw, X=X, Y=Y, vx=vx, vy=vy, yaw=yaw, drag=drag[w], netx=net[w] @ ex,
                s_seg=s_seg, s_joint=s_joint, prof=prof, temps=temps, sw=sw, freq=freq,
                scene=scene, summary=summary, cycles=cycles)


# Paper values drawn where the paper states them (Ding et al. 2012).
PAPER_YAW_DEG = 9.0            # Fig. 4: yaw amplitude, about 9 degrees
PAPER_Y_RMS_MINIMA = (0.2, 0.8)  # Fig. 5D: the "w" shape's minima along the body
PAPER_SPEED_P2P = 0.6          # Fig. 4: forward-speed oscillation, about 60 % peak to peak
PAPER_HEAD_SHARE = 0.3         # Fig. 11: the head takes about 30 % of the power

plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9,
                     "legend.fontsize": 8, "savefig.bbox": "tight"})


def caption(r):
    """One line of the run's parameters, under every figure."""
    sc, su = r["scene"], r["summary"]
    w = sc["swimmer"]
    return (f"{r['sw']['body']} body, A/λ = {w['a_over_lambda']}, f = {w['frequency']} Hz, "
            f"top {100 * float(w.get('depth') or 0):.1f} cm deep, {su.get('grains', 0):,} grains, "
            f"dt = {su['time']['dt_s'] * 1e6:.2f} µs, {r['cycles']} cycle(s) measured; "
            f"seed {sc.get('seed')}; sandfish {su.get('sandfish_version', '')}")


def cycle_average(t, y, freq, bins=40):
    """The phase average of y over whole cycles, tiled back onto t."""
    ph = (t * freq) % 1.0
    b = np.minimum((ph * bins).astype(int), bins - 1)
    mean = np.array([y[b == k].mean() if np.any(b == k) else np.nan for k in range(bins)])
    return mean[b]


def robust_limits(ax, *series, pad=0.15):
    """y limits from the 1st-99th percentiles of the data, so that no single
    spike (a start-up transient, the head segment) sets the axis."""
    v = np.concatenate([np.ravel(x) for x in series])
    v = v[np.isfinite(v)]
    if v.size == 0:
        return
    lo, hi = np.percentile(v, [1, 99])
    if hi <= lo:
        lo, hi = lo - 1, hi + 1
    d = pad * (hi - lo)
    ax.set_ylim(lo - d, hi + d)


def letter(ax, i):
    ax.set_title(f"({'abcdefgh'[i]})", loc="left", fontweight="bold")


def finish(fg, name, runs, out_dirs):
    text = "\n".join(caption(r) for r in runs)
    fg.text(0.01, -0.01, text, ha="left", va="top", fontsize=7, color="0.3")
    for d in out_dirs:
        for ext, kw in ((".png", {"dpi": 200}), (".pdf", {})):
            fg.savefig(os.path.join(d, name + ext), **kw)
    plt.close(fg)


def legend_if_several(ax):
    h, lab = ax.get_legend_handles_labels()
    if len(h) > 1:
        ax.legend()


def profile_figure(runs, out_dirs, colours, name, s_key, key, scale, ylabel, extra=None):
    """One profile along the body per run (scaled), with `extra(ax)` drawn on top."""
    fg, ax = plt.subplots(figsize=(5.5, 3.6))
    for r in runs:
        p = r["prof"]
        ax.plot(p[s_key], scale * np.array(p[key]), color=colours.get(r["sw"]["body"]),
                label=r["sw"]["body"])
    if extra:
        extra(ax)
    ax.set_xlabel(r"position along the body $s/L$ (0 tail, 1 snout)")
    ax.set_ylabel(ylabel)
    legend_if_several(ax)
    fg.tight_layout()
    finish(fg, name, runs, out_dirs)


def plot(runs, out_dirs):
    colours = {"uniform": "C0", "tapered": "C3"}
    # Fig. 4: kinematics, cycle-averaged over the raw samples.
    fg, ax = plt.subplots(4, 1, figsize=(6.5, 8.5), sharex=False)
    for r in runs:
        c = colours.get(r["sw"]["body"], "C2")
        lab = r["sw"]["body"]
        ax[0].plot(100 * r["X"], 100 * r["Y"], color=c, label=lab)
        for k, (key, sym) in enumerate((("vx", "v_x"), ("vy", "v_y"))):
            y = r[key]
            ax[1 + k].plot(r["t"], y, color=c, alpha=0.25, lw=0.8)
            ax[1 + k].plot(r["t"], cycle_average(r["t"], y, r["freq"]), color=c, lw=1.6, label=lab)
        yaw = np.degrees(r["yaw"])
        ax[3].plot(r["t"], yaw, color=c, alpha=0.25, lw=0.8)
        ax[3].plot(r["t"], cycle_average(r["t"], yaw, r["freq"]), color=c, lw=1.6, label=lab)
    v = runs[0]["sw"]["mean_forward_speed_m_s"]
    ax[1].axhspan(v * (1 - PAPER_SPEED_P2P / 2), v * (1 + PAPER_SPEED_P2P / 2), color="0.85",
                  zorder=0, label="paper: ±30 % of the mean")
    for sgn in (1, -1):
        ax[3].axhline(sgn * PAPER_YAW_DEG, color="k", ls="--", lw=0.8,
                      label="paper: ±9°" if sgn > 0 else None)
    ax[0].set_xlabel(r"forward $x$ (cm)")
    ax[0].set_ylabel(r"lateral $y$ (cm)")
    ax[0].set_aspect("equal", adjustable="datalim")
    ax[1].set_ylabel(r"$v_x$ (m s$^{-1}$)")
    ax[2].set_ylabel(r"$v_y$ (m s$^{-1}$)")
    ax[3].set_ylabel(r"yaw $\theta$ (°)")
    ax[3].set_xlabel(r"time after actuation $t$ (s)")
    for i, a in enumerate(ax):
        letter(a, i)
        legend_if_several(a)
    for a, key in ((ax[1], "vx"), (ax[2], "vy")):
        robust_limits(a, *[r[key] for r in runs])
    ax[1].set_title("COM forward speed: cycle average bold, samples faint", fontsize=8)
    fg.tight_layout()
    finish(fg, "fig4_kinematics", runs, out_dirs)
    # Fig. 5D: y_RMS with the paper's minima.
    def paper_minima(ax):
        for k, s0 in enumerate(PAPER_Y_RMS_MINIMA):
            ax.axvline(s0, color="k", ls="--", lw=0.8, label="paper: minima" if k == 0 else None)
    profile_figure(runs, out_dirs, colours, "fig5d_y_rms", "s_segment", "y_rms_m", 100,
                   r"$y_\mathrm{RMS}$ (cm)", paper_minima)
    # Fig. 7: forces, cycle-averaged over the raw samples, robust limits.
    fg, ax = plt.subplots(2, 1, figsize=(6.5, 5), sharex=True)
    for r in runs:
        c = colours.get(r["sw"]["body"], "C2")
        for a, key in ((ax[0], "drag"), (ax[1], "netx")):
            a.plot(r["t"], r[key], color=c, alpha=0.25, lw=0.8)
            a.plot(r["t"], cycle_average(r["t"], r[key], r["freq"]), color=c, lw=1.6,
                   label=r["sw"]["body"])
    ax[1].axhline(0, color="k", lw=0.5)
    ax[0].set_ylabel(r"head drag $F_\mathrm{head}$ (N)")
    ax[1].set_ylabel(r"net forward force $F_x$ (N)")
    ax[1].set_xlabel(r"time after actuation $t$ (s)")
    for i, (a, key) in enumerate(((ax[0], "drag"), (ax[1], "netx"))):
        robust_limits(a, *[r[key] for r in runs])
        letter(a, i)
        legend_if_several(a)
    fg.tight_layout()
    finish(fg, "fig7_forces", runs, out_dirs)
    # Fig. 10B: tau_RMS.
    profile_figure(runs, out_dirs, colours, "fig10b_tau_rms", "s_joint", "tau_rms_n_m", 1e3,
                   r"$\tau_\mathrm{RMS}$ (mN m)")
    # Fig. 11: power along the body; the head segment's value written, not
    # allowed to set the axis.
    fg, ax = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    for r in runs:
        p = r["prof"]
        c = colours.get(r["sw"]["body"], "C2")
        jp = 1e3 * np.array(p["joint_power_mean_w"])
        sp = 1e3 * np.array(p["segment_power_mean_w"])
        ax[0].plot(p["s_joint"], jp, color=c, label=r["sw"]["body"])
        ax[1].plot(p["s_segment"], sp, color=c, label=r["sw"]["body"])
        robust_limits(ax[1], sp[:-2])
        share = r["sw"].get("head_power_share", float("nan"))
        ax[1].annotate(f"{r['sw']['body']} head segment: {sp[-1]:.3g} mW\n"
                       f"head share {share:.2f} (paper ≈ {PAPER_HEAD_SHARE})",
                       xy=(0.98, 0.95 - 0.2 * runs.index(r)), xycoords="axes fraction",
                       ha="right", va="top", fontsize=7, color=c)
    ax[0].set_ylabel(r"actuator power per joint $\bar P$ (mW)")
    ax[1].set_ylabel("power to the medium\nper segment (mW)")
    ax[1].set_xlabel(r"position along the body $s/L$ (0 tail, 1 snout)")
    for i, a in enumerate(ax):
        letter(a, i)
        legend_if_several(a)
    fg.tight_layout()
    finish(fg, "fig11_power", runs, out_dirs)
    for r, d in zip(runs, out_dirs):
        if r["temps"]:
            granular_temperature(r, d)
        tmp = os.path.join(d, "profiles.json.partial")
        with open(tmp, "w") as fo:
            json.dump(r["prof"], fo, indent=1)
        os.replace(tmp, os.path.join(d, "profiles.json"))
        print(f"{d}: figures and profiles.json written")


def granular_temperature(r, d):
    """The map at the middle snapshot of the swimming window as an image of
    0.3 x 0.3 cm cells over the whole bed footprint; cells with fewer than
    two grains in the 1.6 cm band have no temperature and are grey."""
    from mpl_toolkits.axes_grid1 import make_axes_locatable

    k = len(r["temps"]) // 2
    tk, ix, iy, T, body = r["temps"][k]
    nx, ny = ix.max() + 1, iy.max() + 1
    img = np.full((ny, nx), np.nan)
    img[iy, ix] = np.where(T > 0, T, np.nan)
    fg, ax = plt.subplots(figsize=(8, 3.8))
    cmap = plt.get_cmap("inferno").copy()
    cmap.set_bad("0.8")
    im = ax.imshow(img, origin="lower", extent=(0, 0.3 * nx, 0, 0.3 * ny), cmap=cmap,
                   interpolation="nearest")
    ax.plot(100 * body[:, 0], 100 * body[:, 1], color="c", lw=2.5, label="body (segment centres)")
    cax = make_axes_locatable(ax).append_axes("right", size="3%", pad=0.08)
    fg.colorbar(im, cax=cax, label=r"$T_g = \langle |u - \langle u\rangle|^2\rangle$ (m$^2$ s$^{-2}$)")
    ax.set_xlabel(r"$x$ (cm)")
    ax.set_ylabel(r"$y$ (cm)")
    ax.set_title(f"granular temperature at the body's depth, t = {tk:.3f} s "
                 "(grey: fewer than 2 grains in the cell)")
    ax.legend(loc="upper right", fontsize=7)
    fg.tight_layout()
    finish(fg, "granular_temperature", [r], [d])


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    dirs = sys.argv[1:]
    runs = [analyse(d) for d in dirs]
    # Several runs: each folder gets the figures with all runs overlaid.
    plot(runs, dirs)
