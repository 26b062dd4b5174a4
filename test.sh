#!/usr/bin/env bash
# The README's test command: every test of the workspace, then the `xcheck` binary that the
# README's main command runs. Both come from one build (the root Cargo.toml gives the binary
# the features the tests' dependencies turn on), so the last step only confirms it is there
# and `cargo run -- compare --out out/paper` afterwards starts at once.
# Arguments go to `cargo test` (e.g. `./test.sh -- --list`).
set -euo pipefail
cd "$(dirname "$0")"
cargo test --workspace "$@"
cargo build --bin xcheck
