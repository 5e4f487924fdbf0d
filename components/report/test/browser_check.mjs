// The report in a real browser: headless Chromium opens DIR/index.html from disk, with the
// network refused. Fails on any console error, page error or network request, and unless
// every figure (Figs. 7-10) drew line paths with content; saves DIR/screenshot.png.
// usage: node browser_check.mjs DIR        (exit 0 = pass)
import { join } from "node:path";
import { existsSync } from "node:fs";
import { openReport, FIGURES } from "../src/browser.mjs";

const dir = process.argv[2];
if (!dir || !existsSync(join(dir, "index.html"))) {
  console.error(`browser_check: no ${dir ?? "DIR"}/index.html`);
  process.exit(2);
}
const report = await openReport(join(dir, "index.html"));
const problems = [...report.consoleErrors.map((e) => `console: ${e}`)];
// Minimum content per figure: Fig. 7 has 4 views x (reference, payload, 2 vehicles) paths at
// least; the others one path per panel at least.
const minPaths = { fig7: 16, fig8: 4, fig9: 2, fig10: 8 };
for (const f of report.figures) {
  if (f.missing) problems.push(`${f.id}: not on the page`);
  else if (f.paths < minPaths[f.id]) problems.push(`${f.id}: ${f.paths} drawn line paths (${f.traces} traces), expected at least ${minPaths[f.id]}`);
  console.log(`${f.id}: ${f.traces} traces, ${f.paths} line paths, ${f.points} markers`);
}
await report.page.screenshot({ path: join(dir, "screenshot.png"), fullPage: true });
await report.close();
if (FIGURES.length !== report.figures.length) problems.push("figure list mismatch");
if (problems.length) {
  for (const p of problems) console.error(`FAIL: ${p}`);
  process.exit(1);
}
console.log(`browser check passed: ${FIGURES.join(", ")} rendered, no console error; ${join(dir, "screenshot.png")}`);
