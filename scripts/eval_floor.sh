#!/usr/bin/env bash
# Runs the main job on val-mini and fails if its success rate falls below the recorded floor
# (docs/eval-floor.txt), so that a regression of the whole graph fails CI.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=${1:-out/ci-val-mini}
rm -rf "$out"
mkdir -p "$(dirname "$out")"
./target/release/mfnp eval --set val-mini --policy mfnp --out "$out" --jobs 2 2> "$out.log" || { tail -50 "$out.log"; exit 1; }
floor=$(grep -v '^#' docs/eval-floor.txt | head -1)
sr=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['sr'])" "$out/summary.json")
echo "val-mini SR $sr (floor $floor)"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) >= float(sys.argv[2]) else 1)" "$sr" "$floor" \
  || { echo "val-mini SR $sr is below the recorded floor $floor"; exit 1; }
