// Validates a tandem MCAP recording with the official MCAP and omgidl libraries
// (specs/recording.md 7): indexed and streaming reads, every message decoded with the schema
// stored in the file, structural checks, and, with --run-dir, the decoded values checked
// against independent outputs of the same run: the payload and vehicle positions of
// timeseries.csv (60 Hz) and the per-step digests files (one Progress digest per step and
// component).
//
//   node validate.mjs FILE.mcap [--run-dir runs/NAME] [--expect-vendor V] [--min-messages N] [--no-dds]
// Exit code 0 = valid; any failure prints the reason and exits 1.
import { open, readFile, readdir } from "node:fs/promises";
import path from "node:path";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const args = process.argv.slice(2);
const file = args[0];
const opt = (name) => {
  const i = args.indexOf(name);
  return i > 0 ? args[i + 1] : undefined;
};
const runDir = opt("--run-dir");
const expectVendor = opt("--expect-vendor");
const minMessages = BigInt(opt("--min-messages") ?? "1");
const noDds = args.includes("--no-dds");  // files not written by a DDS recorder (golden files)
const fail = (msg) => {
  console.error(`validate: ${file}: ${msg}`);
  process.exit(1);
};
if (!file) fail("usage: node validate.mjs FILE.mcap [--run-dir DIR]");

const decompressHandlers = await loadDecompressHandlers();
const decoders = new Map();
const decoderFor = (schema) => {
  if (!decoders.has(schema.id)) {
    if (schema.encoding !== "omgidl") fail(`schema ${schema.name}: encoding ${schema.encoding}`);
    const defs = parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(schema.id, new MessageReader(schema.name, defs));
  }
  return decoders.get(schema.id);
};

// ---- indexed pass: every message decoded, kept by topic for the value checks
const fh = await open(file, "r");
const r = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(fh), decompressHandlers });
if (r.header.profile !== "") fail(`header profile '${r.header.profile}'`);
if (r.chunkIndexes.length === 0) fail("no chunk indexes");
for (const ci of r.chunkIndexes) if (ci.messageIndexOffsets.size === 0) fail(`chunk at ${ci.chunkStartOffset} has no message index`);
const topicOf = new Map();
for (const ch of r.channelsById.values()) {
  if (ch.messageEncoding !== "cdr" || ch.schemaId === 0) fail(`channel ${ch.topic}: encoding ${ch.messageEncoding}, schema ${ch.schemaId}`);
  for (const key of noDds ? [] : ["dds.type_name", "dds.reliability", "dds.durability", "dds.keyed", "dds.vendor"])
    if (!ch.metadata.has(key)) fail(`channel ${ch.topic}: metadata ${key} missing`);
  if (!noDds && ch.metadata.get("dds.type_name") !== r.schemasById.get(ch.schemaId).name) fail(`channel ${ch.topic}: type name differs from schema name`);
  if (expectVendor && ch.metadata.get("dds.vendor") !== expectVendor) fail(`channel ${ch.topic}: vendor ${ch.metadata.get("dds.vendor")}`);
  decoderFor(r.schemasById.get(ch.schemaId));
  topicOf.set(ch.id, ch.topic);
}
const byTopic = new Map();
const perChannel = new Map();
let last = 0n, n = 0n;
for await (const m of r.readMessages()) {
  const ch = r.channelsById.get(m.channelId);
  let value;
  try {
    value = decoderFor(r.schemasById.get(ch.schemaId)).readMessage(m.data);
  } catch (e) {
    fail(`message ${n} on ${ch.topic} (log time ${m.logTime}) does not decode: ${e.message}`);
  }
  if (m.logTime < last) fail("readMessages not in log_time order");
  last = m.logTime;
  n++;
  perChannel.set(ch.id, (perChannel.get(ch.id) ?? 0n) + 1n);
  if (!byTopic.has(ch.topic)) byTopic.set(ch.topic, []);
  byTopic.get(ch.topic).push({ logTime: m.logTime, value });
}
if (!r.statistics || r.statistics.messageCount !== n) fail(`statistics.message_count ${r.statistics?.messageCount} != ${n} read`);
for (const [id, c] of r.statistics.channelMessageCounts) if ((perChannel.get(id) ?? 0n) !== c) fail(`count of channel ${id}`);
if (n < minMessages) fail(`${n} messages, expected at least ${minMessages}`);
const metadata = new Map();
for await (const md of r.readMetadata()) metadata.set(md.name, md.metadata);
if (!noDds && !metadata.has("recording")) fail("no 'recording' metadata");
await fh.close();

// ---- streaming pass
const s = new McapStreamReader({ decompressHandlers });
s.append(await readFile(file));
let sn = 0n;
for (let rec; (rec = s.nextRecord()); ) if (rec.type === "Message") sn++;
if (!s.done() || s.bytesRemaining() !== 0 || sn !== n) fail(`stream pass: ${sn} messages, done ${s.done()}`);

// ---- values against the run's own outputs
let checkedRows = 0, checkedDigests = 0;
if (runDir) {
  const key = (topic, pick) => {
    const m = new Map();
    for (const { value } of byTopic.get(topic) ?? []) m.set(pick(value), value);
    return m;
  };
  const payload = key("tandem/payload_state", (v) => `${v.header.step}`);
  const vehicle = key("tandem/vehicle_state", (v) => `${v.vehicle_id}/${v.header.step}`);
  const csv = (await readFile(path.join(runDir, "timeseries.csv"), "utf8")).trim().split("\n");
  const cols = csv[0].split(",");
  const col = (name) => {
    const i = cols.indexOf(name);
    if (i < 0) fail(`timeseries.csv has no column ${name}`);
    return i;
  };
  const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));
  const check = (what, rec, names, row) => {
    if (!rec) fail(`timeseries.csv t=${row[0]}: no recorded ${what}`);
    names.forEach((c, i) => {
      const want = Number(row[col(c)]);
      if (!near(rec[i], want)) fail(`timeseries.csv t=${row[0]} ${c}=${want}, recorded ${what} has ${rec[i]}`);
    });
  };
  for (const line of csv.slice(1)) {
    const row = line.split(",");
    const step = Math.round(Number(row[0]) * 1000);
    check(`payload_state step ${step}`, payload.get(`${step}`)?.p_world_m, ["payload_x_m", "payload_y_m", "payload_z_m"], row);
    check(`vehicle_state 1 step ${step}`, vehicle.get(`1/${step}`)?.p_world_m, ["v1_x_m", "v1_y_m", "v1_z_m"], row);
    check(`vehicle_state 2 step ${step}`, vehicle.get(`2/${step}`)?.p_world_m, ["v2_x_m", "v2_y_m", "v2_z_m"], row);
    checkedRows++;
  }
  if (checkedRows === 0) fail("timeseries.csv has no rows");

  // Digests: the roster from the recorded RunConfig, one digest per step and component from Progress.
  const rc = byTopic.get("tandem/run_config")?.[0]?.value;
  if (!rc) fail("no run_config message");
  const names = new Map(rc.roster.map((e) => [e.component_id, e.name]));
  const digests = new Map();
  for (const { value: p } of byTopic.get("tandem/progress") ?? []) {
    const steps = p.step_digests;
    const lastStep = BigInt(p.last_completed_step);
    if (!digests.has(p.component_id)) digests.set(p.component_id, new Map());
    const d = digests.get(p.component_id);
    for (let i = 0; i < steps.length; i++) {
      const step = lastStep - BigInt(steps.length - 1 - i);
      const v = BigInt(steps[i]);
      if (d.has(step) && d.get(step) !== v) fail(`progress of ${names.get(p.component_id)}: two digests for step ${step}`);
      d.set(step, v);
    }
  }
  const files = (await readdir(path.join(runDir, "digests"))).filter((f) => f.endsWith(".u64"));
  if (files.length === 0) fail("no digests files");
  for (const f of files) {
    const name = f.slice(0, -4);
    const id = [...names].find(([, v]) => v === name)?.[0];
    if (id === undefined) fail(`digests/${f}: no roster member ${name}`);
    const buf = await readFile(path.join(runDir, "digests", f));
    const want = new BigUint64Array(buf.buffer, buf.byteOffset, buf.length / 8);
    const got = digests.get(id) ?? new Map();
    if (got.size !== want.length) fail(`${name}: ${got.size} step digests recorded, digests/${f} has ${want.length}`);
    for (let k = 0; k < want.length; k++) {
      if (got.get(BigInt(k)) !== want[k]) fail(`${name}: step ${k} digest ${got.get(BigInt(k))?.toString(16)} != ${want[k].toString(16)}`);
      checkedDigests++;
    }
  }
}

console.log(`OK ${n} messages, ${r.channelsById.size} channels, ${r.chunkIndexes.length} chunks, ` +
  `stream pass equal` + (runDir ? `, ${checkedRows} timeseries rows and ${checkedDigests} step digests equal` : ""));
