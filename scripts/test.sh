#!/usr/bin/env bash
# The test command of the README (and of CI): installs what is missing,
# builds, and runs every test with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
unset DISPLAY
ctest --test-dir build --output-on-failure -j "$(nproc)"
