#!/usr/bin/env bash
# The whole test suite: the Rust tests, then the Python module's tests (pytest) against a
# module built by maturin into a virtual environment under target/ (made on first use).
# Needs cargo and Python 3 with venv/pip; Python packages come from PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

# the Python packages install while cargo builds (the download waits on the network, the
# build on the CPUs): about 30 s of a clean run
venv="$root/target/pyenv"
(
    if [ ! -x "$venv/bin/python" ]; then
        python3 -m venv "$venv"
    fi
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        "maturin>=1.8,<2" "numpy>=1.21" "pandas>=1.5" "pytest>=7" "dask[distributed]>=2023.1" \
        "matplotlib>=3.5" "xarray>=2022.3"
) &
pip_job=$!

# the `ci` profile is release with the Parquet stack at opt-level 1 (Cargo.toml)
cargo test --workspace --profile ci --all-features

wait "$pip_job"
# the module, built from these sources (release, abi3) and installed into the venv
(cd crates/stiction-py && VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" maturin develop --release --quiet)
# the CLI the Python results are compared with (built by the Rust tests above)
STICTION_BIN="$root/target/ci/stiction" "$venv/bin/python" -m pytest -q crates/stiction-py/tests
