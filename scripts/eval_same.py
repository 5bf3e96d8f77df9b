#!/usr/bin/env python3
"""Whether one evaluation run repeats another's episode records exactly.

    python3 scripts/eval_same.py BASE_DIR NEW_DIR

Each DIR is an `mfnp eval --out` directory. Every episode of NEW must be in BASE with the same
record, field for field (steps, path length, SPL, ...), as a deterministic lockstep run on the
same code gives. Prints each difference and exits 1 if there is one, or if NEW has no episodes.
"""
import sys

from eval_table import load


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    base, new = load(sys.argv[1]), load(sys.argv[2])
    if not new:
        sys.exit(f"no episodes in {sys.argv[2]}")
    differ = 0
    for e in sorted(new):
        if e not in base:
            print(f"{e}: not in {sys.argv[1]}")
            differ += 1
            continue
        fields = sorted(set(base[e]) | set(new[e]))
        changed = [f for f in fields if base[e].get(f) != new[e].get(f)]
        if changed:
            differ += 1
            print(f"{e}: " + ", ".join(f"{f} {base[e].get(f)} -> {new[e].get(f)}" for f in changed))
    print(f"{len(new) - differ} of {len(new)} episode records identical")
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
