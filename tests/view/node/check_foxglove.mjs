// Speaks the Foxglove WebSocket protocol to `swarm view` with Foxglove's own client
// (@foxglove/ws-protocol over the ws package), subscribes to every channel it advertises, and
// compares what arrives with the run's database (through the sqlite3 command).
//   node check_foxglove.mjs WS_URL RUN_DIR [SUBPROTOCOL [late]]
// SUBPROTOCOL: the one the client asks for, foxglove.websocket.v1 (the client's own, default) or
// foxglove.sdk.v1 (the same protocol under the name of Foxglove's SDK and foxglove_bridge 3.x).
// late: subscribe to the first channel only, and to the others once its first message has come
// (the stream has started): they must still get every message of the run.
// Exit 0 when every check passes; prints each failure and exits 1 otherwise.
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: its exports come as the default
import WebSocket from "ws";
import { execFileSync } from "node:child_process";
import path from "node:path";

const { FoxgloveClient } = wsProtocol;
const [url, runDir, subprotocol = FoxgloveClient.SUPPORTED_SUBPROTOCOL, order = "at-once"] = process.argv.slice(2);
if (!url || !runDir) {
  console.error("usage: node check_foxglove.mjs WS_URL RUN_DIR [SUBPROTOCOL]");
  process.exit(2);
}
const db = path.join(runDir, "run.db");
const sql = (q) => JSON.parse(execFileSync("sqlite3", ["-readonly", "-json", db, q], { encoding: "utf8" }) || "[]");
// 17 significant digits: the text reads back as exactly the stored double.
const exact = (col) => `printf('%!.17g', ${col}) AS ${col}`;

let passed = 0;
const failures = [];
const check = (ok, what) => {
  if (ok) passed++;
  else failures.push(what);
};

// The channels' tables in run.db (a step's scene comes with its poses).
const tables = {
  "/swarm/pose": "poses",
  "/swarm/reading": "readings",
  "/swarm/measurement": "measurements",
  "/swarm/group/state": "group_states",
  "/swarm/group/estimate": "estimates",
  "/swarm/event": "events",
  "/swarm/clock": "clock",
  "/swarm/target": "targets",
};
const expected = new Map();
for (const [topic, table] of Object.entries(tables)) expected.set(topic, sql(`SELECT count(*) AS n FROM ${table}`)[0].n);
expected.set("/swarm/scene", sql("SELECT count(DISTINCT step) AS n FROM poses")[0].n);
check(expected.get("/swarm/pose") > 0, "the run database has poses");

const ws = new WebSocket(url, [subprotocol]);
const client = new FoxgloveClient({ ws });
let serverInfo = null;
const channels = new Map();  // id -> channel
const topicOf = new Map();   // subscription id -> topic
const received = new Map();  // topic -> [{timestamp, msg}]
const decoder = new TextDecoder();
let badJson = 0;

const done = () => [...expected].every(([t, n]) => (received.get(t) || []).length >= n);
const finish = (why) => {
  clearTimeout(timer);
  client.close();
  report(why);
};
const timer = setTimeout(() => finish("timed out after 60 s"), 60000);

client.on("serverInfo", (info) => (serverInfo = info));
client.on("error", (e) => failures.push("client error: " + e));
const later = [];  // (late) the channels subscribed once the stream has started
client.on("advertise", (cs) => {
  for (const c of cs) {
    channels.set(c.id, c);
    received.set(c.topic, []);
    if (order === "late" && channels.size > 1) later.push(c);
    else topicOf.set(client.subscribe(c.id), c.topic);
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  for (const c of later.splice(0)) topicOf.set(client.subscribe(c.id), c.topic);
  const topic = topicOf.get(subscriptionId);
  let msg = null;
  try {
    msg = JSON.parse(decoder.decode(data));
  } catch {
    badJson++;
  }
  received.get(topic).push({ timestamp, msg });
  if (done()) finish("");
});

function report(why) {
  if (why) failures.push(why);
  check(serverInfo && serverInfo.name.startsWith("swarm view"), "serverInfo names the server");
  check(ws.protocol === subprotocol, `the server chose the subprotocol asked for, ${subprotocol} (it chose ${ws.protocol})`);
  const topics = [...channels.values()].map((c) => c.topic).sort();
  check(JSON.stringify(topics) === JSON.stringify([...expected.keys()].sort()), `advertised: ${topics.join(" ")}`);
  for (const c of channels.values()) {
    check(c.encoding === "json" && c.schemaEncoding === "jsonschema", `${c.topic}: JSON with a JSON schema`);
    let schema = null;
    try {
      schema = JSON.parse(c.schema);
    } catch {}
    check(schema && schema.type === "object", `${c.topic}: the schema parses as an object schema`);
  }
  check(channels.size > 0 && [...channels.values()].find((c) => c.topic === "/swarm/scene").schemaName === "foxglove.SceneUpdate",
        "the scene is a foxglove.SceneUpdate");
  check(badJson === 0, `every payload is JSON (${badJson} not)`);
  for (const [topic, n] of expected)
    check((received.get(topic) || []).length === n, `${topic}: ${(received.get(topic) || []).length} messages, run.db has ${n}`);

  // Poses and readings, value for value, in the order the view plays them (by step, then as recorded).
  const poses = sql(`SELECT agent_id, incarnation, step, ${exact("x")}, ${exact("y")}, ${exact("z")}, mode, group_id,
                     ${exact("recv_wall_s")} FROM poses ORDER BY step, id`);
  const got = (received.get("/swarm/pose") || []).map((m) => m.msg);
  let badPose = 0, badTime = 0;
  poses.forEach((r, k) => {
    const m = got[k];
    if (!m || m.agent_id !== r.agent_id || m.incarnation !== r.incarnation || m.step !== r.step || m.x !== Number(r.x) ||
        m.y !== Number(r.y) || m.z !== Number(r.z) || m.mode !== r.mode || m.group_id !== r.group_id) {
      if (badPose++ < 3) failures.push(`pose ${k}: ${JSON.stringify(m)} but run.db has ${JSON.stringify(r)}`);
    }
    const t = received.get("/swarm/pose")[k];
    if (!t || t.timestamp !== BigInt(Math.round(Number(r.recv_wall_s) * 1e9))) badTime++;
  });
  check(badPose === 0, `every pose equals run.db's (${badPose} differ)`);
  check(badTime === 0, `every pose's log time is its recv_wall_s (${badTime} not)`);
  const readings = sql(`SELECT agent_id, step, ${exact("value")}, dropped FROM readings ORDER BY step, id`);
  const gotR = (received.get("/swarm/reading") || []).map((m) => m.msg);
  const badReading = readings.filter((r, k) => !gotR[k] || gotR[k].agent_id !== r.agent_id || gotR[k].step !== r.step ||
                                          gotR[k].value !== Number(r.value) || gotR[k].dropped !== (r.dropped !== 0)).length;
  check(badReading === 0, `every reading equals run.db's (${badReading} differ)`);
  const steps = sql("SELECT DISTINCT step FROM poses ORDER BY step").map((r) => r.step);
  const scenes = (received.get("/swarm/scene") || []).map((m) => m.msg);
  const agentsAt = (s) => sql(`SELECT count(DISTINCT agent_id) AS n FROM poses WHERE step = ${s}`)[0].n;
  const last = scenes.length ? scenes[scenes.length - 1] : null;
  const sphereCount = last ? last.entities.find((e) => e.id === "agents").spheres.length : -1;
  check(last && sphereCount === agentsAt(steps[steps.length - 1]), `the last scene draws every agent of its step (${sphereCount})`);

  for (const f of failures) console.error("FAIL: " + f);
  console.log(`check_foxglove: ${passed} checks passed, ${failures.length} failed; ` +
              [...received].map(([t, ms]) => `${t} ${ms.length}`).join(", "));
  process.exit(failures.length ? 1 : 0);
}
