#!/usr/bin/env python3
"""Episodes one evaluation run won and lost against another.

    python3 scripts/eval_diff.py BASE_DIR NEW_DIR

Each DIR is an `mfnp eval --out` directory (its results.jsonl). Prints the SR of both on the
episodes they share, then every episode whose success differs, with its split and category, so
that a change's gains and losses can be re-run by number (`mfnp eval --set val:N,N`).
"""
import sys

from eval_table import load


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    base, new = load(sys.argv[1]), load(sys.argv[2])
    common = sorted(set(base) & set(new))
    if not common:
        sys.exit("no episodes in common")
    sr = lambda runs: sum(runs[e]["success"] for e in common) / len(common)
    print(f"{len(common)} episodes in common: SR {sr(base):.3f} -> {sr(new):.3f}")
    rerun = {}
    for label, want in (("won", True), ("lost", False)):
        diff = [e for e in common if new[e]["success"] == want and base[e]["success"] != want]
        print(f"{label} ({len(diff)}):")
        for e in diff:
            r = new[e]
            print(f"  {e} {r['split']} {r['category']} dtg {base[e]['dtg']:.2f} -> {r['dtg']:.2f}")
        rerun[label] = ",".join(str(int(e.rsplit("/", 1)[1])) for e in diff) or "-"
    print(f"re-run: won {rerun['won']}; lost {rerun['lost']}")


if __name__ == "__main__":
    main()
