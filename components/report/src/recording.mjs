// Opens a tandem recording (run.mcap) with the official MCAP readers and decodes its channels
// with the omgidl schemas stored in the file itself: the report knows topic names and field
// names (idl/tandem_msgs.idl), never byte layouts, and links nothing of the simulation.
//
// Every failure is a RecordingError whose message names the file and what is wrong with it:
// not an MCAP file, truncated or unfinished (no summary), corrupt (CRC, bad record), foreign
// (an MCAP file that is not a tandem recording), or a message that does not decode.
import { open, stat } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

export class RecordingError extends Error {}

const MAGIC = [0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]; // \x89MCAP0\r\n
// A tandem recording carries the run's configuration; without it, it is not one of ours.
export const RUN_CONFIG_TOPIC = "tandem/run_config";

function hex(bytes) {
  return Array.from(bytes, (b) => b.toString(16).padStart(2, "0")).join(" ");
}

async function readAt(fh, offset, length) {
  const buf = Buffer.alloc(length);
  const { bytesRead } = await fh.read(buf, 0, length, offset);
  return buf.subarray(0, bytesRead);
}

/// Opens and checks the file; returns { path, reader, channels: Map topic -> channel, decode }.
export async function openRecording(path) {
  let size;
  try {
    size = (await stat(path)).size;
  } catch (e) {
    throw new RecordingError(`${path}: cannot open: ${e.code ?? e.message}`);
  }
  const fh = await open(path, "r");
  try {
    const head = await readAt(fh, 0, 8);
    if (head.length < 8 || MAGIC.some((b, i) => head[i] !== b)) {
      throw new RecordingError(
        `${path}: not an MCAP file (it starts with ${hex(head) || "nothing"}; an MCAP file starts with ${hex(MAGIC)})`,
      );
    }
    const tail = await readAt(fh, Math.max(0, size - 8), 8);
    if (size < 8 + 29 + 8 || MAGIC.some((b, i) => tail[i] !== b)) {
      throw new RecordingError(
        `${path}: truncated or unfinished MCAP file (${size} bytes, no footer and closing magic at the end); ` +
          `a recording cut short by a crash can be finalized with 'tandem recover'`,
      );
    }
    let reader;
    try {
      reader = await McapIndexedReader.Initialize({
        readable: new FileHandleReadable(fh),
        decompressHandlers: await loadDecompressHandlers(),
      });
    } catch (e) {
      throw new RecordingError(`${path}: corrupt MCAP file: ${e.message}`);
    }
    const channels = new Map();
    for (const ch of reader.channelsById.values()) channels.set(ch.topic, ch);
    if (!channels.has(RUN_CONFIG_TOPIC)) {
      const topics = [...channels.keys()].slice(0, 5).join(", ");
      throw new RecordingError(
        `${path}: an MCAP file, but not a tandem recording: it has no channel ${RUN_CONFIG_TOPIC} ` +
          `(its ${channels.size} channels: ${topics || "none"}${channels.size > 5 ? ", ..." : ""})`,
      );
    }
    const decoders = new Map(); // schema id -> MessageReader
    const decoderFor = (ch) => {
      let d = decoders.get(ch.schemaId);
      if (d) return d;
      const schema = reader.schemasById.get(ch.schemaId);
      if (!schema) throw new RecordingError(`${path}: channel ${ch.topic} has no schema (schema id ${ch.schemaId})`);
      if (schema.encoding !== "omgidl" || ch.messageEncoding !== "cdr") {
        throw new RecordingError(
          `${path}: channel ${ch.topic}: schema encoding '${schema.encoding}', message encoding ` +
            `'${ch.messageEncoding}'; a tandem recording has omgidl schemas and cdr messages`,
        );
      }
      try {
        d = new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data)));
      } catch (e) {
        throw new RecordingError(`${path}: schema ${schema.name} of channel ${ch.topic} does not parse: ${e.message}`);
      }
      decoders.set(ch.schemaId, d);
      return d;
    };
    for (const ch of channels.values()) decoderFor(ch);

    /// Calls fn(topic, message, logTime) for every message of the given topics, in log-time
    /// order; topics absent from the file are skipped (the caller checks what it needs).
    const forEach = async (topics, fn) => {
      const ids = topics.filter((t) => channels.has(t)).map((t) => channels.get(t).id);
      if (ids.length === 0) return;
      const byId = new Map([...channels.values()].map((c) => [c.id, c]));
      let n = 0;
      try {
        for await (const m of reader.readMessages({ topics: topics.filter((t) => channels.has(t)) })) {
          const ch = byId.get(m.channelId);
          let msg;
          try {
            msg = decoderFor(ch).readMessage(m.data);
          } catch (e) {
            throw new RecordingError(
              `${path}: message ${m.sequence} of channel ${ch.topic} (log time ${m.logTime} ns) does not decode ` +
                `with schema ${reader.schemasById.get(ch.schemaId).name}: ${e.message}`,
            );
          }
          fn(ch.topic, msg, m.logTime);
          ++n;
        }
      } catch (e) {
        if (e instanceof RecordingError) throw e;
        throw new RecordingError(`${path}: corrupt MCAP file after ${n} messages: ${e.message}`);
      }
    };
    return { path, size, reader, channels, forEach, close: () => fh.close() };
  } catch (e) {
    await fh.close();
    throw e;
  }
}

/// The recorder's "recording" metadata record (deployment, vendor, mode, ...) as a plain
/// object; {} when the file has none.
export async function readRecordingMetadata(rec) {
  try {
    for await (const m of rec.reader.readMetadata({ name: "recording" })) return Object.fromEntries(m.metadata);
  } catch (e) {
    throw new RecordingError(`${rec.path}: corrupt metadata record: ${e.message}`);
  }
  return {};
}

/// The run's effective configuration (the scenario as every component read it), from the
/// RunConfig sample.
export async function readRunConfig(rec) {
  let rc;
  await rec.forEach([RUN_CONFIG_TOPIC], (_t, m) => {
    rc ??= m;
  });
  if (!rc) throw new RecordingError(`${rec.path}: channel ${RUN_CONFIG_TOPIC} holds no message`);
  try {
    return { runConfig: rc, config: JSON.parse(rc.config_json) };
  } catch (e) {
    throw new RecordingError(`${rec.path}: ${RUN_CONFIG_TOPIC}: config_json is not JSON: ${e.message}`);
  }
}
