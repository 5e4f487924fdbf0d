// usage: node cdr_check.mjs PACKAGE_DIR PEER_JSONL
// The bridge's bytes against @foxglove/rosmsg2-serialization's: for every sample the Cyclone
// peer received (its payload as on the wire, and the values Cyclone decoded from it), the npm
// writer serializes the values with the generated .msg definition; the bytes must be equal.
// The writer ends at the last field, while a DDS payload is padded with zeros to a multiple of 4:
// Cyclone announces the count in the encapsulation options (XTypes 1.3), Fast DDS 2.9 leaves
// them 0. So the wire payload must be the npm bytes, zero-padded to a multiple of 4, with options
// either 0 or that count. The npm reader decodes the wire bytes to the same values.
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import fs from "node:fs";
import { definitions } from "./ros2_defs.mjs";

const [pkgDir, jsonl] = process.argv.slice(2);
const types = { VehicleState: definitions(pkgDir, "VehicleState"), PayloadState: definitions(pkgDir, "PayloadState") };
const writers = Object.fromEntries(Object.entries(types).map(([k, d]) => [k, new MessageWriter(d)]));
const readers = Object.fromEntries(Object.entries(types).map(([k, d]) => [k, new MessageReader(d)]));
const big = new Set(["step", "run_id", "stamp_ns"]);
const revive = (k, v) => (big.has(k) && typeof v === "string" ? BigInt(v) : v);
const hex = (b) => Buffer.from(b).toString("hex");
let n = 0;
const perType = {};
for (const line of fs.readFileSync(jsonl, "utf8").split("\n")) {
  if (!line.trim()) continue;
  const s = JSON.parse(line, revive);
  const type = s.topic.endsWith("/state") ? "VehicleState" : "PayloadState";
  const wire = Buffer.from(s.cdr, "hex");
  const ours = writers[type].writeMessage(s.msg);
  const pad = (4 - (ours.length % 4)) % 4;
  const body = wire.subarray(0, ours.length);
  const fail = (why) => {
    console.error(`FAIL ${s.topic} step ${s.msg.header.step}: ${why}\n wire ${hex(wire)}\n npm  ${hex(ours)}`);
    process.exit(1);
  };
  if (wire.length !== ours.length + pad) fail(`length ${wire.length} (wire) vs ${ours.length} + ${pad} padding (npm)`);
  if (wire.subarray(ours.length).some((b) => b !== 0)) fail("non-zero padding");
  if (wire[2] !== 0 || (wire[3] !== 0 && wire[3] !== pad)) fail(`encapsulation options ${wire[2]} ${wire[3]}`);
  if (body[0] !== ours[0] || body[1] !== ours[1]) fail("encapsulation kind differs");
  if (!body.subarray(4).equals(Buffer.from(ours.subarray(4)))) fail("the CDR bodies differ");
  const back = readers[type].readMessage(wire);
  if (JSON.stringify(back, (k, v) => (typeof v === "bigint" ? v.toString() : ArrayBuffer.isView(v) ? Array.from(v) : v)) !==
      JSON.stringify(s.msg, (k, v) => (typeof v === "bigint" ? v.toString() : v)))
    fail(`the npm reader decodes other values: ${JSON.stringify(back, (k, v) => (typeof v === "bigint" ? String(v) : v))}`);
  perType[type] = (perType[type] ?? 0) + 1;
  ++n;
}
if (n === 0) {
  console.error("FAIL: the peer received no sample");
  process.exit(1);
}
console.log(`cdr_check: ${n} samples byte-equal to @foxglove/rosmsg2-serialization (${JSON.stringify(perType)})`);
