#!/usr/bin/python3
"""Two paper reports' rows side by side: which means agree to every digit.

    /usr/bin/python3 scripts/paper_json_diff.py OLD.json NEW.json

Reads the paper.json that scripts/paper_report.py writes beside its
Markdown (its rows keyed by id, each with the mean to 17 significant digits
and n) and prints, for the rows with a mean in both, those that agree
exactly, those that differ (with the relative difference and both n), and
the rows that have a mean in one report only. An earlier report, say the
one kept in git (`git show COMMIT:docs/paper.json > OLD.json`), so checks
what a rerun of the same study repeats.
"""
import argparse
import json


def rows(path):
    with open(path) as f:
        return {k: r for k, r in json.load(f)["rows"].items() if r.get("mean") is not None}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    a = ap.parse_args()
    old, new = rows(a.old), rows(a.new)
    both = [k for k in old if k in new]
    same = [k for k in both if old[k]["mean"] == new[k]["mean"] and old[k]["n"] == new[k]["n"]]
    print(f"{len(both)} rows with a mean in both; {len(same)} agree to every digit "
          "(the same mean and n)")
    for k in both:
        if k in same:
            continue
        o, n = old[k], new[k]
        rel = (n["mean"] - o["mean"]) / abs(o["mean"]) if o["mean"] else float("inf")
        print(f"  differs: {k}: {o['mean']!r} (n = {o['n']}) -> {n['mean']!r} (n = {n['n']}), "
              f"{rel:+.3g} relative")
    for label, a_, b_ in (("only in the old", old, new), ("only in the new", new, old)):
        ks = [k for k in a_ if k not in b_]
        print(f"{len(ks)} rows {label}: {' '.join(ks)}")


if __name__ == "__main__":
    main()
