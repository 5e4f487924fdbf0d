#!/usr/bin/env node
// tandem report RUN.mcap -o DIR [--at t1,t2,...] [--campaign campaign.json] [--summary summary.json]
//                               [--kinematic summary.json] [--reproduction FILE] [--no-png] [--command TEXT]
// Reads a recording and writes DIR/index.html (+ plotly.min.js beside it), DIR/fig7..10.png,
// DIR/metrics.json and DIR/REPRODUCTION.md (also to FILE with --reproduction).
// --summary: the run's own summary.json; every figure it shares with the report must agree
// (fidelity.mjs disagreements()), else exit 4; its final digest goes in REPRODUCTION.md's header.
// --kinematic: the summary.json of the same scenario flown by ideal vehicles (the wind recovery's
// yardstick).
import { copyFile, mkdir, readFile, writeFile } from "node:fs/promises";
import { createRequire } from "node:module";
import { dirname, join, relative, resolve } from "node:path";
import { openRecording, readRunConfig, readRecordingMetadata, RecordingError } from "./recording.mjs";
import { readSeries, computeMetrics } from "./analysis.mjs";
import { figureData, renderPage, PAPER_INSTANTS_S } from "./page.mjs";
import { reproductionRows, reproductionMarkdown } from "./reproduction.mjs";
import { AGREEMENT_TOLERANCE, disagreements } from "./fidelity.mjs";

const USAGE = "usage: tandem report RUN.mcap -o DIR [--at t1,t2,...] [--campaign campaign.json] [--summary summary.json] [--kinematic summary.json] [--reproduction FILE] [--no-png]";
/// Exit code when --summary's figures disagree with the recording's.
const EXIT_DISAGREE = 4;

function parseArgs(argv) {
  const a = { png: true };
  for (let i = 0; i < argv.length; ++i) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value\n${USAGE}`);
      return argv[++i];
    };
    if (k === "-o" || k === "--out") a.out = val();
    else if (k === "--at") {
      const text = val();
      a.at = text.split(",").map((x) => Number(x));
      if (a.at.some((x) => !Number.isFinite(x) || x < 0)) throw new Error(`--at ${text}: expected comma-separated times in seconds, >= 0`);
    } else if (k === "--campaign") a.campaign = val();
    else if (k === "--reproduction") a.reproduction = val();
    else if (k === "--summary") a.summary = val();
    else if (k === "--kinematic") a.kinematic = val();
    else if (k === "--command") a.command = val();
    else if (k === "--no-png") a.png = false;
    else if (k.startsWith("-")) throw new Error(`unknown option ${k}\n${USAGE}`);
    else if (!a.recording) a.recording = k;
    else throw new Error(`unexpected argument ${k}\n${USAGE}`);
  }
  if (!a.recording || !a.out) throw new Error(USAGE);
  return a;
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  const t0 = Date.now();
  const rec = await openRecording(a.recording);
  let series;
  try {
    const { runConfig, config } = await readRunConfig(rec);
    series = await readSeries(rec, config);
    series.runConfig = runConfig;
    series.recordingMeta = await readRecordingMetadata(rec);
  } finally {
    await rec.close();
  }
  const cfg = series.config;
  const instants = (a.at ?? PAPER_INSTANTS_S).filter((t) => t <= cfg.duration_s + 1e-9);
  const metrics = computeMetrics(series);
  const meta = series.recordingMeta;
  metrics.recording = { file: a.recording, bytes: rec.size, config_hash: series.runConfig.config_hash.toString(16),
    mode: series.runConfig.mode, deployment: meta.deployment ?? null, dds_vendor: meta.dds_vendor ?? null };
  let campaign = null, campaignSvg = null;
  if (a.campaign) {
    campaign = await readJson("--campaign", a.campaign);
    campaignSvg = await readFile(join(dirname(a.campaign), "campaign.svg"), "utf8").catch(() => null);
    metrics.campaign = campaign.series;
  }
  const summary = a.summary ? await readJson("--summary", a.summary) : null;
  if (summary) {
    const bad = disagreements(summary, metrics);
    if (bad.length) {
      console.error(`report: error: ${a.recording} and ${a.summary} disagree on ${bad.length} figure(s) (tolerance ${AGREEMENT_TOLERANCE}):\n  ${bad.join("\n  ")}`);
      process.exit(EXIT_DISAGREE);
    }
    metrics.summary = { file: a.summary, agrees_within: AGREEMENT_TOLERANCE, final_digest: summary.final_digest ?? null,
      exit: summary.exit ?? null, real_time_factor: summary.real_time_factor ?? null, wall_s: summary.wall_s ?? null };
  }
  const kinematic = a.kinematic ? await readJson("--kinematic", a.kinematic) : null;
  const rows = reproductionRows(metrics, campaign, kinematic);
  const opt = (flag, v) => (v ? ` ${flag} ${v}` : "");
  const md = reproductionMarkdown(rows, {
    command: a.command ?? `tandem report ${a.recording} -o ${a.out}${opt("--campaign", a.campaign)}${opt("--summary", a.summary)}${opt("--kinematic", a.kinematic)}`,
    recording: a.recording,
    scenario: cfg.name,
    duration_s: cfg.duration_s,
    config_hash: metrics.recording.config_hash,
    run: `${metrics.recording.mode}, deployment ${metrics.recording.deployment ?? "unknown"}, transport ${metrics.recording.dds_vendor ?? "unknown"}`,
    summary: metrics.summary ?? null,
    kinematic: a.kinematic ?? null,
  });
  await mkdir(a.out, { recursive: true });
  const require = createRequire(import.meta.url);
  await copyFile(require.resolve("plotly.js-dist-min/plotly.min.js"), join(a.out, "plotly.min.js"));
  const html = join(a.out, "index.html");
  await writeFile(html, renderPage({ data: figureData(series, instants), metrics, reproduction: { rows }, recordingPath: a.recording, campaignSvg }));
  await writeFile(join(a.out, "metrics.json"), JSON.stringify(metrics, null, 2) + "\n");
  await writeFile(join(a.out, "REPRODUCTION.md"), md);
  if (a.reproduction) await writeFile(a.reproduction, md);
  if (a.png) {
    const { openReport, capture } = await import("./browser.mjs");
    const report = await openReport(html);
    try {
      if (report.consoleErrors.length) throw new Error(`the page has errors in Chromium: ${report.consoleErrors.join("; ")}`);
      await capture(report, a.out);
    } finally {
      await report.close();
    }
  }
  console.error(`report: ${rows.filter((r) => r.pass).length}/${rows.length} reproduction rows pass; ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  console.log(`report written: open ${resolve(html)}`);
}

async function readJson(flag, path) {
  try {
    return JSON.parse(await readFile(path, "utf8"));
  } catch (e) {
    throw new Error(`${flag} ${path}: ${e.message}`);
  }
}

main().catch((e) => {
  console.error(`report: error: ${e instanceof RecordingError ? e.message : e.message ?? e}`);
  process.exit(e instanceof RecordingError ? 3 : 1);
});
