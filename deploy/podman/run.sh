#!/usr/bin/env bash
# Runs a compose file of `swarm compose` under podman-compose, one container per process, and
# leaves the host as it found it:
#   up -d (the recorder, the field service, then the agents), wait for the field service (the
#   mission's end), then for the agents, stop the recorder with SIGTERM (it drains and checks
#   its recording), remove every container and the network, and put net.ipv4.ip_forward back
#   (netavark sets it to 1 even for an internal network). The same clean-up runs on Ctrl-C,
#   SIGTERM and any failure.
#
#   deploy/podman/run.sh COMPOSE_FILE [--timeout SECONDS] [--json]
#
# The run folder is ./run beside the file (the bind mount); podman-compose's own output goes to
# podman-compose.log beside it. --json prints one object at the end: the project, the start-up,
# mission and teardown times, each container's exit code. Exit code: 0 the mission succeeded and
# every process ended cleanly, 1 otherwise (or the timeout, default 600 s, passed), 2 bad usage
# or a missing image or program, 130 interrupted.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
file=""
timeout_s=600
json=0
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s="$2"; shift 2 ;;
    --json) json=1; shift ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) [ -z "$file" ] || { echo "run.sh: one compose file only" >&2; exit 2; }; file="$1"; shift ;;
  esac
done
[ -n "$file" ] && [ -f "$file" ] || { echo "run.sh: no compose file given or '$file' does not exist" >&2; exit 2; }
for p in podman podman-compose python3 sysctl; do
  command -v "$p" >/dev/null || { echo "run.sh: '$p' not found (bash deploy/install-deps.sh)" >&2; exit 2; }
done
export CONTAINERS_CONF="$here/containers.conf"
file="$(cd "$(dirname "$file")" && pwd)/$(basename "$file")"
dir="$(dirname "$file")"
out="$dir/podman-compose.log"
: >"$out"
# (fd 3: this script's stderr, also inside commands whose output goes to $out)
exec 3>&2
log() { echo "run.sh: $*" >&3; }

# The project (podman-compose 1.0 ignores the file's `name:`, so it is passed with -p), the
# containers in start order, their images and the networks, from the file itself.
mapfile -t meta < <(python3 - "$file" <<'EOF'
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
project = doc.get("name") or "swarm"
print(project)
services = doc.get("services") or {}
print(" ".join(s.get("container_name") or f"{project}_{n}_1" for n, s in services.items()))
print(" ".join(sorted({s["image"] for s in services.values() if s.get("image")})))
print(" ".join((d or {}).get("name") or f"{project}_{n}" for n, d in (doc.get("networks") or {}).items()))
EOF
)
[ ${#meta[@]} -eq 4 ] || { log "cannot read $file"; exit 2; }
project="${meta[0]}"
read -r -a containers <<<"${meta[1]}"
read -r -a images <<<"${meta[2]}"
read -r -a networks <<<"${meta[3]}"
field="" recorder="" agents=()
for c in "${containers[@]}"; do
  case "$c" in
    *field-service*) field="$c" ;;
    *recorder*) recorder="$c" ;;
    *) agents+=("$c") ;;
  esac
done
[ -n "$field" ] && [ -n "$recorder" ] || { log "$file has no field-service or recorder service (write it with swarm compose)"; exit 2; }
for i in "${images[@]}"; do
  podman image exists "$i" || { log "no image $i: build it first (deploy/podman/build-image.sh --tag $i)"; exit 2; }
done
for c in "${containers[@]}"; do
  podman container exists "$c" && { log "a container $c exists already (another run of this file?): podman rm -f $c"; exit 2; }
done

ms() { date +%s%N | cut -c1-13; }
secs() { printf '%d.%03d' $(($1 / 1000)) $(($1 % 1000)); }
forward_before="$(sysctl -n net.ipv4.ip_forward)"
declare -A code
cleaned=0
cleanup() {
  [ "$cleaned" -eq 1 ] && return
  cleaned=1
  local t
  t=$(ms)
  # The recorder last: SIGTERM, then it drains what is in flight and writes its report. One
  # podman command for many containers (each call costs about half a second).
  local others=()
  for c in "${containers[@]}"; do [ "$c" = "$recorder" ] || others+=("$c"); done
  podman stop --ignore -t 10 "${others[@]}" >>"$out" 2>&1
  podman stop --ignore -t 30 "$recorder" >>"$out" 2>&1
  local name exit_code
  while read -r name exit_code; do
    [ -n "${code[$name]:-}" ] || code[$name]="$exit_code"
  done < <(podman inspect --format '{{.Name}} {{.State.ExitCode}}' "${containers[@]}" 2>/dev/null)
  podman rm -f --ignore "${containers[@]}" >>"$out" 2>&1
  for n in "${networks[@]}"; do podman network exists "$n" && podman network rm -f "$n" >>"$out" 2>&1; done
  if [ "$(sysctl -n net.ipv4.ip_forward)" != "$forward_before" ]; then
    sysctl -q -w "net.ipv4.ip_forward=$forward_before" || log "could not set net.ipv4.ip_forward back to $forward_before"
  fi
  down_ms=$(( $(ms) - t ))
}
# The long commands run in the background and are waited for, so that a signal is handled at
# once (bash runs a trap only between commands); the trap ends the one running first, so that
# nothing is started after the clean-up.
child=""
in_background() { "$@" & child=$!; wait "$child"; local rc=$?; child=""; return $rc; }
on_signal() {
  log "interrupted: stopping the run"
  [ -n "$child" ] && kill "$child" 2>/dev/null && wait "$child" 2>/dev/null
  cleanup
  exit 130
}
trap on_signal INT TERM HUP
trap cleanup EXIT

t0=$(ms)
log "podman-compose up: ${#containers[@]} containers of $project (output: $out)"
if ! in_background podman-compose -p "$project" -f "$file" up -d --no-build >>"$out" 2>&1; then
  log "podman-compose up failed (see $out)"
fi
up_ms=$(( $(ms) - t0 ))
running=0
for c in "${containers[@]}"; do podman container exists "$c" && running=$((running + 1)); done
log "$running/${#containers[@]} containers started in $(secs $up_ms) s"

# The mission's end: the field service exits (0 converged or the course run, 1 not converged).
if [ "$running" -eq "${#containers[@]}" ]; then
  in_background timeout "$timeout_s" podman wait "$field" >"$dir/.field.exit" 2>>"$out" ||
    log "the field service did not end within $timeout_s s"
  code[$field]="$(cat "$dir/.field.exit")"
  rm -f "$dir/.field.exit"
  mission_ms=$(( $(ms) - t0 ))
  # The agents end on the world's stop by themselves.
  if [ ${#agents[@]} -gt 0 ]; then
    in_background timeout 30 podman wait "${agents[@]}" >"$dir/.agents.exit" 2>>"$out"
    mapfile -t ends <"$dir/.agents.exit"
    rm -f "$dir/.agents.exit"
    for k in "${!ends[@]}"; do code[${agents[$k]}]="${ends[$k]}"; done
  fi
fi
mission_ms=${mission_ms:-$(( $(ms) - t0 ))}
cleanup
trap - EXIT

rc=0
for c in "${containers[@]}"; do [ "${code[$c]:-none}" = 0 ] || rc=1; done
log "the run ended in $(secs $mission_ms) s; torn down in $(secs $down_ms) s; exit codes:$(for c in "${containers[@]}"; do printf ' %s=%s' "${c#"$project"-}" "${code[$c]:-none}"; done)"
if [ "$json" -eq 1 ]; then
  printf '{"project": "%s", "containers": %d, "up_s": %s, "mission_s": %s, "down_s": %s, "ip_forward": "%s", "exit_codes": {' \
    "$project" "${#containers[@]}" "$(secs $up_ms)" "$(secs $mission_ms)" "$(secs $down_ms)" "$(sysctl -n net.ipv4.ip_forward)"
  sep=""
  for c in "${containers[@]}"; do printf '%s"%s": "%s"' "$sep" "${c#"$project"-}" "${code[$c]:-none}"; sep=", "; done
  printf '}}\n'
fi
exit $rc
