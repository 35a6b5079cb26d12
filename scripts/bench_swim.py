#!/usr/bin/python3
"""Phase-by-phase timing of a paper-scale swim window, A/B against other builds.

A short window of scenes/swim_uniform.yaml (the paper bed, the uniform body
at A/lambda = 0.22 and 4 Hz, multibody at every DEM step, active margin 2 cm)
with the body swimming from the first step (actuation_start 0) and the
scene's own output settings. Each round runs every executable once, so a
shared host's slow spells hit all of them alike (every second round in
reverse order); the fastest round of each is printed as milliseconds per DEM
step, in total and by phase, and each build's speed-up against the first as
the median of its round-by-round ratios with a distribution-free 95 %
interval (6 rounds or more):

  pair, wall, integrate, neighbor  the DEM engine
  body       the body-grain contact layer
  multibody  the Bullet multibody step and the coupling's pose updates
  measure    the swim's measurements (power, forces, samples)
  output     observables, thermo, snapshots, checkpoints
  other      the loop's time outside those (the active region's update)

A build older than the split of the coupled step reports body + multibody
as one `external` phase.

usage: /usr/bin/python3 scripts/bench_swim.py BED.h5 EXE [EXE ...]
           [--threads 2] [--rounds 3] [--window 0.05] [--markdown]

An EXE may carry scene overrides after an @, comma-separated, to time one
build in two settings, e.g. build/sandfish@swimmer.active_margin=0.

e.g.  /usr/bin/python3 scripts/bench_swim.py runs/bed_paper_fast/bed.h5 /tmp/old/sandfish build/sandfish
(the bed: build/sandfish run scenes/bed_paper_fast.yaml, about 10 minutes).
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PHASES = ["pair", "wall", "integrate", "neighbor", "body", "multibody", "external", "measure",
          "output", "other"]


def one_run(exe, sets, bed, window, threads, out):
    scene = os.path.join(ROOT, "scenes", "swim_uniform.yaml")
    base = [f"bed.file={os.path.abspath(bed)}", f"time.duration={window:g}",
            "swimmer.actuation_start=0", f"threads={threads}"]
    s = sf.run(scene, out, sets=base + sets, sandfish=exe).summary
    perf, steps = s["performance"], s["time"]["steps"]
    ph = {q: v for q, v in perf["phases_s"].items() if v > 0}
    row = {q: 1e3 * v / steps for q, v in ph.items()}
    row["other"] = 1e3 * (perf["loop_s"] - sum(ph.values())) / steps
    row["total"] = 1e3 * perf["loop_s"] / steps
    row["steps"] = steps
    row["grains"] = s["grains"]
    row["active"] = s.get("active_grains_at_end", s["grains"])
    sub = s["swim"].get("coupling_substeps", 1) if "swim" in s else 1
    if "multibody" in ph:
        row["multibody_us_per_call"] = 1e6 * ph["multibody"] / (steps / sub)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bed")
    ap.add_argument("exe", nargs="+")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--window", type=float, default=0.05, help="simulated seconds per run")
    ap.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    a = ap.parse_args()
    best = {}
    rounds = {}  # each executable's row (ms per step, in all and by phase), round by round
    with tempfile.TemporaryDirectory() as work:
        for r in range(a.rounds):
            for k, entry in sf.round_order(enumerate(a.exe), r):
                exe, _, sets = entry.partition("@")
                try:
                    row = one_run(exe, [x for x in sets.split(",") if x], a.bed, a.window,
                                  a.threads, os.path.join(work, f"run{k}"))
                except sf.RunFailed as e:
                    sys.exit(f"{exe} failed:\n{e.tail}")
                print(f"round {r + 1}: {entry}: {row['total']:.2f} ms/step", flush=True)
                rounds.setdefault(k, []).append(row)
                if k not in best or row["total"] < best[k]["total"]:
                    best[k] = row
    first = best[0]
    print(f"\nms per DEM step, fastest of {a.rounds} rounds, {a.threads} threads, "
          f"{first['steps']} steps ({a.window:g} s) of a paper-scale swim, "
          f"{first['grains']} grains ({first['active']} active at the end)\n")
    cols = [q for q in PHASES if any(q in b for b in best.values())]
    if a.markdown:
        print("| build | total | " + " | ".join(cols) + " | multibody µs/call | steps/s | vs first |")
        print("|---|" + "---:|" * (len(cols) + 4))
    for k, entry in enumerate(a.exe):
        b = best[k]
        mb = f"{b['multibody_us_per_call']:.0f}" if "multibody_us_per_call" in b else "—"
        cells = [f"{b[q]:.3f}" if q in b else "—" for q in cols]
        speed = first["total"] / b["total"]
        if a.markdown:
            print(f"| {entry} | {b['total']:.3f} | " + " | ".join(cells) +
                  f" | {mb} | {1e3 / b['total']:.0f} | {speed:.3f}× |")
        else:
            print(f"{entry}: total {b['total']:.3f}  " +
                  "  ".join(f"{q} {c}" for q, c in zip(cols, cells)) +
                  f"  multibody/call {mb} us  {1e3 / b['total']:.0f} steps/s  ({speed:.3f}x the first)")

    def series(k, q):
        return [row.get(q) for row in rounds[k]]

    for k, entry in enumerate(a.exe[1:], start=1):
        print(f"{entry} against {a.exe[0]}, round by round (speed-up, median [95 %]): "
              + sf.ratio_text(series(0, "total"), series(k, "total")))
        # Each phase the same way: a change to one part of the step is
        # resolved in its own phase before the whole step's noise hides it.
        by_phase = []
        for q in cols:
            x, y = series(0, q), series(k, q)
            if all(v is not None and v > 0 for v in x + y):
                by_phase.append(f"{q} {sf.ratio_text(x, y)}")
        print("  by phase: " + "; ".join(by_phase))
    for k, entry in enumerate(a.exe):
        b = best[k]
        print(f"{entry}: a 1.05 s paper swim (3 cycles after 0.3 s held) at this rate: "
              f"{1.05 / (a.window / b['steps']) * b['total'] / 1e3 / 60:.1f} min of loop")


if __name__ == "__main__":
    main()
