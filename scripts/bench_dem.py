#!/usr/bin/python3
"""Granular-engine benchmark: sandfish against LAMMPS on the same settled beds.

For each size N, the N lowest grains of a settled bed (a shallower bed of the
same floor, itself settled) are stepped for --steps steps with sandfish on 1
and 2 threads and with LAMMPS (pair_style granular, same law) on 1 and 2 MPI
ranks, in --repeat rounds (each round runs every configuration once, so a
shared host's slow spells hit them alike; every second round in reverse
order). Prints ns per grain-step of the fastest run, phase by phase, the
2-vs-2 ratio (also round by round), the 1-vs-1 and 2-vs-2 speed-ups as the
median of the round-by-round ratios with a distribution-free 95 % interval
(6 rounds or more: --repeat 6), and the copy bandwidth of one and of two
cores for the memory-traffic bound. Writes the table as Markdown to --table.

usage: /usr/bin/python3 scripts/bench_dem.py BED.h5 [--sizes 20000,50000,181469]
       [--steps 400] [--repeat 3] [--work bench/work] [--table docs/benchmark-table.md]
       [--no-lammps] [--sandfish build/sandfish]

The LAMMPS input reproduces sandfish's law exactly for the normal force
(hertz with k_n = k / sqrt(R_eff); viscoelastic damping with
eta_n0 = G_n / (sqrt(R_eff) m_eff), per type pair; limit_damping clamps
F_n >= 0) and approximately for friction: linear_nohistory caps the friction
at x G_n sqrt(d) |v_t| where sandfish caps it at kappa m_t/dt |v_t|; x is
chosen so the two caps agree at the bed's mean overlap. Both integrate with
velocity Verlet (fix nve/sphere), same dt, same 0.3 mm skin.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

K, GN, MU_PP, MU_PW, RHO, KAPPA = 2e6, 15.0, 0.10, 0.10, 2470.0, 0.1
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import sandfish_tools as sf  # noqa: E402
EXE = [os.path.join(ROOT, "build", "sandfish")]  # --sandfish replaces it


def load_bed(path):
    with h5py.File(path, "r") as f:
        g = f["grains"]
        return dict(pos=g["position"][:], vel=g["velocity"][:], omega=g["angular_velocity"][:],
                    r=g["radius"][:], container=f["container"][:], density=f.attrs["density"])


def trim(bed, n):
    order = np.argsort(bed["pos"][:, 2], kind="stable")[:n]
    return {k: (v[order] if isinstance(v, np.ndarray) and v.ndim and len(v) == len(bed["r"]) else v)
            for k, v in bed.items()}


def write_sandfish_bed(bed, path):
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "sandfish-bed-1"
        f.attrs["time"] = 0.0
        f.attrs["step"] = np.int64(0)
        f.attrs["phase"] = "bed"
        f.attrs["density"] = float(bed["density"])
        f["container"] = bed["container"]
        f["scene"] = "benchmark bed trimmed by scripts/bench_dem.py"
        g = f.create_group("grains")
        g["position"], g["velocity"], g["angular_velocity"] = bed["pos"], bed["vel"], bed["omega"]
        g["radius"] = bed["r"]
        g["id"] = np.arange(len(bed["r"]), dtype=np.int64)


def contact_time(r):
    m = RHO * 4 / 3 * math.pi * r ** 3
    return 3.2180655 * (0.5 * m / K) ** 0.4


def write_lammps(bed, bed_h5, dt, steps, path, mean_overlap):
    """The LAMMPS input: the data file is the bed exported by `sandfish export`
    (atom_style sphere, one type per radius in increasing order), the input
    script the same contact law."""
    radii = sorted(set(bed["r"]))
    types = {r: i + 1 for i, r in enumerate(radii)}
    L = bed["container"]
    subprocess.run([EXE[0], "export", bed_h5, path + ".data"], check=True, capture_output=True)
    mass = {r: RHO * 4 / 3 * math.pi * r ** 3 for r in radii}
    # processors * 1 1: split along the long x axis (the default splits the
    # shrink-wrapped z axis and leaves one rank nearly empty).
    lines = ["units si", "atom_style sphere", "boundary f f fm", "atom_modify map array",
             "processors * 1 1", f"read_data {os.path.basename(path)}.data", "pair_style granular"]
    for a in radii:
        for b in radii:
            if types[a] > types[b]:
                continue
            reff, meff = a * b / (a + b), mass[a] * mass[b] / (mass[a] + mass[b])
            kn, eta = K / math.sqrt(reff), GN / (math.sqrt(reff) * meff)
            x = KAPPA * (2 / 7) * meff / dt / (GN * math.sqrt(mean_overlap))
            lines.append(f"pair_coeff {types[a]} {types[b]} hertz {kn:.10g} {eta:.10g} tangential "
                         f"linear_nohistory {x:.6g} {MU_PP} damping viscoelastic limit_damping")
    lines += ["comm_modify vel yes", "neighbor 0.0003 bin", "neigh_modify delay 0 every 1 check yes",
              "fix integrate all nve/sphere", "fix g all gravity 9.81 vector 0 0 -1"]
    for r in radii:
        t = types[r]
        kn, eta = K / math.sqrt(r), GN / (math.sqrt(r) * mass[r])
        x = KAPPA * (2 / 7) * mass[r] / dt / (GN * math.sqrt(mean_overlap))
        lines.append(f"group t{t} type {t}")
        for k, plane in enumerate([f"xplane 0 {L[0]}", f"yplane 0 {L[1]}", "zplane 0 NULL"]):
            lines.append(f"fix w{t}{k} t{t} wall/gran granular hertz {kn:.10g} {eta:.10g} tangential "
                         f"linear_nohistory {x:.6g} {MU_PW} damping viscoelastic limit_damping {plane}")
    lines += [f"timestep {dt:.10g}", "thermo 100000", f"run {steps}"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def run_lammps(path, ranks):
    cmd = ["lmp", "-in", os.path.basename(path), "-log", "none", "-nocite"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, cwd=os.path.dirname(path), capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit("LAMMPS failed:\n" + p.stdout[-3000:] + p.stderr[-3000:])
    m = re.search(r"Loop time of ([\d.e+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", p.stdout)
    phases = {}
    for name in ("Pair", "Neigh", "Comm", "Output", "Modify", "Other"):
        mm = re.search(rf"^{name}\s*\|\s*(?:[\d.e+-]+\s*\|\s*)?([\d.e+-]+)", p.stdout, re.M)
        if name == "Other":
            mm = re.search(r"^Other\s*\|\s*\|\s*([\d.e+-]+)", p.stdout, re.M)
        if mm:
            phases[name] = float(mm.group(1))
    return float(m.group(1)), int(m.group(3)), int(m.group(4)), phases


def run_sandfish(bed_path, dt, steps, threads, work):
    scene = os.path.join(work, f"bench_t{threads}.yaml")
    with open(scene, "w") as f:
        f.write(f"kind: grains\nthreads: {threads}\ntime: {{duration: {steps * dt:.12g}, dt: {dt:.12g}}}\n"
                f"bed: {{file: {os.path.abspath(bed_path)}}}\n"
                "output: {thermo_interval: 1000, observables_interval: 1000, checkpoint_interval: 0}\n")
    out = os.path.join(work, f"run_t{threads}")
    try:
        s = sf.run(scene, out, sandfish=EXE[0]).summary
    except sf.RunFailed as e:
        sys.exit("sandfish failed:\n" + e.tail)
    return s["performance"]["loop_s"], s["time"]["steps"], s["performance"]["phases_s"]


def _copy_rate(barrier=None):
    a = np.ones(2 ** 25)
    b = np.empty_like(a)
    best = 0
    for _ in range(5):
        if barrier is not None:
            barrier.wait()
        t = time.perf_counter()
        np.copyto(b, a)
        best = max(best, 2 * a.nbytes / (time.perf_counter() - t))
    return best


def _copy_worker(barrier, out):
    out.put(_copy_rate(barrier))


def stream_bandwidth():
    """Bytes/s of a large copy (read + write), numpy: one core alone, and the
    sum of two copies running at once on both cores."""
    import multiprocessing as mp
    one = _copy_rate()
    barrier, out = mp.Barrier(2), mp.Queue()
    procs = [mp.Process(target=_copy_worker, args=(barrier, out)) for _ in range(2)]
    for p in procs:
        p.start()
    two = out.get() + out.get()
    for p in procs:
        p.join()
    return one, two


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bed")
    ap.add_argument("--sizes", default="20000,50000,181469")
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--work", default=os.path.join(ROOT, "bench", "work"))
    ap.add_argument("--table", default="")
    ap.add_argument("--no-lammps", action="store_true")
    ap.add_argument("--sandfish", default=EXE[0], help="the sandfish executable to time")
    ap.add_argument("--repeat", type=int, default=3, help="runs per configuration; the fastest counts")
    a = ap.parse_args()
    EXE[0] = os.path.abspath(a.sandfish)
    full = load_bed(a.bed)
    os.makedirs(a.work, exist_ok=True)
    dt = contact_time(full["r"].min()) / 50
    bw = stream_bandwidth()
    rows = []
    print(f"bed {a.bed}: {len(full['r'])} grains; dt = {dt:.4g} s; {a.steps} steps; "
          f"copy bandwidth {bw[0] / 1e9:.1f} GB/s on one core, {bw[1] / 1e9:.1f} GB/s on two (numpy)")
    for n in [int(s) for s in a.sizes.split(",")]:
        n = min(n, len(full["r"]))
        bed = trim(full, n)
        work = os.path.join(a.work, f"n{n}")
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
        bpath = os.path.join(work, "bed.h5")
        write_sandfish_bed(bed, bpath)
        res = {"n": n}
        # Rounds, each running every configuration once, so that a shared
        # host's slow spells hit all of them alike; the fastest run of each
        # counts, and the ratio is also taken round by round.
        configs = [(f"sf{t}", lambda t=t: run_sandfish(bpath, dt, a.steps, t, work)) for t in (1, 2)]
        if not a.no_lammps:
            write_lammps(bed, bpath, dt, a.steps, os.path.join(work, "in.bench"), 1e-6)
            configs += [(f"lmp{r}", lambda r=r: run_lammps(os.path.join(work, "in.bench"), r))
                        for r in (1, 2)]
        runs = {k: [] for k, _ in configs}
        for rnd in range(a.repeat):
            for k, fn in sf.round_order(configs, rnd):
                runs[k].append(fn())
        for k, rs in runs.items():
            if k.startswith("sf"):
                loop, steps, ph = min(rs, key=lambda r: r[0])
                atoms = n
            else:
                loop, steps, atoms, ph = min(rs, key=lambda r: r[0])
            res[k] = 1e9 * loop / (atoms * steps)
            res[f"{k}_ph"] = {q: 1e9 * v / (atoms * steps) for q, v in ph.items()}
        if "lmp2" in runs:
            # Per grain-step, LAMMPS's over sandfish's, round by round: the
            # median and its distribution-free 95 % interval (6 rounds or
            # more); for 2 vs 2 also the range, which the table prints.
            for t in (1, 2):
                lm = [1e9 * r[0] / (r[2] * r[1]) for r in runs[f"lmp{t}"]]
                sm = [1e9 * r[0] / (n * r[1]) for r in runs[f"sf{t}"]]
                res[f"paired_{t}v{t}"] = sf.ratio_text(lm, sm)
                if t == 2:
                    res["round_ratios"] = sorted(l_ / s_ for l_, s_ in zip(lm, sm))
                    res["round_median"] = 1 / sf.paired_ratio(lm, sm)[0]
        rows.append(res)
        print(json.dumps(res, indent=None))
    # Table.
    hdr = ("| grains | sandfish 1 thread | sandfish 2 threads | LAMMPS 1 rank | LAMMPS 2 ranks "
           "| speed-up vs LAMMPS (2 vs 2) | round by round |\n|---|---|---|---|---|---|---|\n")
    body = ""
    for r in rows:
        l1, l2 = r.get("lmp1", float("nan")), r.get("lmp2", float("nan"))
        rr = r.get("round_ratios", [])
        spread = f"{rr[0]:.2f}–{rr[-1]:.2f}× (median {r['round_median']:.2f}×)" if rr else ""
        body += (f"| {r['n']} | {r['sf1']:.1f} | {r['sf2']:.1f} | {l1:.1f} | {l2:.1f} | "
                 f"{l2 / r['sf2']:.2f}× | {spread} |\n")
    phase = "\n| grains | threads | neighbour | pair | wall | integrate | output |\n|---|---|---|---|---|---|---|\n"
    for r in rows:
        for t in (1, 2):
            p = r[f"sf{t}_ph"]
            phase += (f"| {r['n']} | {t} | {p['neighbor']:.1f} | {p['pair']:.1f} | {p['wall']:.1f} | "
                      f"{p['integrate']:.1f} | {p['output']:.1f} |\n")
    lphase = ""
    if not a.no_lammps:
        lphase = "\n| grains | ranks | Pair | Neigh | Comm | Modify (walls, integrate) | Other |\n|---|---|---|---|---|---|---|\n"
        for r in rows:
            for k in (1, 2):
                p = r[f"lmp{k}_ph"]
                lphase += (f"| {r['n']} | {k} | {p.get('Pair', 0):.1f} | {p.get('Neigh', 0):.1f} | "
                           f"{p.get('Comm', 0):.1f} | {p.get('Modify', 0):.1f} | {p.get('Other', 0):.1f} |\n")
    text = (f"ns per grain-step (lower is better), {a.steps} steps of a settled bed, dt = {dt:.4g} s, "
            f"fastest of {a.repeat} rounds (each round runs every configuration once; "
            "'round by round' is the range of the 2-vs-2 ratio within a round).\n\n"
            + hdr + body + "\nsandfish phases (ns per grain-step):\n" + phase
            + ("\nLAMMPS phases (ns per grain-step):\n" + lphase if lphase else "")
            + f"\nCopy bandwidth (numpy, read + write): {bw[0] / 1e9:.1f} GB/s on one core, "
            f"{bw[1] / 1e9:.1f} GB/s on two at once.\n")
    paired = [f"- {r['n']} grains: 1 vs 1 {r['paired_1v1']}; 2 vs 2 {r['paired_2v2']}"
              for r in rows if "paired_2v2" in r]
    if paired:
        text += ("\nSpeed-up against LAMMPS round by round (each round's two runs, median "
                 "[95 %]):\n" + "\n".join(paired) + "\n")
    print(text)
    if a.table:
        with open(a.table, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
