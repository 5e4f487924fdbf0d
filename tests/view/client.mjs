// A client of `tandem view` built from Foxglove's own libraries: @foxglove/ws-protocol's
// FoxgloveClient over `ws`, and the omgidl parser and CDR decoder Foxglove uses for MCAP and live
// data. It subscribes to every advertised channel, decodes every message with its advertised
// schema (cdr with omgidl; json), and checks what it received:
//
//   node client.mjs URL [options]
//     --idle-exit-s S     leave once data has stopped for S seconds (default 4)
//     --max-wait-s S      give up after S seconds in all (default 180)
//     --run-dir DIR       vehicle and payload positions against DIR/timeseries.csv at equal steps
//     --expect-time       lock-step: time messages, non-decreasing, and timestamps = header.step x 1 ms
//     --expect-scene      the scene channel's SceneUpdates (ENU) against the vehicle states
//     --stall-s S         stop reading the socket for S seconds after subscribing (a slow client)
//     --expect-drops      a status message about dropped messages must arrive
//     --min-messages N    at least N messages (default 1)
//     --expect-channels N exactly N channels advertised
//     --mcap FILE         the messages must be the file's, in the file's order (tandem view FILE)
//     --out FILE          write a summary (JSON)
//     --publish-track     advertise tandem/obstacle_track (json) and send one track, and advertise
//                         tandem/velocity_command, which the server must refuse with a status error
//     --expect-refused    the obstacle track's advertise must be refused too (publishing is off)
// Exit 0 = every check passed; any failure prints the reason and exits 1.
import { readFile, writeFile } from "node:fs/promises";
import path from "node:path";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { flag, opt, url } from "./cli.mjs";
const { FoxgloveClient } = wsProtocol;
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const idleExitS = Number(opt("--idle-exit-s", "4"));
const maxWaitS = Number(opt("--max-wait-s", "180"));
const runDir = opt("--run-dir");
const stallS = Number(opt("--stall-s", "0"));
const minMessages = Number(opt("--min-messages", "1"));
const mcapFile = opt("--mcap");
const outFile = opt("--out");
const t0 = Date.now();
const fail = (msg) => {
  console.error(`client: ${msg}`);
  process.exit(1);
};
if (!url) fail("usage: node client.mjs ws://127.0.0.1:PORT [options]");

const channels = new Map();   // channel id -> {channel, decode}
const subs = new Map();       // subscription id -> channel id
const byTopic = new Map();    // topic -> [{timestamp, value}]
const order = [];             // [topic, timestamp, bytes length, first bytes] in arrival order (for --mcap)
const times = [];
const statuses = [];
let received = 0, lastData = Date.now(), firstDataMs, serverInfo;
const arrivalLatencyNs = [];  // async runs: arrival - header.stamp_ns (the producer's CLOCK_REALTIME at writing)

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
client.on("error", (e) => fail(`connection error: ${e?.message ?? e}`));
client.on("serverInfo", (i) => (serverInfo = i));
client.on("status", (s) => statuses.push(s));
client.on("advertise", (list) => {
  for (const ch of list) {
    let decode;
    if (ch.encoding === "cdr") {
      if (ch.schemaEncoding !== "omgidl") fail(`channel ${ch.topic}: cdr with schema encoding ${ch.schemaEncoding}`);
      const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
      decode = (data) => reader.readMessage(data);
    } else if (ch.encoding === "json") {
      if (ch.schemaEncoding !== "jsonschema") fail(`channel ${ch.topic}: json with schema encoding ${ch.schemaEncoding}`);
      JSON.parse(ch.schema);
      const td = new TextDecoder();
      decode = (data) => JSON.parse(td.decode(data));
    } else fail(`channel ${ch.topic}: encoding ${ch.encoding}`);
    channels.set(ch.id, { channel: ch, decode });
    subs.set(client.subscribe(ch.id), ch.id);
  }
  // The tests start their run once this line is out: what a run writes before a subscription
  // exists is not the view's to deliver.
  console.log(`client: subscribed to ${list.length} channels`);
  if (flag("--publish-track")) publishTrack();
  if (stallS > 0 && !stalled) {
    stalled = true;
    ws._socket.pause();  // stop reading: the server's send buffer and then its queue for us fill
    const resume = () => {
      resumed = true;
      lastData = Date.now();
      ws._socket.resume();
    };
    setTimeout(resume, stallS * 1000);
    process.on("SIGUSR2", resume);  // the test ends the stall when its run is over
  }
});
let stalled = false, resumed = false;
client.on("time", (t) => times.push(t.timestamp));
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const arrival = BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
  const chId = subs.get(subscriptionId);
  if (chId === undefined) fail(`message for unknown subscription ${subscriptionId}`);
  const { channel, decode } = channels.get(chId);
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  let value;
  try {
    value = decode(bytes);
  } catch (e) {
    fail(`message ${received} on ${channel.topic} (timestamp ${timestamp}) does not decode: ${e.message}`);
  }
  received++;
  lastData = Date.now();
  if (firstDataMs === undefined) firstDataMs = lastData;
  if (mcapFile) order.push([channel.topic, timestamp, Buffer.from(bytes).toString("base64")]);
  if (!byTopic.has(channel.topic)) byTopic.set(channel.topic, []);
  const list = byTopic.get(channel.topic);
  if (channel.topic === "tandem/vehicle_state" || channel.topic === "tandem/payload_state" || channel.topic === "tandem/scene")
    list.push({ timestamp, value });
  else if (list.length < 5) list.push({ timestamp, value });
  if (channel.topic === "tandem/vehicle_state" && value.header?.stamp_ns > 10n ** 17n)
    arrivalLatencyNs.push(Number(arrival - BigInt(value.header.stamp_ns)));
});

function publishTrack() {
  const id = client.advertise({ topic: "tandem/obstacle_track", encoding: "json", schemaName: "tandem::msg::ObstacleTrack" });
  const track = {
    source_id: 7, track_id: 1, p_world_m: { x: 6, y: 12, z: 4 }, v_world_m_s: { x: 0, y: 0, z: 0 },
    extent_m: { x: 0, y: 0, z: 0 }, stamp_ns: 0, valid_from_ns: 0, valid_until_ns: 1e12, varsigma: 0, source: "client",
  };
  setTimeout(() => client.sendMessage(id, new TextEncoder().encode(JSON.stringify(track))), 200);
  // a viewer must never command a vehicle: refused in every mode
  client.advertise({ topic: "tandem/velocity_command", encoding: "json", schemaName: "tandem::msg::VelocityCommand" });
}

await new Promise((resolve) => {
  const timer = setInterval(() => {
    const idle = (Date.now() - lastData) / 1000;
    if ((received > 0 && idle > idleExitS && (!stalled || resumed)) || (Date.now() - t0) / 1000 > maxWaitS) {
      clearInterval(timer);
      resolve();
    }
  }, 200);
});
client.close();

// ---- checks
const summary = { received, channels: channels.size, times: times.length, statuses, topics: {} };
for (const [t, l] of byTopic) summary.topics[t] = l.length;
// (reduce, not Math.min(...): a long run's states outnumber the arguments a call may take)
const firstVehicleStep = (byTopic.get("tandem/vehicle_state") ?? []).reduce(
  (m, { value }) => Math.min(m, Number(value.header.step)), Infinity);
if (firstVehicleStep !== Infinity) summary.first_vehicle_step = firstVehicleStep;
if (firstDataMs !== undefined) summary.first_message_unix_ms = firstDataMs;
if (!serverInfo) fail("no serverInfo");
const expectChannels = opt("--expect-channels");
if (expectChannels !== undefined && channels.size !== Number(expectChannels))
  fail(`${channels.size} channels advertised, expected ${expectChannels}: ${[...channels.values()].map((c) => c.channel.topic)}`);
if (received < minMessages) fail(`${received} messages, expected at least ${minMessages}`);
const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));

if (flag("--expect-time")) {
  if (!serverInfo.capabilities.includes("time")) fail("serverInfo lacks the time capability");
  if (times.length < 10) fail(`${times.length} time messages`);
  for (let i = 1; i < times.length; i++) if (times[i] < times[i - 1]) fail(`time message ${i} goes back: ${times[i]} < ${times[i - 1]}`);
  for (const { timestamp, value } of byTopic.get("tandem/vehicle_state") ?? [])
    if (timestamp !== BigInt(value.header.step) * 1000000n) fail(`vehicle_state step ${value.header.step} has timestamp ${timestamp}`);
  const lastT = times[times.length - 1];
  const maxData = (byTopic.get("tandem/vehicle_state") ?? []).reduce((m, x) => (x.timestamp > m ? x.timestamp : m), 0n);
  if (lastT > maxData + 1000000n) fail(`last time ${lastT} is ahead of the data (${maxData})`);
  if (Number(maxData - lastT) > 100e6) fail(`last time ${lastT} lags the data (${maxData}) by more than 100 ms`);
  summary.last_time_ns = String(lastT);
}

if (runDir) {
  const csv = (await readFile(path.join(runDir, "timeseries.csv"), "utf8")).trim().split("\n");
  const cols = csv[0].split(",");
  const col = (name) => {
    const i = cols.indexOf(name);
    if (i < 0) fail(`timeseries.csv has no column ${name}`);
    return i;
  };
  const rows = new Map(csv.slice(1).map((l) => l.split(",")).map((r) => [Math.round(Number(r[0]) * 1000), r]));
  let matched = { payload: 0, v1: 0, v2: 0 };
  const check = (what, p, names, row, step) => {
    names.forEach((c, i) => {
      const want = Number(row[col(c)]);
      if (!near(p[i], want)) fail(`${what} step ${step}: ${c} is ${want} in timeseries.csv, ${p[i]} from the view`);
    });
  };
  for (const { value } of byTopic.get("tandem/payload_state") ?? []) {
    const row = rows.get(Number(value.header.step));
    if (!row) continue;
    check("payload_state", value.p_world_m, ["payload_x_m", "payload_y_m", "payload_z_m"], row, value.header.step);
    matched.payload++;
  }
  for (const { value } of byTopic.get("tandem/vehicle_state") ?? []) {
    const row = rows.get(Number(value.header.step));
    if (!row) continue;
    const v = value.vehicle_id;
    check(`vehicle_state ${v}`, value.p_world_m, [`v${v}_x_m`, `v${v}_y_m`, `v${v}_z_m`], row, value.header.step);
    matched[`v${v}`]++;
  }
  const need = Math.max(10, Math.floor((rows.size - 1) / 10));
  for (const [k, n] of Object.entries(matched)) if (n < need) fail(`${k}: only ${n} messages at steps of timeseries.csv (${rows.size} rows), need ${need}`);
  summary.matched = matched;
}

if (flag("--expect-scene")) {
  const scenes = byTopic.get("tandem/scene") ?? [];
  if (scenes.length < 10) fail(`${scenes.length} scene updates`);
  const states = new Map((byTopic.get("tandem/vehicle_state") ?? []).map(({ value }) => [`${value.vehicle_id}/${value.header.step}`, value]));
  let checked = 0, sawStatic = false, complete = false;
  for (const { timestamp, value } of scenes) {
    const ents = new Map(value.entities.map((e) => [e.id, e]));
    for (const e of value.entities) if (e.frame_id !== "world") fail(`scene entity ${e.id} in frame ${e.frame_id}`);
    if (ents.has("obstacles")) sawStatic = true;
    const need = ["vehicle_1", "vehicle_2", "payload", "cables", "reference"];
    if (!complete && !need.every((n) => ents.has(n))) continue;  // the run's first frames are still on their way
    complete = true;
    for (const n of need) if (!ents.has(n)) fail(`scene at ${timestamp} has no ${n}: ${[...ents.keys()]}`);
    if (ents.has("obstacles")) sawStatic = true;
    if (ents.get("cables").lines.length !== 2) fail(`scene at ${timestamp}: ${ents.get("cables").lines.length} cables`);
    // the vehicle's cube against the vehicle state of the same step, NWU -> ENU: (x, y, z)_enu = (-y, x, z)_nwu
    for (const v of [1, 2]) {
      const ent = ents.get(`vehicle_${v}`);
      const step = BigInt(ent.timestamp.sec) * 1000n + BigInt(ent.timestamp.nsec) / 1000000n;
      if (step * 1000000n > timestamp) fail(`scene at ${timestamp} holds vehicle_${v} of the later step ${step}`);
      const s = states.get(`${v}/${step}`);
      if (!s) continue;
      const p = ent.cubes[0].pose.position;
      if (!near(p.x, -s.p_world_m[1]) || !near(p.y, s.p_world_m[0]) || !near(p.z, s.p_world_m[2]))
        fail(`scene vehicle_${v} at ${p.x},${p.y},${p.z}, state (NWU) ${s.p_world_m}`);
      checked++;
    }
  }
  if (!sawStatic) fail("no scene update carried the obstacles and buildings");
  if (checked < 5) fail(`only ${checked} scene vehicles checked against a vehicle state of the same step`);
  summary.scene_vehicles_checked = checked;
}

if (flag("--expect-drops")) {
  const drops = statuses.filter((s) => s.id === "drops" && /dropped \d+ messages/.test(s.message));
  if (drops.length === 0) fail(`no status about drops; statuses: ${JSON.stringify(statuses)}`);
  summary.drop_status = drops.map((s) => s.message);
}

if (flag("--publish-track")) {
  const refused = (topic) => statuses.some((s) => s.level === 2 && s.message.includes(`'${topic}' refused`));
  if (!refused("tandem/velocity_command")) fail(`a velocity command's advertise was not refused; statuses ${JSON.stringify(statuses)}`);
  if (flag("--expect-refused") && !refused("tandem/obstacle_track"))
    fail(`the obstacle track's advertise was not refused; statuses ${JSON.stringify(statuses)}`);
  summary.refused = statuses.filter((s) => s.level === 2).map((s) => s.message);
}

if (mcapFile) {
  // The file's messages in file order (the streaming reader: chunks in offset order, each
  // chunk's messages as stored), which is the order tandem view sends them in.
  const { McapStreamReader } = await import("@mcap/core");
  const { loadDecompressHandlers } = await import("@mcap/support");
  const s = new McapStreamReader({ decompressHandlers: await loadDecompressHandlers(), validateCrcs: true });
  s.append(await readFile(mcapFile));
  const topicOf = new Map();
  const want = [];
  for (let rec; (rec = s.nextRecord()); ) {
    if (rec.type === "Channel") topicOf.set(rec.id, rec.topic);
    if (rec.type === "Message") want.push([topicOf.get(rec.channelId), rec.logTime, Buffer.from(rec.data).toString("base64")]);
  }
  const got = order.filter(([t]) => topicOf.size === 0 || [...topicOf.values()].includes(t));  // not the derived channels
  if (got.length !== want.length) fail(`${got.length} messages from the view, the file has ${want.length}`);
  for (let i = 0; i < want.length; i++)
    if (got[i][0] !== want[i][0] || got[i][1] !== want[i][1] || got[i][2] !== want[i][2])
      fail(`message ${i}: the view sent ${got[i][0]} at ${got[i][1]}, the file has ${want[i][0]} at ${want[i][1]}` +
        (got[i][2] !== want[i][2] ? " (payloads differ)" : ""));
  summary.mcap_equal = want.length;
}

if (arrivalLatencyNs.length > 0) {
  const s = [...arrivalLatencyNs].sort((x, y) => x - y);
  const q = (f) => s[Math.min(s.length - 1, Math.floor(f * s.length))] / 1e6;
  summary.latency_ms = { n: s.length, p50: q(0.5), p90: q(0.9), p99: q(0.99), max: s[s.length - 1] / 1e6 };
}
if (outFile) await writeFile(outFile, JSON.stringify(summary, (k, v) => (typeof v === "bigint" ? String(v) : v), 1));
console.log(`client OK: ${received} messages on ${channels.size} channels, ${times.length} time messages` +
  (summary.first_vehicle_step !== undefined ? `, vehicle states from step ${summary.first_vehicle_step}` : "") +
  (summary.matched ? `, timeseries rows matched ${JSON.stringify(summary.matched)}` : "") +
  (summary.scene_vehicles_checked ? `, ${summary.scene_vehicles_checked} scene vehicles checked` : "") +
  (summary.mcap_equal ? `, ${summary.mcap_equal} messages equal to the file's` : "") +
  (summary.latency_ms ? `, latency ${JSON.stringify(summary.latency_ms)}` : ""));
process.exit(0);
