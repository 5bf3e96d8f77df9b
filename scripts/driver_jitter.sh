#!/usr/bin/env bash
# Send-loop jitter of the go1-driver against the simulator's Go1 emulator over UDP on loopback,
# for SECONDS (default 60) with one busy loop loading the other core. Prints the driver's final
# statistics (inter-send gap p50/p99/p99.9/max, link counters) as JSON, and fails if the driver
# does not stop cleanly on SIGTERM. GO1_DRIVER overrides the driver command (words split on
# spaces; scripts/aarch64.sh runs the aarch64 build under qemu-user that way).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
secs=${1:-60}
tmp=$(mktemp -d)
cat > "$tmp/cfg.toml" <<TOML
[graph]
prefix = "jit$$_"
root_path = "/tmp/jit$$/"
mode = "realtime"
[driver]
bind_addr = "127.0.0.1"
TOML
./target/release/mfnp-sim go1-emulator --bind 127.0.0.1:18182 --seconds $((secs + 10)) > "$tmp/emu.log" &
emu=$!
sh -c 'end=$(( $(date +%s) + '"$secs"' )); while [ $(date +%s) -lt $end ]; do :; done' &
load=$!
read -r -a driver <<<"${GO1_DRIVER:-./target/release/go1-driver}"
"${driver[@]}" --config "$tmp/cfg.toml" --robot 127.0.0.1:18182 --local-port 18191 --stats "$tmp/stats.json" 2> "$tmp/driver.log" &
drv=$!
sleep "$secs"
kill -TERM $drv 2>/dev/null || true  # it may have exited already: wait says how
rc=0; wait $drv || rc=$?
kill $load 2>/dev/null || true; kill $emu 2>/dev/null || true
if [ "$rc" != 0 ]; then
  tail -20 "$tmp/driver.log" >&2
  echo "driver_jitter: the driver exited with $rc on SIGTERM" >&2
  rm -rf "$tmp" "/tmp/jit$$/"
  exit 1
fi
cat "$tmp/stats.json"; echo
rm -rf "$tmp" "/tmp/jit$$/"
