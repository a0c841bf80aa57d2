#!/usr/bin/env python3
"""Group formation over loopback DDS: time from request to committed group, messages per formation.

usage: SEED=7 SWARM_BIN=build/h-dds/bin coordinator/tools/formation_bench.py N HOLD_S OUTDIR

Writes a wall-clock scenario of N agents (seed $SEED) in a box of ~N/3 unit squares, starts
`swarm run` with N/4 agents (ids 0, 4, 8, ...) asking for a group of 3 at step 30 (3 s after the
world's clock starts, i.e. after discovery), Ctrl-Cs it HOLD_S + 3 s after the clock started,
and prints one JSON line from the agents' reports: request results, request -> Committed
latency (p50, p99, max; each requester's own wall clock), non-heartbeat protocol messages sent
by all agents per committed formation, heartbeats, and the run summary's protocol counts.
"""
import json, os, subprocess, sys, time, signal, glob
n, hold, out = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
k = max(3, n // 4)
os.makedirs(out, exist_ok=True)
sc = f"{out}/g{n}.yaml"
open(sc, "w").write(f"""name: groups{n}
seed: {os.environ.get("SEED","7")}
field: {{kind: bowl}}
noise: {{kind: none}}
agents: {{count: {n}, region: {{min: [0, 0], max: [{(n/3)**0.5:.2f}, {(n/3)**0.5:.2f}]}}, max_step: 0.01}}
strategy: {{type: gradient, step: 0.001}}
clock: {{mode: wallclock, rate_hz: 10}}
stop: {{max_steps: 100000, distance_tolerance: 0.0001}}
on_agent_exit: continue
""")
reqs = list(range(0, n, n // k))[:k]
argv = [os.path.join(os.environ.get("SWARM_BIN", "build/h-dds/bin"), "swarm"), "run", sc, "--json", "--quiet", "--out", f"{out}/run", "--start-timeout", "170"]
for r in reqs: argv += ["--agent-arg", f"{r}:--request-help=30:3"]
print(" ".join(argv), flush=True)
p = subprocess.Popen(argv, stdout=open(f"{out}/summary.json", "w"))
t0 = time.time()
# wait for the world's clock to start (field service log), then hold
while time.time() - t0 < 200:
    try:
        if "agents present" in open(f"{out}/run/field_service.log").read(): break
    except FileNotFoundError: pass
    time.sleep(0.2)
print(f"clock started after {time.time()-t0:.1f} s", flush=True)
time.sleep(3.0 + hold)
p.send_signal(signal.SIGINT); p.wait(60)
lat, res, msgs, hb = [], {}, 0, 0
for f in glob.glob(f"{out}/run/agent-*.report.json"):
    r = json.load(open(f))
    for q in r["groups"]["requests"]:
        res[q["result"]] = res.get(q["result"], 0) + 1
        if q["result"] == "committed": lat.append(q["latency_s"] * 1000)
    sk = r["topics"]["swarm/group/msg"]["sent_by_kind"]
    msgs += sum(v for kk, v in sk.items() if kk != "heartbeat"); hb += sk.get("heartbeat", 0)
lat.sort()
pct = lambda q: lat[min(len(lat) - 1, int(q * len(lat)))] if lat else None
s = json.load(open(f"{out}/summary.json"))
print(json.dumps({"agents": n, "requests": len(reqs), "results": res, "latency_ms_p50": pct(0.5), "latency_ms_p99": pct(0.99),
                  "latency_ms_max": lat[-1] if lat else None, "non_heartbeat_msgs": msgs, "per_formation": msgs / max(1, res.get("committed", 0)),
                  "heartbeats": hb, "summary_group_protocol": s["messages"]["group_protocol"], "violations": s["violations"],
                  "all_ready_s": s["startup"]["all_agents_ready_s"], "groups": len(s["groups"])}))
