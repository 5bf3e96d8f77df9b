#!/usr/bin/env bash
# One-at-a-time sweep of the decider's tunables on tuning seeds (disjoint from val and
# val-mini: buildings 0..N, see tests/src/episode.rs), through the real lockstep graph.
#
#   scripts/sweep.sh [OUT_DIR] [SET] [JOBS] [VARIANT...]
#
# Each variant is a config overlay in scripts/sweep/NAME.toml; `base` is the defaults. The
# binaries are copied first, so rebuilding during a sweep does not change it half way. A variant
# whose summary exists is not run again (resumable). Prints a Markdown table at the end; the
# table is also written to OUT_DIR/table.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-out/sweep}
set_name=${2:-0..8}
jobs=${3:-3}
shift $(( $# < 3 ? $# : 3 ))
variants=("$@")
if [ ${#variants[@]} -eq 0 ]; then
  variants=(base)
  for f in scripts/sweep/*.toml; do
    n=$(basename "$f" .toml)
    [ "$n" = base ] || variants+=("$n")
  done
fi
mkdir -p "$out/bin"
for b in mfnp perception mapper decider planner go1-driver; do
  [ -e "$out/bin/$b" ] || cp "target/release/$b" "$out/bin/$b"
done
for v in "${variants[@]}"; do
  cfg=scripts/sweep/$v.toml
  [ -f "$cfg" ] || { echo "no overlay $cfg" >&2; exit 2; }
  dir=$out/$v
  if [ -f "$dir/summary.json" ]; then continue; fi
  echo "== $v ($(grep -v '^#' "$cfg" | tr '\n' ' '))"
  "$out/bin/mfnp" eval --set "$set_name" --policy mfnp --config "$cfg" --jobs "$jobs" --out "$dir" \
    2> "$dir.log" | grep -E "episodes in" || { tail -20 "$dir.log"; exit 1; }
done
python3 - "$out" "$set_name" "${variants[@]}" <<'EOF' | tee "$out/table.md"
import json, sys
out, set_name, names = sys.argv[1], sys.argv[2], sys.argv[3:]
print(f"| variant (set {set_name}) | overlay | n | SR | SPL | SR same | SR other |")
print("|---|---|---:|---:|---:|---:|---:|")
for n in names:
    try:
        s = json.load(open(f"{out}/{n}/summary.json"))
    except OSError:
        continue
    over = " ".join(l.strip() for l in open(f"scripts/sweep/{n}.toml") if l.strip() and not l.startswith("#") and not l.startswith("["))
    same, other = s["same_floor"], s["other_floor"]
    print(f"| {n} | {over or 'defaults'} | {s['n']} | {s['sr']:.3f} | {s['spl']:.3f} | {same['sr']:.3f} | {other['sr']:.3f} |")
EOF
