#!/usr/bin/python3
"""Interleaved A/B timing of sandfish builds on one bed.

Each round runs every executable once (so a shared host's slow spells hit all
of them alike; in every second round in reverse order); the fastest run of
each is printed as ns per grain-step, in total and by phase, and each build's
speed-up against the first as the median of its round-by-round ratios with a
distribution-free 95 % interval (6 rounds or more;
sandfish_tools.paired_ratio). 300 steps at the benchmark's time step, no
output but the summary.

usage: /usr/bin/python3 scripts/bench_ab.py BED.h5 EXE [EXE ...] [--threads 2] [--rounds 3]
       /usr/bin/python3 scripts/bench_ab.py SCENE.yaml EXE [EXE ...] [--threads 2] [--rounds 3]

Given a scene file instead of a bed, each round runs that scene as it stands
(its own duration and outputs; checkpoints off) with every executable, e.g.
a bed preparation: scenes/bed_paper_fast.yaml@container.size=[0.117,0.05,0.1]
for a ninth of its floor. ns per grain-step then counts the grains at the end.

An EXE may carry scene overrides after an @, comma-separated, to time one
build in two settings, e.g. build/sandfish@material.contact_law=hertz_mindlin.

e.g.   /usr/bin/python3 scripts/bench_ab.py bench/work/n181469/bed.h5 /tmp/old/sandfish build/sandfish
(scripts/bench_dem.py writes its trimmed beds under bench/work/).
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402

DT = 2.42674763157e-06  # bench_dem.py's dt for the paper's grains: t_contact / 50


def split_sets(text):
    """Comma-separated overrides, a comma inside [...] kept: a=[1,2],b=3."""
    out, depth, cur = [], 0, ""
    for ch in text:
        depth += (ch == "[") - (ch == "]")
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    return [x for x in out + [cur] if x]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bed")
    ap.add_argument("exe", nargs="+")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=300)
    a = ap.parse_args()
    best = {}
    host = {}
    rounds = {}  # every round's row of each executable, for the paired ratios
    given = a.bed.endswith((".yaml", ".yml"))
    with tempfile.TemporaryDirectory() as work:
        if given:
            scene = os.path.abspath(a.bed)
        else:
            scene = os.path.join(work, "scene.yaml")
            with open(scene, "w") as f:
                f.write(f"kind: grains\nthreads: {a.threads}\n"
                        f"time: {{duration: {a.steps * DT:.12g}, dt: {DT:.12g}}}\n"
                        f"bed: {{file: {os.path.abspath(a.bed)}}}\n"
                        "output: {thermo_interval: 1000, observables_interval: 1000, "
                        "checkpoint_interval: 0}\n")
        for r in range(a.rounds):
            for k, entry in sf.round_order(enumerate(a.exe), r):
                out = os.path.join(work, f"run{k}")
                exe, _, sets = entry.partition("@")
                try:
                    extra = ["output.checkpoint_interval=0"] if given else []
                    s = sf.run(scene, out, sets=extra + split_sets(sets),
                               threads=a.threads if given else None, sandfish=exe).summary
                except sf.RunFailed as e:
                    sys.exit(f"{exe} failed:\n{e.tail}")
                perf, scale = s["performance"], 1e9 / (s["grains"] * s["time"]["steps"])
                row = {"total": perf["loop_s"] * scale,
                       **{q: v * scale for q, v in perf["phases_s"].items() if v > 0}}
                host[k] = (perf.get("cpu", "?"), perf.get("pair_kernel", "?"))
                rounds.setdefault(k, []).append(row)
                if k not in best or row["total"] < best[k]["total"]:
                    best[k] = row
    what = f"{a.bed} as it stands" if given else f"{a.steps} steps"
    print(f"ns per grain-step, fastest of {a.rounds} rounds, {a.threads} threads, {what}")
    cpus = sorted({c for c, _ in host.values()})
    print("host: " + ", ".join(cpus) + " (pair kernel: " +
          ", ".join(f"{a.exe[k]} {isa}" for k, (_, isa) in sorted(host.items())) + ")")
    for k, exe in enumerate(a.exe):
        r = best[k]
        print(f"{exe}: total {r['total']:.1f}  " +
              "  ".join(f"{q} {v:.1f}" for q, v in r.items() if q != "total"))
    # The fastest runs may come from different rounds; the ratio of each
    # round's two runs, taken minutes apart at most, is the steadier measure.
    for k, exe in enumerate(a.exe[1:], start=1):
        text = [f"{q} " + sf.ratio_text([x[q] for x in rounds[0]], [x[q] for x in rounds[k]])
                for q in ("total", "pair") if all(q in x for x in rounds[0] + rounds[k])]
        print(f"{exe} against {a.exe[0]}, round by round (speed-up, median [95 %]): " +
              "; ".join(text))


if __name__ == "__main__":
    main()
