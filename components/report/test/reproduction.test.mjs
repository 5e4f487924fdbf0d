// The reproduction table's verdicts: each row passes inside its stated tolerance and fails
// outside it, with an explanation where it fails.
import { test } from "node:test";
import assert from "node:assert/strict";
import { reproductionRows, reproductionMarkdown } from "../src/reproduction.mjs";

function metrics(over = {}) {
  return {
    wind_windows: [{ t_start_s: 37.5, t_end_s: 120, v_world_m_s: [5.5, 0, 0] }],
    static_obstacle: { detections: [{ t_s: 49.9, closest_m: 3.1, t_closest_s: 55, centre_above_m: 1.2 }],
      geometry: { entries: [49.6], radius_m: 3.72, h_m: 3.6 } },
    moving_obstacle: { detections: [{ t_s: 171.0 }], geometry: { entries: [170.2], radius_m: 3.72, h_m: 3.6 } },
    distance_band: { band_m: [3, 5], first_spread_s: 5, fraction_inside: 0.97, fraction_inside_task1_inactive: 0.99,
      max_outside_m: 0.1, max_outside_task1_inactive_m: 0.02, d_range_m: [2.9, 5.1] },
    load_share: [{ t_start_s: 0, t_end_s: 190, rho: 0.5, calm_mean_share: 0.51, calm_samples: 100, calm_rms_share_error: 0.02,
      wind_rms_share_error: 0.05 }, { t_start_s: 190, t_end_s: 240, rho: 2 / 3, calm_mean_share: 0.6, calm_samples: 100,
      calm_rms_share_error: 0.07, wind_rms_share_error: null }],
    heights: { rho_change_s: 190, z1_minus_z2_after_change_m: 1.1, z1_minus_z2_at_end_m: 1.3, z1_minus_z2_before_change_m: -0.1 },
    wind_effect: { rms_calm_before_m: 0.2, rms_in_wind_m: 0.5, rms_after_removal_m: 0.2, peak_after_removal_m: 0.8,
      recovery_s: 8, recovery_limit_m: 0.3, error_at_100_s_m: 0.7 },
    velocity_tracking: [{ vehicle: 1, rms_error_m_s: [0.1, 0.1, 0.05], rms_error_psi_dot_rad_s: 0.02, rms_command_m_s: [1, 1, 0.2] },
      { vehicle: 2, rms_error_m_s: [0.3, 0.1, 0.05], rms_error_psi_dot_rad_s: 0.02, rms_command_m_s: [1, 1, 0.2] }],
    ...over,
  };
}
const byClaim = (rows, text) => {
  const r = rows.find((x) => x.claim.includes(text));
  assert.ok(r, `no row '${text}'`);
  return r;
};

test("rows pass inside and fail outside their tolerance", () => {
  const rows = reproductionRows(metrics(), null);
  assert.equal(byClaim(rows, "static obstacle [0, 0, 5] detected").pass, true);
  assert.equal(byClaim(rows, "passed above").pass, true);
  assert.equal(byClaim(rows, "moving obstacle detected (1st)").pass, false);
  assert.match(byClaim(rows, "moving obstacle detected (1st)").note, /unreachable from the printed geometry.*170\.2/);
  assert.equal(byClaim(rows, "where the printed geometry puts them").pass, true);
  assert.equal(byClaim(rows, "d kept in [3, 5] m").pass, true);
  assert.equal(byClaim(rows, "follows rho = 0.500").pass, true);
  const late = byClaim(rows, "follows rho = 0.667");
  assert.equal(late.pass, false);
  assert.ok(late.note.length > 0, "a failing row explains itself");
  assert.equal(byClaim(rows, "leading vehicle higher").pass, true);
  assert.equal(byClaim(rows, "vehicle 1: commanded").pass, true);
  assert.equal(byClaim(rows, "vehicle 2: commanded").pass, false);
  assert.equal(byClaim(rows, "recovery after the wind").pass, true);
  const slow = byClaim(reproductionRows(metrics({ wind_effect: { ...metrics().wind_effect, recovery_s: 28 } }), null), "recovery after");
  assert.equal(slow.pass, false);
  assert.match(slow.note, /only after 28\.0 s/);
});

test("a late static detection, a band left, no recovery: each fails", () => {
  const rows = reproductionRows(metrics({
    static_obstacle: { detections: [{ t_s: 53, closest_m: 2, t_closest_s: 56, centre_above_m: -0.5 }], geometry: { entries: [49.6], radius_m: 3.72 } },
    distance_band: { band_m: [3, 5], first_spread_s: 5, fraction_inside: 0.8, fraction_inside_task1_inactive: 0.9,
      max_outside_m: 1.4, max_outside_task1_inactive_m: 0.5, d_range_m: [1.6, 5] },
    wind_effect: { rms_calm_before_m: 0.2, rms_in_wind_m: 0.5, rms_after_removal_m: 0.2, peak_after_removal_m: 3, recovery_s: null,
      recovery_limit_m: 0.3, error_at_100_s_m: 0.7 },
  }), null);
  for (const claim of ["static obstacle [0, 0, 5] detected", "passed above", "d kept in", "no obstacle is avoided", "recovery after"]) {
    const r = byClaim(rows, claim);
    assert.equal(r.pass, false, claim);
    assert.ok(r.note.length > 0, `${claim}: no explanation`);
  }
});

test("the campaign's knee becomes rows, and the markdown counts the passes", () => {
  const campaign = { campaign: "wind-sweep", knee_factor: 2, runs: [{ wind_km_h: 0 }, { wind_km_h: 60 }],
    series: [{ label: "1.5 kg", payload_mass_kg: 1.5, knee_km_h: 20.4, calm_rms_m: 1.9, knee_note: "between 20 and 25" },
      { label: "3 kg", payload_mass_kg: 3, knee_km_h: null, calm_rms_m: 1.5, knee_note: "stays below" }]};
  const rows = reproductionRows(metrics(), campaign);
  assert.equal(byClaim(rows, "knee of the tracking RMS, 1.5 kg").pass, false);
  assert.equal(byClaim(rows, "knee of the tracking RMS, 3 kg").pass, true);
  const md = reproductionMarkdown(rows, { command: "tandem report x", recording: "x", scenario: "s", duration_s: 240, config_hash: "ab" });
  assert.match(md, new RegExp(`${rows.filter((r) => r.pass).length} of ${rows.length} rows pass`));
  assert.equal(md.split("\n").filter((l) => l.startsWith("| ") && !l.startsWith("| claim")).length, rows.length);
});
