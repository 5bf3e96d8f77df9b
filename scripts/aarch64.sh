#!/usr/bin/env bash
# The robot's build: aarch64 binaries that run on the Go1's Jetson Nano (Ubuntu 18.04, glibc
# 2.27), built here with cargo-zigbuild, and checked here under qemu-user (docs/robot.md).
#
#   scripts/aarch64.sh setup            rustup's aarch64 standard library, zig (PyPI, in a venv),
#                                       cargo-zigbuild (crates.io), qemu-user and Debian's arm64
#                                       glibc (apt). Exits 3 if rustup cannot fetch the library.
#   scripts/aarch64.sh build [BIN...]   release build, glibc symbols pinned to 2.27, then fails if
#                                       any binary needs a newer glibc. Default: the binaries
#                                       scripts/install-robot.sh installs.
#   scripts/aarch64.sh test [CARGO_TEST_ARGS...]
#                                       tests built for aarch64, run under qemu-user. Default:
#                                       the driver's codec (unit, test vectors, round trips), the
#                                       planner's unit and fast-marching tests, the mapper's unit
#                                       tests. Tests that start a process binary cannot run here
#                                       (no binfmt handler for qemu is installed).
#   scripts/aarch64.sh install          scripts/verify_install.sh on the aarch64 binaries: the
#                                       installer splits their debug info off, and the stripped
#                                       launcher still runs under qemu-user.
#   scripts/aarch64.sh driver [SECONDS]  scripts/driver_jitter.sh with the aarch64 go1-driver
#                                       under qemu-user (default 30 s): fails unless it sent at
#                                       ~500 Hz, took the replies, dropped none and stopped
#                                       cleanly.
#   scripts/aarch64.sh lockstep SET OUT [NATIVE_DIR]
#                                       `mfnp eval` on SET with the graph's processes run as the
#                                       aarch64 binaries under qemu-user (the launcher stays
#                                       native); with NATIVE_DIR, an x86_64 run of the same
#                                       episodes, every record must be identical.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

TARGET=aarch64-unknown-linux-gnu
GLIBC=2.27
ZIG_VERSION=0.13.0
ZIGBUILD_VERSION=0.25.0
ZIG_VENV="${MFNP_ZIG_VENV:-${XDG_CACHE_HOME:-$HOME/.cache}/mfnp-zig-venv}"
SYSROOT=/usr/aarch64-linux-gnu
OUT_DIR="target/$TARGET/release"
BINS=(perception mapper planner decider go1-driver mfnp recorder)

export PATH="$ZIG_VENV/bin:$PATH"
# A GNU build ID in every binary, as the native linker writes by default and zig's does not: the
# installer files the split debug info under it, where gdb, perf and systemd-coredump look
# (/usr/lib/debug/.build-id/). The same flags for build and test, or each rebuilds the other.
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUSTFLAGS="-C link-arg=-Wl,--build-id=sha1"

setup() {
    if ! rustup target list --installed | grep -qx "$TARGET"; then
        # Bounded: a network that drops packets rather than refusing them must not hang CI.
        timeout 600 rustup target add "$TARGET" || {
            echo "aarch64: rustup cannot fetch the $TARGET standard library" >&2
            exit 3
        }
    fi
    if ! "$ZIG_VENV/bin/python" -m ziglang version 2>/dev/null | grep -qx "$ZIG_VERSION"; then
        python3 -m venv "$ZIG_VENV"
        "$ZIG_VENV/bin/pip" install -q "ziglang==$ZIG_VERSION"
    fi
    if ! cargo-zigbuild --version 2>/dev/null | grep -qx "cargo-zigbuild $ZIGBUILD_VERSION"; then
        cargo install cargo-zigbuild --version "$ZIGBUILD_VERSION" --locked
    fi
    if ! command -v qemu-aarch64 >/dev/null || [ ! -e "$SYSROOT/lib/ld-linux-aarch64.so.1" ] ||
        ! command -v aarch64-linux-gnu-objcopy >/dev/null; then
        # binutils-aarch64-linux-gnu: an objcopy that reads aarch64, for the installer's split.
        local pkgs=(qemu-user libc6-arm64-cross libgcc-s1-arm64-cross binutils-aarch64-linux-gnu)
        export DEBIAN_FRONTEND=noninteractive
        apt-get install -y -q "${pkgs[@]}" >/dev/null ||
            { apt-get update -q >/dev/null && apt-get install -y -q "${pkgs[@]}" >/dev/null; }
    fi
    echo "aarch64: $(rustc --version), zig $("$ZIG_VENV/bin/python" -m ziglang version), $(cargo-zigbuild --version), $(qemu-aarch64 --version | head -1)"
}

# The newest glibc symbol version binary $1 needs.
glibc_needed() {
    objdump -T "$1" | grep -o 'GLIBC_[0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -1
}

build() {
    local bins=("$@")
    [ ${#bins[@]} -gt 0 ] || bins=("${BINS[@]}")
    local args=()
    for b in "${bins[@]}"; do args+=(--bin "$b"); done
    local start=$SECONDS
    cargo zigbuild --release --target "$TARGET.$GLIBC" "${args[@]}"
    echo "aarch64: built in $((SECONDS - start)) s"
    local bad=0
    for b in "${bins[@]}"; do
        local f="$OUT_DIR/$b" need
        readelf -h "$f" 2>/dev/null | grep -q 'Machine:.*AArch64' || { echo "aarch64: $f is not an aarch64 binary" >&2; bad=1; continue; }
        [[ "$(readelf -n "$f")" == *"Build ID"* ]] || { echo "aarch64: $b has no build ID" >&2; bad=1; }
        need=$(glibc_needed "$f")
        if [ "$(printf '%s\n%s\n' "$need" "$GLIBC" | sort -V | tail -1)" != "$GLIBC" ]; then
            echo "aarch64: $b needs glibc $need, newer than the Nano's $GLIBC" >&2
            bad=1
        else
            echo "aarch64: $b needs glibc $need (<= $GLIBC), $(du -k "$f" | cut -f1) KiB"
        fi
    done
    return $bad
}

unit_tests() {
    export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="qemu-aarch64 -L $SYSROOT"
    local t=(cargo-zigbuild test --release --target "$TARGET.$GLIBC")
    if [ $# -gt 0 ]; then
        "${t[@]}" "$@"
        return
    fi
    "${t[@]}" -p mfnp-go1-driver --lib --test vectors --test roundtrip
    "${t[@]}" -p mfnp-planner --lib --test fmm
    "${t[@]}" -p mfnp-mapper --lib
}

driver() {
    local secs=${1:-30}
    [ -x target/release/mfnp-sim ] || { echo "aarch64: the native target/release/mfnp-sim is not built" >&2; exit 2; }
    stats=$(mktemp)
    trap 'rm -f "$stats"' EXIT
    GO1_DRIVER="qemu-aarch64 -L $SYSROOT $PWD/$OUT_DIR/go1-driver" bash scripts/driver_jitter.sh "$secs" >"$stats"
    python3 - "$stats" "$secs" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
secs = float(sys.argv[2])
link, gaps = s["link"], s["send_gaps"]
print(f"aarch64: go1-driver under qemu-user, {secs:.0f} s: sent {link['sent']}, accepted {link['accepted']}, "
      f"send gap p50 {gaps['p50_us']} us, p99 {gaps['p99_us']} us, max {gaps['max_us']} us (emulated: not the Nano's timing)")
problems = []
if link["sent"] < 0.9 * 500 * secs:
    problems.append(f"sent {link['sent']} HighCmd, under 90 % of 500 Hz")
if link["accepted"] < 0.9 * link["sent"]:
    problems.append(f"accepted {link['accepted']} HighState of {link['sent']} sent")
dropped = {k: v for k, v in link.items() if k.startswith("dropped_") and v}
if dropped or link["send_errors"]:
    problems.append(f"drops {dropped}, send errors {link['send_errors']}")
for p in problems:
    print("aarch64: " + p, file=sys.stderr)
sys.exit(1 if problems else 0)
PY
}

lockstep() {
    local set=${1:?usage: aarch64.sh lockstep SET OUT [NATIVE_DIR]} out=${2:?usage: aarch64.sh lockstep SET OUT [NATIVE_DIR]}
    local native=${3:-}
    [ -x target/release/mfnp ] || { echo "aarch64: the native launcher target/release/mfnp is not built" >&2; exit 2; }
    wrap=$(mktemp -d)
    trap 'rm -rf "$wrap"' EXIT
    # The launcher starts BIN_DIR/NAME; each wrapper runs the aarch64 NAME under qemu-user.
    for b in perception mapper planner decider go1-driver recorder; do
        [ -x "$OUT_DIR/$b" ] || continue
        printf '#!/bin/sh\nexec qemu-aarch64 -L %s %s "$@"\n' "$SYSROOT" "$PWD/$OUT_DIR/$b" >"$wrap/$b"
        chmod +x "$wrap/$b"
    done
    printf '[launcher]\nbin_dir = "%s"\n' "$wrap" >"$wrap/aarch64.toml"
    rm -rf "$out"
    mkdir -p "$(dirname "$out")"
    local start=$SECONDS
    ./target/release/mfnp eval --set "$set" --policy mfnp --out "$out" --jobs 2 \
        --config "$wrap/aarch64.toml" 2>"$out.log" || { tail -30 "$out.log"; exit 1; }
    echo "aarch64: $set under qemu-user in $((SECONDS - start)) s"
    grep -q "$wrap/perception" "$out.log" || { echo "aarch64: the graph did not run the aarch64 binaries" >&2; exit 1; }
    if [ -n "$native" ]; then
        python3 scripts/eval_same.py "$native" "$out"
    fi
}

cmd=${1:-}
shift || true
case "$cmd" in
    setup) setup ;;
    build) build "$@" ;;
    test) unit_tests "$@" ;;
    install) RUNNER="qemu-aarch64 -L $SYSROOT" bash scripts/verify_install.sh --target "$TARGET" ;;
    driver) driver "$@" ;;
    lockstep) lockstep "$@" ;;
    *) sed -n '2,28p' "$0" >&2; exit 2 ;;
esac
