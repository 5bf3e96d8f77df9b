#!/usr/bin/env bash
# Installs the MFNP stack for systemd (docs/robot.md):
#   binaries  -> ROOT/usr/local/bin/          perception mapper planner decider go1-driver mfnp
#                                             (recorder too, if it was built), debug info split off
#   debug     -> ROOT/usr/lib/debug/.build-id/ their DWARF, where gdb, perf and systemd-coredump
#                                             look it up by build ID (usr/lib/debug/usr/local/bin/
#                                             NAME.debug for a binary without one)
#   units     -> ROOT/etc/systemd/system/     mfnp.target, mfnp-*.service
#   user      -> ROOT/etc/sysusers.d/mfnp.conf (system user and group `mfnp`)
#   config    -> ROOT/etc/mfnp/mfnp.toml      from deploy/mfnp.toml, only if absent
# then, on the live system only (ROOT = /): creates the user, `systemctl daemon-reload`, checks the
# installed config with `mfnp config check`, and with --enable `systemctl enable mfnp.target`.
# Nothing is started.
#
#   scripts/install-robot.sh [--target TRIPLE | --bin-dir DIR] [--prefix ROOT] [--enable]
#                            [--keep-debug] [--dry-run]
#
#   --target TRIPLE  binaries from target/TRIPLE/release (default: target/release)
#   --bin-dir DIR    binaries from DIR
#   --prefix ROOT    install under ROOT (staging, packaging; also DESTDIR=ROOT); no systemctl
#   --enable         start the stack at boot (a symlink under ROOT when staging)
#   --keep-debug     install the binaries as built, debug info inside (the release profile's line
#                    tables make perception about 160 MiB on aarch64, 29 MiB without them)
#   --dry-run        print what would be done, change nothing
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() { sed -n '2,25p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }

bin_dir=""
target=""
root="${DESTDIR:-}"
enable=0
dry=0
keep_debug=0
while [ $# -gt 0 ]; do
  case "$1" in
    --target) target="${2:?--target needs a triple}"; shift 2 ;;
    --bin-dir) bin_dir="${2:?--bin-dir needs a directory}"; shift 2 ;;
    --prefix) root="${2:?--prefix needs a directory}"; shift 2 ;;
    --enable) enable=1; shift ;;
    --keep-debug) keep_debug=1; shift ;;
    --dry-run|-n) dry=1; shift ;;
    -h|--help) usage 0 ;;
    *) echo "install-robot: unknown argument $1" >&2; usage ;;
  esac
done
if [ -z "$bin_dir" ]; then
  if [ -n "$target" ]; then bin_dir="$repo/target/$target/release"; else bin_dir="$repo/target/release"; fi
fi
root="${root%/}"   # "" means the live system
live=0
[ -z "$root" ] && live=1

run() {
  if [ "$dry" = 1 ]; then
    printf '[dry-run]'; printf ' %q' "$@"; printf '\n'
  else
    "$@"
  fi
}

# The binaries the units start, plus the launcher; the recorder is optional.
bins=(perception mapper planner decider go1-driver mfnp)
missing=()
for b in "${bins[@]}"; do
  [ -x "$bin_dir/$b" ] || missing+=("$b")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-robot: not built in $bin_dir: ${missing[*]}" >&2
  echo "  build them first (docs/robot.md, 'Building for the robot'), or pass --bin-dir / --target" >&2
  exit 1
fi
units=(mfnp.target mfnp-perception.service mfnp-mapper.service mfnp-planner.service
       mfnp-decider.service mfnp-go1-driver.service)
if [ -x "$bin_dir/recorder" ]; then
  bins+=(recorder)
  units+=(mfnp-recorder.service)
else
  echo "install-robot: no recorder in $bin_dir; mfnp-recorder.service is not installed"
fi

echo "install-robot: from $bin_dir into ${root:-/}$([ "$dry" = 1 ] && echo ' (dry run)')"
run install -d -m 0755 "$root/usr/local/bin" "$root/etc/systemd/system" "$root/etc/sysusers.d" \
  "$root/etc/mfnp"
# install_split SRC NAME: the binary without its DWARF (symbols kept, so perf and backtraces
# still name functions) and the DWARF in a debug file of its own, linked to it by build ID and
# by .gnu_debuglink. A file with no debug sections (or not ELF) is installed as it is.
install_split() {
  local src="$1" name="$2" dest="$root/usr/local/bin/$2"
  # Read whole, not piped into grep -q: with pipefail, grep's early exit fails readelf (SIGPIPE).
  local sections
  sections="$(readelf -S "$src" 2>/dev/null || true)"
  if [ "$keep_debug" = 1 ] || [[ "$sections" != *.debug_* ]]; then
    run install -m 0755 "$src" "$dest"
    return
  fi
  local id debug
  id="$(readelf -n "$src" | sed -n 's/.*Build ID: \([0-9a-f]*\).*/\1/p' | head -1)"
  if [ -n "$id" ]; then
    debug="$root/usr/lib/debug/.build-id/${id:0:2}/${id:2}.debug"
  else
    debug="$root/usr/lib/debug/usr/local/bin/$name.debug"
  fi
  if [ "$dry" = 1 ]; then
    printf '[dry-run] split %q: %q + %q\n' "$src" "$dest" "$debug"
    return
  fi
  # GNU objcopy reads only its own architecture (Debian's x86_64 one refuses an aarch64 file):
  # the cross one (binutils-aarch64-linux-gnu) or llvm-objcopy, which reads all of them.
  local work tool
  work="$(mktemp -d)"
  for tool in objcopy aarch64-linux-gnu-objcopy llvm-objcopy $(compgen -c llvm-objcopy- | sort -uV | tail -1); do
    command -v "$tool" >/dev/null 2>&1 || continue
    if "$tool" --only-keep-debug "$src" "$work/$(basename "$debug")" 2>/dev/null &&
      "$tool" --strip-debug --add-gnu-debuglink="$work/$(basename "$debug")" "$src" "$work/bin" 2>/dev/null; then
      install -d -m 0755 "$(dirname "$debug")"
      install -m 0644 "$work/$(basename "$debug")" "$debug"
      install -m 0755 "$work/bin" "$dest"
      echo "install-robot: $name $(( $(stat -c %s "$src") >> 20 )) MiB -> $(( $(stat -c %s "$dest") >> 20 )) MiB, debug info in ${debug#"$root"}"
      rm -rf "$work"
      return
    fi
  done
  rm -rf "$work"
  echo "install-robot: cannot split the debug info of $src: no objcopy here reads it" >&2
  echo "  install binutils-aarch64-linux-gnu or llvm (llvm-objcopy reads every architecture)," >&2
  echo "  or pass --keep-debug" >&2
  exit 1
}

for b in "${bins[@]}"; do
  install_split "$bin_dir/$b" "$b"
done
for u in "${units[@]}"; do
  run install -m 0644 "$repo/deploy/systemd/$u" "$root/etc/systemd/system/$u"
done
run install -m 0644 "$repo/deploy/sysusers.d/mfnp.conf" "$root/etc/sysusers.d/mfnp.conf"
if [ -e "$root/etc/mfnp/mfnp.toml" ]; then
  echo "install-robot: keeping the existing $root/etc/mfnp/mfnp.toml (the shipped one is deploy/mfnp.toml)"
else
  run install -m 0644 "$repo/deploy/mfnp.toml" "$root/etc/mfnp/mfnp.toml"
fi
if [ "$enable" = 1 ] && [ "$live" = 0 ]; then
  # What `systemctl enable mfnp.target` does, without a running systemd.
  run install -d -m 0755 "$root/etc/systemd/system/multi-user.target.wants"
  run ln -sf /etc/systemd/system/mfnp.target "$root/etc/systemd/system/multi-user.target.wants/mfnp.target"
fi

if [ "$live" = 1 ]; then
  if [ "$dry" = 0 ] && [ "$(id -u)" != 0 ]; then
    echo "install-robot: installing into / needs root (or use --prefix DIR / --dry-run)" >&2
    exit 1
  fi
  if command -v systemd-sysusers >/dev/null 2>&1; then
    run systemd-sysusers /etc/sysusers.d/mfnp.conf
  elif ! id mfnp >/dev/null 2>&1; then
    run useradd --system --no-create-home --home-dir / --shell /usr/sbin/nologin --user-group mfnp
    if getent group video >/dev/null; then run usermod -a -G video mfnp; fi
  fi
  run /usr/local/bin/mfnp config check /etc/mfnp/mfnp.toml
  run systemctl daemon-reload
  if [ "$enable" = 1 ]; then run systemctl enable mfnp.target; fi
  echo "install-robot: done. Start with: systemctl start mfnp.target  (logs: journalctl -u 'mfnp-*' -f)"
else
  echo "install-robot: staged under $root (no user created, no systemctl run)"
fi
