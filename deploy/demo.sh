#!/usr/bin/env bash
# Quick start, command 1: install what is needed, build, and run the shipped demo (three agent
# processes descending the thesis's bowl over Cyclone DDS on loopback).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target swarm   # the command and the processes it starts
exec ./build/release/bin/swarm run bowl "$@"
