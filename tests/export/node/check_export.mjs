// Reads what `swarm export` wrote for a run with the official MCAP reader (@mcap/core) and a CSV
// parser (csv-parse), and compares it with the run database (through the sqlite3 command).
//   node check_export.mjs RUN_DIR MCAP_FILE [CSV_DIR]
// Exit 0 when every check passes; prints each failure and exits 1 otherwise.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "csv-parse/sync";
import { execFileSync } from "node:child_process";
import { open, readFile } from "node:fs/promises";
import { crc32 } from "node:zlib";
import path from "node:path";

const [runDir, mcapPath, csvDir] = process.argv.slice(2);
if (!runDir || !mcapPath) {
  console.error("usage: node check_export.mjs RUN_DIR MCAP_FILE [CSV_DIR]");
  process.exit(2);
}
const db = path.join(runDir, "run.db");
const sql = (q) => JSON.parse(execFileSync("sqlite3", ["-readonly", "-json", db, q], { encoding: "utf8" }) || "[]");

let passed = 0;
const failures = [];
const check = (ok, what) => {
  if (ok) passed++;
  else failures.push(what);
};

// The topics' tables, their DDS topics and the MCAP topic of a row (docs/RECORDING.md, "Export").
const topics = [
  ["poses", "swarm/pose", "pose", true],
  ["readings", "swarm/reading", "reading", true],
  ["measurements", "swarm/measurement", "measurement", true],
  ["clock", "swarm/clock", "clock", false],
  ["group_messages", "swarm/group/msg", "group_msg", false],
  ["group_states", "swarm/group/state", "group_state", false],
  ["estimates", "swarm/group/estimate", "group_estimate", false],
  ["switches", "swarm/switch", "switch", false],
  ["events", "swarm/event", "event", false],
  ["targets", "swarm/target", "target", false],
];

// ---- run.db: rows per MCAP topic, and every row's id per table ------------------------------
const expected = new Map();  // MCAP topic -> count
const idsOf = new Map();     // table -> sorted ids
let dbRows = 0;
for (const [table, dds, name, perAgent] of topics) {
  const rows = perAgent
    ? sql(`SELECT '/swarm/agent_' || agent_id || '/${name}' AS topic, count(*) AS n FROM ${table} GROUP BY agent_id`)
    : sql(`SELECT '/${dds}' AS topic, count(*) AS n FROM ${table} HAVING count(*) > 0`);
  for (const r of rows) {
    expected.set(r.topic, r.n);
    dbRows += r.n;
  }
  idsOf.set(table, sql(`SELECT id FROM ${table} ORDER BY id`).map((r) => r.id));
}
check(dbRows > 0, "the run database has rows");

// ---- MCAP, indexed: summary, statistics, chunk indexes, every message ------------------------
const fh = await open(mcapPath, "r");
const readable = {
  size: async () => BigInt((await fh.stat()).size),
  read: async (offset, size) => {
    const buf = new Uint8Array(Number(size));
    const { bytesRead } = await fh.read(buf, 0, Number(size), Number(offset));
    if (bytesRead !== Number(size)) throw new Error(`short read at ${offset}`);
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });  // checks the footer's summary CRC
const stats = reader.statistics;
check(stats !== undefined, "the summary has a Statistics record");
check(reader.chunkIndexes.length > 0, "the summary has Chunk Index records");
for (const op of [3, 4, 8, 11, 13]) check(reader.summaryOffsetsByOpcode.has(op), `a Summary Offset for opcode ${op}`);
check(reader.footer.summaryCrc !== 0, "the footer has a summary CRC");
const bytes = await readFile(mcapPath);
check(reader.dataSectionCrc === crc32(bytes.subarray(0, Number(reader.dataEndOffset))),
      `Data End's CRC (${reader.dataSectionCrc}) is that of the data section`);
check(stats && stats.chunkCount === reader.chunkIndexes.length, "Statistics counts the chunks");
check(stats && stats.channelCount === reader.channelsById.size, "Statistics counts the channels");
for (const s of reader.schemasById.values()) {
  check(s.encoding === "jsonschema", `schema ${s.name} is a JSON Schema`);
  let schema = null;
  try { schema = JSON.parse(new TextDecoder().decode(s.data)); } catch {}
  check(schema && schema.type === "object" && schema.properties, `schema ${s.name} parses as an object schema`);
}
const byTopic = new Map();
for (const c of reader.channelsById.values()) {
  check(c.messageEncoding === "json", `channel ${c.topic} is JSON`);
  byTopic.set(c.topic, c.id);
}
check(JSON.stringify([...byTopic.keys()].sort()) === JSON.stringify([...expected.keys()].sort()),
      `one channel per topic (and agent): got ${[...byTopic.keys()].sort().join(" ")}, expected ${[...expected.keys()].sort().join(" ")}`);

// The times: log_time is the recorder's recv_wall_s, publish_time the world clock's time at the
// sample's step (step x dt where the clock has no sample of that step).
const clockAt = new Map(sql("SELECT step, min(time_s) AS t FROM clock GROUP BY step").map((r) => [r.step, r.t]));
const dt = (sql("SELECT min(dt) AS dt FROM clock WHERE dt > 0")[0] ?? {}).dt;
const ns = (s) => BigInt(Math.round(s * 1e9));
const near = (a, b) => (a > b ? a - b : b - a) <= 1000n;  // within 1 us (double rounding)
let badLog = 0, badPublish = 0;

const counts = new Map();
const idsRead = new Map();
let lastLog = -1n, ordered = true, read = 0, badJson = 0;
for await (const m of reader.readMessages({ validateCrcs: true })) {
  const ch = reader.channelsById.get(m.channelId);
  counts.set(ch.topic, (counts.get(ch.topic) ?? 0) + 1);
  if (m.logTime < lastLog) ordered = false;
  lastLog = m.logTime;
  let row = null;
  try { row = JSON.parse(new TextDecoder().decode(m.data)); } catch { badJson++; }
  if (row) {
    const table = ch.metadata.get("table");
    if (!idsRead.has(table)) idsRead.set(table, []);
    idsRead.get(table).push(row.id);
    if (row.recv_wall_s !== undefined && !near(m.logTime, ns(row.recv_wall_s))) badLog++;
    if (row.step !== undefined) {
      const t = clockAt.get(row.step) ?? (dt ? row.step * dt : undefined);
      if (t !== undefined && !near(m.publishTime, ns(t))) badPublish++;
    }
  }
  read++;
}
check(read === dbRows, `every message read back: ${read} of ${dbRows}`);
check(stats && Number(stats.messageCount) === read, "Statistics counts the messages");
check(ordered, "readMessages gives log-time order");
check(badJson === 0, `every message is JSON (${badJson} not)`);
check(badLog === 0, `log_time is the row's recv_wall_s (${badLog} messages not)`);
check(badPublish === 0, `publish_time is the world clock's time at the row's step (${badPublish} messages not)`);
for (const [topic, n] of expected) {
  check(counts.get(topic) === n, `${topic}: ${counts.get(topic) ?? 0} messages, run.db has ${n}`);
  check(stats && Number(stats.channelMessageCounts.get(byTopic.get(topic))) === n, `${topic}: Statistics count`);
}
for (const [table, ids] of idsOf) {
  const got = (idsRead.get(table) ?? []).sort((a, b) => a - b);
  check(JSON.stringify(got) === JSON.stringify(ids), `${table}: every row exactly once`);
}
let runMeta = null;
for await (const md of reader.readMetadata({ name: "swarm.run" })) runMeta = md.metadata;
const runRow = sql("SELECT scenario_name, CAST(seed AS TEXT) AS seed FROM runs ORDER BY run_id LIMIT 1")[0];
check(runMeta && runMeta.get("scenario_name") === runRow.scenario_name && runMeta.get("seed") === runRow.seed,
      "the swarm.run metadata names the run's scenario and seed");
await fh.close();

// ---- MCAP, streamed from start to end (no index) ---------------------------------------------
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
let streamed = 0, sawDataEnd = false, sawFooter = false;
for (let rec; (rec = stream.nextRecord()); ) {
  if (rec.type === "Message") streamed++;
  if (rec.type === "DataEnd") sawDataEnd = true;
  if (rec.type === "Footer") sawFooter = true;
}
check(stream.done(), "the stream reader reaches the trailing magic");
check(streamed === dbRows && sawDataEnd && sawFooter, `streamed: ${streamed} messages, Data End and Footer`);

// ---- CSV: one file per table, a header of its columns, every row ------------------------------
if (csvDir) {
  const files = [...topics.map(([t, , name]) => [t, name]), ["runs", "run"], ["agents", "agent"], ["faults", "fault"],
                 ["publisher_reports", "publisher_report"], ["completeness", "completeness"]];
  for (const [table, name] of files) {
    const text = await readFile(path.join(csvDir, `${name}.csv`), "utf8");
    const rows = parse(text, { columns: true, relax_column_count: false });
    const cols = sql(`SELECT name FROM pragma_table_info('${table}') ORDER BY cid`).map((r) => r.name);
    const header = parse(text, { to_line: 1 })[0];
    check(JSON.stringify(header) === JSON.stringify(cols), `${name}.csv: header ${header} is ${table}'s columns`);
    const n = sql(`SELECT count(*) AS n FROM ${table}`)[0].n;
    check(rows.length === n, `${name}.csv: ${rows.length} rows, ${table} has ${n}`);
  }
  // Text with commas, quotes and line breaks survives: events' JSON details, the scenario text.
  const events = parse(await readFile(path.join(csvDir, "event.csv"), "utf8"), { columns: true });
  const details = new Map(sql("SELECT id, detail FROM events").map((r) => [String(r.id), r.detail ?? ""]));
  check(events.every((e) => details.get(e.id) === e.detail), "event.csv: every detail equals run.db's");
  const run = parse(await readFile(path.join(csvDir, "run.csv"), "utf8"), { columns: true })[0];
  check(run && run.scenario_text === sql("SELECT scenario_text FROM runs ORDER BY run_id LIMIT 1")[0].scenario_text,
        "run.csv: the scenario text equals run.db's");
  const poses = parse(await readFile(path.join(csvDir, "pose.csv"), "utf8"), { columns: true });
  const sumX = poses.reduce((s, p) => s + Number(p.x), 0);
  const dbSumX = sql("SELECT sum(x) AS s FROM poses")[0].s ?? 0;
  check(Math.abs(sumX - dbSumX) <= 1e-9 * Math.max(1, Math.abs(dbSumX)), `pose.csv: sum of x ${sumX} = run.db's ${dbSumX}`);
}

for (const f of failures) console.error(`FAILED: ${f}`);
console.log(`${path.basename(mcapPath)}: ${read} messages on ${reader.channelsById.size} channels in ` +
            `${reader.chunkIndexes.length} chunks`);
console.log(`${passed} passed, ${failures.length} failed`);
process.exit(failures.length === 0 ? 0 : 1);
