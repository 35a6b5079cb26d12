#!/usr/bin/python3
"""Error against run time for a swim scene in one accuracy knob, as a study:
the scene at each value of the knob in each bed seed, every value compared
with the reference paired by bed (the ensemble mean's deviation with its 95 %
interval; docs/stability.md says why one run per value measures only the
chaos). A front end that writes the study and runs it with `sandfish study`
(docs/studies.md; the shipped equivalents are scenes/studies/swim_*.yaml).

    /usr/bin/python3 scripts/convergence.py SCENE --knob KEY --values V1,V2,...
        [--reference V] [--seeds 1,2,...] [--bed-scene BED.yaml] [--set key=value ...]
        [--out DIR] [--sandfish build/sandfish] [--threads N]

KEY is any scene key: time.steps_per_contact (the time step: dt = t_c / KEY),
swimmer.active_margin (the active region), swimmer.coupling_substeps. The
reference is --reference if given, else the last value (list the finest
last). With --bed-scene, a bed is poured per seed and each swim runs in the
bed of its seed; without it the scene's own bed (or --set bed.file=...) is
used for every seed. Writes DIR/convergence.md (the table) and
DIR/convergence.png/.pdf (deviation against wall time), beside the study's
own report.md and study.h5.

Example (the shipped study scenes/studies/swim_timestep.yaml, by hand):
    /usr/bin/python3 scripts/convergence.py tests/golden/swim.yaml \\
        --bed-scene tests/golden/bed.yaml --seeds 1,2,3,4,5,6,7,8 \\
        --knob time.steps_per_contact --values 12.5,25,50,100
"""
import argparse
import os
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import convergence_study  # noqa: E402
import sandfish_tools as sf  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--knob", required=True)
    ap.add_argument("--values", required=True)
    ap.add_argument("--reference")
    ap.add_argument("--seeds", default="1")
    ap.add_argument("--bed-scene")
    ap.add_argument("--set", action="append")
    ap.add_argument("--out")
    ap.add_argument("--sandfish", default="build/sandfish")
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    values = [float(v) for v in a.values.split(",")]
    ref = float(a.reference) if a.reference is not None else values[-1]
    if ref not in values:
        values.append(ref)
    stem = os.path.splitext(os.path.basename(a.scene))[0]
    out = a.out or os.path.join("runs", f"convergence_{stem}_{a.knob.replace('.', '_')}")
    sets = {}
    for kv in a.set or []:
        k, v = kv.split("=", 1)
        sets[k] = yaml.safe_load(v)
    swims = {"name": "swims", "scene": a.scene, "grid": {a.knob: values}}
    if sets:
        swims["set"] = sets
    stages = [swims]
    if a.bed_scene:
        stages = [{"name": "beds", "scene": a.bed_scene}, dict(swims, inputs={"bed.file":
                                                                             "beds/bed.h5"})]
    study = {"name": f"convergence_{stem}", "seeds": [int(x) for x in a.seeds.split(",")],
             "threads": a.threads, "stages": stages,
             "compare": [{"stage": "swims", "key": a.knob, "a": repr(v), "b": repr(ref),
                          "paired": True} for v in values if v != ref]}
    sf.study(study, out, sandfish=a.sandfish)
    key, reference, rows = convergence_study.analyse(out)
    text = f"# Convergence of `{a.scene}` in `{a.knob}`\n\n" + \
        convergence_study.table(key, reference, rows) + "\n"
    with open(os.path.join(out, "convergence.md.partial"), "w") as f:
        f.write(text)
    os.replace(os.path.join(out, "convergence.md.partial"), os.path.join(out, "convergence.md"))
    print(text)
    convergence_study.figure([(key, reference, rows)], os.path.join(out, "convergence.png"))
    print("wrote", os.path.join(out, "convergence.md"), "and convergence.png")


if __name__ == "__main__":
    main()
