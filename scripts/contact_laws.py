#!/usr/bin/python3
"""What the contact law changes in a poured bed: the paper's law against
Hertz-Mindlin (tangential history spring) without and with rolling
resistance, on the same pour (same scene, same seed).

For each law: pour and settle the bed scene, relax it for --rest seconds
more, then read the final state (bed.h5) and report the settle time, the
interior volume fraction and coordination number, the surface creep (mean
vertical speed of the top layer, as the bed kind reports it), the number of
grains still moving faster than 1 mm/s and 1 cm/s (the surface rollers), the
fastest grain, and the run's wall time.

    /usr/bin/python3 scripts/contact_laws.py [--scene scenes/bed_demo.yaml]
        [--rest 0.2] [--threads 2] [--work runs/contact_laws] [--rolling 0.1]

Prints a Markdown table (docs/physics.md, "Contact laws", quotes one).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/bed_demo.yaml")
    ap.add_argument("--rest", type=float, default=0.2, help="relaxation after settling, s")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rolling", type=float, default=0.1, help="rolling friction of the third law")
    ap.add_argument("--work", default="runs/contact_laws")
    ap.add_argument("--sandfish", default=None)
    a = ap.parse_args()

    import h5py
    import numpy as np

    laws = [
        ("paper", ["material.contact_law=paper"]),
        ("hertz_mindlin", ["material.contact_law=hertz_mindlin"]),
        (f"hertz_mindlin, mu_r {a.rolling:g}",
         ["material.contact_law=hertz_mindlin", f"material.rolling_friction={a.rolling:g}"]),
    ]
    rows = []
    for i, (name, sets) in enumerate(laws):
        out = os.path.join(a.work, f"law{i}")
        # Settled when 99.9 % of the grains are below the settle speed: the
        # laws without rolling resistance keep a few surface rollers.
        r = sf.run(a.scene, out, sets=sets + [f"pour.relax_time={a.rest:g}",
                                              "pour.settle_quantile=0.999"],
                   threads=a.threads, sandfish=a.sandfish, echo=True)
        b = r.summary["bed"]
        with h5py.File(os.path.join(out, "bed.h5"), "r") as f:
            v = np.linalg.norm(f["grains/velocity"][()], axis=1)
        rows.append((name, b["settle_time_s"], b["volume_fraction_interior"], b["coordination"],
                     b["surface_creep_m_s"], int((v > 1e-3).sum()), int((v > 1e-2).sum()),
                     float(v.max()), b["grains"], r.wall))
    print(f"\n{a.scene}, {a.rest:g} s of rest after settling, {a.threads} threads\n")
    print("| law | settle time (s) | interior phi | Z | surface creep (m/s) | "
          "grains > 1 mm/s | grains > 1 cm/s | fastest (m/s) | grains | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]:.3f} | {r[2]:.4f} | {r[3]:.3f} | {r[4]:.2e} | {r[5]} | {r[6]} | "
              f"{r[7]:.2e} | {r[8]} | {r[9]:.0f} |")


if __name__ == "__main__":
    main()
