#!/usr/bin/python3
"""Cost as the bed grows: ns per grain-step and bytes of memory per grain.

From one settled bed (the paper bed: 35 x 15 x 10 cm, 181,469 grains) it
makes beds of each size N: the N lowest grains where N is smaller, and where
N is larger, copies of the bed side by side (3 x 3 copies: a 1.05 x 0.45 m
floor, about the 1 x 0.5 m of the performance issue) and stacked in layers as
deep as N needs, then the N lowest grains of that. Copies meet where the
bed's walls were (a loose wall layer on each side of every seam) and each
layer rests on the one below from 1 mm above it, so a tiled bed is a dense,
resting bed like the paper's, not a settled one: good for the cost of a step,
not for physics. Each bed is stepped --steps steps (`kind: grains`, no output
but the summary) on each thread count, in --rounds rounds (the fastest run
counts). Prints, per N and thread count: ns per grain-step (and by phase),
the peak resident memory of the run and bytes per grain; then the growth:
the log-log slope of the time per step against N, and the memory's linear
fit (bytes per grain and fixed cost).

With --swim TILES it times the swim instead, as the bed grows: the bed tiled
nx x ny (one layer, so the same 10 cm depth on a larger floor: 1x1 is the
paper bed), and in each the paper swim's window of scripts/bench_swim.py
(the body at the scene's place, in the first copy) with each --margins
active margin (0: every grain integrated); ms per DEM step by phase, the
active grains at the window's end, and the growth of the step's cost with N.

usage: /usr/bin/python3 scripts/bench_scaling.py BED.h5 [--sizes 20000,181469,1000000,4000000]
       [--threads 1,2] [--steps 200] [--rounds 1] [--work bench/work/scaling]
       [--sandfish build/sandfish] [--markdown] [--plot docs/img/scaling.png]
       [--swim 1x1,2x1,2x2,3x3 --margins 0.02,0 --window 0.002]
       [--prep 0.111,0.25 --prep-scene scenes/bed_paper_fast.yaml]

With --prep FRACTIONS it times bed preparation instead: the scene (the fast
paper bed) on floors of those fractions of its area (the same 10 cm depth
and aspect), each prepared once on the last --threads; grains, steps to the
end of the preparation, wall minutes and ns per grain-step. (BED.h5 is then
not read.)

e.g.  /usr/bin/python3 scripts/bench_scaling.py runs/bed_paper_fast/bed.h5
(the bed: build/sandfish run scenes/bed_paper_fast.yaml).
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import bench_dem  # noqa: E402
import bench_swim  # noqa: E402
import sandfish_tools as sf  # noqa: E402


def tiled(bed, n, nx=3, ny=3):
    """The n lowest grains of bed, or of nx x ny copies of it stacked in layers."""
    m = len(bed["r"])
    if n <= m:
        return bench_dem.trim(bed, n)
    L = bed["container"]
    layers = math.ceil(n / (nx * ny * m))
    height = float((bed["pos"][:, 2] + bed["r"]).max()) + 1e-3
    shifts = [(i * L[0], j * L[1], k * height)
              for k in range(layers) for i in range(nx) for j in range(ny)]
    big = {key: np.concatenate([bed[key]] * len(shifts)) for key in ("vel", "omega", "r")}
    big["pos"] = np.concatenate([bed["pos"] + np.array(s) for s in shifts])
    big["container"] = np.array([nx * L[0], ny * L[1], max(L[2], layers * height)])
    big["density"] = bed["density"]
    return bench_dem.trim(big, n)


def growth(rows, n_key, y_key):
    """Over rows: N (array), the log-log slope of y against N, and y's linear fit in N."""
    n = np.array([r[n_key] for r in rows], float)
    y = np.array([r[y_key] for r in rows], float)
    return n, np.polyfit(np.log(n), np.log(y), 1)[0], np.polyfit(n, y, 1)


def groups(rows, key, values):
    """(value, its rows) for each value that has at least two rows to fit."""
    for v in values:
        rs = [r for r in rows if r[key] == v]
        if len(rs) >= 2:
            yield v, rs


def run(exe, bed_path, dt, steps, threads, work):
    """One run: (its summary, peak resident memory in bytes)."""
    scene = os.path.join(work, f"scaling_t{threads}.yaml")
    with open(scene, "w") as f:
        f.write(f"kind: grains\nthreads: {threads}\n"
                f"time: {{duration: {steps * dt:.12g}, dt: {dt:.12g}}}\n"
                f"bed: {{file: {os.path.abspath(bed_path)}}}\n"
                "output: {thermo_interval: 1000, observables_interval: 1000, "
                "checkpoint_interval: 0}\n")
    out = os.path.join(work, f"run_t{threads}")
    cmd = sf.command(scene, out, sandfish=exe)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env)
    text = p.stdout.read().decode(errors="replace")
    _, status, usage = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit(f"sandfish failed ({' '.join(cmd)}):\n{text[-3000:]}")
    return json.load(open(os.path.join(out, "summary.json"))), usage.ru_maxrss * 1024


def prep_cost(a):
    """Bed preparation on floors of the given fractions of the scene's."""
    threads = int(a.threads.split(",")[-1])
    scene = os.path.abspath(a.prep_scene)
    check = subprocess.run([a.sandfish, "check", scene], capture_output=True, text=True, check=True)
    size = yaml.safe_load(check.stdout)["container"]["size"]  # the scene as resolved
    rows = []
    for frac in (float(x) for x in a.prep.split(",")):
        k = math.sqrt(frac)
        box = [size[0] * k, size[1] * k, size[2]]
        out = os.path.join(a.work, f"prep{frac:g}")
        sets = [f"container.size=[{box[0]:.6g},{box[1]:.6g},{box[2]:.6g}]",
                "output.checkpoint_interval=0"]
        try:
            s = sf.run(scene, out, sets=sets, threads=threads, sandfish=a.sandfish).summary
        except sf.RunFailed as e:
            sys.exit(f"{a.sandfish} failed:\n{e.tail}")
        perf = s["performance"]
        rows.append(dict(frac=frac, box=box, n=s["grains"], steps=s["time"]["steps"],
                         sim=s["time"]["simulated_s"], wall=perf["loop_s"],
                         ns=perf["ns_per_grain_step"]))
        r = rows[-1]
        print(f"floor {box[0]:.3f} x {box[1]:.3f} m ({frac:g} of the scene's): {r['n']:,} grains, "
              f"{r['steps']:,} steps ({r['sim']:.3f} s), {r['wall'] / 60:.1f} min, "
              f"{r['ns']:.1f} ns/grain-step", flush=True)
    if a.markdown:
        print("\n| floor (m) | grains | steps | simulated (s) | wall (min) | ns per grain-step |")
        print("|---|---:|---:|---:|---:|---:|")
        for r in rows:
            print(f"| {r['box'][0]:.3f} × {r['box'][1]:.3f} | {r['n']:,} | {r['steps']:,} | "
                  f"{r['sim']:.3f} | {r['wall'] / 60:.1f} | {r['ns']:.1f} |")
    if len(rows) > 1:
        n, slope, _ = growth(rows, "n", "wall")
        print(f"\npreparation wall time grows as N^{slope:.3f} over {int(n[0]):,}-{int(n[-1]):,} "
              f"grains ({threads} threads)")


def swim_cost(a, bed):
    """The paper swim's window in the bed tiled nx x ny, at each active margin."""
    tiles = [tuple(int(k) for k in t.split("x")) for t in a.swim.split(",")]
    margins = [float(x) for x in a.margins.split(",")]
    threads = int(a.threads.split(",")[-1])
    m = len(bed["r"])
    rows = []
    for nx, ny in tiles:
        work = os.path.join(a.work, f"swim{nx}x{ny}")
        os.makedirs(work, exist_ok=True)
        path = os.path.join(work, "bed.h5")
        b = tiled(bed, nx * ny * m, nx, ny)  # one layer: the paper bed's depth
        bench_dem.write_sandfish_bed(b, path)
        for margin in margins:
            best = None
            for _ in range(a.rounds):
                try:
                    row = bench_swim.one_run(a.sandfish, [f"swimmer.active_margin={margin:g}"], path,
                                             a.window, threads, os.path.join(work, "run"))
                except sf.RunFailed as e:
                    sys.exit(f"{a.sandfish} failed:\n{e.tail}")
                if best is None or row["total"] < best["total"]:
                    best = row
            best.update(tiles=f"{nx}x{ny}", margin=margin, floor=b["container"][:2].tolist())
            rows.append(best)
            print(f"{nx}x{ny}  N {best['grains']:>9,}  margin {margin:g} m  {best['total']:8.3f} ms/step  "
                  f"active {best['active']:,}  " +
                  "  ".join(f"{q} {best[q]:.3f}" for q in bench_swim.PHASES if q in best), flush=True)
    print(f"\nms per DEM step, fastest of {a.rounds} round(s), {threads} threads, "
          f"{rows[0]['steps']} steps ({a.window:g} s) of the paper swim")
    # The phases include the run's set-up (the first force pass and neighbour build over the
    # whole bed, before the region is made), the loop's total does not: a long enough window
    # keeps that small.
    cols = [q for q in ("pair", "integrate", "neighbor", "wall", "body", "multibody")
            if any(q in r for r in rows)]
    if a.markdown:
        print("\n| tiles | floor (m) | grains | active margin | active at end | ms per step | "
              + " | ".join(cols) + " | ns per grain-step | ns per active grain-step |")
        print("|---|---|---:|---:|---:|---:|" + "---:|" * (len(cols) + 2))
        for r in rows:
            cells = " | ".join(f"{r.get(q, 0):.3f}" for q in cols)
            per = 1e6 * r["total"]
            margin = "none" if r["margin"] == 0 else f"{100 * r['margin']:g} cm"
            print(f"| {r['tiles']} | {r['floor'][0]:.2f} × {r['floor'][1]:.2f} | {r['grains']:,} | "
                  f"{margin} | {r['active']:,} | "
                  f"{r['total']:.3f} | {cells} | {per / r['grains']:.1f} | {per / r['active']:.1f} |")
    print()
    for margin, rs in groups(rows, "margin", margins):
        n, slope, fit = growth(rs, "grains", "total")
        print(f"margin {margin:g} m: the step grows as N^{slope:.3f} over {int(n[0]):,}-{int(n[-1]):,} "
              f"grains; linear fit {fit[1]:.3f} ms + {1e6 * fit[0]:.3f} ns per grain")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bed")
    ap.add_argument("--sizes", default="20000,181469,1000000,4000000")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--work", default=os.path.join(ROOT, "bench", "work", "scaling"))
    ap.add_argument("--sandfish", default=os.path.join(ROOT, "build", "sandfish"))
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--plot", default="")
    ap.add_argument("--swim", default="", help="tilings nx x ny, e.g. 1x1,2x1,2x2,3x3")
    ap.add_argument("--margins", default="0.02,0", help="active margins (m) for --swim")
    ap.add_argument("--window", type=float, default=0.002, help="simulated seconds per --swim run")
    ap.add_argument("--prep", default="", help="floor fractions for bed preparation, e.g. 0.111,0.25")
    ap.add_argument("--prep-scene", default=os.path.join(ROOT, "scenes", "bed_paper_fast.yaml"))
    a = ap.parse_args()
    if a.prep:
        return prep_cost(a)
    if a.swim:
        return swim_cost(a, bench_dem.load_bed(a.bed))
    sizes = [int(x) for x in a.sizes.split(",")]
    threads = [int(x) for x in a.threads.split(",")]
    bed = bench_dem.load_bed(a.bed)
    dt = bench_dem.contact_time(float(bed["r"].min())) / 50  # bench_dem.py's step
    rows = []
    for n in sizes:
        work = os.path.join(a.work, f"n{n}")
        os.makedirs(work, exist_ok=True)
        path = os.path.join(work, "bed.h5")
        b = tiled(bed, n)
        bench_dem.write_sandfish_bed(b, path)  # always: the work folder may hold another bed's
        for t in threads:
            best = None
            for _ in range(a.rounds):
                s, rss = run(a.sandfish, path, dt, a.steps, t, work)
                perf = s["performance"]
                ns = perf["ns_per_grain_step"]
                if best is None or ns < best["ns"]:
                    scale = 1e9 / (s["grains"] * s["time"]["steps"])
                    best = dict(n=s["grains"], threads=t, ns=ns, rss=rss,
                                phases={q: v * scale for q, v in perf["phases_s"].items() if v > 0},
                                floor=b["container"][:2].tolist())
            rows.append(best)
            print(f"N {best['n']:>9,}  {t} thread(s)  {best['ns']:7.1f} ns/grain-step  "
                  f"peak memory {best['rss'] / 2**20:8.1f} MiB = {best['rss'] / best['n']:6.0f} B/grain  "
                  + "  ".join(f"{q} {v:.1f}" for q, v in best["phases"].items()), flush=True)
    print(f"\n{a.steps} steps at dt = {dt:.4g} s; floor of the tiled beds "
          f"{rows[-1]['floor'][0]:.2f} x {rows[-1]['floor'][1]:.2f} m")
    if a.markdown:
        print("\n| grains | threads | ns per grain-step | pair | integrate | wall | neighbour "
              "| peak memory (MiB) | bytes per grain |")
        print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in rows:
            p = r["phases"]
            print(f"| {r['n']:,} | {r['threads']} | {r['ns']:.1f} | {p.get('pair', 0):.1f} | "
                  f"{p.get('integrate', 0):.1f} | {p.get('wall', 0):.1f} | "
                  f"{p.get('neighbor', 0):.1f} | {r['rss'] / 2**20:.0f} | {r['rss'] / r['n']:.0f} |")
    print()
    for t, rs in groups(rows, "threads", threads):
        for r in rs:
            r["ns_per_step"] = r["ns"] * r["n"]
        n, slope, _ = growth(rs, "n", "ns_per_step")
        mem = growth(rs, "n", "rss")[2]
        print(f"{t} thread(s): time per step grows as N^{slope:.3f} over {int(n[0]):,}-{int(n[-1]):,} "
              f"grains; memory {mem[0]:.0f} B per grain + {mem[1] / 2**20:.0f} MiB fixed")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, 2, figsize=(9, 3.6))
        for t in threads:
            rs = [r for r in rows if r["threads"] == t]
            n = [r["n"] for r in rs]
            axs[0].semilogx(n, [r["ns"] for r in rs], "o-", label=f"{t} thread(s)")
            axs[1].semilogx(n, [r["rss"] / r["n"] for r in rs], "o-", label=f"{t} thread(s)")
        axs[0].set_ylabel("ns per grain-step")
        axs[1].set_ylabel("peak memory per grain (bytes)")
        for ax in axs:
            ax.set_xlabel("grains")
            ax.set_ylim(bottom=0)
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=200)
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
