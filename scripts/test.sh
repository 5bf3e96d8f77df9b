#!/usr/bin/env bash
# The project's test command (README): every unit, property and integration test in release mode.
# The integration tests start the real process binaries of several crates, so those are built
# first (`cargo test` alone builds only the binaries of the crate under test).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cargo build --release --workspace --bins
cargo test --workspace --release "$@"
