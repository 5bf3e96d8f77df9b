#!/usr/bin/env python3
"""Episodes one evaluation run won and lost against another.

    python3 scripts/eval_diff.py BASE_DIR[,DIR...] NEW_DIR[,DIR...]

Each DIR is an `mfnp eval --out` directory (its results.jsonl); a comma-separated list merges
several (two halves of a tuning set). Prints the SR of both on the episodes they share, by split
too, then every episode whose success differs, with its split and category, so that a change's
gains and losses can be re-run by number (`mfnp eval --set val:N,N`).

Episodes are paired by id. Runs of the same buildings under different set names (`0..32` and
`32..64` against `0..64`) share no id; they are paired by what defines an episode instead
(seed, category, start floor, geodesic distance), and the script says so.
"""
import sys

from eval_table import load


def load_all(dirs):
    rows = {}
    for d in dirs.split(","):
        rows.update(load(d))
    return rows


def content_key(r):
    return (r["seed"], r["category"], r["start_floor"], round(r["geodesic_distance"], 3))


def by_content(rows):
    return {content_key(r): r for r in rows.values()}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    base, new = load_all(sys.argv[1]), load_all(sys.argv[2])
    if not set(base) & set(new):
        base, new = by_content(base), by_content(new)
        print("no episode ids in common: paired by seed, category, start floor and geodesic")
    common = sorted(set(base) & set(new))
    if not common:
        sys.exit("no episodes in common")
    sr = lambda runs: sum(runs[e]["success"] for e in common) / len(common)
    print(f"{len(common)} episodes in common: SR {sr(base):.3f} -> {sr(new):.3f}")
    for split in ("same_floor", "other_floor"):
        keys = [e for e in common if new[e]["split"] == split]
        won = lambda runs: sum(runs[e]["success"] for e in keys)
        print(f"  {split}: {won(base)} -> {won(new)} of {len(keys)}")
    rerun = {}
    for label, want in (("won", True), ("lost", False)):
        diff = [e for e in common if new[e]["success"] == want and base[e]["success"] != want]
        print(f"{label} ({len(diff)}):")
        for e in diff:
            r = new[e]
            print(f"  {r['episode_id']} {r['split']} {r['category']} dtg {base[e]['dtg']:.2f} -> {r['dtg']:.2f}")
        rerun[label] = ",".join(str(int(new[e]["episode_id"].rsplit("/", 1)[1])) for e in diff) or "-"
    print(f"re-run: won {rerun['won']}; lost {rerun['lost']}")


if __name__ == "__main__":
    main()
