#!/usr/bin/env bash
# The project's test command (README): every unit, property and integration test in release mode
# (integration tests start the real process binaries, which `cargo test` builds first).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cargo test --workspace --release "$@"
