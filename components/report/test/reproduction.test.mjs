// The reproduction table's verdicts: each row passes inside its stated tolerance and fails
// outside it, with an explanation where it fails.
import { test } from "node:test";
import assert from "node:assert/strict";
import { reproductionRows, reproductionMarkdown } from "../src/reproduction.mjs";
import { AGREEMENT_TOLERANCE, disagreements } from "../src/fidelity.mjs";

const DEFS = { after_s: 20, task1_settle_s: 10, calm_settle_s: 10, rho_settle_s: 10, share_tolerance: 0.03, wind_step_window_s: 10,
  turn_rate_threshold_rad_s: 0.1, recovery_window_s: 30 };
const vel = (x) => ({ x_m_s: x, y_m_s: 0.1, z_m_s: 0.05, psi_dot_rad_s: 0.02, samples: 100 });
function fidelity(over = {}) {
  return {
    definitions: DEFS,
    distance_band: { band_m: [3, 5], tolerance_m: 0.05, samples: 1000, fraction_inside: 0.97 },
    velocity_tracking_rms: { vehicle_1: { after_settling: vel(0.1), calm: vel(0.01), wind_steps: vel(0.15), turns: vel(0.02) },
      vehicle_2: { after_settling: vel(0.3), calm: vel(0.01), wind_steps: vel(0.15), turns: vel(0.02) } },
    load_share_calm: [{ t_start_s: 0, t_end_s: 190, rho: 0.5, settle_s: 20, gamma1_change_to_settle_rad: 0.02, law_min_settle_s: 2,
      calm_samples: 100, fraction_within_tolerance: 0.9, mean_share_f1: 0.51, mean_error: 0.01, rms_error: 0.02 },
    { t_start_s: 190, t_end_s: 240, rho: 2 / 3, settle_s: 38, gamma1_change_to_settle_rad: -0.3, law_min_settle_s: 30,
      calm_samples: 100, fraction_within_tolerance: 0.2, mean_share_f1: 0.6, mean_error: -0.067, rms_error: 0.07 }],
    wind_recovery: [{ t_wind_stop_s: 120, samples: 1800, payload_xy_rms_m: 0.6 }],
    ...over,
  };
}
function metrics(over = {}) {
  return {
    wind_windows: [{ t_start_s: 37.5, t_end_s: 120, v_world_m_s: [5.5, 0, 0] }],
    static_obstacle: { detections: [{ t_s: 49.9, closest_m: 3.1, t_closest_s: 55, centre_above_m: 1.2 }],
      geometry: { entries: [49.6], radius_m: 3.72, h_m: 3.6 } },
    moving_obstacle: { detections: [{ t_s: 171.0 }], geometry: { entries: [170.2], radius_m: 3.72, h_m: 3.6 } },
    fidelity: fidelity(),
    distance_d_m_after_20_s: { min: 2.9, max: 5.1 },
    distance_band: { band_m: [3, 5], d_range_in_window_m: [2.97, 5.04], max_outside_band_in_window_m: 0.04,
      strict_after_20_s: { samples: 1200, fraction_inside: 0.96, max_outside_m: 0.1 } },
    load_share_in_wind: [{ t_start_s: 0, rho: 0.5, samples: 50, rms_error: 0.05 }, { t_start_s: 190, rho: 2 / 3, samples: 0, rms_error: null }],
    heights: { rho_change_s: 190, z1_minus_z2_after_change_m: 1.1, z1_minus_z2_at_end_m: 1.3, z1_minus_z2_before_change_m: -0.1 },
    wind_effect: { rms_calm_before_m: 0.2, rms_in_wind_m: 0.5, peak_after_removal_m: 0.8,
      recovery_s: 8, recovery_limit_m: 0.3, error_at_100_s_m: 0.7 },
    command_rms_after_settling: [[1, 1, 0.2, 0.1], [1, 1, 0.2, 0.1]],
    ...over,
  };
}
const kinematic = { fidelity: { wind_recovery: [{ t_wind_stop_s: 120, samples: 1800, payload_xy_rms_m: 0.5 }] } };
const byClaim = (rows, text) => {
  const r = rows.find((x) => x.claim.includes(text));
  assert.ok(r, `no row '${text}'`);
  return r;
};

test("rows pass inside and fail outside their tolerance", () => {
  const rows = reproductionRows(metrics(), null, kinematic);
  assert.equal(byClaim(rows, "static obstacle [0, 0, 5] detected").pass, true);
  assert.equal(byClaim(rows, "passed above").pass, true);
  assert.equal(byClaim(rows, "moving obstacle detected (1st)").pass, false);
  assert.match(byClaim(rows, "moving obstacle detected (1st)").note, /unreachable from the printed geometry.*170\.2/);
  assert.equal(byClaim(rows, "where the printed geometry puts them").pass, true);
  assert.equal(byClaim(rows, "d kept in [3, 5] m +/- 5 cm after 20 s").pass, true);
  assert.equal(byClaim(rows, "stricter measure").pass, true);
  assert.equal(byClaim(rows, "follows rho = 0.500").pass, true);
  const late = byClaim(rows, "follows rho = 0.667");
  assert.equal(late.pass, false);
  assert.ok(late.note.length > 0, "a failing row explains itself");
  assert.equal(byClaim(rows, "leading vehicle higher").pass, true);
  assert.equal(byClaim(rows, "vehicle 1: commanded").pass, true);
  assert.equal(byClaim(rows, "vehicle 2: commanded").pass, false);
  assert.equal(byClaim(rows, "recovery after the wind").pass, true); // 0.6 m against 1.5 x 0.5 m
  assert.equal(byClaim(rows, "time to recover").pass, true);
  const slow = byClaim(reproductionRows(metrics({ wind_effect: { ...metrics().wind_effect, recovery_s: 28 } }), null, kinematic), "time to recover");
  assert.equal(slow.pass, false);
  assert.match(slow.note, /only after 28\.0 s/);
  const unjudged = byClaim(reproductionRows(metrics(), null, null), "recovery after the wind");
  assert.equal(unjudged.pass, false);
  assert.match(unjudged.note, /no kinematic run given/);
});

test("a late static detection, a band left, no recovery: each fails", () => {
  const rows = reproductionRows(metrics({
    static_obstacle: { detections: [{ t_s: 53, closest_m: 2, t_closest_s: 56, centre_above_m: -0.5 }], geometry: { entries: [49.6], radius_m: 3.72 } },
    fidelity: fidelity({ distance_band: { band_m: [3, 5], tolerance_m: 0.05, samples: 1000, fraction_inside: 0.8 },
      wind_recovery: [{ t_wind_stop_s: 120, samples: 1800, payload_xy_rms_m: 0.8 }] }),
    distance_band: { band_m: [3, 5], d_range_in_window_m: [2.5, 5.3], max_outside_band_in_window_m: 0.5,
      strict_after_20_s: { samples: 1200, fraction_inside: 0.96, max_outside_m: 1.4 } },
    wind_effect: { rms_calm_before_m: 0.2, rms_in_wind_m: 0.5, peak_after_removal_m: 3, recovery_s: null,
      recovery_limit_m: 0.3, error_at_100_s_m: 0.7 },
  }), null, kinematic);
  for (const claim of ["static obstacle [0, 0, 5] detected", "passed above", "d kept in", "stricter measure", "recovery after", "time to recover"]) {
    const r = byClaim(rows, claim);
    assert.equal(r.pass, false, claim);
    assert.ok(r.note.length > 0, `${claim}: no explanation`);
  }
});

test("the report's figures against a summary.json: equal ones agree, a changed or missing one does not", () => {
  const m = { monitor_samples: 14400, payload_tracking_rms_m: { whole_run: { x: 1, y: 2, z: 3 }, after_20_s: null },
    distance_d_m_after_20_s: { min: 3, max: 5 }, fidelity: fidelity() };
  const summary = { ...structuredClone(m), distance_d_m: { after_20_s: { min: 3, max: 5 }, whole_run: { min: 2, max: 5 } },
    fidelity: { ...fidelity(), buildings: null }, final_digest: "ab" };
  summary.samples = summary.monitor_samples;
  assert.deepEqual(disagreements(summary, m), []);
  const nudged = structuredClone(summary);
  nudged.fidelity.load_share_calm[1].mean_share_f1 += 2 * AGREEMENT_TOLERANCE;
  assert.deepEqual(disagreements(nudged, m), [`fidelity.load_share_calm.1.mean_share_f1: summary ${nudged.fidelity.load_share_calm[1].mean_share_f1}, report 0.6`]);
  const fewer = structuredClone(summary);
  fewer.fidelity.distance_band.samples = 999;
  assert.match(disagreements(fewer, m)[0], /distance_band\.samples: summary 999, report 1000/);
  const nulled = structuredClone(summary);
  nulled.fidelity.wind_recovery[0].payload_xy_rms_m = null;
  assert.match(disagreements(nulled, m)[0], /wind_recovery\.0\.payload_xy_rms_m: summary null, report 0\.6/);
  const old = structuredClone(summary);
  delete old.fidelity;
  assert.match(disagreements(old, m)[0], /^fidelity: summary null, report \{/);
  const extra = structuredClone(summary);
  extra.fidelity.velocity_tracking_rms.vehicle_1.new_window = vel(0.1);
  assert.match(disagreements(extra, m)[0], /new_window: summary .*the report has no such figure/);
});

test("the campaign's knee becomes rows, and the markdown counts the passes", () => {
  const point = (payload_kg, wind_km_h, rms_m) => ({ parameters: { payload_kg, wind_km_h }, completed: true, measures: { rms_m } });
  const campaign = { campaign: "wind-sweep", points: [point(1.5, 0, 1.9), point(1.5, 60, 40.2), point(3, 0, 1.5), point(3, 60, 2.1)],
    knee: { along: "wind_km_h", measure: "rms_m", factor: 2, series: [
      { label: "1.5 kg", grid: { payload_kg: 1.5 }, at: 20.4, reference_value: 1.9, note: "between 20 and 25" },
      { label: "3 kg", grid: { payload_kg: 3 }, at: null, reference_value: 1.5, note: "stays below" }] } };
  const rows = reproductionRows(metrics(), campaign);
  assert.equal(byClaim(rows, "knee of the tracking RMS, 1.5 kg").pass, false);
  assert.equal(byClaim(rows, "knee of the tracking RMS, 3 kg").pass, true);
  assert.match(byClaim(rows, "knee of the tracking RMS, 1.5 kg").note, /40\.2 m at 60 km\/h/);
  const md = reproductionMarkdown(rows, { command: "tandem report x", recording: "x", scenario: "s", duration_s: 240, config_hash: "ab" });
  assert.match(md, new RegExp(`${rows.filter((r) => r.pass).length} of ${rows.length} rows pass`));
  assert.equal(md.split("\n").filter((l) => l.startsWith("| ") && !l.startsWith("| claim")).length, rows.length);
});
