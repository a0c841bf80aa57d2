#!/usr/bin/env bash
# Quick start, command 2: install what is needed, build, and run every test: the default suite
# (unit + integration), then the longer soak/fault suites behind their labels, then the interop
# label (Fast DDS beside a run) one test at a time. Between them, the fuzzers: a clang configuration
# of their own (the fuzz preset, fuzz/CMakeLists.txt), each run for a bounded time (60 s) on its
# corpus; a crash, leak, UBSan error, out-of-memory or hang fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
# Style by machine (docs/CONTRIBUTING.md): the tree is clang-formatted, the changed files clang-tidy clean.
bash deploy/style.sh build/release
ctest --preset release -LE 'soak|fault|interop|container'
ctest --preset release -L 'soak|fault' --no-tests=ignore
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
ctest --preset fuzz
# Another vendor's DDS beside a run, alone on the machine (tests/interop/CMakeLists.txt says why).
ctest --preset release -L interop -j1 --no-tests=ignore
# One container per process under podman (tests/containers): the image from this build, a thesis
# run as containers against the process run, the host as before; alone, like interop.
ctest --preset release -L container -j1
