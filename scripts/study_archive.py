#!/usr/bin/python3
"""A study's finished runs, packed small enough to commit, and restored into a
study folder on another machine (or after the run folders are lost).

    /usr/bin/python3 scripts/study_archive.py pack STUDY_FOLDER ARCHIVE
    /usr/bin/python3 scripts/study_archive.py restore ARCHIVE STUDY_FOLDER
    /usr/bin/python3 scripts/study_archive.py list ARCHIVE

A study's run folders are its results, and they live in runs/ (ignored by
git): a study of many hours is lost with the machine. `pack` writes every
finished run of STUDY_FOLDER (its plan.json names them) to ARCHIVE/<run id>/:

- scene.yaml, summary.json and log.txt, with the study folder's path written
  as {study} (restore writes the new folder's path back);
- run.h5 without the grain snapshots (/particles, and /xdmf and run.xmf, which
  view them; hundreds of MB a paper swim), every other dataset kept exactly
  (as stored where sandfish compressed it, else with shuffle + gzip). A swim's
  granular-temperature maps, which the paper report draws from the snapshots,
  are computed here first and stored as /archive/granular_temperature
  (scripts/plot_swim.py reads them);
- bed.h5 as it is (the input of later runs, compressed as written);
- a run.h5 packed before (a run restored, or taken from an archive with
  --take-from: it holds the maps and no snapshots) as it is, so git stores
  the two archives' copies once.

Every dataset written is read back and compared with the original's before
the run's folder is renamed into place; ARCHIVED.json holds the SHA-256 of
each archived file, which restore checks. A run packed before is packed again
only when its summary changed.

`restore` copies each archived run into STUDY_FOLDER/<run id>/ where that run
has not run there (its folder absent, or holding only the scene.yaml the study
writes); a finished or partial run there is left alone and named. Then
`sandfish study STUDY.yaml` takes the restored runs as finished after
checking each one's scene against the study (a changed study is refused, as
for any finished run) and runs only the rest. Restored runs lack the grain
snapshots: a figure or run that needs them (ParaView's grains, resuming from
a swim's grains) needs the run again.
"""
import argparse
import datetime
import hashlib
import json
import os
import re
import shutil
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOKEN = "{study}"
TEXT = ("scene.yaml", "summary.json", "log.txt")
DROPPED = ("particles", "xdmf")  # top-level groups of run.h5 left out
SMALL = 64 * 1024  # uncompressed datasets below this many bytes are stored in one block


def fail(msg):
    sys.exit(f"study_archive: {msg}")


def finished(d):
    return os.path.exists(os.path.join(d, "summary.json")) and \
        not os.path.exists(os.path.join(d, "run.h5.partial"))


def partial(d):
    return any(os.path.exists(os.path.join(d, f)) for f in
               ("checkpoint.h5", "run.h5.partial", "bed.h5.partial", "run.h5", "log.txt"))


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def path_pattern(root):
    """The study folder's path where it is the whole path or a path's start
    (not /x/paper in /x/paper_beds)."""
    return re.compile(re.escape(root) + r"(?=/|\"|'|\s|$)")


def copy_attrs(src, dst):
    for k in src.attrs:
        a = src.attrs.get_id(k)
        dst.attrs.create(k, src.attrs[k], shape=a.shape, dtype=a.dtype)


def copy_tree(src, dst, skip=(), seen=None):
    """Groups and datasets of src into dst (h5py groups), leaving out the
    top-level names in skip. A compressed dataset is copied as it is stored
    (H5Ocopy); an uncompressed one is compressed in chunks of about 1 MB of
    whole rows, or, below 64 KiB, stored in one block (the archive is read,
    never appended to). A soft link stays a soft link, and an object reached
    a second time (a hard link, as H5MD's /particles/grains/box) becomes a
    hard link again."""
    seen = {} if seen is None else seen
    copy_attrs(src, dst)
    for name in src:
        if name in skip:
            continue
        link = src.get(name, getlink=True)
        if isinstance(link, (h5py.SoftLink, h5py.ExternalLink)):
            dst[name] = link
            continue
        obj = src[name]
        if obj.id in seen:
            dst[name] = dst.file[seen[obj.id]]
            continue
        seen[obj.id] = f"{dst.name.rstrip('/')}/{name}"
        if isinstance(obj, h5py.Group):
            copy_tree(obj, dst.create_group(name), seen=seen)
        elif obj.shape == () or obj.dtype.kind in "OSUV" or obj.compression:
            src.copy(obj, dst, name)  # as written (sandfish compresses its series already)
        elif obj.nbytes < SMALL:  # contiguous: a chunk per appended sample costs more
            copy_attrs(obj, dst.create_dataset(name, data=obj[()], dtype=obj.dtype))
        else:
            rows = max(1, (1 << 20) // max(1, obj.nbytes // max(1, obj.shape[0])))
            chunks = (min(rows, obj.shape[0]),) + tuple(obj.shape[1:])
            copy_attrs(obj, dst.create_dataset(name, data=obj[()], dtype=obj.dtype,
                                               chunks=chunks, compression="gzip",
                                               compression_opts=4, shuffle=True))


def compare_tree(a, b, where="", skip=()):
    """The attributes and datasets of b equal a's (values, dtype, shape), b's
    top-level names in skip aside; raises with the first difference."""
    same_attrs(a, b, where or "/")
    for name, obj in b.items():
        if name in skip:
            continue
        o = a[name]
        if isinstance(obj, h5py.Group):
            compare_tree(o, obj, f"{where}/{name}")
            continue
        x, y = o[()], obj[()]
        same = o.dtype == obj.dtype and np.shape(x) == np.shape(y) and (
            np.array_equal(x, y, equal_nan=True) if o.dtype.kind in "fc" else np.array_equal(x, y))
        if not same:
            raise ValueError(f"dataset {where}/{name} differs")
        same_attrs(o, obj, f"{where}/{name}")


def same_attrs(a, b, where):
    if set(a.attrs) != set(b.attrs):
        raise ValueError(f"{where}: attributes {sorted(a.attrs)} became {sorted(b.attrs)}")
    for k in b.attrs:
        if not np.array_equal(np.asarray(a.attrs[k]), np.asarray(b.attrs[k])):
            raise ValueError(f"attribute {where}@{k} differs")


def temperature_maps(run_dir, summary):
    """plot_swim's granular-temperature maps of a finished swim with grain
    snapshots, else []."""
    if "swim" not in summary or not summary["swim"].get("whole_cycles"):
        return []
    sys.path.insert(0, HERE)
    import plot_swim  # noqa: E402 (matplotlib only on demand)
    return plot_swim.analyse(run_dir)["temps"]


MAPS = "archive/granular_temperature"


def present(run_h5, names):
    """Which of names (HDF5 paths) run.h5 holds: MAPS where the run was packed
    before (restored from an archive, or taken from one with --take-from)."""
    with h5py.File(run_h5, "r") as f:
        return {n for n in names if n in f}


def pack_h5(src_path, dst_path, skip, temps=(), kept=False):
    """kept: the source holds the maps already; they are copied with the rest."""
    with h5py.File(src_path, "r") as s, h5py.File(dst_path, "w") as d:
        copy_tree(s, d, skip)
        if temps and not kept:
            g = d.create_group(MAPS)
            g.attrs["about"] = ("<(u - <u>)^2> (m2 s-2) in 0.3 x 0.3 cm cells (ix, iy) of the "
                                "1.6 cm band at the body's depth, at each grain snapshot of the "
                                "swimming window, and the segment centres (m); computed by "
                                "scripts/plot_swim.py from the /particles this archive leaves out")
            for k, (tk, ix, iy, T, body) in enumerate(temps):
                m = g.create_group(str(k))
                m.attrs["time"] = tk
                for name, v in (("ix", ix), ("iy", iy), ("T", T), ("body_xy", body)):
                    m.create_dataset(name, data=np.asarray(v), compression="gzip", shuffle=True)
    with h5py.File(src_path, "r") as s, h5py.File(dst_path, "r") as d:
        compare_tree(s, d, skip=() if kept else ("archive",))


def study_root(plan):
    roots = set()
    for r in plan["runs"]:
        d = r["dir"].rstrip("/")
        if not d.endswith("/" + r["id"]):
            fail(f"plan.json: run {r['id']}'s folder {d} does not end with its id")
        roots.add(d[: -len(r["id"]) - 1])
    if len(roots) != 1:
        fail(f"plan.json: the runs lie under {len(roots)} study folders ({sorted(roots)})")
    return roots.pop()


def pack(study, archive):
    plan_path = os.path.join(study, "plan.json")
    if not os.path.exists(plan_path):
        fail(f"{plan_path}: not found; STUDY_FOLDER is the folder a study writes (its 'output')")
    plan = json.load(open(plan_path))
    root = study_root(plan)
    pat = path_pattern(root)
    os.makedirs(archive, exist_ok=True)
    packed, same, todo = [], [], []
    for r in plan["runs"]:
        src = os.path.join(os.path.abspath(study), r["id"])
        if not finished(src):
            todo.append(r["id"])
            continue
        dst = os.path.join(archive, r["id"])
        summary_text = pat.sub(TOKEN, open(os.path.join(src, "summary.json")).read())
        summary = json.loads(summary_text)
        old = os.path.join(dst, "summary.json")
        if os.path.exists(os.path.join(dst, "ARCHIVED.json")) and os.path.exists(old) and \
                open(old).read() == summary_text:
            same.append(r["id"])
            continue
        tmp = dst.rstrip("/") + ".packing"
        shutil.rmtree(tmp, ignore_errors=True)
        os.makedirs(tmp)
        files, left = {}, []
        for name in sorted(os.listdir(src)):
            p = os.path.join(src, name)
            if name in TEXT:
                with open(os.path.join(tmp, name), "w") as f:
                    f.write(pat.sub(TOKEN, open(p, errors="replace").read()))
            elif name == "run.h5":
                has = present(p, (MAPS,) + DROPPED)
                if has == {MAPS}:
                    # Packed before (restored, or taken from an archive): nothing
                    # to leave out, so the same bytes, which git then stores once.
                    shutil.copyfile(p, os.path.join(tmp, name))
                else:
                    pack_h5(p, os.path.join(tmp, name), DROPPED,
                            () if MAPS in has else temperature_maps(src, summary),
                            kept=MAPS in has)
            elif name == "bed.h5":  # compressed as written; later runs read these bytes
                shutil.copyfile(p, os.path.join(tmp, name))
            else:
                left.append(name)
                continue
            files[name] = sha256(os.path.join(tmp, name))
        meta = {"id": r["id"], "study": plan.get("name"), "packed_from": root,
                "packed": datetime.datetime.now(datetime.timezone.utc).isoformat(
                    timespec="seconds"),
                "sandfish_version": summary.get("sandfish_version"),
                "left_out": {"run.h5": [f"/{g}" for g in DROPPED], "files": left},
                "sha256": files}
        with open(os.path.join(tmp, "ARCHIVED.json"), "w") as f:
            json.dump(meta, f, indent=1)
        if os.path.exists(dst):
            shutil.rmtree(dst)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        os.replace(tmp, dst)
        size = sum(os.path.getsize(os.path.join(dst, n)) for n in os.listdir(dst))
        print(f"packed {r['id']} ({size / 1e6:.1f} MB)", flush=True)
        packed.append(r["id"])
    index = {"study": plan.get("name"), "study_file": plan.get("study"),
             "runs": sorted(set(os.path.relpath(os.path.dirname(p), archive)
                                for p in walk_archived(archive)))}
    with open(os.path.join(archive, "index.json.partial"), "w") as f:
        json.dump(index, f, indent=1)
    os.replace(os.path.join(archive, "index.json.partial"), os.path.join(archive, "index.json"))
    print(f"{archive}: {len(packed)} run(s) packed, {len(same)} already packed, "
          f"{len(todo)} not finished in {study}; {len(index['runs'])} in the archive")


def walk_archived(archive):
    for d, dirs, files in os.walk(archive):
        if d.endswith((".packing", ".restoring")):
            dirs[:] = []
            continue
        if "ARCHIVED.json" in files:
            dirs[:] = []
            yield os.path.join(d, "ARCHIVED.json")


def restore(archive, study):
    if not os.path.isdir(archive):
        fail(f"{archive}: no such archive folder")
    root = os.path.abspath(study)
    restored, kept, busy = [], [], []
    for meta_path in sorted(walk_archived(archive)):
        src = os.path.dirname(meta_path)
        meta = json.load(open(meta_path))
        rid = meta["id"]
        if os.path.relpath(src, archive) != rid:
            fail(f"{meta_path}: names run {rid}, but lies in {os.path.relpath(src, archive)}")
        for name, h in meta["sha256"].items():
            if sha256(os.path.join(src, name)) != h:
                fail(f"{os.path.join(src, name)}: its SHA-256 is not the one ARCHIVED.json "
                     "holds; the archive is damaged (check it out again)")
        dst = os.path.join(root, rid)
        if os.path.isdir(dst) and finished(dst):
            kept.append(rid)
            continue
        if os.path.isdir(dst) and partial(dst):
            busy.append(rid)
            continue
        tmp = dst + ".restoring"
        shutil.rmtree(tmp, ignore_errors=True)
        os.makedirs(tmp)
        for name in sorted(os.listdir(src)):
            p = os.path.join(src, name)
            if name in TEXT:
                with open(os.path.join(tmp, name), "w") as f:
                    f.write(open(p).read().replace(TOKEN, root))
            else:
                shutil.copyfile(p, os.path.join(tmp, name))
        if os.path.exists(dst):
            shutil.rmtree(dst)
        os.replace(tmp, dst)
        restored.append(rid)
    for rid in busy:
        print(f"left alone: {rid} has partial results in {root} (finish or remove them first)")
    print(f"{study}: {len(restored)} run(s) restored from {archive}, {len(kept)} already "
          f"finished there, {len(busy)} partial there and left alone")
    if restored:
        print("next: sandfish study STUDY.yaml -o " + root + " checks the restored runs' scenes "
              "against the study and runs the rest")


def list_archive(archive):
    n, size = 0, 0
    for meta_path in sorted(walk_archived(archive)):
        d = os.path.dirname(meta_path)
        s = sum(os.path.getsize(os.path.join(d, f)) for f in os.listdir(d))
        meta = json.load(open(meta_path))
        print(f"{meta['id']:70s} {s / 1e6:7.1f} MB  packed {meta['packed']}")
        n, size = n + 1, size + s
    print(f"{n} run(s), {size / 1e6:.1f} MB")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("pack", help="pack STUDY_FOLDER's finished runs into ARCHIVE")
    p.add_argument("study")
    p.add_argument("archive")
    p = sub.add_parser("restore", help="restore ARCHIVE's runs into STUDY_FOLDER")
    p.add_argument("archive")
    p.add_argument("study")
    p = sub.add_parser("list", help="the runs an archive holds and their sizes")
    p.add_argument("archive")
    a = ap.parse_args()
    if a.cmd == "pack":
        pack(a.study, a.archive)
    elif a.cmd == "restore":
        restore(a.archive, a.study)
    else:
        list_archive(a.archive)


if __name__ == "__main__":
    main()
