// From a decoded recording to the series of the paper's Figs. 7-10 and the run's metrics.
// Time is simulation time, the frame's physics step (1 ms), never the recorder's log time.
import { RecordingError } from "./recording.mjs";
import { fidelityFigures, headingRateWorld, isMonitorStep, monitorSamples } from "./fidelity.mjs";

export const TOPICS = {
  vehicle: "tandem/vehicle_state",
  payload: "tandem/payload_state",
  reference: "tandem/reference",
  telemetry: "tandem/formation_telemetry",
  command: "tandem/velocity_command",
  tracks: "tandem/obstacle_tracks",
  cable: "tandem/cable_shape",
  force: "tandem/load_force",
};
const REQUIRED = [TOPICS.vehicle, TOPICS.payload, TOPICS.reference, TOPICS.telemetry, TOPICS.command, TOPICS.force];
/// Vehicle and payload states come at 1 kHz; the figures need 100 Hz.
const STATE_EVERY_STEPS = 10;
/// Obstacle tracks come at 60 Hz; their paths are drawn at 10 Hz.
const TRACK_EVERY_STEPS = 100;
/// Re-activations of task 1 within this time continue one detection (as the monitor counts).
const DETECTION_GAP_S = 1.0;

const num = (x) => Number(x); // uint64 fields decode as bigint
const stepOf = (m) => num(m.header.step);

/// Reads every series the report needs from the recording.
export async function readSeries(rec, config) {
  const missing = REQUIRED.filter((t) => !rec.channels.has(t));
  if (missing.length) {
    throw new RecordingError(
      `${rec.path}: a tandem recording, but without ${missing.join(", ")}: the report needs ` +
        `${REQUIRED.join(", ")} (record every topic of the run)`,
    );
  }
  const veh = [new Map(), new Map()]; // step -> {p, v, psi, joint}
  const payload = new Map();
  const reference = new Map();
  const telemetry = new Map();
  const command = [new Map(), new Map()]; // valid_from_step -> {v, psi_dot, step}
  const tracks = new Map(); // `${source}/${track}` -> Map step -> p
  const cables = new Map(); // step -> {count, nodes, p: [[x,y,z]...]}
  // The 1 kHz frames at the monitor's sample steps (fidelity.mjs), whole.
  const frames = new Map(); // step -> {vehicles: [state, state], payload, forces: [norm, norm]}
  const frameAt = (k) => {
    if (!isMonitorStep(k, config)) return null;
    if (!frames.has(k)) frames.set(k, { vehicles: [null, null], payload: null, forces: [undefined, undefined] });
    return frames.get(k);
  };
  await rec.forEach(Object.values(TOPICS), (topic, m) => {
    switch (topic) {
      case TOPICS.vehicle: {
        const k = stepOf(m);
        if (m.vehicle_id !== 1 && m.vehicle_id !== 2) return;
        const fr = frameAt(k);
        if (fr) fr.vehicles[m.vehicle_id - 1] = { p: [...m.p_world_m], v: [...m.v_world_m_s], q: [...m.q_world_body], omega: [...m.omega_body_rad_s] };
        if (k % STATE_EVERY_STEPS !== 0) return;
        veh[m.vehicle_id - 1].set(k, { p: [...m.p_world_m], v: [...m.v_world_m_s], psi: m.psi_rad, joint: [...m.p_joint_world_m],
          psiDot: headingRateWorld(m.q_world_body, m.omega_body_rad_s) });
        return;
      }
      case TOPICS.payload: {
        const k = stepOf(m);
        const fr = frameAt(k);
        if (fr) fr.payload = { p: [...m.p_world_m] };
        if (k % STATE_EVERY_STEPS === 0) payload.set(k, { p: [...m.p_world_m], onGround: m.on_ground });
        return;
      }
      case TOPICS.force: {
        const fr = frameAt(stepOf(m));
        if (fr && (m.vehicle_id === 1 || m.vehicle_id === 2)) fr.forces[m.vehicle_id - 1] = m.norm_n;
        return;
      }
      case TOPICS.reference:
        reference.set(stepOf(m), { p: [...m.p_m], v: [...m.v_m_s], a: [...m.a_m_s2], rho: m.rho });
        return;
      case TOPICS.telemetry:
        telemetry.set(stepOf(m), {
          V: m.potential_V,
          active: m.active_obstacles,
          eD: m.e_distance_m,
          eG1: m.e_gamma1_rate_rad_s,
          eZ: m.e_altitude_m,
          eXY: [...m.e_xy_m],
          eG2: m.e_gamma2_rad,
          ePsi: [...m.e_psi_rad],
          f: [...m.f_filtered_n],
          d: m.d_m,
          h: m.h_m,
        });
        return;
      case TOPICS.command:
        if (m.vehicle_id === 1 || m.vehicle_id === 2)
          command[m.vehicle_id - 1].set(num(m.valid_from_step), { v: [...m.v_world_m_s], psiDot: m.psi_dot_rad_s,
            step: stepOf(m), validFrom: num(m.valid_from_step) });
        return;
      case TOPICS.tracks: {
        const k = stepOf(m);
        if (k % TRACK_EVERY_STEPS !== 0) return;
        for (const tr of m.tracks) {
          const id = `${tr.source_id}/${tr.track_id}`;
          if (!tracks.has(id)) tracks.set(id, new Map());
          tracks.get(id).set(k, [tr.p_world_m.x, tr.p_world_m.y, tr.p_world_m.z]);
        }
        return;
      }
      case TOPICS.cable:
        cables.set(stepOf(m), { count: m.cable_count, nodes: m.nodes_per_cable, p: m.p_world_m.map((q) => [q.x, q.y, q.z]) });
        return;
    }
  });
  const sorted = (map) => [...map.entries()].sort((a, b) => a[0] - b[0]);
  const toRows = (map) => sorted(map).map(([k, v]) => ({ t: k * 1e-3, k, ...v }));
  const out = {
    config,
    vehicles: veh.map(toRows),
    payload: toRows(payload),
    reference: toRows(reference),
    telemetry: toRows(telemetry),
    commands: command.map(toRows),
    tracks: [...tracks.entries()].map(([id, m]) => ({ id, rows: toRows(new Map([...m].map(([k, p]) => [k, { p }]))) })),
    cables: toRows(cables),
    monitorFrames: sorted(frames).map(([k, v]) => ({ k, ...v })),
  };
  for (const [name, rows] of [["vehicle 1 states", out.vehicles[0]], ["vehicle 2 states", out.vehicles[1]],
    ["payload states", out.payload], ["reference", out.reference], ["telemetry", out.telemetry]]) {
    if (rows.length < 2) throw new RecordingError(`${rec.path}: only ${rows.length} ${name} in the recording`);
  }
  return out;
}

// ---- helpers ------------------------------------------------------------------------------

const sub = (a, b) => a.map((x, i) => x - b[i]);
const norm = (a) => Math.hypot(...a);
const mean = (xs) => (xs.length ? xs.reduce((s, x) => s + x, 0) / xs.length : NaN);
const rms = (xs) => (xs.length ? Math.sqrt(xs.reduce((s, x) => s + x * x, 0) / xs.length) : NaN);

/// The row of `rows` (sorted by t) nearest to time t.
export function nearest(rows, t) {
  let lo = 0, hi = rows.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (rows[mid].t < t) lo = mid;
    else hi = mid;
  }
  return Math.abs(rows[lo].t - t) <= Math.abs(rows[hi].t - t) ? rows[lo] : rows[hi];
}

const windWindows = (cfg) => {
  const w = (cfg.wind?.windows ?? []).map((x) => ({ t0: x.t_start_s, t1: x.t_end_s, v: x.v_world_m_s }));
  const c = cfg.wind?.constant_v_world_m_s;
  if (c && norm(c) > 0) w.push({ t0: 0, t1: cfg.duration_s, v: c, constant: true });
  return w;
};

/// Formation centre (xi_1 + xi_2 + xi_l) / 3, paper Section 3.3, at 100 Hz.
function centres(s) {
  const n = Math.min(s.vehicles[0].length, s.vehicles[1].length, s.payload.length);
  const out = [];
  for (let i = 0; i < n; ++i) {
    const a = s.vehicles[0][i].p, b = s.vehicles[1][i].p, l = s.payload[i].p;
    out.push({ t: s.payload[i].t, p: [0, 1, 2].map((k) => (a[k] + b[k] + l[k]) / 3) });
  }
  return out;
}

/// Task-1 activations grouped as the monitor groups them (gap below 1 s continues one).
export function detections(s) {
  const out = [];
  for (const r of s.telemetry) {
    if (!(r.active > 0)) continue;
    const last = out[out.length - 1];
    if (!last || r.t - last.tLast > DETECTION_GAP_S) out.push({ t: r.t, tLast: r.t, activeS: 0 });
    out[out.length - 1].tLast = r.t;
    out[out.length - 1].activeS += 1 / 60;
  }
  // Attribute each detection to the obstacle nearest the formation centre at its start.
  const cs = centres(s);
  for (const d of out) {
    const c = nearest(cs, d.t).p;
    let best = null;
    for (const tr of s.tracks) {
      if (!tr.rows.length) continue;
      const p = nearest(tr.rows, d.t).p;
      const dist = norm(sub(c, p));
      if (!best || dist < best.dist) best = { id: tr.id, dist, p };
    }
    d.track = best;
  }
  return out;
}

/// Obstacles as the scenario describes them: static points and circles (for the geometry
/// check, independent of the run).
function scenarioObstacles(cfg) {
  const out = [];
  for (const src of cfg.obstacles ?? []) {
    for (const sp of src.static_points ?? []) out.push({ kind: "static", at: () => sp.p_world_m });
    for (const c of src.circles ?? []) {
      const w = (2 * Math.PI) / c.period_s;
      out.push({
        kind: "moving",
        at: (t) => [c.center_world_m[0] + c.radius_m * Math.cos(w * t + c.phase_rad),
          c.center_world_m[1] + c.radius_m * Math.sin(w * t + c.phase_rad), c.center_world_m[2]],
      });
    }
  }
  return out;
}

/// Activation radius of one obstacle's potential: V_i = exp(-sum(|x_c - x_o|^n / a)) crosses
/// varsigma where sum(...) = ln(1/varsigma); for a = a_x = a_y = a_z and n = 2 that is
/// r = sqrt(a ln(1/varsigma)) (controller-notes erratum 8: 3.72 m for Section 6's constants).
function activationRadius(cfg) {
  const t1 = cfg.controller?.task1_obstacles ?? {};
  const a = t1.a_x ?? 2, n = t1.n ?? 2, vs = t1.varsigma ?? 0.001;
  return Math.pow(a * Math.log(1 / vs), 1 / n);
}

/// The reference geometry alone: the desired formation centre (the payload reference raised by
/// two thirds of the run's median cable depth h) against each scripted obstacle; the first
/// times it enters the activation radius.
function geometryEntries(s, kind) {
  const cfg = s.config;
  const hs = s.telemetry.map((r) => r.h).filter((h) => h > 0).sort((a, b) => a - b);
  const h = hs.length ? hs[hs.length >> 1] : Math.sqrt(16 - 4);
  const R = activationRadius(cfg);
  const entries = [];
  for (const ob of scenarioObstacles(cfg).filter((o) => o.kind === kind)) {
    let inside = false, lastIn = -1e9;
    for (const r of s.reference) {
      const c = [r.p[0], r.p[1], r.p[2] + (2 / 3) * h];
      const now = norm(sub(c, ob.at(r.t))) < R;
      if (now && !inside && r.t - lastIn > DETECTION_GAP_S) entries.push(r.t);
      if (now) lastIn = r.t;
      inside = now;
    }
  }
  return { entries, radius_m: R, h_m: h };
}

// ---- metrics --------------------------------------------------------------------------------

/// Every figure that the monitor's summary.json also gives is computed here from the monitor's
/// samples with its definitions (fidelity.mjs): `payload_tracking_rms_m`, `distance_d_m_after_20_s`
/// and `fidelity` have the summary's shape and values. The report's own figures (detections'
/// attribution, heights, the wind's effect, the recovery time) use the same samples and windows.
/// `definitions` overrides the monitor's constants (tests on short synthetic recordings only).
export function computeMetrics(s, { definitions = {} } = {}) {
  const cfg = s.config;
  const T = cfg.duration_s;
  const m = { scenario: cfg.name, duration_s: T };
  const samples = monitorSamples(s);
  const figures = fidelityFigures(samples, cfg, definitions); // also marks each sample settled / task1Episode / calm
  const settle = figures.fidelity.definitions.after_s;
  m.monitor_samples = figures.samples;
  m.payload_tracking_rms_m = figures.payload_tracking_rms_m;
  m.distance_d_m_after_20_s = figures.distance_d_m_after_20_s;
  m.fidelity = figures.fidelity;
  const err = samples.map((x) => ({ t: x.t, e: norm(x.err) }));
  // Wind phases.
  const wins = windWindows(cfg).filter((w) => !w.constant);
  m.wind_windows = wins.map((w) => ({ t_start_s: w.t0, t_end_s: w.t1, v_world_m_s: w.v }));
  if (wins.length) {
    const w = wins[0];
    const seg = (a, b) => rms(err.filter((x) => x.t >= a && x.t < b).map((x) => x.e));
    const calmBefore = seg(settle, w.t0);
    m.wind_effect = {
      rms_calm_before_m: calmBefore,
      rms_in_wind_m: seg(w.t0, w.t1),
      peak_after_removal_m: Math.max(...err.filter((x) => x.t >= w.t1 && x.t < w.t1 + 10).map((x) => x.e)),
    };
    // Recovery time (this report's own measure, beside the summary's wind_recovery RMS): from
    // the removal until the error is back within 1.5x the calm RMS before the wind (at least
    // 10 cm: a few centimetres is below what the paper's Fig. 8 can show), and stays there 5 s.
    const limit = Math.max(1.5 * calmBefore, 0.1);
    let recovered = null, since = null;
    for (const x of err.filter((x) => x.t >= w.t1)) {
      if (x.e <= limit) {
        since ??= x.t;
        if (x.t - since >= 5) {
          recovered = since - w.t1;
          break;
        }
      } else since = null;
    }
    m.wind_effect.recovery_s = recovered;
    m.wind_effect.recovery_limit_m = limit;
    m.wind_effect.error_at_100_s_m = err.length ? nearest(err, 100).e : null;
  }
  // Detections, static and moving.
  const dets = detections(s);
  m.detections = dets.map((d) => ({ t_s: d.t, t_last_active_s: d.tLast, active_s: d.activeS,
    track: d.track?.id ?? null, distance_m: d.track?.dist ?? null }));
  const staticIds = new Set(), movingIds = new Set();
  for (const tr of s.tracks) {
    const ps = tr.rows.map((r) => r.p);
    const moved = ps.length > 1 && Math.max(...ps.map((p) => norm(sub(p, ps[0])))) > 1e-6;
    (moved ? movingIds : staticIds).add(tr.id);
  }
  const cs = centres(s);
  const passing = (ids) => {
    const ds = dets.filter((d) => d.track && ids.has(d.track.id));
    return ds.map((d) => {
      // Closest approach of the formation centre during this detection, and how it passed.
      let best = null;
      for (const c of cs.filter((c) => c.t >= d.t && c.t <= d.tLast + 1)) {
        const tr = s.tracks.find((x) => x.id === d.track.id);
        const p = nearest(tr.rows, c.t).p;
        const dist = norm(sub(c.p, p));
        if (!best || dist < best.dist) best = { t: c.t, dist, dz: c.p[2] - p[2] };
      }
      return { t_s: d.t, closest_m: best?.dist ?? null, t_closest_s: best?.t ?? null, centre_above_m: best?.dz ?? null };
    });
  };
  m.static_obstacle = { detections: passing(staticIds), geometry: geometryEntries(s, "static") };
  m.moving_obstacle = { detections: passing(movingIds), geometry: geometryEntries(s, "moving") };
  // d: the summary's band fraction (fidelity.distance_band) with how far d went in the same
  // window, and the stricter measure: [d_min, d_max] without tolerance, every sample after 20 s.
  const band = m.fidelity.distance_band.band_m;
  const outside = (d) => Math.max(band[0] - d, d - band[1], 0);
  const range = (xs) => (xs.length ? [Math.min(...xs), Math.max(...xs)] : null);
  const inWindow = samples.filter((x) => x.settled && !x.task1Episode).map((x) => x.d);
  const settled = samples.filter((x) => x.settled).map((x) => x.d);
  m.distance_band = {
    band_m: band,
    d_range_in_window_m: range(inWindow),
    max_outside_band_in_window_m: inWindow.length ? Math.max(...inWindow.map(outside)) : null,
    strict_after_20_s: {
      samples: settled.length,
      fraction_inside: settled.length ? settled.filter((d) => d >= band[0] && d <= band[1]).length / settled.length : null,
      max_outside_m: settled.length ? Math.max(...settled.map(outside)) : null,
    },
  };
  // The load share in wind (the calm share is the summary's fidelity.load_share_calm): the RMS
  // of f1/(f1+f2) - rho over each phase's settled samples with wind on a body.
  m.load_share_in_wind = m.fidelity.load_share_calm.map((ph) => {
    const xs = samples.filter((x) => x.settled && x.windOnAnyBody && x.t >= ph.t_start_s && x.t < ph.t_end_s);
    return { t_start_s: ph.t_start_s, rho: ph.rho, samples: xs.length,
      rms_error: xs.length ? rms(xs.map((x) => x.share - ph.rho)) : null };
  });
  const sched = cfg.rho_schedule ?? [];
  // Heights of the two vehicles: the leading one (1) after the last rho change, and before.
  const lastChange = sched.length > 1 ? sched[sched.length - 1].t_s : null;
  if (lastChange !== null) {
    const dz = (a, b) => {
      const rows = s.vehicles[0].filter((r) => r.t >= a && r.t < b);
      return mean(rows.map((r) => r.p[2] - nearest(s.vehicles[1], r.t).p[2]));
    };
    m.heights = {
      rho_change_s: lastChange,
      z1_minus_z2_after_change_m: dz(lastChange + 10, T + 1),
      z1_minus_z2_at_end_m: s.vehicles[0].at(-1).p[2] - s.vehicles[1].at(-1).p[2],
      z1_minus_z2_before_change_m: dz(Math.max(settle, lastChange - 50), lastChange),
    };
  }
  // Commanded against actual velocities (Fig. 10): the summary's fidelity.velocity_tracking_rms,
  // beside the RMS of the commands themselves over the same samples (after settling).
  m.command_rms_after_settling = [0, 1].map((v) => {
    const cs = samples.filter((x) => x.settled && x.cmd[0] && x.cmd[1]).map((x) => x.cmd[v]);
    return [0, 1, 2, 3].map((a) => rms(cs.map((c) => c[a])));
  });
  return m;
}

export { windWindows };
