#!/usr/bin/env bash
# The Python package's tests (issue #31): a private virtual environment under target/,
# the wheel built by maturin and installed there, then pytest on crates/python/tests
# against the `panhead` program in PANHEAD_BIN (default: the one `cargo test` built).
# Where Python's tools cannot be installed the tests skip, saying so; once they run, any
# failure, and pytest collecting no test at all (its exit code 5), fails.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/pyvenv
if [ ! -x "$venv/bin/python" ] && ! python3 -m venv "$venv"; then
  echo "python-tests: SKIPPED: python3 -m venv failed"
  exit 0
fi
"$venv/bin/python" -m pip install -q "maturin>=1.9,<2" pytest numpy pandas pyarrow >/dev/null 2>&1 ||
  echo "python-tests: pip could not install every tool; using what the environment holds"
if ! [ -x "$venv/bin/maturin" ] || ! "$venv/bin/python" -c "import pytest, numpy" 2>/dev/null; then
  echo "python-tests: SKIPPED: maturin, pytest or numpy is missing from $venv"
  exit 0
fi
wheels=target/wheels/ci
rm -rf "$wheels"
VIRTUAL_ENV="$PWD/$venv" "$venv/bin/maturin" build --release --locked --strip \
  -m crates/python/Cargo.toml -o "$wheels"
"$venv/bin/python" -m pip install -q --force-reinstall --no-deps "$wheels"/panhead-*.whl
export PANHEAD_BIN="${PANHEAD_BIN:-$PWD/target/debug/panhead}"
status=0
(cd crates/python && "../../$venv/bin/python" -m pytest -q tests) || status=$?
if [ "$status" -eq 5 ]; then
  echo "python-tests: pytest collected no test"
fi
exit "$status"
