#!/usr/bin/env bash
# Coverage-guided fuzzing of the Go1 UDP decoders (go1-driver/fuzz, cargo-fuzz + libFuzzer),
# bounded in time so CI can run it:
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET]     (default 30)
#
# Works on the stable toolchain: cargo-fuzz needs nightly-only rustc flags (-Zsanitizer, sancov
# passes), which RUSTC_BOOTSTRAP=1 unlocks. Installs cargo-fuzz from crates.io if missing.
# The seed corpus in go1-driver/fuzz/corpus/<target>/ is only read; new units go to a temporary
# directory that is removed afterwards. Exits non-zero if any target finds a crash (crash
# inputs are kept in go1-driver/fuzz/artifacts/<target>/, which git ignores).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

DURATION="${1:-30}"
case "$DURATION" in
    '' | *[!0-9]*) echo "usage: $0 [SECONDS_PER_TARGET]" >&2; exit 2 ;;
esac
FUZZ_DIR=go1-driver/fuzz
TARGETS=(decode_high_state decode_high_cmd decode_low)

export RUSTC_BOOTSTRAP=1

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "fuzz: installing cargo-fuzz"
    start=$(date +%s)
    cargo install cargo-fuzz --locked
    echo "fuzz: cargo-fuzz installed in $(($(date +%s) - start)) s"
fi
echo "fuzz: $(cargo fuzz --version)"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# One build of all targets (instrumented, ASan, release); `cargo fuzz run` then finds them built.
start=$(date +%s)
cargo fuzz build --fuzz-dir "$FUZZ_DIR"
echo "fuzz: targets built in $(($(date +%s) - start)) s"

# Reads libFuzzer's final stats from log $1: "stat::NAME: VALUE".
stat() { sed -n "s/^stat::$2: *\([0-9]*\).*/\1/p" "$1" | tail -n 1; }

failed=0
summary=()
for t in "${TARGETS[@]}"; do
    log="$work/$t.log"
    mkdir -p "$work/corpus/$t"
    start=$(date +%s)
    rc=0
    # First corpus dir is the writable one (new units); the seed dir after it is only read.
    cargo fuzz run --fuzz-dir "$FUZZ_DIR" "$t" "$work/corpus/$t" "$FUZZ_DIR/corpus/$t" -- \
        -max_total_time="$DURATION" -print_final_stats=1 >"$log" 2>&1 || rc=$?
    wall=$(($(date +%s) - start))
    execs=$(stat "$log" number_of_executed_units)
    rate=$(stat "$log" average_exec_per_sec)
    new=$(stat "$log" new_units_added)
    crashes=$(grep -c 'Test unit written to' "$log" || true)
    if [[ $rc -ne 0 || $crashes -ne 0 || -z $execs ]]; then
        failed=1
        [[ $crashes -eq 0 ]] && crashes="? (exit $rc)"
        echo "fuzz: $t FAILED, last lines of its log:" >&2
        tail -n 60 "$log" >&2
    fi
    summary+=("$(printf 'fuzz: %-18s executions %-10s exec/s %-8s seconds %-4s new_units %-5s crashes %s' \
        "$t" "${execs:-?}" "${rate:-?}" "$wall" "${new:-?}" "$crashes")")
done

printf '%s\n' "${summary[@]}"
exit "$failed"
