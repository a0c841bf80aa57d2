#!/usr/bin/env bash
# Quick start, command 2: install what is needed, build, and run every test: the default suite
# (unit + integration) and then the longer soak/fault suites behind their labels.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release -LE 'soak|fault'
ctest --preset release -L 'soak|fault' --no-tests=ignore
