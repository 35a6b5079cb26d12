#!/usr/bin/python3
"""Figures and tables of the bed-preparation studies (docs/physics.md,
'Preparing a bed at a chosen packing' and 'A fast bed'):

    build/sandfish study scenes/studies/bed_creep.yaml
    build/sandfish study scenes/studies/bed_fast_small.yaml
    build/sandfish study scenes/studies/paper_beds.yaml
    /usr/bin/python3 scripts/bed_figures.py [--creep DIR] [--fast DIR] [--paper DIR] [--img DIR]

DIR defaults to each study's output folder (runs/studies/<name>). Prints the
Markdown tables and writes bed_creep.png, bed_fast_vs_slow.png and
paper_beds.png (and PDFs).
"""
import argparse
import glob
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def runs(folder):
    """[summary] of a stage point folder's seeds, sorted by seed."""
    return [json.load(open(f)) for f in sorted(glob.glob(os.path.join(folder, "seed*/summary.json")))]


def ci(v):
    """Mean and 95 % Student-t half width."""
    v = np.asarray(v, float)
    if len(v) < 2:
        return v.mean(), float("nan")
    return v.mean(), stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / np.sqrt(len(v))


def fmt(v, digits=4):
    m, h = ci(v)
    return f"{m:.{digits}f} ± {h:.{digits}f}" if np.isfinite(h) else f"{m:.{digits}f}"


def profiles(beds):
    """The seeds' depth bins (m), pressure and φ profiles (seeds x bins, cut to
    the shortest), force distributions, their bin, and P(f > 2<f>) per seed."""
    n = min(len(x["pressure_pa"]) for x in beds)
    depth = np.array(beds[0]["depth_m"])[:n]
    P = np.array([x["pressure_pa"][:n] for x in beds])
    phi = np.array([x["volume_fraction_profile"][:n] for x in beds])
    pdf = np.array([x["force_pdf"] for x in beds])
    fb = beds[0]["force_pdf_bin"]
    return depth, P, phi, pdf, fb, pdf[:, int(round(2 / fb)):].sum(1) * fb


def plot_profiles(axs, label, depth, P, phi, pdf, fb):
    """One bed protocol's mean profiles into the three panels."""
    d = depth * 100
    inside = phi.mean(0) > 0.5  # the profile within the bed (bins cut by the surface left out)
    axs[0].plot(phi.mean(0)[inside], d[inside], label=label)
    axs[1].errorbar(P.mean(0), d, xerr=P.std(0, ddof=1), label=label, capsize=1.5)
    f = (np.arange(len(pdf[0])) + 0.5) * fb
    axs[2].semilogy(f, pdf.mean(0), marker=".", label=label)


def finish_bed_figure(fig, axs, title, img, name):
    """Axes, panel letters and title of the three-panel bed figure; writes PNG and PDF."""
    axs[0].set_xlim(0.55, 0.66)
    axs[0].set_xlabel("volume fraction φ")
    axs[1].set_xlabel("pressure −tr σ / 3 (Pa)")
    for a in axs[:2]:
        a.set_ylabel("depth (cm)")
        a.invert_yaxis()
    axs[2].set_xlabel("f / ⟨f⟩ (interior contacts)")
    axs[2].set_ylabel("P(f / ⟨f⟩)")
    axs[2].set_xlim(0, 5)
    for a, letter in zip(axs, "ABC"):
        a.text(-0.16, 1.02, letter, transform=a.transAxes, fontweight="bold")
    axs[2].legend(fontsize=6.5, loc="upper right")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(img, f"{name}.{ext}"), dpi=200)
    print(f"\nwrote {img}/{name}.png")


def creep(folder, img):
    pts = sorted(glob.glob(os.path.join(folder, "beds", "*")))
    print("| law | slip_kappa | deposited at friction | deposited φ | φ after 0.1 s | φ after 1 s "
          "| creep over the last 0.5 s (1/s) | surface creep (m/s) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for p in pts:
        for s in runs(p):
            b, m = s["bed"], s["scene"]["material"]
            t = np.array(b["rest_time_s"]) - b["rest_time_s"][0]
            phi = np.array(b["rest_volume_fraction"])
            k = np.searchsorted(t, 0.1 - 1e-9)
            half = np.searchsorted(t, t[-1] - 0.5 - 1e-9)
            rate = (phi[-1] - phi[half]) / (t[-1] - t[half])
            law = m["contact_law"]
            kappa = f"{m['slip_kappa']:g}" if law == "paper" else "—"
            print(f"| {law} | {kappa} | {b['preparation_friction']:g} | "
                  f"{phi[0]:.4f} | {phi[k]:.4f} | {phi[-1]:.4f} | {rate:+.4f} | "
                  f"{b['surface_creep_m_s']:.2g} |")
            label = f"{law}" + (f", κ = {kappa}" if law == "paper" else "") + \
                f", deposited at μ = {b['preparation_friction']:g}"
            ax.plot(t, phi, marker="o", ms=2.5, lw=1.2, label=label,
                    ls="-" if b["preparation_friction"] > 0.2 else "--")
    ax.axhline(0.620, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("time at rest under μ = 0.1 (s)")
    ax.set_ylabel("interior volume fraction φ")
    ax.set_title("Creep of a 6 × 6 × 4 cm bed under the working law", fontsize=10)
    ax.legend(fontsize=6.5, ncol=2, loc="lower right")
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(img, f"bed_creep.{ext}"), dpi=200)
    print(f"\nwrote {img}/bed_creep.png")


def fast(folder, img):
    stages = [("beds_default", "default pour (spacing 1.15, 50 steps/contact)"),
              ("beds_fast", "fast pour (spacing 1.02, 25 steps/contact)"),
              ("beds_fast_annealed", "fast pour annealed to 0.628")]
    stages += [(f"beds_fast_thrown/{os.path.basename(p)}", "fast pour thrown at "
                f"{os.path.basename(p).split('=')[1]} m/s")
               for p in sorted(glob.glob(os.path.join(folder, "beds_fast_thrown", "*")))]
    stages += [("beds_fast_thrown_annealed", "thrown at 1 m/s, annealed to 0.628 (bed_paper_fast)")]
    drags = {"beds_default": "drags_default", "beds_fast_annealed": "drags_fast_annealed",
             "beds_fast_thrown_annealed": "drags_fast_thrown_annealed"}
    print("| bed | n | interior φ | Z | Z without rattlers | pressure at 3.5 cm (Pa) "
          "| P(f > 2⟨f⟩) | rod drag (N) | wall (s, 1 thread) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    fig, axs = plt.subplots(1, 3, figsize=(10, 3.6))
    for st, label in stages:
        path = os.path.join(folder, st if "/" in st else os.path.join(st, "base"))
        rs = runs(path)
        if not rs:
            continue
        b = [r["bed"] for r in rs]
        depth, P, phi, pdf, fb, tail = profiles(b)
        k35 = int(np.argmin(abs(depth - 0.035)))
        drag = "—"
        if st in drags:
            d = [r["drag"]["drag_n"] for r in runs(os.path.join(folder, drags[st], "base"))]
            drag = fmt(d, 3) if d else "—"
        print(f"| {label} | {len(rs)} | {fmt([x['volume_fraction_interior'] for x in b])} | "
              f"{fmt([x['coordination'] for x in b], 3)} | "
              f"{fmt([x['coordination_nonrattler'] for x in b], 3)} | {fmt(P[:, k35], 1)} | "
              f"{fmt(tail, 4)} | {drag} | "
              f"{np.mean([r['performance']['wall_s'] for r in rs]):.0f} |")
        if st not in ("beds_default", "beds_fast", "beds_fast_thrown_annealed"):
            continue  # in the table only
        plot_profiles(axs, label, depth, P, phi, pdf, fb)
    finish_bed_figure(fig, axs, "Small bed (18 × 7 × 5 cm), four seeds each way", img,
                      "bed_fast_vs_slow")


# Table 2 at the rod's two extremes (docs/drag.md): broadside the long faces
# take C_S sin(atan(gamma)) = 5.57 sin(atan 1.93); along the axis the faces rub
# with C_F + C_L and the caps push with 19.52 sin(atan 0.14).
TABLE2 = {"broadside_faces": 5.57 * np.sin(np.arctan(1.93)), "axial_faces": 2.30 - 1.74,
          "axial_caps": 19.52 * np.sin(np.arctan(0.14))}


def paper(folder, img):
    """The four paper beds at both packings (scenes/studies/paper_beds.yaml)."""
    packs = [("natural", "natural pour (0.628)"), ("dense", "annealed to 0.636")]
    print("| bed | seed | steps | loop (min, 2 threads; a resumed run's pieces summed) | deposited φ | interior φ | container φ "
          "| global φ | Z | Z without rattlers | p at 3.5 cm (Pa) | p at 7.6 cm (Pa) "
          "| P(f > 2⟨f⟩) | anneal ends at μ | surface creep (mm/s) |")
    print("|---|---:|" + "---:|" * 13)
    fig, axs = plt.subplots(1, 3, figsize=(10, 3.6))
    agg = {}
    for key, label in packs:
        rs = runs(os.path.join(folder, f"beds_{key}", "base"))
        if not rs:
            continue
        seeds = [os.path.basename(os.path.dirname(f))[4:] for f in
                 sorted(glob.glob(os.path.join(folder, f"beds_{key}", "base", "seed*/summary.json")))]
        b = [r["bed"] for r in rs]
        depth, P, phi, pdf, fb, tail = profiles(b)
        k35 = int(np.argmin(abs(depth - 0.035)))
        k76 = int(np.argmin(abs(depth - 0.076)))
        wall = [r["performance"]["loop_s"] / 60 for r in rs]
        for i, (r, x) in enumerate(zip(rs, b)):
            mu = x.get("anneal_end_friction")
            print(f"| {label} | {seeds[i]} | {r['time']['steps']:,} | {wall[i]:.1f} | "
                  f"{x['volume_fraction_deposited']:.4f} | {x['volume_fraction_interior']:.4f} | "
                  f"{x['volume_fraction_container']:.4f} | {x['volume_fraction_global']:.4f} | "
                  f"{x['coordination']:.3f} | {x['coordination_nonrattler']:.3f} | "
                  f"{P[i, k35]:.0f} | {P[i, k76]:.0f} | {tail[i]:.4f} | "
                  f"{'—' if mu is None else f'{mu:.3f}'} | {1e3 * x['surface_creep_m_s']:.1f} |")
        agg[key] = (label, len(rs), wall, b, P[:, k35], P[:, k76], tail)
        plot_profiles(axs, label, depth, P, phi, pdf, fb)
    if not agg:
        return
    print("\nMean ± 95 % interval over the seeds:\n")
    print("| bed | n | loop (min) | interior φ | container φ | global φ | Z | Z without rattlers "
          "| p at 3.5 cm (Pa) | p at 7.6 cm (Pa) | P(f > 2⟨f⟩) |")
    print("|---|---:|" + "---:|" * 9)
    for label, nb, wall, b, p35, p76, tail in agg.values():
        print(f"| {label} | {nb} | {fmt(wall, 1)} | {fmt([x['volume_fraction_interior'] for x in b])} | "
              f"{fmt([x['volume_fraction_container'] for x in b])} | "
              f"{fmt([x['volume_fraction_global'] for x in b])} | "
              f"{fmt([x['coordination'] for x in b], 3)} | "
              f"{fmt([x['coordination_nonrattler'] for x in b], 3)} | {fmt(p35, 0)} | "
              f"{fmt(p76, 0)} | {fmt(tail)} |")
    print("\nRod drag (square rod, 4 cm, axis 7.6 cm deep, 0.1 m/s; mean over the second "
          "centimetre), mean ± 95 % interval over the beds, beside Table 2:\n")
    print("| bed | n | broadside drag (N) | broadside long faces F⊥ (N) | axial drag (N) "
          "| axial long faces F∥ (N) | axial caps (N) | loop per drag (min) |")
    print("|---|---:|" + "---:|" * 6)
    for key, label in packs:
        side = runs(os.path.join(folder, f"drags_{key}", "angle_deg=90"))
        axial = runs(os.path.join(folder, f"drags_{key}", "angle_deg=0"))
        if not side and not axial:
            continue
        col = lambda rs, f: fmt([f(r["drag"]) for r in rs], 3) if rs else "—"  # noqa: E731
        wall = [r["performance"]["loop_s"] / 60 for r in side + axial]
        print(f"| {label} | {len(side)} / {len(axial)} | {col(side, lambda d: d['drag_n'])} | "
              f"{col(side, lambda d: d['long_faces']['F_perp_n'])} | "
              f"{col(axial, lambda d: d['drag_n'])} | "
              f"{col(axial, lambda d: d['long_faces']['F_par_n'])} | "
              f"{col(axial, lambda d: d['end_caps']['F_par_n'])} | {np.mean(wall):.1f} |")
    t2 = TABLE2
    print(f"| Table 2 (eq. 3 at ψ = 90° and 0°) | — | {t2['broadside_faces']:.2f} (faces only) | "
          f"{t2['broadside_faces']:.2f} | {t2['axial_faces'] + t2['axial_caps']:.2f} | "
          f"{t2['axial_faces']:.2f} | {t2['axial_caps']:.2f} | — |")
    finish_bed_figure(fig, axs, "Paper bed (35 × 15 × 10 cm, 181,469 grains), four seeds at "
                      "each packing", img, "paper_beds")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--creep", default=os.path.join(ROOT, "runs/studies/bed_creep"))
    ap.add_argument("--fast", default=os.path.join(ROOT, "runs/studies/bed_fast_small"))
    ap.add_argument("--paper", default=os.path.join(ROOT, "runs/studies/paper_beds"))
    ap.add_argument("--img", default=os.path.join(ROOT, "docs/img"))
    a = ap.parse_args()
    os.makedirs(a.img, exist_ok=True)
    if os.path.isdir(a.creep):
        creep(a.creep, a.img)
    if os.path.isdir(a.fast):
        fast(a.fast, a.img)
    if os.path.isdir(a.paper):
        paper(a.paper, a.img)


if __name__ == "__main__":
    main()
