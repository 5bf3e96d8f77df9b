#!/usr/bin/env bash
# Send-loop jitter of the go1-driver against the simulator's Go1 emulator over UDP on loopback,
# for SECONDS (default 60) with one busy loop loading the other core. Prints the driver's final
# statistics (inter-send gap p50/p99/p99.9/max, link counters) as JSON. Fails if the emulator
# cannot start (its port taken) or the driver does not stop cleanly on SIGTERM. GO1_DRIVER
# overrides the driver command (words split on spaces; scripts/aarch64.sh runs the aarch64
# build under qemu-user that way).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
secs=${1:-60}
tmp=$(mktemp -d)
emu= load= drv=
cleanup() {
  for p in $drv $load $emu; do kill "$p" 2>/dev/null || true; done
  rm -rf "$tmp" "/tmp/jit$$/"
}
trap cleanup EXIT
cat > "$tmp/cfg.toml" <<TOML
[graph]
prefix = "jit$$_"
root_path = "/tmp/jit$$/"
mode = "realtime"
[driver]
bind_addr = "127.0.0.1"
TOML
./target/release/mfnp-sim go1-emulator --bind 127.0.0.1:18182 --seconds $((secs + 10)) > "$tmp/emu.log" 2>&1 &
emu=$!
# Wait for it to have bound its port: a driver must not end up talking to another run's emulator.
for _ in $(seq 200); do
  grep -q '^Go1 emulator on' "$tmp/emu.log" && break
  kill -0 "$emu" 2>/dev/null || break
  sleep 0.1
done
grep -q '^Go1 emulator on' "$tmp/emu.log" || { cat "$tmp/emu.log" >&2; echo "driver_jitter: the emulator did not start" >&2; exit 1; }
sh -c 'end=$(( $(date +%s) + '"$secs"' )); while [ $(date +%s) -lt $end ]; do :; done' &
load=$!
read -r -a driver <<<"${GO1_DRIVER:-./target/release/go1-driver}"
"${driver[@]}" --config "$tmp/cfg.toml" --robot 127.0.0.1:18182 --local-port 18191 --stats "$tmp/stats.json" 2> "$tmp/driver.log" &
drv=$!
sleep "$secs"
kill -TERM "$drv" 2>/dev/null || true  # it may have exited already: wait says how
rc=0; wait "$drv" || rc=$?
drv=
if [ "$rc" != 0 ]; then
  tail -20 "$tmp/driver.log" >&2
  echo "driver_jitter: the driver exited with $rc on SIGTERM" >&2
  exit 1
fi
cat "$tmp/stats.json"; echo
