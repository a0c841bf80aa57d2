#!/usr/bin/env bash
# `swarm view` in real clients. A real run is recorded, then served by `swarm view`:
#  - headless Chromium loads the page, which marks on <body> how many agents it drew, how many
#    frames it received and how many script errors it had; two screenshots a virtual second apart
#    must differ (the agents moved);
#  - Foxglove's own client (node/check_foxglove.mjs, @foxglove/ws-protocol) subscribes to every
#    channel and compares what arrives with run.db;
#  - bad input: a missing run and a port in use exit 2 with a message naming them.
# With "live", the run is `swarm run --view` in wall-clock mode and the page is loaded while it runs.
#   view_clients.sh SWARM NODE_DIR WORK_DIR SCENARIO replay|live [SCREENSHOT]
set -euo pipefail
swarm=$1 node_dir=$2 work=$3 scenario=$4 mode=$5 screenshot=${6:-}
rm -rf "$work"
mkdir -p "$work"
run="$work/run"
view_pid=""
cleanup() { [ -n "$view_pid" ] && kill "$view_pid" 2>/dev/null || true; }
trap cleanup EXIT

chromium_bin=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium_bin" ] || { echo "chromium is not installed (deploy/install-deps.sh installs it)"; exit 1; }
# chrome VIRTUAL_MS ARGS...: a fresh headless browser, nothing shared between calls. Headless
# Chromium itself sometimes hangs under load with --virtual-time-budget (seen once in a dozen runs beside
# a busy loop: the screenshot call right after a page load that had worked sat for 60 s, with
# nothing on its stderr but the D-Bus noise every call has); such a hang is retried once, with a
# fresh profile, and said on stderr. A second hang, or any other failure, fails the test.
chrome() {
  local ms=$1; shift
  local attempt rc profile
  for attempt in 1 2; do
    profile=$(mktemp -d "$work/chrome.XXXX")
    rc=0
    timeout 60 "$chromium_bin" --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions \
      --user-data-dir="$profile" --window-size=1400,900 --virtual-time-budget="$ms" "$@" 2>>"$work/chrome.err" </dev/null ||
      rc=$?
    [ "$rc" -eq 124 ] && [ "$attempt" -eq 1 ] || return "$rc"
    echo "chromium hung for 60 s ($*); retrying once" >&2
  done
}
# The URL that a view printed into FILE (waits for the line, at most 30 s).
url_in() {
  for _ in $(seq 300); do
    if grep -q "swarm view: http://" "$1" 2>/dev/null; then
      grep -o "http://[0-9.:]*/" "$1" | head -1
      return 0
    fi
    sleep 0.1
  done
  echo "no URL printed in $1: $(cat "$1")" >&2
  return 1
}
body_attr() { grep -o "<body[^>]*>" "$1" | grep -o "$2=\"[^\"]*\"" | cut -d'"' -f2; }

if [ "$mode" = live ]; then
  # Wall clock at 10 steps/s and a stop no agent reaches: the run goes on (at most 5 minutes)
  # until it has been watched, then it is interrupted.
  "$swarm" run "$scenario" --out "$run" --quiet --view --view-port 0 --set clock.mode=wallclock --set clock.rate_hz=10 \
    --set stop.distance_tolerance=0.000001 --max-steps 3000 >"$work/summary.txt" 2>"$work/run.err" &
  run_pid=$!
  view_pid=$run_pid
  url=$(url_in "$work/run.err")
  # Wait until the run has recorded some steps, then load the page while it goes on.
  for _ in $(seq 300); do
    n=$(sqlite3 -readonly "$run/run.db" "SELECT max(step) FROM poses" 2>/dev/null || true)
    [ -n "$n" ] && [ "$n" -ge 10 ] && break
    sleep 0.1
  done
  chrome 1500 --dump-dom "$url" >"$work/live.html" || { echo "chromium failed on the live page"; exit 1; }
  live_step=$(body_attr "$work/live.html" data-step)
  agents=$(body_attr "$work/live.html" data-agents)
  errors=$(body_attr "$work/live.html" data-errors)
  grep -q '<span id="state">live</span>' "$work/live.html" || { echo "the page did not say live"; exit 1; }
  kill -INT "$run_pid"
  rc=0
  wait "$run_pid" || rc=$?
  view_pid=""
  [ "$rc" -eq 130 ] || { echo "swarm run --view exited $rc on SIGINT (not 130): $(cat "$work/run.err")"; exit 1; }
  want=$(sqlite3 -readonly "$run/run.db" "SELECT count(DISTINCT agent_id) FROM poses")
  last=$(sqlite3 -readonly "$run/run.db" "SELECT max(step) FROM poses")
  [ "$agents" = "$want" ] || { echo "live page drew $agents agents, the run has $want"; exit 1; }
  [ "$errors" = 0 ] || { echo "live page: $errors errors"; exit 1; }
  [ "$live_step" -ge 1 ] && [ "$live_step" -lt "$last" ] ||
    { echo "live page showed step $live_step; the run ended at $last: not live"; exit 1; }
  echo "live view of $scenario: ok ($agents agents at step $live_step of $last while it ran)"
  exit 0
fi

rc=0
"$swarm" run "$scenario" --out "$run" --quiet >"$work/summary.txt" || rc=$?
[ "$rc" -le 1 ] || { echo "swarm run exited $rc"; cat "$work/summary.txt"; exit 1; }

"$swarm" view "$run" --port 0 --rate 5000 >"$work/view.out" 2>"$work/view.err" &
view_pid=$!
url=$(url_in "$work/view.out")
port=${url##*:}
port=${port%/}

# ---- the page in headless Chromium ------------------------------------------------------------
q() { sqlite3 -readonly "$run/run.db" "$1"; }
agents=$(q "SELECT count(DISTINCT agent_id) FROM poses")
last=$(q "SELECT max(step) FROM poses")
steps=$(q "SELECT count(*) FROM (SELECT step FROM poses UNION SELECT step FROM readings UNION SELECT step FROM measurements
          UNION SELECT step FROM estimates UNION SELECT step FROM group_states UNION SELECT step FROM events
          UNION SELECT step FROM clock UNION SELECT step FROM targets)")
# At 1x the page plays the run's dt per step; 'step=LAST' shows the end at once.
chrome 3000 --dump-dom "${url}?step=$last" >"$work/end.html" || { echo "chromium failed on the page"; exit 1; }
[ "$(body_attr "$work/end.html" data-agents)" = "$agents" ] ||
  { echo "the page drew $(body_attr "$work/end.html" data-agents) agents, the run has $agents"; exit 1; }
[ "$(body_attr "$work/end.html" data-frames)" = "$steps" ] ||
  { echo "the page received $(body_attr "$work/end.html" data-frames) frames, the run has $steps steps"; exit 1; }
[ "$(body_attr "$work/end.html" data-step)" = "$last" ] ||
  { echo "the page shows step $(body_attr "$work/end.html" data-step), asked for $last"; exit 1; }
[ "$(body_attr "$work/end.html" data-errors)" = 0 ] || { echo "the page had script errors: $(grep -o 'id="problem">[^<]*' "$work/end.html")"; exit 1; }
grep -q "<title>swarm view: " "$work/end.html" || { echo "no title"; exit 1; }

# Two screenshots a virtual second apart while the replay plays: the agents moved between them.
chrome 1500 --screenshot="$work/shot-1.png" "${url}?speed=1" >/dev/null || { echo "chromium failed on the first screenshot"; exit 1; }
chrome 2500 --screenshot="$work/shot-2.png" "${url}?speed=1" >/dev/null || { echo "chromium failed on the second screenshot"; exit 1; }
[ -s "$work/shot-1.png" ] && [ -s "$work/shot-2.png" ] || { echo "no screenshots"; exit 1; }
if cmp -s "$work/shot-1.png" "$work/shot-2.png"; then echo "the two screenshots are the same: nothing moved"; exit 1; fi
# The picture for the README: in the middle of the cooperation when a group formed, else the end.
shown=$(q "SELECT CASE WHEN count(*) > 0 THEN (min(step) + max(step)) / 2 ELSE $last END FROM estimates")
chrome 3000 --screenshot="$work/shot.png" "${url}?step=$shown" >/dev/null || { echo "chromium failed on the screenshot of step $shown"; exit 1; }
[ -s "$work/shot.png" ] || { echo "no screenshot of step $shown"; exit 1; }
[ -z "$screenshot" ] || cp "$work/shot.png" "$screenshot"

# ---- Foxglove's client ------------------------------------------------------------------------
node "$node_dir/check_foxglove.mjs" "ws://127.0.0.1:$port" "$run"
# The same protocol under the name of Foxglove's SDK (foxglove_bridge 3.x): every message again.
node "$node_dir/check_foxglove.mjs" "ws://127.0.0.1:$port" "$run" foxglove.sdk.v1
# Channels subscribed after the stream has started still get every message, from the first step
# (a client subscribes one channel at a time; a tick of the stream can come between two).
node "$node_dir/check_foxglove.mjs" "ws://127.0.0.1:$port" "$run" foxglove.websocket.v1 late
# A client that offers neither name is refused with a 400 that names both.
node "$node_dir/check_refused.mjs" "ws://127.0.0.1:$port" mqtt

# ---- bad input --------------------------------------------------------------------------------
set +e
"$swarm" view "$work/no-such-run" 2>"$work/err1.txt"; rc1=$?
"$swarm" view "$run" --port "$port" 2>"$work/err2.txt"; rc2=$?
set -e
[ "$rc1" -eq 2 ] && grep -q "no-such-run" "$work/err1.txt" || { echo "a missing run: exit $rc1, $(cat "$work/err1.txt")"; exit 1; }
[ "$rc2" -eq 2 ] && grep -q -- "--port.*cannot listen on 127.0.0.1:$port" "$work/err2.txt" || { echo "a port in use: exit $rc2, $(cat "$work/err2.txt")"; exit 1; }

kill -TERM "$view_pid"
rc=0
wait "$view_pid" || rc=$?
view_pid=""
[ "$rc" -eq 0 ] || { echo "swarm view exited $rc on SIGTERM"; exit 1; }
echo "view of $scenario in Chromium and Foxglove's client: ok"
