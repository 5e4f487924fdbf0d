// The reader on files that are not good recordings: each gives a RecordingError naming the
// file and what is wrong; and a good synthetic recording yields the series and metrics.
import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdtemp, readFile, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { openRecording, readRunConfig, RecordingError } from "../src/recording.mjs";
import { readSeries, computeMetrics } from "../src/analysis.mjs";
import { writeFixture } from "./fixture.mjs";

const dir = await mkdtemp(join(tmpdir(), "tandem-report-test-"));
const good = join(dir, "good.mcap");
await writeFixture(good, { seconds: 3 });
test.after(() => rm(dir, { recursive: true, force: true }));

async function readAll(path) {
  const rec = await openRecording(path);
  try {
    const { config } = await readRunConfig(rec);
    return await readSeries(rec, config);
  } finally {
    await rec.close();
  }
}

async function expectError(path, pattern) {
  await assert.rejects(readAll(path), (e) => {
    assert.ok(e instanceof RecordingError, `not a RecordingError: ${e.stack}`);
    assert.ok(e.message.startsWith(path + ":"), `does not name the file: ${e.message}`);
    assert.match(e.message, pattern);
    return true;
  });
}

test("a good recording gives the series and metrics", async () => {
  const s = await readAll(good);
  assert.equal(s.vehicles[0].length, 301); // 100 Hz over 3 s
  assert.equal(s.payload.length, 301);
  assert.ok(s.telemetry.length > 150);
  const m = computeMetrics(s, { definitions: { after_s: 0.5 } });
  assert.equal(m.detections.length, 1);
  assert.ok(Math.abs(m.detections[0].t_s - 1.0) < 0.05, `detection at ${m.detections[0].t_s}`);
  assert.equal(m.detections[0].track, "1/1");
  // The monitor's samples: steps floor(j * 1000 / 60) + 1 up to 3000.
  assert.equal(m.monitor_samples, 180);
  const near = (a, b, what) => assert.ok(Math.abs(a - b) < 1e-12, `${what}: ${a}, expected ${b}`);
  near(m.payload_tracking_rms_m.whole_run.z, 0.1, "payload z RMS");
  // x: the reference frame held is the newest at or before the sample, up to 17 ms old at 1 m/s.
  assert.ok(m.payload_tracking_rms_m.whole_run.x > 0 && m.payload_tracking_rms_m.whole_run.x < 0.017);
  const fid = m.fidelity;
  // d = 4 m; band samples from 0.5 s until the task-1 episode starts after 1 s (steps 501 .. 1001; its
  // 10 s settling outlasts the run).
  assert.equal(fid.distance_band.fraction_inside, 1);
  assert.equal(fid.distance_band.samples, 31);
  // Calm air: those but the last (the wind starts at 1 s); the share 9.6 / (9.6 + 10.4) is within
  // 0.03 of rho = 0.5, so the phase settles at its first calm-air sample (t = 0.501 s).
  assert.equal(fid.load_share_calm[0].calm_samples, 30);
  near(fid.load_share_calm[0].mean_error, -0.02, "calm share error");
  near(fid.load_share_calm[0].settle_s, 0.501, "settling time");
  assert.equal(fid.load_share_calm[0].law_min_settle_s, null, "no k_gamma1_1 in the fixture's configuration");
  // After the rho change to 2/3 the share (0.48) never comes within 0.03: no settling, no figure.
  assert.equal(fid.load_share_calm[1].settle_s, null);
  assert.equal(fid.load_share_calm[1].mean_share_f1, null, "never settled: null, not 0");
  // The wind stops at 2 s: the 30 s after are cut by the run's end at 3 s.
  assert.equal(fid.wind_recovery.length, 1);
  assert.equal(fid.wind_recovery[0].samples, 60);
  assert.ok(fid.wind_recovery[0].payload_xy_rms_m < 0.017, "recovery x-y RMS: the reference's age only");
  // The vehicles fly the commanded velocity; the commanded heading rate 0.01 rad/s is not flown.
  const v = fid.velocity_tracking_rms.vehicle_1.after_settling;
  for (const a of ["x_m_s", "y_m_s", "z_m_s"]) near(v[a], 0, a);
  near(v.psi_dot_rad_s, 0.01, "psi_dot RMS");
  assert.ok(fid.velocity_tracking_rms.vehicle_1.wind_steps.samples > 0);
  // The defaults: nothing after 20 s in a 3 s run, so null.
  const d = computeMetrics(s);
  assert.equal(d.payload_tracking_rms_m.after_20_s, null);
  assert.equal(d.fidelity.distance_band.fraction_inside, null);
});

test("a missing file", async () => {
  await expectError(join(dir, "nothing.mcap"), /cannot open: ENOENT/);
});

test("a file that is not MCAP", async () => {
  const p = join(dir, "text.mcap");
  await writeFile(p, "t_s,ref_x_m\n0,1\n".repeat(10));
  await expectError(p, /not an MCAP file \(it starts with 74 5f 73/);
});

test("a truncated recording", async () => {
  const bytes = await readFile(good);
  for (const keep of [9, 1000, Math.floor(bytes.length / 2), bytes.length - 1]) {
    const p = join(dir, `cut-${keep}.mcap`);
    await writeFile(p, bytes.subarray(0, keep));
    await expectError(p, /truncated or unfinished MCAP file/);
  }
});

test("a corrupt recording (bytes flipped inside a chunk and in the summary)", async () => {
  const bytes = await readFile(good);
  for (const at of [200, Math.floor(bytes.length / 3), bytes.length - 200]) {
    const bad = Buffer.from(bytes);
    for (let i = 0; i < 16; ++i) bad[at + i] ^= 0x5a;
    const p = join(dir, `bad-${at}.mcap`);
    await writeFile(p, bad);
    await expectError(p, /corrupt MCAP file|does not decode|not a tandem recording|has no schema/);
  }
});

test("a foreign MCAP file (no tandem channels)", async () => {
  const p = join(dir, "foreign.mcap");
  await writeFixture(p, { seconds: 0.1, topics: ["other/topic"] });
  await expectError(p, /an MCAP file, but not a tandem recording: it has no channel tandem\/run_config \(its 1 channels: other\/topic\)/);
});

test("a tandem recording without the topics the report needs", async () => {
  const p = join(dir, "partial.mcap");
  await writeFixture(p, { seconds: 0.1, topics: ["tandem/run_config", "tandem/vehicle_state"] });
  await expectError(p, /without tandem\/payload_state, tandem\/reference, tandem\/formation_telemetry, tandem\/velocity_command/);
});
