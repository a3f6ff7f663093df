#!/usr/bin/env bash
# Every test of the project: the Rust workspace, then the Python package in a fresh virtual
# environment (numpy, pandas, pytest, dask[distributed] and maturin from PyPI), built from source with
# `pip install ./python` and tested with pytest against the CLI, all in one build (profile `ci`).
set -euo pipefail
cd "$(dirname "$0")"
# The report test (tests/report_browser.rs) loads report.html in headless Chromium.
if [ ! -x /usr/bin/chromium ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -qq chromium || { apt-get update -qq && apt-get install -y -qq chromium; }
fi
# One build for everything below: the `ci` profile (Cargo.toml) holds the tests, the CLI they
# and the Python tests call (target/ci/washboard), and the Python package's crates.
cargo test --workspace --profile ci

venv=target/py-venv
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
"$venv/bin/pip" install --quiet maturin numpy pandas pytest "dask[distributed]"
# maturin (the build backend) must be on PATH; the venv's own is used without build isolation.
# The package in the same profile (MATURIN_PEP517_ARGS reaches maturin through pip), with the
# tests' feature set (python/Cargo.toml): it reuses every crate `cargo test` compiled and builds
# only pyo3, numpy and the extension. Verbose, so that cargo's progress shows while it compiles.
PATH="$PWD/$venv/bin:$PATH" MATURIN_PEP517_ARGS="--profile ci" \
    "$venv/bin/pip" install --verbose --no-build-isolation ./python
WASHBOARD_CLI="$PWD/target/ci/washboard" "$venv/bin/python" -m pytest -q python/tests
