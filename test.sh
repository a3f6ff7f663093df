#!/usr/bin/env bash
# Every test of the project: the Rust workspace, then the Python package in a fresh virtual
# environment (numpy, pandas, pytest, dask[distributed] and maturin from PyPI), built from source with
# `pip install ./python` and tested with pytest against the release CLI.
set -euo pipefail
cd "$(dirname "$0")"
# The report test (tests/report_browser.rs) loads report.html in headless Chromium.
if [ ! -x /usr/bin/chromium ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -qq chromium || { apt-get update -qq && apt-get install -y -qq chromium; }
fi
cargo test --workspace

venv=target/py-venv
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
"$venv/bin/pip" install --quiet maturin numpy pandas pytest "dask[distributed]"
# maturin (the build backend) must be on PATH; the venv's own is used without build isolation.
# A release build, as users get it; the CLI is built in the same profile as the reference the
# Python results must equal. Verbose, so that cargo's progress shows while it compiles.
PATH="$PWD/$venv/bin:$PATH" "$venv/bin/pip" install --verbose --no-build-isolation ./python
# The CLI with the package's feature set (-p washboard-python: pyo3 and numpy switch on features
# of shared crates, e.g. matrixmultiply's cgemm under nalgebra, syn's extra-traits under
# serde_derive): every crate the package build just compiled is reused, only the binary is
# built. `--bin washboard` alone would compile the workspace a third time.
cargo build --release -p washboard -p washboard-python --bin washboard
WASHBOARD_CLI="$PWD/target/release/washboard" "$venv/bin/python" -m pytest -q python/tests
