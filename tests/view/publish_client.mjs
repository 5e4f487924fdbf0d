// A client of `tandem view` that publishes (Foxglove's own @foxglove/ws-protocol client over `ws`):
//
//   node publish_client.mjs URL [options]
//     --expect-refused   publishing is off: the obstacle track's advertise must be refused; leave
//     --source-id S      the tracks' source (default 7)
//     --for-s T          publish for T seconds (default 16)
//     --out FILE         write a summary (JSON)
//
// Always: a velocity command's advertise must be refused with a status error (in every mode).
// With publishing on, it first sends three malformed messages on its tandem/obstacle_track channel
// (not JSON; a p_world_m of 2 numbers; an unknown key "colour"), each of which must be answered
// by a status error naming what is wrong (those name source 9, which the scenario does not
// declare: had one reached the run, the run would count it as undeclared_source). Then, at 20 Hz,
// the track of tests/integration/external_client.sh: source S, track 1, from (6, 12, 4) to
// (6, 4, 4) during the first 6 s, then still, each valid for 0.5 s and stamped on arrival.
// Exit 0 = every check passed; a failure prints the reason and exits 1.
import { writeFile } from "node:fs/promises";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { flag, opt, url } from "./cli.mjs";
const { FoxgloveClient } = wsProtocol;

const sourceId = Number(opt("--source-id", "7"));
const forS = Number(opt("--for-s", "16"));
const outFile = opt("--out");
const fail = (msg) => {
  console.error(`publish_client: ${msg}`);
  process.exit(1);
};
if (!url) fail("usage: node publish_client.mjs ws://127.0.0.1:PORT [options]");

const statuses = [];
let serverInfo;
const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
client.on("error", (e) => fail(`connection error: ${e?.message ?? e}`));
client.on("serverInfo", (i) => (serverInfo = i));
client.on("status", (s) => statuses.push(s));
const opened = new Promise((resolve) => client.on("open", resolve));
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const errors = () => statuses.filter((s) => s.level === 2).map((s) => s.message);
const waitFor = async (what, pred, s = 10) => {
  for (const t0 = Date.now(); !pred(); await sleep(20)) if (Date.now() - t0 > s * 1000) fail(`${what}; status errors: ${JSON.stringify(errors())}`);
};
const refused = (topic) => errors().some((m) => m.includes(`'${topic}' refused`));

await opened;
await waitFor("no serverInfo", () => serverInfo !== undefined);
const summary = { capabilities: serverInfo.capabilities };
// A viewer must never command a vehicle.
client.advertise({ topic: "tandem/velocity_command", encoding: "json", schemaName: "tandem::msg::VelocityCommand" });
await waitFor("a velocity command's advertise was not refused", () => refused("tandem/velocity_command"));
const ch = client.advertise({ topic: "tandem/obstacle_track", encoding: "json", schemaName: "tandem::msg::ObstacleTrack" });
if (flag("--expect-refused")) {
  await waitFor("the obstacle track's advertise was not refused", () => refused("tandem/obstacle_track"));
  summary.refused = errors();
} else {
  if (!serverInfo.capabilities.includes("clientPublish")) fail(`no clientPublish capability: ${serverInfo.capabilities}`);
  const enc = new TextEncoder();
  const send = (obj) => client.sendMessage(ch, enc.encode(typeof obj === "string" ? obj : JSON.stringify(obj)));
  const bad = [
    ["{source_id: 9", "invalid JSON"],
    [{ source_id: 9, track_id: 1, p_world_m: [6, 12] }, "p_world_m"],
    [{ source_id: 9, track_id: 1, p_world_m: [6, 12, 4], colour: "red" }, "colour"],
  ];
  for (const [m] of bad) send(m);
  for (const [, word] of bad)
    await waitFor(`no status error naming '${word}'`, () => errors().some((m) => m.includes("message") && m.includes(word)));
  summary.malformed = errors().slice(1, 4);
  // The refusal must come before any publishing is accepted: the advertise itself was not refused.
  if (refused("tandem/obstacle_track")) fail(`the obstacle track's advertise was refused: ${JSON.stringify(errors())}`);
  const t0 = Date.now();
  let sent = 0;
  for (let t = 0; t <= forS; t = (Date.now() - t0) / 1000) {
    const moving = t < 6;
    send({ source_id: sourceId, track_id: 1, p_world_m: [6, moving ? 12 - (4 / 3) * t : 4, 4],
      v_world_m_s: [0, moving ? -4 / 3 : 0, 0], extent_m: [0, 0, 0], valid_s: 0.5 });
    sent++;
    await sleep(50);
  }
  summary.sent = sent;
  await sleep(300);
  const later = errors().length - 3 - 1;  // the velocity command's and the three malformed messages'
  if (later > 0) fail(`good tracks were refused: ${JSON.stringify(errors().slice(4))}`);
}
if (outFile) await writeFile(outFile, JSON.stringify(summary, null, 1));
console.log(`publish_client OK: ${JSON.stringify(summary)}`);
client.close();
process.exit(0);
