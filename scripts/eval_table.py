#!/usr/bin/env python3
"""The comparison table in the paper's form from `mfnp eval` output directories.

    python3 scripts/eval_table.py [--common] OUT/single-floor OUT/mfnp OUT/mfnp-no-time ...

Each directory holds `results.jsonl` (one line per episode). Columns: SR, SPL, DTG over all
episodes, SR on same-floor and other-floor episodes, and SR on the "stair-triggered" subset: the
episodes in which the full policy (the directory named `mfnp`, else the first one that changed
floor at all) climbed or descended at least once. Every policy is scored on that same subset,
so the column compares like with like. With `--common`, every run is cut to the episodes that
all runs have (for comparing a partial run with whole ones).
"""
import json
import os
import sys


def load(d):
    rows = {}
    with open(os.path.join(d, "results.jsonl")) as f:
        for line in f:
            line = line.strip()
            if line:
                r = json.loads(line)
                rows[r["episode_id"]] = r
    return rows


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def main(args):
    common = "--common" in args
    dirs = [a for a in args if a != "--common"]
    runs = [(os.path.basename(os.path.normpath(d)), load(d)) for d in dirs]
    if common:
        keep = set.intersection(*(set(r) for _, r in runs))
        runs = [(n, {k: e for k, e in r.items() if k in keep}) for n, r in runs]
    ref = next((r for n, r in runs if n == "mfnp"), None)
    if ref is None:
        ref = next((r for _, r in runs if any(e["floor_changes"] > 0 for e in r.values())), {})
    triggered = {k for k, e in ref.items() if e["floor_changes"] > 0}
    print(f"| policy | n | SR | SPL | DTG (m) | SR same floor | SR other floor | SR stair-triggered (n={len(triggered)}) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, r in runs:
        eps = list(r.values())
        same = [e for e in eps if e["split"] == "same_floor"]
        other = [e for e in eps if e["split"] == "other_floor"]
        trig = [e for k, e in r.items() if k in triggered]
        sr = lambda es: mean([1.0 if e["success"] else 0.0 for e in es])
        print(
            f"| `{name}` | {len(eps)} | {sr(eps):.3f} | {mean([e['spl'] for e in eps]):.3f} | "
            f"{mean([e['dtg'] for e in eps]):.2f} | {sr(same):.3f} | {sr(other):.3f} | {sr(trig):.3f} |"
        )


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
