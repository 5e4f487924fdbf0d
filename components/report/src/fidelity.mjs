// The monitor's figures, recomputed from a recording with the monitor's samples and definitions,
// so that the report and summary.json never give two numbers for one claim:
// - samples: the monitor's (components/monitor/src/monitor.cpp), at its CSV schedule, steps
//   floor(j * 1000 / csv_rate_hz) + 1, each with the frames the monitor reads at that step (the
//   1 kHz states of the step itself; the newest 60 Hz reference and telemetry at or before it);
// - definitions: the fidelity block's (components/monitor/src/fidelity.{hpp,cpp}): the d band
//   with its tolerance, the task-1 episodes and their settling time, the calm windows, the load
//   share from each rho phase's settling on, the held command, the wind recovery window.
// tests/report/report_agreement.sh runs a real run and requires these to equal its summary.json.
// Buildings (the fidelity block's minimum clearance) are not recomputed: the report has no use
// for them yet.

/// The fidelity block's constants (FidelitySettings' defaults; summary.json states them in
/// `fidelity.definitions`).
export const DEFINITIONS = Object.freeze({
  after_s: 20.0,
  d_tolerance_m: 0.05,
  task1_settle_s: 10.0,
  calm_settle_s: 10.0,
  rho_settle_s: 10.0,
  share_tolerance: 0.03,
  wind_step_window_s: 10.0,
  turn_rate_threshold_rad_s: 0.1,
  recovery_window_s: 30.0,
});
const WINDOWS = ["after_settling", "calm", "wind_steps", "turns"];
const STEPS_PER_SECOND = 1000;

/// Schedule::contains (components/runtime/exec/include/tandem/runtime/schedule.hpp).
export function onSchedule(k, rateHz, offset) {
  const rel = k - offset;
  if (rel < 0) return false;
  const j = Math.floor(((rel + 1) * rateHz - 1) / STEPS_PER_SECOND);
  return Math.floor((j * STEPS_PER_SECOND) / rateHz) + offset === k;
}
/// The monitor's sample steps: its CSV rate, one step after the controller's ticks.
export const monitorRateHz = (cfg) => cfg.monitor?.csv_rate_hz ?? 60;
export const isMonitorStep = (k, cfg) => onSchedule(k, monitorRateHz(cfg), 1);

/// The scenario's wind field (tandem::physics::WindField::at) as the effective configuration
/// states it: windows in integer nanoseconds, the constant wind as one more window past the
/// last step, scaled by the smallest shelter factor at p.
export function windField(cfg) {
  const wins = (cfg.wind?.windows ?? []).map((w) => ({
    t0: Math.round(w.t_start_s * 1e9), t1: Math.round(w.t_end_s * 1e9), v: w.v_world_m_s }));
  const c = cfg.wind?.constant_v_world_m_s;
  if (c && Math.hypot(...c) > 0) wins.push({ t0: 0, t1: Math.round(cfg.duration_s * STEPS_PER_SECOND) * 1e6 + 1, v: c });
  const shelters = cfg.wind?.shelters ?? [];
  return (p, tNs) => {
    const w = [0, 0, 0];
    for (const x of wins) if (tNs >= x.t0 && tNs < x.t1) for (let a = 0; a < 3; ++a) w[a] += x.v[a];
    let factor = 1.0;
    for (const s of shelters) {
      const inside = [0, 1, 2].every((a) => p[a] >= s.min_world_m[a] && p[a] <= s.max_world_m[a]);
      if (inside && s.factor < factor) factor = s.factor;
    }
    return w.map((x) => factor * x);
  };
}
// Eigen's isZero(): every coefficient within its dummy precision of 0.
const isZero = (v) => v.every((x) => Math.abs(x) <= 1e-12);

/// Heading rate in W from the body rates (tandem::shells::heading_rate_world_rad_s).
export function headingRateWorld(q, omega) {
  const [w, x, y, z] = q;
  const phi = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const theta = Math.asin(Math.min(1, Math.max(-1, 2 * (w * y - z * x))));
  const c = Math.max(Math.cos(theta), 1e-6);
  return (omega[1] * Math.sin(phi) + omega[2] * Math.cos(phi)) / c;
}

const norm3 = (v) => Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
const sub3 = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];

/// The rows of `rows` (sorted by step) newest at or before each step, walked forward.
function cursor(rows) {
  let i = -1;
  return (k) => {
    while (i + 1 < rows.length && rows[i + 1].k <= k) ++i;
    return i >= 0 ? rows[i] : null;
  };
}

/// The command a vehicle flew during the step before step k: of the last four commands seen by
/// step k (header step <= k), the newest valid from step k - 1 or earlier (Monitor::observe_fidelity).
function heldCommand(rows) {
  let i = -1;
  return (k) => {
    while (i + 1 < rows.length && rows[i + 1].step <= k) ++i;
    for (let j = i; j >= 0 && j > i - 4; --j) if (rows[j].validFrom + 1 <= k) return rows[j];
    return null;
  };
}

/// The monitor's samples from the series readSeries() took from the recording
/// (series.monitorFrames: the 1 kHz frames at the monitor's steps).
export function monitorSamples(s) {
  const cfg = s.config;
  const wind = windField(cfg);
  const ref = cursor(s.reference);
  const tel = cursor(s.telemetry);
  const held = s.commands.map(heldCommand);
  const out = [];
  for (const fr of s.monitorFrames) {
    const { k, vehicles: [v1, v2], payload, forces } = fr;
    const r = ref(k);
    if (!(v1 && v2 && payload && forces[0] !== undefined && forces[1] !== undefined && r)) continue; // as the monitor: no sample
    const t = k * 1e-3;
    const tm = tel(k);
    const fsum = forces[0] + forces[1];
    const cmd = held.map((at) => at(k));
    const d = norm3(sub3(v1.p, v2.p));
    out.push({
      k, t,
      d,
      gamma1: d > 0 ? Math.asin(Math.min(1, Math.max(-1, (v2.p[2] - v1.p[2]) / d))) : 0.0, // paper eq. (1)
      err: sub3(payload.p, r.p),
      share: fsum > 0 ? forces[0] / fsum : 0.5,
      rho: r.rho,
      task1: !!tm && tm.active > 0,
      refV: r.v, refA: r.a,
      cmd: cmd.map((c) => (c ? [...c.v, c.psiDot] : null)),
      actual: [v1, v2].map((v) => [...v.v, headingRateWorld(v.q, v.omega)]),
      windOnAnyBody: !isZero(wind(v1.p, k * 1e6)) || !isZero(wind(v2.p, k * 1e6)) || !isZero(wind(payload.p, k * 1e6)),
    });
  }
  return out;
}

/// The inputs FidelitySettings takes from the scenario (monitor.cpp fidelity_settings()).
/// `definitions` overrides DEFINITIONS (tests on short synthetic recordings only).
export function fidelitySettings(cfg, definitions = {}) {
  const T = cfg.duration_s;
  const change = [], stop = [];
  for (const w of cfg.wind?.windows ?? []) {
    if (isZero(w.v_world_m_s)) continue;
    // Through integer nanoseconds, as the scenario stores them.
    const t0 = Math.round(w.t_start_s * 1e9) * 1e-9, t1 = Math.round(w.t_end_s * 1e9) * 1e-9;
    if (t0 > 0 && t0 < T) change.push(t0);
    if (t1 > 0 && t1 < T) {
      change.push(t1);
      stop.push(t1);
    }
  }
  const sched = cfg.rho_schedule ?? [];
  return {
    ...DEFINITIONS,
    ...definitions,
    d_min_m: cfg.controller.task2_distance.d_min_m,
    d_max_m: cfg.controller.task2_distance.d_max_m,
    k_gamma1_1_rad_s: cfg.controller.task2_load_share?.k_gamma1_1 ?? 0,
    wind_change_times_s: change,
    wind_stop_times_s: stop,
    rho_phases: sched.map((r, i) => ({ t_start_s: r.t_s, t_end_s: i + 1 < sched.length ? sched[i + 1].t_s : T, rho: r.rho })),
  };
}

const rmsOr = (sumSq, n) => (n ? Math.sqrt(sumSq / n) : null);

/// The fidelity block (FidelityMetrics::observe and to_json, without buildings) and the
/// summary's payload tracking RMS and d range, from the monitor's samples. Every sample also
/// gets its window flags (`settled`, `task1Episode`, `calm`), for the report's other figures.
export function fidelityFigures(samples, cfg, definitions = {}) {
  const k = fidelitySettings(cfg, definitions);
  let lastTask1 = -Infinity, lastWind = -Infinity;
  let bandN = 0, bandIn = 0;
  const vel = [0, 1].map(() => WINDOWS.map(() => ({ sumSq: [0, 0, 0, 0], n: 0 })));
  const share = k.rho_phases.map((p) => ({ ...p, sum: 0, sumErrSq: 0, n: 0, seen: false, settled: false,
    gamma1Start: 0, gamma1Settled: 0, tSettled: 0 }));
  const recovery = k.wind_stop_times_s.map((t) => ({ t_wind_stop_s: t, sumSq: 0, n: 0 }));
  const track = { whole: [0, 0, 0], settled: [0, 0, 0], n: 0, nSettled: 0 };
  const dRange = { min: Infinity, max: -Infinity, n: 0 };
  const inWindowAfter = (times, t, width) => times.some((t0) => t >= t0 && t < t0 + width);
  for (const s of samples) {
    const t = s.t;
    ++track.n;
    for (let a = 0; a < 3; ++a) track.whole[a] += s.err[a] * s.err[a];
    if (t >= k.after_s) {
      ++track.nSettled;
      for (let a = 0; a < 3; ++a) track.settled[a] += s.err[a] * s.err[a];
      dRange.min = Math.min(dRange.min, s.d);
      dRange.max = Math.max(dRange.max, s.d);
      ++dRange.n;
    }
    if (s.task1) lastTask1 = t;
    if (s.windOnAnyBody) lastWind = t;
    const settled = t >= k.after_s;
    const task1Episode = s.task1 || t - lastTask1 < k.task1_settle_s;
    if (settled && !task1Episode) {
      ++bandN;
      if (s.d >= k.d_min_m - k.d_tolerance_m && s.d <= k.d_max_m + k.d_tolerance_m) ++bandIn;
    }
    let rhoSince = Infinity;
    for (let i = 1; i < share.length; ++i) if (t >= share[i].t_start_s) rhoSince = t - share[i].t_start_s;
    const calmAir = settled && !task1Episode && !s.windOnAnyBody && t - lastWind >= k.calm_settle_s;
    const calm = calmAir && rhoSince >= k.rho_settle_s;
    Object.assign(s, { settled, task1Episode, calm });
    if (settled && s.cmd[0] && s.cmd[1]) {
      const [vx, vy] = s.refV, [ax, ay] = s.refA;
      const vh2 = vx * vx + vy * vy;
      const turnRate = vh2 > 1e-12 ? (vx * ay - vy * ax) / vh2 : 0.0;
      const inWindow = [true, calm, inWindowAfter(k.wind_change_times_s, t, k.wind_step_window_s),
        Math.abs(turnRate) >= k.turn_rate_threshold_rad_s];
      for (let v = 0; v < 2; ++v) {
        const e = s.cmd[v].map((c, a) => c - s.actual[v][a]);
        for (let w = 0; w < WINDOWS.length; ++w) {
          if (!inWindow[w]) continue;
          for (let a = 0; a < 4; ++a) vel[v][w].sumSq[a] += e[a] * e[a];
          ++vel[v][w].n;
        }
      }
    }
    // The load share per phase: calm air from the phase's settling on (its first calm-air
    // sample within share_tolerance of rho), with the settling time and gamma1's change.
    for (const p of share) {
      if (t < p.t_start_s || t >= p.t_end_s) continue;
      if (!p.seen) {
        p.seen = true;
        p.gamma1Start = s.gamma1;
      }
      const err = s.share - p.rho;
      if (calmAir && !p.settled && Math.abs(err) <= k.share_tolerance) {
        p.settled = true;
        p.tSettled = t;
        p.gamma1Settled = s.gamma1;
      }
      if (calmAir && p.settled) {
        p.sum += s.share;
        p.sumErrSq += err * err;
        ++p.n;
      }
    }
    for (const r of recovery) {
      if (t < r.t_wind_stop_s || t >= r.t_wind_stop_s + k.recovery_window_s) continue;
      r.sumSq += s.err[0] * s.err[0] + s.err[1] * s.err[1];
      ++r.n;
    }
  }
  const axes = (sq, n) => (n ? { x: Math.sqrt(sq[0] / n), y: Math.sqrt(sq[1] / n), z: Math.sqrt(sq[2] / n) } : null);
  const velocity = {};
  for (let v = 0; v < 2; ++v) {
    velocity[`vehicle_${v + 1}`] = Object.fromEntries(WINDOWS.map((name, w) => {
      const a = vel[v][w];
      return [name, a.n ? { x_m_s: rmsOr(a.sumSq[0], a.n), y_m_s: rmsOr(a.sumSq[1], a.n), z_m_s: rmsOr(a.sumSq[2], a.n),
        psi_dot_rad_s: rmsOr(a.sumSq[3], a.n), samples: a.n } : null];
    }));
  }
  return {
    samples: samples.length,
    payload_tracking_rms_m: { whole_run: axes(track.whole, track.n), after_20_s: axes(track.settled, track.nSettled) },
    distance_d_m_after_20_s: dRange.n ? { min: dRange.min, max: dRange.max } : null,
    fidelity: {
      definitions: Object.fromEntries(Object.keys(DEFINITIONS).map((x) => [x, k[x]])),
      distance_band: { band_m: [k.d_min_m, k.d_max_m], tolerance_m: k.d_tolerance_m, samples: bandN,
        fraction_inside: bandN ? bandIn / bandN : null },
      velocity_tracking_rms: velocity,
      load_share_calm: share.map((p) => ({ t_start_s: p.t_start_s, t_end_s: p.t_end_s, rho: p.rho,
        settle_s: p.settled ? p.tSettled - p.t_start_s : null,
        gamma1_change_to_settle_rad: p.settled ? p.gamma1Settled - p.gamma1Start : null,
        law_min_settle_s: p.settled && k.k_gamma1_1_rad_s > 0 ? Math.abs(p.gamma1Settled - p.gamma1Start) / k.k_gamma1_1_rad_s : null,
        calm_samples: p.n,
        mean_share_f1: p.n ? p.sum / p.n : null, mean_error: p.n ? p.sum / p.n - p.rho : null,
        rms_error: p.n ? Math.sqrt(p.sumErrSq / p.n) : null })),
      wind_recovery: recovery.map((r) => ({ t_wind_stop_s: r.t_wind_stop_s, samples: r.n, payload_xy_rms_m: rmsOr(r.sumSq, r.n) })),
    },
  };
}

/// How closely the report's figures must equal the summary's: absolute, on figures of order 1
/// (m, m/s, rad/s, fractions); sample counts must be equal. Both sides compute from the same
/// samples in the same order, so they may differ only by the libm functions' rounding (atan2,
/// asin, sin, cos of the heading rate): far below this.
export const AGREEMENT_TOLERANCE = 1e-9;

/// The figures of a summary.json that the report recomputes, side by side with ours:
/// [what, summary's, ours].
function comparedFigures(summary, m) {
  // Without a fidelity block (an older summary) the comparison fails: null against ours.
  const { buildings, ...fidelity } = summary.fidelity ?? {};
  const d = summary.distance_d_m?.after_20_s ?? null;
  return [
    ["samples", summary.samples, m.monitor_samples],
    ["payload_tracking_rms_m", summary.payload_tracking_rms_m, m.payload_tracking_rms_m],
    ["distance_d_m.after_20_s", d && { min: d.min, max: d.max }, m.distance_d_m_after_20_s],
    ["fidelity", summary.fidelity ? fidelity : null, m.fidelity],
  ];
}

/// Every figure where the report's metrics and the run's summary.json disagree (beyond
/// AGREEMENT_TOLERANCE), as "path: summary X, report Y"; empty when they agree. A figure the
/// summary has and the report lacks (or null on one side only) is a disagreement too.
export function disagreements(summary, m, tol = AGREEMENT_TOLERANCE) {
  const out = [];
  const walk = (path, a, b) => {
    if (b === undefined) out.push(`${path}: summary ${JSON.stringify(a)}, the report has no such figure`);
    else if (typeof a === "number" && typeof b === "number") {
      if (!(Math.abs(a - b) <= tol)) out.push(`${path}: summary ${a}, report ${b}`);
    } else if (a === null || b === null || typeof a !== "object" || typeof b !== "object") {
      if (a !== b) out.push(`${path}: summary ${JSON.stringify(a)}, report ${JSON.stringify(b)}`);
    } else if (Array.isArray(a) !== Array.isArray(b) || (Array.isArray(a) && a.length !== b.length)) {
      out.push(`${path}: summary ${JSON.stringify(a)}, report ${JSON.stringify(b)}`);
    } else {
      for (const key of Object.keys(a)) walk(`${path}.${key}`, a[key], b[key]);
    }
  };
  for (const [what, a, b] of comparedFigures(summary, m)) walk(what, a ?? null, b ?? null);
  return out;
}
