#!/usr/bin/env bash
# The main job of the README: builds polygran and runs the default draining
# crater (data/demo.toml) with its analysis and figures into runs/demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
rm -rf runs/demo
exec build/apps/polygran run data/demo.toml --out runs/demo "$@"
