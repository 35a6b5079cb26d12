#!/usr/bin/python3
"""A bed through a real LAMMPS and back (built only where `lmp` is installed:
SANDFISH_WITH_LAMMPS=1 bash scripts/install-deps.sh): sandfish pours a small
bed, `sandfish export` writes it as a data file, LAMMPS reads it (read_data)
and writes it as a custom dump (17 digits, sorted by id), and a sandfish run
starting from that dump (bed.format lammps-dump) holds the very same
positions, radii and velocities at its first snapshot.

    /usr/bin/python3 tests/io/test_lammps_roundtrip.py SANDFISH LMP SRC OUT
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

exe, lmp, src, out = sys.argv[1:5]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout[-1500:]}{p.stderr[-1500:]}")


run([exe, "run", f"{src}/tests/golden/bed.yaml", "-o", f"{out}/bed", "-q"])
run([exe, "export", f"{out}/bed/bed.h5", f"{out}/bed.data"])
open(f"{out}/in.dump", "w").write(
    "atom_style sphere\nboundary f f f\nread_data bed.data\n"
    "dump d all custom 1 bed.dump id type x y z radius vx vy vz omegax omegay omegaz\n"
    "dump_modify d format float %.17g sort id\nrun 0\n")
run([lmp, "-in", "in.dump", "-log", "none", "-screen", "none"], cwd=out)
open(f"{out}/from_dump.yaml", "w").write(
    "kind: grains\nbed: {file: bed.dump}\ncontainer: {size: [0.14, 0.05, 0.035]}\n"
    "time: {duration: 1.0e-5, impact_speed: 0.5, steps_per_contact: 25}\n")
run([exe, "run", f"{out}/from_dump.yaml", "-o", f"{out}/run", "-q"])
with h5py.File(f"{out}/bed/bed.h5", "r") as a, h5py.File(f"{out}/run/run.h5", "r") as b:
    order = np.argsort(a["grains/id"][()])
    same = {name: np.array_equal(a[f"grains/{name}"][()][order],
                                 b[f"particles/grains/{name}/value"][0])
            for name in ("position", "velocity", "angular_velocity")}
    same["radius"] = np.array_equal(a["grains/radius"][()][order], b["particles/grains/radius"][()])
print(same)
if not all(same.values()):
    sys.exit("the bed changed on its way through LAMMPS")
print(f"{len(order)} grains: sandfish -> LAMMPS data -> LAMMPS dump -> sandfish, bit for bit")
