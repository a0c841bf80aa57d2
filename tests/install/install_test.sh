#!/usr/bin/env bash
# An install works on its own: `cmake --install` of this build into an empty prefix, then
#  1. PREFIX/bin/swarm runs the bowl scenario, with its scenario and DDS config from
#     PREFIX/share/swarm (not from the source tree), and records it;
#  2. a project of a user's own (tests/install/consumer) finds swarm with find_package(swarm) in
#     the prefix, builds against swarm::core and swarm::messages, and runs.
#   install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install failed"; }
for f in bin/swarm bin/swarm-agent bin/swarm-field-service bin/swarm-recorder share/swarm/deploy/cyclonedds.xml \
         share/swarm/scenarios/bowl.yaml include/swarm/core/kalman.hpp include/swarm/messages.hpp \
         lib/cmake/swarm/swarmConfig.cmake lib/cmake/swarm/swarmTargets.cmake; do
  [ -e "$prefix/$f" ] || fail "$f is not installed"
done

# 1. The installed programs, with their own shipped files (no CYCLONEDDS_URI from the test harness:
# the run must find PREFIX/share/swarm/deploy/cyclonedds.xml, the same loopback config, itself).
rc=0
(cd "$work" && env -u CYCLONEDDS_URI -u SWARM_HOME "$prefix/bin/swarm" run bowl --max-steps 30 --quiet --json \
   --out "$work/run" >"$work/run.json" 2>"$work/run.err") || rc=$?
[ "$rc" -le 1 ] || { cat "$work/run.err"; fail "swarm run bowl exited with $rc"; }
python3 - "$work/run.json" "$prefix" "$work/run" <<'PY' || fail "the installed run is not what it should be"
import json, sys, pathlib
summary = json.load(open(sys.argv[1]))
prefix, run = sys.argv[2], pathlib.Path(sys.argv[3])
ok = True
def check(cond, what):
    global ok
    if not cond:
        print("install_test:", what, file=sys.stderr); ok = False
check(summary.get("steps") == 30, f"steps {summary.get('steps')}, not 30")
check(summary.get("invariant_violations") == 0, "invariant violations")
check(summary.get("recording", {}).get("complete") is True, "the recording is not complete")
check(str(summary.get("scenario_path", "")).startswith(prefix + "/share/swarm/scenarios/"),
      f"scenario from {summary.get('scenario_path')}, not from the prefix")
log = (run / "agent-0.log").read_text()
check(f"DDS config file://{prefix}/share/swarm/deploy/cyclonedds.xml" in log, "agent 0 did not use the installed DDS config")
sys.exit(0 if ok else 1)
PY

# 2. A user's project against the installed package.
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "configuring the consumer failed"; }
cmake --build "$work/consumer" >>"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "building the consumer failed"; }
out="$("$work/consumer/consumer")" || fail "the consumer failed: $out"
[[ "$out" =~ ^n_min\ [0-9]+\ z\ -?[0-9.]+\ agent\ 7$ ]] || fail "the consumer printed '$out'"
echo "install_test: installed in $prefix, swarm run bowl from it (30 steps, recorded), consumer: $out"
