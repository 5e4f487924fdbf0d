// Decodes a golden file written by tests/recorder/golden_writer with the official readers and
// compares every decoded field with the expected values beside it (FILE.json): the schema
// texts of every topic type parse, MessageReader constructs for each, and the neutral XCDR1
// encoder's bytes decode to exactly the values that were encoded.
//
//   node golden.mjs golden-zstd.mcap
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const file = process.argv[2];
const expected = JSON.parse(await readFile(file.replace(/\.mcap$/, ".json"), "utf8"));
const fh = await open(file, "r");
const r = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(fh), decompressHandlers: await loadDecompressHandlers() });
const readers = new Map();
for (const s of r.schemasById.values()) readers.set(s.id, new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data))));

const fail = (msg) => {
  console.error(`golden: ${file}: ${msg}`);
  process.exit(1);
};
const same = (want, got, where) => {
  if (Array.isArray(want)) {
    if (got == null || got.length !== want.length) fail(`${where}: length ${got?.length} != ${want.length}`);
    want.forEach((w, i) => same(w, got[i], `${where}[${i}]`));
  } else if (want !== null && typeof want === "object") {
    for (const k of Object.keys(want)) same(want[k], got?.[k], `${where}.${k}`);
    for (const k of Object.keys(got)) if (!(k in want)) fail(`${where}: unexpected field ${k}`);
  } else if (typeof want === "string" && typeof got === "bigint") {
    if (String(got) !== want) fail(`${where}: ${got} != ${want}`);
  } else if (typeof want === "string" && typeof got === "number") {
    if (!Object.is(Number(want), got)) fail(`${where}: ${got} != ${want}`);
  } else if (!Object.is(want, got)) {
    fail(`${where}: ${JSON.stringify(got)} != ${JSON.stringify(want)}`);
  }
};
let i = 0;
for await (const m of r.readMessages()) {
  const e = expected[i];
  const ch = r.channelsById.get(m.channelId);
  if (!e || ch.topic !== e.topic || String(m.logTime) !== e.log_time) fail(`message ${i}: ${ch.topic} at ${m.logTime}, expected ${e?.topic}`);
  same(e.value, readers.get(ch.schemaId).readMessage(m.data), `${e.topic}#${i}`);
  i++;
}
if (i !== expected.length) fail(`${i} messages, expected ${expected.length}`);
await fh.close();
console.log(`OK ${i} messages of ${r.schemasById.size} types decoded equal to the encoded values`);
