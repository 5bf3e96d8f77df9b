#!/usr/bin/env bash
# Stages the real built binaries with scripts/install-robot.sh and checks the debug info split:
# every installed binary has its symbols but no DWARF, its DWARF is in the debug file under
# usr/lib/debug/.build-id/ named by the same build ID, and gdb, told only that directory, finds
# a source line in it (when gdb is installed). Also that --keep-debug installs them as built.
#
#   [RUNNER=CMD] scripts/verify_install.sh [--target TRIPLE]     (default: target/release)
#
# RUNNER runs a foreign binary (scripts/aarch64.sh sets it to qemu-user).
#
# Exit 0 when everything passes. scripts/verify_units.sh checks the units with stub binaries.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
args=("$@")
RUNNER="${RUNNER:-}"
fail=0
bad() { echo "verify_install: FAIL: $*" >&2; fail=1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

bash "$repo/scripts/install-robot.sh" "${args[@]}" --prefix "$tmp/split" >"$tmp/split.log"
bash "$repo/scripts/install-robot.sh" "${args[@]}" --prefix "$tmp/keep" --keep-debug >/dev/null
bin="$tmp/split/usr/local/bin"
n=0
for f in "$bin"/*; do
  b="$(basename "$f")"
  n=$((n + 1))
  sections="$(readelf -S "$f")"
  [[ "$sections" != *.debug_info* ]] || bad "$b: installed with its DWARF"
  [[ "$sections" == *.symtab* ]] || bad "$b: installed without its symbol table"
  [[ "$sections" == *.gnu_debuglink* ]] || bad "$b: no .gnu_debuglink"
  id="$(readelf -n "$f" | sed -n 's/.*Build ID: \([0-9a-f]*\).*/\1/p' | head -1)"
  if [ -z "$id" ]; then
    bad "$b: no build ID"
    continue
  fi
  debug="$tmp/split/usr/lib/debug/.build-id/${id:0:2}/${id:2}.debug"
  if [ ! -f "$debug" ]; then
    bad "$b: no debug file at ${debug#"$tmp/split"}"
    continue
  fi
  # (A debug-only file keeps the program headers without their contents: readelf complains.)
  [[ "$(readelf -S "$debug" 2>/dev/null)" == *.debug_line* ]] || bad "$b: its debug file has no line table"
  [[ "$(readelf -n "$debug" 2>/dev/null)" == *"$id"* ]] || bad "$b: its debug file has another build ID"
  cmp -s "$f" "$tmp/keep/usr/local/bin/$b" && bad "$b: --keep-debug installed the split binary"
done
[ "$n" -ge 6 ] || bad "only $n binaries installed"
# The stripped launcher still runs: it loads the robot config.
if $RUNNER "$bin/mfnp" config check "$repo/deploy/mfnp.toml" >/dev/null; then
  echo "ok: the installed mfnp loads deploy/mfnp.toml${RUNNER:+ (under $RUNNER)}"
else
  bad "the installed mfnp does not run"
fi

if command -v gdb >/dev/null 2>&1; then
  # The line of the go1-driver's main, from the debug directory alone.
  out="$(gdb -nx -batch -ex "set debug-file-directory $tmp/split/usr/lib/debug" \
    -ex "file $bin/go1-driver" -ex 'info line go1_driver::main' 2>&1 || true)"
  if [[ "$out" == *"not in executable format"* ]]; then
    echo "skipped: the gdb line lookup (this gdb does not read the target's binaries)"
  elif [[ "$out" == *"Line "*" of \""* ]]; then
    echo "ok: gdb finds go1_driver::main's line through the build ID"
    out="$(gdb -nx -batch -ex "set debug-file-directory $tmp/none" \
      -ex "file $bin/go1-driver" -ex 'info line go1_driver::main' 2>&1 || true)"
    [[ "$out" != *"Line "*" of \""* ]] || bad "gdb found a line without the debug files: the check proves nothing"
  else
    bad "gdb found no line for go1_driver::main: $(printf '%s' "$out" | tail -1)"
  fi
else
  echo "skipped: the gdb line lookup (no gdb)"
fi
sed 's/^install-robot: /  /' "$tmp/split.log" | grep 'MiB ->' || true
if [ "$fail" = 0 ]; then echo "verify_install: $n binaries split, all checks passed"; fi
exit "$fail"
