#!/usr/bin/env bash
# A real run exported and read back: `swarm run SCENARIO --export mcap --export csv`, then
# `swarm export` again with small chunks, and node/check_export.mjs reads both MCAP files with the
# official reader and the CSV files with csv-parse against the run's database.
#   export_roundtrip.sh SWARM NODE_DIR WORK_DIR [SCENARIO]
set -euo pipefail
swarm=$1 node_dir=$2 work=$3 scenario=${4:-bowl}
rm -rf "$work"
mkdir -p "$work"
run="$work/run"

rc=0
"$swarm" run "$scenario" --out "$run" --quiet --json --export mcap --export csv >"$work/summary.json" || rc=$?
# 0 converged, 1 did not (the export is what is tested here); anything else is a failure.
[ "$rc" -le 1 ] || { echo "swarm run exited $rc"; cat "$work/summary.json"; exit 1; }
node -e '
  const s = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  for (const f of ["mcap", "csv"]) {
    const e = (s.export || {})[f];
    if (!e || e.error || !(e.messages > 0)) { console.error("swarm run --export " + f + ": " + JSON.stringify(e)); process.exit(1); }
  }' "$work/summary.json"
[ -f "$run/run.mcap" ] && [ -f "$run/csv/pose.csv" ] || { echo "swarm run --export wrote no files"; exit 1; }

node "$node_dir/check_export.mjs" "$run" "$run/run.mcap" "$run/csv"

# The command itself, with chunks small enough that the run spans many.
"$swarm" export "$run" --format mcap --out "$work/small-chunks.mcap" --chunk-size 4096
node "$node_dir/check_export.mjs" "$run" "$work/small-chunks.mcap"

# Bad input: exit 2 and a message naming what is wrong.
set +e
"$swarm" export "$work/no-such-run" --format mcap 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "no-such-run" "$work/err.txt" || { echo "a missing run: exit $rc, $(cat "$work/err.txt")"; exit 1; }
echo "export round trip of $scenario: ok"
