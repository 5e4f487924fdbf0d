// The report page: one self-contained HTML file that works offline. The plotting library
// (plotly.js from npm, pinned in package-lock.json) is copied beside it; the data is inlined.
import { nearest, detections, windWindows } from "./analysis.mjs";

/// The paper's instants of Fig. 7.
export const PAPER_INSTANTS_S = [0, 40, 60, 100, 122.5, 160, 240];
/// Plotted time series are thinned to this rate (the recording has 60 Hz and 1 kHz topics).
const PLOT_HZ = 20;

const r4 = (x) => (typeof x === "number" ? Math.round(x * 1e4) / 1e4 : x);
const thin = (rows, hz = PLOT_HZ) => {
  const out = [];
  let next = -Infinity;
  for (const r of rows) if (r.t >= next - 1e-9) { out.push(r); next = r.t + 1 / hz; }
  return out;
};
const col = (rows, f) => rows.map((r) => r4(f(r)));

/// Everything the page's script draws, in plain arrays.
export function figureData(s, instants) {
  const cfg = s.config;
  const veh = s.vehicles.map((v) => thin(v));
  const pl = thin(s.payload);
  const ref = thin(s.reference);
  const tel = thin(s.telemetry);
  const events = {
    wind: windWindows(cfg).filter((w) => !w.constant).flatMap((w) => [{ t: w.t0, label: "wind on" }, { t: w.t1, label: "wind off" }]),
    detections: detections(s).map((d) => ({ t: d.t, label: `detection ${d.track?.id ?? ""}` })),
    rho: (cfg.rho_schedule ?? []).slice(1).map((r) => ({ t: r.t_s, label: `rho = ${r4(r.rho)}` })),
  };
  const snaps = instants.map((t) => {
    const v1 = nearest(s.vehicles[0], t), v2 = nearest(s.vehicles[1], t), p = nearest(s.payload, t);
    let cables = [[v1.joint, p.p], [v2.joint, p.p]]; // straight, when the recording has no cable shapes
    if (s.cables.length) {
      const c = nearest(s.cables, t);
      if (Math.abs(c.t - t) < 0.2 && c.count > 0) {
        cables = [];
        for (let i = 0; i < c.count; ++i) cables.push(c.p.slice(i * c.nodes, (i + 1) * c.nodes));
      }
    }
    const obstacles = s.tracks.filter((tr) => tr.rows.length).map((tr) => nearest(tr.rows, t).p);
    return { t, v1: v1.p, v2: v2.p, payload: p.p, cables, obstacles };
  });
  return {
    name: cfg.name,
    duration_s: cfg.duration_s,
    paths: {
      reference: [0, 1, 2].map((k) => col(ref, (r) => r.p[k])),
      payload: [0, 1, 2].map((k) => col(pl, (r) => r.p[k])),
      v1: [0, 1, 2].map((k) => col(veh[0], (r) => r.p[k])),
      v2: [0, 1, 2].map((k) => col(veh[1], (r) => r.p[k])),
      obstacles: s.tracks.map((tr) => [0, 1, 2].map((k) => col(tr.rows, (r) => r.p[k]))),
    },
    snaps,
    events,
    tasks: {
      t: col(tel, (r) => r.t),
      V: col(tel, (r) => r.V),
      e_d: col(tel, (r) => r.eD),
      e_z: col(tel, (r) => r.eZ),
      e_gamma1_rate: col(tel, (r) => r.eG1),
      e_x: col(tel, (r) => r.eXY[0]),
      e_y: col(tel, (r) => r.eXY[1]),
      e_gamma2: col(tel, (r) => r.eG2),
      e_psi1: col(tel, (r) => r.ePsi[0]),
      e_psi2: col(tel, (r) => r.ePsi[1]),
      f1: col(tel, (r) => r.f[0]),
      f2: col(tel, (r) => r.f[1]),
      share: col(tel, (r) => (r.f[0] + r.f[1] > 0 ? r.f[0] / (r.f[0] + r.f[1]) : null)),
      rho: col(tel, (r) => nearest(s.reference, r.t).rho),
    },
    velocities: [0, 1].map((i) => {
      const cmd = thin(s.commands[i]);
      const act = veh[i];
      // The heading rate from the body rates, as the monitor and fidelity.mjs compare it.
      const yaw = act.map((r) => ({ t: r.t, r: r.psiDot }));
      return {
        cmd_t: col(cmd, (r) => r.t),
        cmd: [0, 1, 2].map((k) => col(cmd, (r) => r.v[k])).concat([col(cmd, (r) => r.psiDot)]),
        act_t: col(act, (r) => r.t),
        act: [0, 1, 2].map((k) => col(act, (r) => r.v[k])),
        yaw_t: col(yaw, (r) => r.t),
        yaw: col(yaw, (r) => r.r),
      };
    }),
  };
}

const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);

export function renderPage({ data, metrics, reproduction, recordingPath, campaignSvg }) {
  const json = JSON.stringify(data).replace(/</g, "\\u003c");
  const rows = reproduction.rows
    .map((r) => `<tr class="${r.pass === true ? "pass" : r.pass === false ? "fail" : "info"}"><td>${esc(r.claim)}</td>` +
      `<td>${esc(r.paper)}</td><td>${esc(r.ours)}</td><td>${esc(r.tolerance)}</td>` +
      `<td>${r.pass === true ? "pass" : r.pass === false ? "FAIL" : "-"}</td><td>${esc(r.note ?? "")}</td></tr>`)
    .join("\n");
  return `<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>tandem report: ${esc(data.name)}</title>
<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; }
.figure { width: 1200px; margin-bottom: 2em; }
.figure .plot { width: 1200px; }
table { border-collapse: collapse; font-size: 13px; }
td, th { border: 1px solid #ccc; padding: 3px 6px; vertical-align: top; }
tr.pass td:nth-child(5) { color: #080; } tr.fail td:nth-child(5) { color: #c00; font-weight: bold; }
pre { background: #f6f6f6; padding: 0.5em; }
</style>
<script src="plotly.min.js"></script>
</head><body>
<h1>tandem report: ${esc(data.name)}</h1>
<p>Recording <code>${esc(recordingPath)}</code>, ${r4(data.duration_s)} s simulated. Times are simulation time (physics steps).
Red lines: wind on and off; black dotted: obstacle detections (task 1 activations); blue: the rho change.</p>
<div class="figure" id="fig7"><h2>Fig. 7: vehicles, payload, obstacles; formation and cables at t = ${data.snaps.map((s) => r4(s.t)).join(", ")} s</h2><div class="plot" id="fig7-plot" style="height:1100px"></div></div>
<div class="figure" id="fig8"><h2>Fig. 8: errors per task</h2><div class="plot" id="fig8-plot" style="height:1000px"></div></div>
<div class="figure" id="fig9"><h2>Fig. 9: distribution of the load weight</h2><div class="plot" id="fig9-plot" style="height:600px"></div></div>
<div class="figure" id="fig10"><h2>Fig. 10: commanded and actual velocities</h2><div class="plot" id="fig10-plot" style="height:1650px"></div></div>
${campaignSvg ? `<div class="figure" id="campaign"><h2>Wind-tolerance campaign</h2>${campaignSvg}</div>` : ""}
<h2 id="reproduction">Reproduction of the paper's Section 6</h2>
<table><tr><th>claim</th><th>paper</th><th>this run</th><th>tolerance</th><th>result</th><th>explanation</th></tr>
${rows}
</table>
<h2>metrics.json</h2>
<pre>${esc(JSON.stringify(metrics, null, 1))}</pre>
<script>
const D = ${json};
${PAGE_SCRIPT}
</script>
</body></html>
`;
}

// The page's own drawing code (runs in the browser).
const PAGE_SCRIPT = String.raw`
const C = { ref: "#2ca02c", payload: "#006400", v1: "#1f77b4", v2: "#d62728", obst: "#000", snap: "#ff7f0e" };
const iso = (x, y, z) => [0.866 * (x - y), 0.5 * (x + y) + z]; // isometric projection for the 3-D view
function eventShapes(axes, withLabels) {
  const shapes = [], ann = [];
  const add = (list, colour, dash) => list.forEach((e) => axes.forEach((ax) => {
    shapes.push({ type: "line", xref: ax, yref: ax.replace("x", "y") + " domain", x0: e.t, x1: e.t, y0: 0, y1: 1,
      line: { color: colour, width: 1, dash } });
  }));
  add(D.events.wind, "red", "solid");
  add(D.events.detections, "black", "dot");
  add(D.events.rho, "blue", "solid");
  return shapes;
}
function views() {
  const traces = [];
  const P = D.paths;
  const views = [["x", "y", "3-D (isometric)"], [0, 1, "xy"], [0, 2, "xz"], [1, 2, "yz"]];
  views.forEach((v, i) => {
    const ax = i === 0 ? "" : String(i + 1);
    const xa = "x" + ax, ya = "y" + ax;
    const proj = (p) => i === 0 ? p[0].map((_, k) => iso(p[0][k], p[1][k], p[2][k])) : p[0].map((_, k) => [p[v[0]][k], p[v[1]][k]]);
    const line = (p, name, colour, dash, width = 1.5) => {
      const q = proj(p);
      traces.push({ x: q.map((a) => a[0]), y: q.map((a) => a[1]), mode: "lines", name, legendgroup: name,
        showlegend: i === 0, line: { color: colour, dash, width }, xaxis: xa, yaxis: ya });
    };
    line(P.reference, "payload reference", C.ref, "dot");
    line(P.payload, "payload", C.payload, "solid");
    line(P.v1, "vehicle 1", C.v1, "dashdot", 1);
    line(P.v2, "vehicle 2", C.v2, "dashdot", 1);
    P.obstacles.forEach((o, k) => { if (k === 0 || i > 0) line(o, "obstacles", C.obst, "solid", 3);
      else { line(o, "obstacles", C.obst, "solid", 3); traces[traces.length - 1].showlegend = false; } });
    D.snaps.forEach((s, k) => {
      const pts = (list) => proj([list.map((p) => p[0]), list.map((p) => p[1]), list.map((p) => p[2])]);
      const tri = pts([s.v1, s.v2, s.payload, s.v1]);
      traces.push({ x: tri.map((a) => a[0]), y: tri.map((a) => a[1]), mode: "lines", name: "formation",
        legendgroup: "formation", showlegend: i === 0 && k === 0, line: { color: C.snap, width: 1 }, xaxis: xa, yaxis: ya });
      s.cables.forEach((c) => { const q = pts(c);
        traces.push({ x: q.map((a) => a[0]), y: q.map((a) => a[1]), mode: "lines", name: "cables", legendgroup: "cables",
          showlegend: false, line: { color: "#555", width: 1 }, xaxis: xa, yaxis: ya }); });
      const m = pts([s.v1, s.v2, s.payload]);
      traces.push({ x: m.map((a) => a[0]), y: m.map((a) => a[1]), mode: "markers+text", text: ["t=" + s.t, "", ""],
        textposition: "top center", textfont: { size: 9 }, showlegend: false,
        marker: { color: [C.v1, C.v2, C.payload], size: [7, 7, 6], symbol: ["circle", "circle", "square"] }, xaxis: xa, yaxis: ya });
      const ob = pts(s.obstacles);
      if (ob.length) traces.push({ x: ob.map((a) => a[0]), y: ob.map((a) => a[1]), mode: "markers", showlegend: false,
        marker: { color: C.obst, size: 8, symbol: "x" }, xaxis: xa, yaxis: ya });
    });
  });
  const names = ["3-D (isometric projection)", "x-y", "x-z", "y-z"];
  const lab = [["", ""], ["x [m]", "y [m]"], ["x [m]", "z [m]"], ["y [m]", "z [m]"]];
  const layout = { grid: { rows: 2, columns: 2, pattern: "independent" }, margin: { t: 30 },
    annotations: names.map((n, i) => ({ text: n, showarrow: false, xref: (i ? "x" + (i + 1) : "x") + " domain",
      yref: (i ? "y" + (i + 1) : "y") + " domain", x: 0.5, y: 1.06 })) };
  lab.forEach((l, i) => { const ax = i ? String(i + 1) : "";
    layout["xaxis" + ax] = { title: { text: l[0] } };
    layout["yaxis" + ax] = { title: { text: l[1] }, scaleanchor: "x" + ax }; });
  Plotly.newPlot("fig7-plot", traces, layout, { staticPlot: false, responsive: false });
}
function panels(div, rows, height, oneLegend = false) {
  const traces = [], layout = { grid: { rows: rows.length, columns: 1, pattern: "independent" }, margin: { t: 20 },
    height, shapes: [] };
  rows.forEach((row, i) => {
    const ax = i ? String(i + 1) : "";
    row.series.forEach((s) => traces.push({ x: s.t, y: s.y, name: s.name, mode: "lines",
      line: { width: 1.2, dash: s.dash, color: s.colour }, legendgroup: s.name, showlegend: !oneLegend || i === 0,
      xaxis: "x" + ax, yaxis: "y" + ax }));
    layout["yaxis" + ax] = { title: { text: row.title } };
    layout["xaxis" + ax] = { title: { text: i === rows.length - 1 ? "t [s]" : "" }, range: [0, D.duration_s] };
    layout.shapes.push(...eventShapes(["x" + ax]));
  });
  Plotly.newPlot(div, traces, layout);
}
function tasks() {
  const T = D.tasks, t = T.t;
  panels("fig8-plot", [
    { title: "task 1: V", series: [{ t, y: T.V, name: "V" }] },
    { title: "task 2", series: [{ t, y: T.e_d, name: "distance error [m]" }, { t, y: T.e_z, name: "altitude error [m]" },
      { t, y: T.e_gamma1_rate, name: "gamma1 rate (force imbalance) [rad/s]" }] },
    { title: "task 3 [m]", series: [{ t, y: T.e_x, name: "x error" }, { t, y: T.e_y, name: "y error" }] },
    { title: "task 4 [rad]", series: [{ t, y: T.e_gamma2, name: "gamma2 error" }, { t, y: T.e_psi1, name: "psi1 error" },
      { t, y: T.e_psi2, name: "psi2 error" }] },
  ], 1000);
}
function forces() {
  const T = D.tasks, t = T.t;
  panels("fig9-plot", [
    { title: "filtered |F| [N]", series: [{ t, y: T.f1, name: "f1 (vehicle 1)" }, { t, y: T.f2, name: "f2 (vehicle 2)" }] },
    { title: "share", series: [{ t, y: T.share, name: "f1/(f1+f2)" }, { t, y: T.rho, name: "rho", dash: "dash" }] },
  ], 600);
}
function velocities() {
  const rows = [];
  const names = ["x_dot [m/s]", "y_dot [m/s]", "z_dot [m/s]", "psi_dot [rad/s]"];
  D.velocities.forEach((v, i) => names.forEach((n, k) => rows.push({ title: "v" + (i + 1) + " " + n, series: [
    { t: v.cmd_t, y: v.cmd[k], name: "commanded", dash: "dot", colour: "#000" },
    k < 3 ? { t: v.act_t, y: v.act[k], name: "actual", colour: i ? C.v2 : C.v1 }
      : { t: v.yaw_t, y: v.yaw, name: "actual", colour: i ? C.v2 : C.v1 }] })));
  panels("fig10-plot", rows, 1600, true);
}
for (const f of [views, tasks, forces, velocities]) f();
document.body.dataset.rendered = "yes";
`;
