// Writes small synthetic tandem recordings for the reader's tests, with the official MCAP
// writer and the project's own IDL (idl/tandem_msgs.idl) as the schema text: the same kind of
// file the recorder writes, with analytic motion instead of a simulation. The real-recording
// tests (tests/report/) use a recorded run.
import { open, readFile } from "node:fs/promises";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { McapWriter } from "@mcap/core";
import { FileHandleWritable } from "@mcap/nodejs";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageWriter } from "@foxglove/omgidl-serialization";

const here = dirname(fileURLToPath(import.meta.url));
export const IDL_PATH = join(here, "../../../idl/tandem_msgs.idl");

/// Writes `path`: `seconds` of a formation moving along x at 1 m/s, with the topics the report
/// reads. `topics` limits which channels are written (a foreign file has none of ours).
export async function writeFixture(path, { seconds = 3, topics = null, config = {} } = {}) {
  const idl = (await readFile(IDL_PATH, "utf8")).split("\n").filter((l) => !l.trim().startsWith("#")).join("\n");
  const defs = parseIDL(idl);
  const fh = await open(path, "w");
  const w = new McapWriter({ writable: new FileHandleWritable(fh), useStatistics: true, useSummaryOffsets: true, useChunks: true, chunkSize: 64 * 1024 });
  await w.start({ profile: "", library: "tandem-report-test-fixture" });
  const channels = {};
  const want = (t) => !topics || topics.includes(t);
  const add = async (topic, type) => {
    if (!want(topic)) return;
    const schemaId = await w.registerSchema({ name: type, encoding: "omgidl", data: new TextEncoder().encode(idl) });
    channels[topic] = { id: await w.registerChannel({ topic, schemaId, messageEncoding: "cdr", metadata: new Map() }),
      writer: new MessageWriter(type, defs), seq: 0 };
  };
  await add("tandem/run_config", "tandem::msg::RunConfig");
  await add("tandem/vehicle_state", "tandem::msg::VehicleState");
  await add("tandem/payload_state", "tandem::msg::PayloadState");
  await add("tandem/load_force", "tandem::msg::LoadForce");
  await add("tandem/reference", "tandem::msg::Reference");
  await add("tandem/formation_telemetry", "tandem::msg::FormationTelemetry");
  await add("tandem/velocity_command", "tandem::msg::VelocityCommand");
  await add("tandem/obstacle_tracks", "tandem::msg::ObstacleTrackSet");
  await add("other/topic", "tandem::msg::Vec3");
  const put = async (topic, step, msg) => {
    const ch = channels[topic];
    if (!ch) return;
    const t = BigInt(1_700_000_000_000_000_000n) + BigInt(step) * 1_000_000n;
    await w.addMessage({ channelId: ch.id, sequence: ch.seq++, logTime: t, publishTime: t, data: ch.writer.writeMessage(msg) });
  };
  const hdr = (step) => ({ producer_id: 1, step: BigInt(step), run_id: 7n, stamp_ns: BigInt(step) * 1_000_000n });
  const cfg = { name: "fixture", duration_s: seconds, wind: { windows: [{ t_start_s: 1, t_end_s: 2, v_world_m_s: [5.5, 0, 0] }] },
    rho_schedule: [{ t_s: 0, rho: 0.5 }, { t_s: seconds / 2, rho: 2 / 3 }],
    obstacles: [{ static_points: [{ p_world_m: [1, 0, 5] }], circles: [] }],
    controller: { task2_distance: { d_min_m: 3, d_max_m: 5 }, task1_obstacles: { a_x: 2, n: 2, varsigma: 0.001 } }, ...config };
  await put("tandem/run_config", 0, { header: hdr(0), scenario: "fixture", mode: "lockstep", config_hash: 42n, roster: [],
    config_json: JSON.stringify(cfg) });
  const v3 = (x, y, z) => [x, y, z];
  for (let k = 0; k <= seconds * 1000; k += 1) {
    const t = k / 1000, x = t;
    for (const id of [1, 2]) {
      await put("tandem/vehicle_state", k, { vehicle_id: id, header: hdr(k), p_world_m: v3(x + (id === 1 ? 2 : -2), 0, 4),
        v_world_m_s: v3(1, 0, 0), q_world_body: [1, 0, 0, 0], omega_body_rad_s: v3(0, 0, 0), psi_rad: 0.01 * t,
        p_joint_world_m: v3(x + (id === 1 ? 2 : -2), 0, 3.8), v_joint_world_m_s: v3(1, 0, 0), rotor_speed_rad_s: 160,
        servo_cmd: [0, 0, 0, 0, 0] });
    }
    for (const id of [1, 2]) // f1 / (f1 + f2) = 0.48
      await put("tandem/load_force", k, { vehicle_id: id, header: hdr(k), f_world_n: v3(0, 0, id === 1 ? 9.6 : 10.4), norm_n: id === 1 ? 9.6 : 10.4 });
    await put("tandem/payload_state", k, { header: hdr(k), p_world_m: v3(x, 0, 0.5), v_world_m_s: v3(1, 0, 0), on_ground: false });
    if (k % 17 === 0 || k % 50 === 0) { // about 60 Hz
      const j = Math.floor(k / 16.667);
      await put("tandem/reference", k, { header: hdr(k), p_m: v3(x, 0, 0.5 + 0.1), v_m_s: v3(1, 0, 0), a_m_s2: v3(0, 0, 0),
        j_m_s3: v3(0, 0, 0), rho: t < seconds / 2 ? 0.5 : 2 / 3 });
      await put("tandem/formation_telemetry", k, { header: hdr(k), sample: BigInt(j), potential_V: t > 1 && t < 1.5 ? 0.01 : 0,
        active_obstacles: t > 1 && t < 1.5 ? 1 : 0, e_distance_m: 0, e_gamma1_rate_rad_s: 0, e_altitude_m: 0.1, e_xy_m: [0, 0],
        e_gamma2_rad: 0, e_psi_rad: [0, 0], f_filtered_n: [10, 10], d_m: 4, gamma1_rad: 0, gamma2_rad: Math.PI, alpha_rad: 0,
        h_m: 3.5, conflict_norm: [0, 0, 0, 0, 0, 0], flags: 0, tracks_used: 0, tracks_rejected: [0n, 0n, 0n, 0n, 0n],
        ticks_inputs_missing: 0n });
      for (const id of [1, 2])
        await put("tandem/velocity_command", k, { vehicle_id: id, header: hdr(k), v_world_m_s: v3(1, 0, 0), psi_dot_rad_s: 0.01,
          valid_from_step: BigInt(k + 1), sample: BigInt(j) });
      await put("tandem/obstacle_tracks", k, { source_id: 1, header: hdr(k), tracks: [{ source_id: 1, track_id: 1,
        p_world_m: { x: 1, y: 0, z: 5 }, v_world_m_s: { x: 0, y: 0, z: 0 }, extent_m: { x: 0, y: 0, z: 0 }, stamp_ns: BigInt(k) * 1_000_000n,
        valid_from_ns: 0n, valid_until_ns: 10n ** 15n, varsigma: 0, source: "scripted" }] });
    }
    await put("other/topic", k, { x: 1, y: 2, z: 3 });
  }
  await w.end();
  await fh.close();
}
