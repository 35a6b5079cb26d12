#!/usr/bin/python3
"""Figures and profiles of a swim run, as in the paper (Ding et al. 2012).

    /usr/bin/python3 scripts/plot_swim.py RUN_DIR [RUN_DIR2 ...]

For each run folder (with run.h5 and summary.json) writes into it:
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


def analyse(run_dir):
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
    t1 = ta + cycles / freq
    t, com = series(f, "com_position")
    _, vcom = series(f, "com_velocity")
    _, links = series(f, "link_position")  # [T, 60, 3]
    _, tau = series(f, "joint_torque")  # [T, 59]
    _, jp = series(f, "joint_power")
    _, sp = series(f, "segment_power")  # [T, 60]
    _, drag = series(f, "head_drag")
    _, net = series(f, "net_force")
    w = (t >= ta - 1e-9) & (t <= t1 + 1e-9)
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
        "run": run_dir, "body": sw["body"], "window_s": [ta, t1], "samples": int(w.sum()),
        "s_segment": s_seg.tolist(), "y_rms_m": y_rms.tolist(),
        "corr_y_com": corr_com.tolist(), "corr_y_yaw": corr_yaw.tolist(),
        "s_joint": s_joint.tolist(), "tau_rms_n_m": tau_rms.tolist(),
        "joint_power_mean_w": jp_mean.tolist(), "segment_power_mean_w": sp_mean.tolist(),
        "yaw_amplitude_deg": float(np.degrees(np.abs(yaw).max())),
        "head_drag_mean_n": float(drag[w].mean()),
        "net_forward_force_mean_n": float((net[w] @ ex).mean()),
    }
    tw = t[w] - ta
    # Granular temperature at the body's depth from the grain snapshots.
    temps = []
    if "particles/grains/velocity" in f:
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
        if temps:
            prof["granular_temperature_max_m2_s2"] = [float(x[3].max()) for x in temps]
            prof["granular_temperature_times_s"] = [x[0] for x in temps]
    return dict(t=tw, X=X, Y=Y, vx=vx, vy=vy, yaw=yaw, drag=drag[w], netx=net[w] @ ex,
                s_seg=s_seg, s_joint=s_joint, prof=prof, temps=temps, sw=sw, freq=freq)


def plot(runs, out_dirs):
    figs = {}

    def fig(name, rows, cols, size):
        if name not in figs:
            figs[name] = plt.subplots(rows, cols, figsize=size)
        return figs[name][1]

    for r in runs:
        lab = r["sw"]["body"]
        ax = fig("fig4_kinematics", 3, 1, (7, 8))
        ax[0].plot(100 * r["X"], 100 * r["Y"], label=lab)
        ax[0].set_xlabel("forward x (cm)")
        ax[0].set_ylabel("lateral y (cm)")
        ax[0].set_aspect("equal", adjustable="datalim")
        ax[1].plot(r["t"], r["vx"], label=f"{lab} v_x")
        ax[1].plot(r["t"], r["vy"], "--", label=f"{lab} v_y")
        ax[1].set_ylabel("COM velocity (m/s)")
        ax[2].plot(r["t"], np.degrees(r["yaw"]), label=lab)
        ax[2].set_ylabel("yaw (deg)")
        ax[2].set_xlabel("time after actuation (s)")
        ax = fig("fig5d_y_rms", 1, 1, (6, 4))
        p = r["prof"]
        ax.plot(p["s_segment"], 100 * np.array(p["y_rms_m"]), label=f"{lab} y_RMS")
        ax.set_xlabel("position along the body (0 tail, 1 snout)")
        ax.set_ylabel("y_RMS (cm)")
        ax = fig("fig7_forces", 2, 1, (7, 5))
        ax[0].plot(r["t"], r["drag"], label=lab)
        ax[0].set_ylabel("head drag (N)")
        ax[1].plot(r["t"], r["netx"], label=lab)
        ax[1].axhline(0, color="k", lw=0.5)
        ax[1].set_ylabel("net forward force (N)")
        ax[1].set_xlabel("time after actuation (s)")
        ax = fig("fig10b_tau_rms", 1, 1, (6, 4))
        ax.plot(p["s_joint"], 1e3 * np.array(p["tau_rms_n_m"]), label=lab)
        ax.set_xlabel("position along the body (0 tail, 1 snout)")
        ax.set_ylabel("τ_RMS (mN m)")
        ax = fig("fig11_power", 2, 1, (6, 6))
        ax[0].plot(p["s_joint"], 1e3 * np.array(p["joint_power_mean_w"]), label=lab)
        ax[0].set_ylabel("actuator power per joint (mW)")
        ax[1].plot(p["s_segment"], 1e3 * np.array(p["segment_power_mean_w"]), label=lab)
        ax[1].set_ylabel("power to the medium per segment (mW)")
        ax[1].set_xlabel("position along the body (0 tail, 1 snout)")
    for name, (fg, ax) in figs.items():
        for a in np.atleast_1d(ax):
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=8)
        fg.tight_layout()
        for d in out_dirs:
            fg.savefig(os.path.join(d, name + ".png"), dpi=120)
        plt.close(fg)
    for r, d in zip(runs, out_dirs):
        if r["temps"]:
            k = len(r["temps"]) // 2
            tk, ix, iy, T, body = r["temps"][k]
            fg, ax = plt.subplots(figsize=(8, 4))
            sc = ax.scatter(0.3 * (ix + 0.5), 0.3 * (iy + 0.5), c=T, s=4, marker="s", cmap="inferno")
            ax.plot(100 * body[:, 0], 100 * body[:, 1], "c-", lw=2)
            fg.colorbar(sc, label="<(u - <u>)^2> (m²/s²)")
            ax.set_aspect("equal")
            ax.set_xlabel("x (cm)")
            ax.set_ylabel("y (cm)")
            ax.set_title(f"granular temperature at the body's depth, t = {tk:.3f} s")
            fg.tight_layout()
            fg.savefig(os.path.join(d, "granular_temperature.png"), dpi=120)
            plt.close(fg)
        tmp = os.path.join(d, "profiles.json.partial")
        with open(tmp, "w") as fo:
            json.dump(r["prof"], fo, indent=1)
        os.replace(tmp, os.path.join(d, "profiles.json"))
        print(f"{d}: figures and profiles.json written")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    dirs = sys.argv[1:]
    runs = [analyse(d) for d in dirs]
    # Several runs: each folder gets the figures with all runs overlaid.
    plot(runs, dirs)
