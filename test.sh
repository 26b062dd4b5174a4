#!/usr/bin/env bash
# The README's test command: every test of the workspace, then the `xcheck` binary that the
# README's main command runs, then the Python package's tests. The first two come from one
# build (the root Cargo.toml gives the binary the features the tests' dependencies turn on),
# so `cargo run -- compare --out out/paper` afterwards starts at once.
# Arguments go to `cargo test` (e.g. `./test.sh -- --list`).
#
# The Python step (python/README.md) needs only python3 (>= 3.9) and pip: it keeps a virtual
# environment in target/pyenv with maturin, numpy, pandas, pyarrow, pytest and the outside
# engines (installed in the background while the Rust tests build and run), builds the
# package into it in the dev profile with `maturin develop` on the same target/ (nothing the
# cargo steps built is compiled again: PYO3_PYTHON and PYO3_BUILD_EXTENSION_MODULE are the
# ones maturin sets, so pyo3's build script sees the same), then runs pytest on python/tests.
# XCHECK_SKIP_PYTHON=1 skips it.
set -euo pipefail
cd "$(dirname "$0")"
target="${CARGO_TARGET_DIR:-target}"
venv="$target/pyenv"
if [ "${XCHECK_SKIP_PYTHON:-}" != 1 ]; then
    python="${PYTHON:-python3}"
    if [ ! -x "$venv/bin/python" ]; then
        "$python" -m venv "$venv"
    fi
    # The build sees the interpreter maturin will give it.
    PYO3_PYTHON="$(cd "$venv/bin" && pwd)/python"
    export PYO3_PYTHON PYO3_BUILD_EXTENSION_MODULE=1
    # The test requirements download while Cargo compiles (a fresh machine waits on the
    # network for most of it); the Python step below waits for them.
    requirements="python/requirements-test.txt"
    stamp="$venv/.requirements"
    pip_log="$venv/pip-install.log"
    pip_pid=""
    if ! cmp -s "$requirements" "$stamp"; then
        "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$requirements" >"$pip_log" 2>&1 &
        pip_pid=$!
        trap 'kill "$pip_pid" 2>/dev/null || true' EXIT
    fi
fi
cargo test --workspace "$@"
cargo build --bin xcheck
if [ "${XCHECK_SKIP_PYTHON:-}" != 1 ]; then
    start=$(date +%s)
    if [ -n "$pip_pid" ]; then
        if ! wait "$pip_pid"; then
            cat "$pip_log" >&2
            echo "test.sh: pip could not install $requirements (above)" >&2
            exit 1
        fi
        trap - EXIT
        cp "$requirements" "$stamp"
    fi
    VIRTUAL_ENV="$(cd "$venv" && pwd)" PATH="$(cd "$venv/bin" && pwd):$PATH" \
        "$venv/bin/maturin" develop --manifest-path python/Cargo.toml --quiet
    XCHECK="$target/debug/xcheck" "$venv/bin/python" -m pytest python/tests -q
    echo "test.sh: the Python step took $(($(date +%s) - start)) s"
fi
