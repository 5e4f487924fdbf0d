// Compares the messages of some topics in two recordings byte for byte, matched by topic,
// instance key and frame step (decoded with each file's schema).
//
//   node compare.mjs REFERENCE.mcap OTHER.mcap --topics a,b [--subset]
// Without --subset both files must hold exactly the same messages on those topics; with it,
// every message of OTHER must equal REFERENCE's at the same (topic, key, step), and REFERENCE
// may hold more (OTHER was recorded by an observer outside the lock-step roster).
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const [refFile, otherFile] = process.argv.slice(2);
const args = process.argv.slice(4);
const topics = args[args.indexOf("--topics") + 1].split(",");
const subset = args.includes("--subset");
const handlers = await loadDecompressHandlers();
const fail = (m) => {
  console.error(`compare: ${m}`);
  process.exit(1);
};

async function load(file) {
  const fh = await open(file, "r");
  const r = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(fh), decompressHandlers: handlers });
  const readers = new Map();
  const out = new Map();
  for await (const m of r.readMessages({ topics })) {
    const ch = r.channelsById.get(m.channelId);
    if (!readers.has(ch.schemaId)) {
      const s = r.schemasById.get(ch.schemaId);
      readers.set(ch.schemaId, new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data))));
    }
    const v = readers.get(ch.schemaId).readMessage(m.data);
    const key = `${ch.topic} key ${v.vehicle_id ?? v.source_id ?? v.component_id ?? "-"} step ${v.header?.step}`;
    if (out.has(key)) fail(`${file}: two messages for ${key}`);
    out.set(key, Buffer.from(m.data).toString("hex"));
  }
  await fh.close();
  return out;
}

const ref = await load(refFile);
const other = await load(otherFile);
if (other.size === 0) fail(`${otherFile}: no messages on ${topics}`);
for (const [k, v] of other) {
  if (!ref.has(k)) fail(`${k}: in ${otherFile}, not in ${refFile}`);
  if (ref.get(k) !== v) fail(`${k}: payloads differ\n  ${ref.get(k)}\n  ${v}`);
}
if (!subset && ref.size !== other.size) fail(`${refFile} holds ${ref.size} messages on ${topics}, ${otherFile} ${other.size}`);
console.log(`OK ${other.size} messages on ${topics} byte-identical` + (subset ? ` (of ${ref.size} in the reference)` : ""));
