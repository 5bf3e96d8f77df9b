#!/usr/bin/env bash
# Runs the comparison table's policies on an episode set and prints the table
# (scripts/eval_table.py). Resumable: `mfnp eval` skips finished episodes.
#
#   scripts/eval_tables.sh SET OUT_DIR [--noisy] [POLICY...]
#
# Default policies: single-floor, mfnp, and the ablations. No LLM server is configured here, so
# P_LLM and the frontier ranking come from the embedded co-occurrence prior (`mfnp-no-llm`
# switches that term off). The binaries are copied first, so a rebuild does not change a run.
# Logs are appended to, so resuming a policy keeps the log of the run it resumes.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
set_name=$1
out=$2
shift 2
noisy=()
if [ "${1:-}" = --noisy ]; then noisy=(--noisy); shift; fi
policies=("$@")
[ ${#policies[@]} -gt 0 ] || policies=(single-floor mfnp mfnp-no-time mfnp-no-objects mfnp-no-explored mfnp-no-llm)
jobs=${MFNP_EVAL_JOBS:-3}
# MFNP_EVAL_LIMIT=N runs only the set's first N episodes (a whole val run is ~18 min here).
limit=()
if [ -n "${MFNP_EVAL_LIMIT:-}" ]; then limit=(--limit "$MFNP_EVAL_LIMIT"); fi
mkdir -p "$out/bin"
for b in mfnp perception mapper decider planner go1-driver; do
  [ -e "$out/bin/$b" ] || cp "target/release/$b" "$out/bin/$b"
done
dirs=()
for p in "${policies[@]}"; do
  echo "== $p on $set_name ${noisy[*]}"
  "$out/bin/mfnp" eval --set "$set_name" --policy "$p" --out "$out/$p" --jobs "$jobs" "${noisy[@]}" "${limit[@]}" \
    2>> "$out/$p.log" | grep -E "episodes in" || { tail -20 "$out/$p.log"; exit 1; }
  dirs+=("$out/$p")
done
python3 scripts/eval_table.py ${limit:+--common} "${dirs[@]}" | tee "$out/table.md"
