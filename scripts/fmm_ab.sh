#!/usr/bin/env bash
# Paired A/B timing of two `planner` builds' fast marcher on one grid.
#
#   scripts/fmm_ab.sh PLANNER_A PLANNER_B [PAIRS] [GRID_JSON] [REPEAT]
#
# Runs A then B, each `planner fmm --repeat REPEAT` (default 9), PAIRS times (default 30), and
# prints the median of the per-pair ratios B/A and how many pairs B won. This machine's speed
# drifts by 2x within minutes (another tenant), so a ratio taken within a pair, a second apart,
# is the figure to read, not either build's milliseconds. Also says whether the two builds
# wrote the same field. Grids: `fmm_bench` dumps them (default /tmp/mfnp_fmm_bench).
set -euo pipefail
a=${1:?usage: fmm_ab.sh PLANNER_A PLANNER_B [PAIRS] [GRID_JSON] [REPEAT]}
b=${2:?usage: fmm_ab.sh PLANNER_A PLANNER_B [PAIRS] [GRID_JSON] [REPEAT]}
pairs=${3:-30}
grid=${4:-/tmp/mfnp_fmm_bench/obst_480.json}
repeat=${5:-9}
[ -f "$grid" ] || { echo "no grid $grid (run fmm_bench once to dump the grids)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median_ms() { python3 -c 'import json, sys; print(json.load(sys.stdin)["median_ms"])'; }
for _ in $(seq "$pairs"); do
  ta=$("$a" fmm --grid "$grid" --out "$tmp/a.f32" --repeat "$repeat" | median_ms)
  tb=$("$b" fmm --grid "$grid" --out "$tmp/b.f32" --repeat "$repeat" | median_ms)
  echo "$ta $tb"
done >"$tmp/pairs"
python3 - "$tmp/pairs" <<'EOF'
import statistics as st, sys
pairs = [tuple(map(float, line.split())) for line in open(sys.argv[1])]
a = [x for x, _ in pairs]
b = [y for _, y in pairs]
r = [y / x for x, y in pairs]
print(f"pairs {len(pairs)}: A median {st.median(a):.2f} ms (min {min(a):.2f}), "
      f"B median {st.median(b):.2f} ms (min {min(b):.2f}); "
      f"B/A per pair: median {st.median(r):.3f}, mean {st.mean(r):.3f}; "
      f"B faster in {sum(x < 1 for x in r)} of {len(r)}")
EOF
if cmp -s "$tmp/a.f32" "$tmp/b.f32"; then echo "fields: identical"; else echo "fields: differ"; fi
