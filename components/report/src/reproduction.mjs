// REPRODUCTION.md: the paper's Section 6 against one run, row by row. Every "ours" value is
// computed from the recording (metrics.json); the paper's values and the tolerances are the
// only constants here, and each tolerance is stated in its row.

const f = (x, d = 2) => (x === null || x === undefined || Number.isNaN(x) ? "n/a" : Number(x).toFixed(d));
const within = (x, target, tol) => x !== null && x !== undefined && Math.abs(x - target) <= tol;

export function reproductionRows(m, campaign, kinematic = null) {
  const rows = [];
  const row = (claim, paper, ours, tolerance, pass, note) => rows.push({ claim, paper, ours, tolerance, pass, note });

  // Wind: the scenario's inputs, then the effect.
  const w = m.wind_windows?.[0];
  row("wind: constant 5.5 m/s along +x from 37.5 s to 120 s (input)", "37.5 s to 120 s, 5.5 m/s",
    w ? `${f(w.t_start_s, 1)} s to ${f(w.t_end_s, 1)} s, [${w.v_world_m_s.map((x) => f(x, 1)).join(", ")}] m/s` : "no wind window",
    "exact", !!w && w.t_start_s === 37.5 && w.t_end_s === 120 && w.v_world_m_s[0] === 5.5,
    !w ? "the run had no wind window" : w.t_start_s === 37.5 && w.t_end_s === 120 && w.v_world_m_s[0] === 5.5 ? "" : "the run's wind differs from Section 6's");

  // Static obstacle.
  const sd = m.static_obstacle?.detections?.[0];
  const sg = m.static_obstacle?.geometry;
  row("static obstacle [0, 0, 5] detected (first task-1 activation attributed to it)", "t = 49.6 s",
    sd ? `t = ${f(sd.t_s, 2)} s (the reference geometry gives ${sg?.entries?.map((t) => f(t, 1)).join(", ") || "none"} s)` : "not detected",
    "+/- 1.5 s", sd ? within(sd.t_s, 49.6, 1.5) : false,
    sd ? (within(sd.t_s, 49.6, 1.5) ? "" : `the formation centre entered the ${f(sg?.radius_m)} m activation radius ${f(sd.t_s - 49.6, 1)} s off the paper`) : "task 1 never activated near the static obstacle");
  row("static obstacle passed above", "from above (Fig. 7, t = 60 s)",
    sd && sd.centre_above_m !== null ? `formation centre ${f(sd.centre_above_m)} m above it at the closest approach (${f(sd.closest_m)} m, t = ${f(sd.t_closest_s, 1)} s)` : "n/a",
    "centre above the obstacle (> 0 m)", sd ? sd.centre_above_m > 0 : false,
    !sd ? "task 1 never activated near the static obstacle" : !(sd.centre_above_m > 0) ? "the formation passed beside or below it" : "");

  // Moving obstacle: the paper's times against ours and against what the geometry gives.
  const md = m.moving_obstacle?.detections ?? [];
  const mg = m.moving_obstacle?.geometry;
  const geo = mg?.entries?.map((t) => f(t, 1)).join(", ") || "never";
  const ours = md.map((d) => f(d.t_s, 1)).join(", ") || "none";
  row("moving obstacle detected (1st)", "t = 128.9 s", `t = ${md[0] ? f(md[0].t_s, 1) : "none"} s`, "+/- 2 s",
    md[0] ? within(md[0].t_s, 128.9, 2) : false,
    `unreachable from the printed geometry: the desired formation centre (reference + 2/3 of the median cable depth ${f(mg?.h_m)} m) enters the ${f(mg?.radius_m)} m activation radius of the 0.9 m circle at z = 11 m first at t = ${geo} s (controller-notes)`);
  row("moving obstacle detected (2nd)", "t = 153.3 s", md[1] ? `t = ${f(md[1].t_s, 1)} s` : "none", "+/- 2 s",
    md[1] ? within(md[1].t_s, 153.3, 2) : false,
    `our detections of it: ${ours} s; the geometry gives ${geo} s`);
  row("moving obstacle: detections where the printed geometry puts them", `geometry: ${geo} s`, `${ours} s`,
    "each geometric entry matched by a detection within 5 s",
    (mg?.entries?.length ?? 0) > 0 && mg.entries.every((g) => md.some((d) => Math.abs(d.t_s - g) <= 5)),
    "the check the paper's geometry allows, in place of its unreachable times");

  // Distance band: the claim with the monitor's definition (summary.json fidelity.distance_band),
  // then a stricter measure of this report's, labelled as such.
  const fid = m.fidelity;
  const b = fid.distance_band, db = m.distance_band, settleS = fid.definitions.task1_settle_s;
  const bandOk = b.fraction_inside !== null && b.fraction_inside >= 0.95;
  row(`d kept in [${b.band_m[0]}, ${b.band_m[1]}] m +/- ${f(100 * b.tolerance_m, 0)} cm after ${f(fid.definitions.after_s, 0)} s, outside task-1 episodes and the ${f(settleS, 0)} s after each (summary.json fidelity.distance_band)`,
    "kept in the band (the vehicles correct their separation only when it is outside)",
    b.fraction_inside === null ? "no samples in the window" : `${f(100 * b.fraction_inside, 1)} % of ${b.samples} samples inside; d in [${db.d_range_in_window_m?.map((x) => f(x)).join(", ")}] m, at most ${f(db.max_outside_band_in_window_m, 3)} m outside [${b.band_m.join(", ")}]`,
    ">= 95 % inside", bandOk,
    bandOk ? "" : "the dead-band distance task does not hold d with no obstacle near (vehicle dynamics, cable swing or wind)");
  const st = db.strict_after_20_s;
  const dr = m.distance_d_m_after_20_s;
  const strictOk = st.fraction_inside !== null && st.fraction_inside >= 0.95 && st.max_outside_m <= 0.25;
  row(`stricter measure, not the summary's: d in [${b.band_m[0]}, ${b.band_m[1]}] m with no tolerance, every sample after ${f(fid.definitions.after_s, 0)} s (obstacle avoidance included)`,
    "kept in the band",
    st.fraction_inside === null ? "no samples" : `${f(100 * st.fraction_inside, 1)} % of ${st.samples} samples inside; d in [${dr ? f(dr.min) : "n/a"}, ${dr ? f(dr.max) : "n/a"}] m (summary.json distance_d_m.after_20_s), at most ${f(st.max_outside_m)} m outside`,
    ">= 95 % inside, <= 0.25 m outside", strictOk,
    strictOk ? "" : "while task 1 avoids an obstacle d may leave the band (J_V contains J_d through h(d), controller-notes), and the dead band lets d settle on its edge");

  // Load share in calm air (summary.json fidelity.load_share_calm).
  const calmText = `calm air: after ${f(fid.definitions.after_s, 0)} s, no wind on any body now and for ${f(fid.definitions.calm_settle_s, 0)} s, outside task-1 episodes; from the phase's settling on, its first calm-air sample within ${fid.definitions.share_tolerance} of rho`;
  for (const ph of fid.load_share_calm) {
    const ok = ph.mean_share_f1 !== null && within(ph.mean_share_f1, ph.rho, 0.03);
    const settle = ph.settle_s === null ? "never settles" : `settles ${f(ph.settle_s, 1)} s into the phase${ph.law_min_settle_s !== null ? ` (the law's bound for its gamma1 change of ${f(ph.gamma1_change_to_settle_rad, 3)} rad: ${f(ph.law_min_settle_s, 1)} s)` : ""}`;
    row(`load share f1/(f1+f2) of the cable forces (tandem/load_force; Fig. 9 plots the controller's filtered norms) follows rho = ${f(ph.rho, 3)} in calm air, ${f(ph.t_start_s, 0)}-${f(ph.t_end_s, 0)} s (summary.json fidelity.load_share_calm; ${calmText})`,
      `${f(ph.rho, 3)}`, ph.mean_share_f1 === null ? `no calm samples after the settling (${settle})` : `mean ${f(ph.mean_share_f1, 3)} (error ${f(ph.mean_error, 3)}, RMS error ${f(ph.rms_error, 3)}, ${ph.calm_samples} samples, ${f(100 * ph.fraction_within_tolerance, 1)} % of them within ${fid.definitions.share_tolerance}); ${settle}`,
      "mean within +/- 0.03 of rho", ok,
      ok ? "" : ph.mean_share_f1 === null ? "the share never came within the tolerance of rho in calm air in this phase" : "the share drifts off rho in calm air after settling");
  }
  const ph0 = fid.load_share_calm[0], pw0 = (m.load_share_in_wind ?? [])[0];
  if (ph0 && pw0 && pw0.rms_error !== null && ph0.rms_error !== null) {
    row("the wind disturbs the force balance (Fig. 9)", "disturbed during the wind",
      `share RMS error ${f(pw0.rms_error, 3)} with wind on a body (${pw0.samples} samples) against ${f(ph0.rms_error, 3)} in calm air`,
      "larger in wind", pw0.rms_error > ph0.rms_error,
      pw0.rms_error > ph0.rms_error ? "" : "the share is no worse in wind than in calm air");
  }
  if (m.heights) {
    const h = m.heights;
    row(`leading vehicle higher after the rho change at ${f(h.rho_change_s, 0)} s`, "higher (yz view of Fig. 7; no number given)",
      `z1 - z2 = ${f(h.z1_minus_z2_after_change_m)} m on average from ${f(h.rho_change_s + 10, 0)} s, ${f(h.z1_minus_z2_at_end_m)} m at the end`,
      "> 0.1 m on average", h.z1_minus_z2_after_change_m > 0.1,
      h.z1_minus_z2_after_change_m > 0.1 ? "the kinematic check of controller-notes gives about 1.2 m" : "the leading vehicle does not climb to take two thirds");
    row("before the change the vehicle behind flies a little higher", "vehicle behind a little higher",
      `z1 - z2 = ${f(h.z1_minus_z2_before_change_m)} m (50 s before the change)`, "< 0 m", h.z1_minus_z2_before_change_m < 0,
      h.z1_minus_z2_before_change_m < 0 ? "" : "the leading vehicle flies higher already (or level) at rho = 0.5");
  }

  // Wind on tracking, and the recovery.
  const we = m.wind_effect;
  if (we) {
    row("the wind degrades the payload tracking", "larger errors in wind (Fig. 8)",
      `tracking RMS ${f(we.rms_in_wind_m, 3)} m in wind, ${f(we.rms_calm_before_m, 3)} m in calm air before`,
      "larger in wind", we.rms_in_wind_m > we.rms_calm_before_m,
      we.rms_in_wind_m > we.rms_calm_before_m ? "" : "the calm stretch before the wind is worse (take-off and the static obstacle's avoidance fall in it)");
    row("tracking error at t = 100 s (formation turned across the wind)", "error observed",
      `${f(we.error_at_100_s_m, 3)} m (RMS in wind ${f(we.rms_in_wind_m, 3)} m)`, "above the calm RMS",
      we.error_at_100_s_m > we.rms_calm_before_m, we.error_at_100_s_m > we.rms_calm_before_m ? "" : "no extra error at 100 s");
    const rec = fid.wind_recovery[0];
    const kin = kinematic?.fidelity?.wind_recovery?.[0]?.payload_xy_rms_m ?? null;
    const recOk = rec?.payload_xy_rms_m != null && kin !== null && rec.payload_xy_rms_m <= 1.5 * kin;
    if (rec) {
      row(`recovery after the wind is removed at ${f(rec.t_wind_stop_s, 1)} s: payload x-y RMS error in the ${f(fid.definitions.recovery_window_s, 0)} s after (summary.json fidelity.wind_recovery)`,
        "an oscillation, then recovery (Fig. 8)",
        rec.payload_xy_rms_m === null ? "no samples after the wind's end" : `${f(rec.payload_xy_rms_m, 3)} m (${rec.samples} samples)${kin !== null ? `; kinematic vehicles ${f(kin, 3)} m (${f(rec.payload_xy_rms_m / kin, 2)} x)` : ""}`,
        "<= 1.5 x the kinematic vehicles'", recOk,
        recOk ? "" : kin === null ? "not judged: no kinematic run given (tandem report --kinematic SUMMARY.json)" : "the helicopters recover more slowly than 1.5 x the ideal vehicles");
    }
    row("time to recover after the wind is removed (this report's own measure)", "an oscillation, then recovery (Fig. 8)",
      we.recovery_s === null ? "not recovered" : `back within ${f(we.recovery_limit_m, 3)} m (1.5 x calm RMS, at least 0.1 m) for 5 s after ${f(we.recovery_s, 1)} s; peak ${f(we.peak_after_removal_m, 3)} m`,
      "<= 15 s", we.recovery_s !== null && we.recovery_s <= 15,
      we.recovery_s === null ? "the error stays above 1.5 x the calm RMS" : we.recovery_s > 15 ? `recovered, but only after ${f(we.recovery_s, 1)} s: the payload's pendulum swing left by the gust decays slowly; task 3's position feedback takes about k_x1 k_x2 of its damping away, which task 3's swing damping (controller.task3_xy.k_swing_1_s) gives back; neither the velocity integral nor the disturbance observer's memory sets the time (docs/strong-wind.md)` : "");
  }

  // Velocities (Fig. 10): summary.json fidelity.velocity_tracking_rms.
  for (const v of [1, 2]) {
    const per = fid.velocity_tracking_rms[`vehicle_${v}`];
    const a = per.after_settling, ws = per.wind_steps;
    const axes = a ? [a.x_m_s, a.y_m_s, a.z_m_s] : null;
    const worst = axes ? Math.max(...axes) : null;
    const cmd = m.command_rms_after_settling?.[v - 1];
    row(`vehicle ${v}: commanded against actual velocity (Fig. 10), after ${f(fid.definitions.after_s, 0)} s (summary.json fidelity.velocity_tracking_rms: against the command held during the step before)`, "good tracking",
      !a ? "no samples" : `RMS error x, y, z = ${axes.map((x) => f(x, 3)).join(", ")} m/s, psi_dot ${f(a.psi_dot_rad_s, 3)} rad/s (commands' RMS ${cmd ? cmd.slice(0, 3).map((x) => f(x, 2)).join(", ") : "n/a"} m/s); in the ${f(fid.definitions.wind_step_window_s, 0)} s after the wind steps ${ws ? [ws.x_m_s, ws.y_m_s, ws.z_m_s].map((x) => f(x, 3)).join(", ") : "n/a"} m/s`,
      "<= 0.2 m/s on every axis after 20 s", worst !== null && worst <= 0.2, worst !== null && worst <= 0.2 ? "" : "the adaptation stage lags its 60 Hz commands by more than the tolerance");
  }

  // The wind sweep's knees (tandem campaign scenarios/wind-sweep.json: campaign.json's knee
  // series, one per payload mass, along wind_km_h; the points' measure rms_m).
  if (campaign) {
    const levels = campaign.points.map((p) => p.parameters.wind_km_h);
    for (const s of campaign.knee.series) {
      const mass = s.grid.payload_kg;
      const above = campaign.points.filter((p) => p.parameters.payload_kg === mass && p.completed && s.at !== null && p.parameters.wind_km_h > s.at);
      row(`wind tolerance: knee of the tracking RMS, ${s.label}`, mass > 1.5 ? "a heavier payload handles up to 60 km/h" : "errors large above about 40 km/h",
        s.at === null ? `no knee up to ${Math.max(...levels)} km/h` : `${f(s.at, 1)} km/h (calm RMS ${f(s.reference_value, 3)} m)`,
        mass > 1.5 ? "knee >= 50 km/h" : "knee within +/- 10 km/h of 40",
        mass > 1.5 ? s.at === null || s.at >= 50 : s.at !== null && Math.abs(s.at - 40) <= 10,
        `${s.note}; above it: ${above.slice(0, 2).map((p) => `${f(p.measures.rms_m, 1)} m at ${f(p.parameters.wind_km_h, 0)} km/h`).join(", ") || "no run"} (campaign ${campaign.campaign}, docs/wind-sweep.md)` +
          (mass > 1.5 && s.at !== null && s.at < 50
            ? "; the weight does not lessen the cable's drag on the upwind vehicle: near 50 km/h with the formation along the wind that vehicle needs 1967 of the X-Cell's 2000 W to hold station, and flying upwind at 1 m/s (54 km/h of airspeed) 2155 W. The controller turns the formation across a strong wind (task4_wind; 1570 W at 50 km/h), but at 50 km/h the take-off with the payload dragged and flung downwind, or a wind that arrives along the axis, leaves the upwind vehicle sinking against its climb commands before the formation is across (trim table and signals, docs/strong-wind.md)"
            : ""));
    }
  }
  return rows;
}

export function reproductionMarkdown(rows, source) {
  const cell = (s) => String(s ?? "").replace(/\|/g, "\\|");
  const pass = rows.filter((r) => r.pass === true).length;
  const lines = [
    "# Reproduction of the paper's Section 6",
    "",
    `Generated by \`${source.command}\` from the recording of a real run (\`${source.recording}\`: scenario ${source.scenario}, ${source.duration_s} s, ${source.run ?? "run details unknown"}, config hash ${source.config_hash}${source.summary ? `, final digest ${source.summary.final_digest}, exit ${source.summary.exit}, real-time factor ${f(source.summary.real_time_factor, 2)}` : ", no summary.json given"}).`,
    "`deploy/reproduce.sh` regenerates it: the main job's run (`deploy/run-main.sh`), the wind campaign (`tandem campaign scenarios/wind-sweep.json`, table and plot in `docs/wind-sweep.md`), the same scenario with ideal (kinematic) vehicles, then that command.",
    source.summary
      ? `Every value in the column "this run" is computed from that recording. Where the run's \`summary.json\` (\`${source.summary.file}\`) gives the same figure, a row names the field, the definitions are the monitor's, and the report checked that all of them agree within ${source.summary.agrees_within}.`
      : "Every value in the column \"this run\" is computed from that recording.",
    ...(source.kinematic ? [`The kinematic vehicles' figures come from \`${source.kinematic}\`.`] : []),
    "Regenerate this file rather than edit it.",
    "",
    `${pass} of ${rows.length} rows pass.`,
    "",
    "| claim | paper | this run | tolerance | result | explanation |",
    "|---|---|---|---|---|---|",
    ...rows.map((r) => `| ${cell(r.claim)} | ${cell(r.paper)} | ${cell(r.ours)} | ${cell(r.tolerance)} | ${r.pass === true ? "pass" : "**fail**"} | ${cell(r.note)} |`),
    "",
  ];
  return lines.join("\n");
}
