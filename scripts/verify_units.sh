#!/usr/bin/env bash
# Checks the systemd deployment in deploy/ without a running systemd (CI, a laptop):
#   1. stages it with scripts/install-robot.sh --prefix into a temporary root, with stub binaries
#      (systemd-analyze checks that every ExecStart= binary exists and is executable);
#   2. `systemd-analyze verify --root=...` on every unit: any message fails the check;
#   3. project rules systemd cannot know: the iceoryx2 settings (same user, RemoveIPC=no, no
#      PrivateTmp=/DynamicUser=/RestrictRealtime=), Type=notify with a watchdog, real-time
#      scheduling only for the go1-driver and the planner;
#   4. deploy/sysusers.d/mfnp.conf with systemd-sysusers into an empty root: a system user mfnp;
#   5. the robot config deploy/mfnp.toml: root_path inside the units' RuntimeDirectory, and
#      `mfnp config check` with a built mfnp (skipped when none is built);
#   6. that the check can fail: a copy with a misspelt directive and one with a missing binary
#      must both be rejected.
# Exit 0 when everything passes. Installs systemd with apt-get if systemd-analyze is missing.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
units_dir="$repo/deploy/systemd"
fail=0
bad() { echo "verify_units: FAIL: $*" >&2; fail=1; }

if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "verify_units: systemd-analyze not found; installing the Debian package systemd"
  sudo_=""; [ "$(id -u)" = 0 ] || sudo_="sudo"
  $sudo_ apt-get update -qq && $sudo_ apt-get install -y -qq systemd >/dev/null
fi
systemd-analyze --version | head -1

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/bin"
for b in perception mapper planner decider go1-driver mfnp recorder; do
  printf '#!/bin/sh\nexit 0\n' >"$tmp/bin/$b"
  chmod 0755 "$tmp/bin/$b"
done
root="$tmp/root"
bash "$repo/scripts/install-robot.sh" --bin-dir "$tmp/bin" --prefix "$root" --enable >/dev/null
sysdir="$root/etc/systemd/system"

# verify ROOT UNIT...: 0 when systemd-analyze exits 0 and prints nothing.
verify() {
  local r="$1"; shift
  local out rc=0
  out="$(cd "$r" && systemd-analyze verify --root="$r" --man=no --generators=no \
    --recursive-errors=no "$@" 2>&1)" || rc=$?
  if [ "$rc" != 0 ] || [ -n "$out" ]; then
    printf '%s\n' "$out"
    return 1
  fi
}

echo "== systemd-analyze verify"
units=()
for f in "$units_dir"/*; do units+=("$sysdir/$(basename "$f")"); done
if verify "$root" "${units[@]}"; then
  echo "ok: ${#units[@]} units ($(cd "$units_dir" && echo *))"
else
  bad "systemd-analyze verify reported problems (above)"
fi

echo "== project rules"
key() { sed -n "s/^$2=//p" "$1" | tail -1; }
for f in "$units_dir"/mfnp-*.service; do
  u="$(basename "$f" .service)"
  proc="${u#mfnp-}"
  [ "$(key "$f" User)" = mfnp ] || bad "$u: User= must be mfnp (iceoryx2 needs one user for all)"
  [ "$(key "$f" RemoveIPC)" = no ] || bad "$u: RemoveIPC=no is required (shared memory)"
  [ "$(key "$f" RuntimeDirectory)" = mfnp ] || bad "$u: RuntimeDirectory=mfnp (the iceoryx2 root path)"
  [ "$(key "$f" RuntimeDirectoryPreserve)" = yes ] || bad "$u: RuntimeDirectoryPreserve=yes (shared by all units)"
  for k in PrivateTmp DynamicUser RestrictRealtime PrivateIPC; do
    v="$(key "$f" "$k")"
    case "$v" in ""|no|false) ;; *) bad "$u: $k=$v breaks iceoryx2 or SCHED_FIFO" ;; esac
  done
  exec_start="$(key "$f" ExecStart)"
  case "$exec_start" in
    "/usr/local/bin/$proc --config /etc/mfnp/mfnp.toml") ;;
    *) bad "$u: ExecStart= must be /usr/local/bin/$proc --config /etc/mfnp/mfnp.toml" ;;
  esac
  grep -q '^PartOf=mfnp.target$' "$f" || bad "$u: PartOf=mfnp.target missing"
  if [ "$proc" = recorder ]; then continue; fi
  [ "$(key "$f" Type)" = notify ] || bad "$u: Type=notify (the processes send READY=1)"
  [ "$(key "$f" NotifyAccess)" = main ] || bad "$u: NotifyAccess=main"
  [ -n "$(key "$f" WatchdogSec)" ] || bad "$u: WatchdogSec= missing (the main loops pet it)"
  grep -q "^Wants=.*$u.service" "$units_dir/mfnp.target" || bad "$u: not wanted by mfnp.target"
  rt="$(key "$f" CPUSchedulingPolicy)"
  case "$proc" in
    go1-driver|planner)
      [ "$rt" = fifo ] || bad "$u: CPUSchedulingPolicy=fifo expected"
      [ -n "$(key "$f" CPUAffinity)" ] || bad "$u: CPUAffinity= expected" ;;
    *)
      [ -z "$rt" ] || bad "$u: real-time scheduling is for the go1-driver and the planner only"
      [ -z "$(key "$f" CPUAffinity)" ] || bad "$u: CPUAffinity= is for the go1-driver and the planner only" ;;
  esac
done
drv_prio="$(key "$units_dir/mfnp-go1-driver.service" CPUSchedulingPriority)"
pl_prio="$(key "$units_dir/mfnp-planner.service" CPUSchedulingPriority)"
[ "${drv_prio:-0}" -gt "${pl_prio:-0}" ] || bad "the go1-driver's priority must be above the planner's"
[ "$fail" = 0 ] && echo "ok"

echo "== sysusers.d/mfnp.conf"
if command -v systemd-sysusers >/dev/null 2>&1; then
  mkdir -p "$tmp/users/etc"
  if systemd-sysusers --root="$tmp/users" "$root/etc/sysusers.d/mfnp.conf" >/dev/null 2>&1; then
    uid="$(awk -F: '$1 == "mfnp" { print $3 }' "$tmp/users/etc/passwd")"
    if [ -n "$uid" ] && [ "$uid" -lt 1000 ]; then
      echo "ok: system user mfnp (uid $uid in an empty root)"
    else
      bad "sysusers.d/mfnp.conf did not create a system user mfnp (uid '${uid}')"
    fi
  else
    bad "systemd-sysusers rejected sysusers.d/mfnp.conf"
  fi
else
  echo "skipped: no systemd-sysusers"
fi

echo "== robot config deploy/mfnp.toml"
rp="$(sed -n 's/^root_path *= *"\(.*\)".*/\1/p' "$repo/deploy/mfnp.toml")"
case "$rp" in
  /run/mfnp/*) echo "ok: graph.root_path = $rp (inside RuntimeDirectory=mfnp)" ;;
  *) bad "deploy/mfnp.toml: graph.root_path ($rp) must be under /run/mfnp/ (ProtectSystem=strict)" ;;
esac
mfnp_bin="${MFNP_BIN:-$repo/target/release/mfnp}"
if [ -x "$mfnp_bin" ]; then
  "$mfnp_bin" config check "$repo/deploy/mfnp.toml" || bad "deploy/mfnp.toml does not load"
else
  echo "skipped: mfnp config check (no $mfnp_bin; build the workspace or set MFNP_BIN)"
fi

echo "== the check rejects broken units"
broken="$tmp/broken"
cp -a "$root" "$broken"
b="$broken/etc/systemd/system"
sed -i 's/^WatchdogSec=/WatchdogSecs=/' "$b/mfnp-mapper.service"
sed -i 's#^ExecStart=/usr/local/bin/planner #ExecStart=/usr/local/bin/no-such-planner #' \
  "$b/mfnp-planner.service"
for u in mfnp-mapper.service mfnp-planner.service; do
  if out="$(verify "$broken" "$b/$u")"; then
    bad "a deliberately broken $u passed"
  else
    echo "ok: broken $u rejected: $(printf '%s' "$out" | head -1)"
  fi
done

if [ "$fail" = 0 ]; then echo "verify_units: all checks passed"; fi
exit "$fail"
