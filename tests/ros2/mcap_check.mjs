// usage: node mcap_check.mjs FILE.mcap PACKAGE_DIR
// A `tandem record --ros2` file as a ROS 2 tool reads it: @mcap/core's indexed reader (with
// @mcap/support's zstd and lz4); every
// schema is ros2msg, named tandem_msgs/msg/X, and its text equals the definition built from the
// generated .msg files; every channel has a ROS 2 name (/tandem/...) and cdr messages; every
// message decodes with @foxglove/rosmsg2-serialization's reader from the schema's own text.
// Prints "rt-topic step x y z" (p_world_m) per message of the vehicle and payload states, for
// the comparison with the run's timeseries.csv.
import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import fs from "node:fs/promises";
import { definitionText } from "./ros2_defs.mjs";

const [file, pkgDir] = process.argv.slice(2);
const handle = await fs.open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => {
    const buf = Buffer.alloc(Number(length));
    await handle.read(buf, 0, Number(length), Number(offset));
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: await loadDecompressHandlers() });
const fail = (why) => {
  console.error(`FAIL: ${why}`);
  process.exit(1);
};
const readers = new Map();
for (const [id, s] of reader.schemasById) {
  if (s.encoding !== "ros2msg") fail(`schema ${s.name}: encoding ${s.encoding}`);
  const m = /^tandem_msgs\/msg\/(\w+)$/.exec(s.name);
  if (!m) fail(`schema name ${s.name}`);
  const text = new TextDecoder().decode(s.data);
  const strip = (t) => t.split("\n").map((l) => l.split("#")[0].trimEnd()).filter((l) => l).join("\n");
  if (strip(text) !== strip(definitionText(pkgDir, m[1]))) fail(`schema ${s.name}: text differs from the .msg files'`);
  readers.set(id, new MessageReader(parse(text, { ros2: true })));
}
for (const [, c] of reader.channelsById) {
  if (!/^\/tandem\/[a-z0-9_/]+$/.test(c.topic)) fail(`channel ${c.topic}: no ROS 2 name`);
  if (c.messageEncoding !== "cdr") fail(`channel ${c.topic}: encoding ${c.messageEncoding}`);
}
let n = 0;
const out = [];
for await (const msg of reader.readMessages()) {
  const c = reader.channelsById.get(msg.channelId);
  const v = readers.get(c.schemaId).readMessage(msg.data);
  const key = /vehicle_(\d+)/.exec(c.topic);
  if (key && v.vehicle_id !== Number(key[1])) fail(`${c.topic}: vehicle_id ${v.vehicle_id}`);
  if (v.p_world_m && v.header) out.push(`rt${c.topic} ${v.header.step} ${v.p_world_m.join(" ")}`);
  ++n;
}
if (n === 0) fail("no messages");
console.log(out.join("\n"));
console.error(`mcap_check: ${n} messages on ${reader.channelsById.size} ROS 2 channels decode with their ros2msg schemas`);
