#!/usr/bin/env bash
# Short software-in-the-loop soak: the real-time graph against the Go1 emulator with faults on a
# schedule (process kills, a perception stall, LLM slow/down/garbage, UDP faults). Exit status
# is the soak's verdict; the report goes to OUT/report.md.
#   bash scripts/soak.sh [SECS] [OUT]      (CI: 150 s; by hand: hours, e.g. 14400)
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-150}"
out="${2:-out/soak}"
[ -x target/release/mfnp ] || cargo build --release
./target/release/mfnp soak --duration "$secs" --out "$out"
