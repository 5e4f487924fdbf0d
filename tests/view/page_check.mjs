// tandem's live page in headless Chromium (Debian's /usr/bin/chromium, WebGL through SwiftShader),
// during a run: fails on any console error or page error, on any request that leaves the view
// server (no CDN, nothing from outside), unless the status line shows the run's simulated time,
// and unless both the 3D canvas and the plots change between two screenshots 1 s apart.
//   node page_check.mjs http://127.0.0.1:PORT/ OUT_DIR     (exit 0 = pass; OUT_DIR gets the screenshots,
//   and the empty file OUT_DIR/connected once the page is connected: the test then starts its run)
import { mkdtemp, rm, writeFile } from "node:fs/promises";
import { existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "playwright-core";

const [url, out] = process.argv.slice(2);
const origin = new URL(url).origin;
const exe = process.env.TANDEM_CHROMIUM ?? "/usr/bin/chromium";
if (!existsSync(exe)) { console.log(`SKIPPED: no Chromium at ${exe}`); process.exit(77); }
const profile = await mkdtemp(join(tmpdir(), "tandem-view-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: exe, headless: true, viewport: { width: 1100, height: 640 },
  args: ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run"],
});
const problems = [];
try {
  const page = context.pages()[0] ?? (await context.newPage());
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => problems.push(`request failed: ${r.url()}`));
  await page.route((u) => u.origin !== origin, (route) => {
    problems.push(`outside request: ${route.request().url()}`);
    return route.abort();
  });
  page.on("websocket", (w) => { if (new URL(w.url()).host !== new URL(url).host) problems.push(`outside WebSocket: ${w.url()}`); });
  await page.goto(url, { waitUntil: "load" });
  // Connected: the test starts its run now (Chromium may take long to start on a loaded machine).
  await page.waitForFunction(() => /connected/.test(document.getElementById("status").textContent), null, { timeout: 120000 })
    .catch(() => problems.push("the page never connected"));
  await writeFile(join(out, "connected"), "");
  await page.waitForFunction(() => /sim time [\d.]+ s/.test(document.getElementById("status").textContent), null, { timeout: 300000 })
    .catch(() => problems.push("the status line never showed the simulated time"));
  await page.waitForTimeout(1500);
  const shot = async (sel, name) => page.locator(sel).screenshot({ path: join(out, name) });
  const scene1 = await shot("#scene", "scene-1.png"), plots1 = await shot("#plots", "plots-1.png");
  await page.waitForTimeout(1000);
  const scene2 = await shot("#scene", "scene-2.png"), plots2 = await shot("#plots", "plots-2.png");
  await page.screenshot({ path: join(out, "page.png") });
  if (scene1.equals(scene2)) problems.push("the 3D canvas did not change in 1 s");
  if (plots1.equals(plots2)) problems.push("the plots did not change in 1 s");
  const text = await page.locator("#status").textContent();
  console.log(`status line: ${text}`);
  // the scene drew something: the canvas is not one flat colour
  const spread = await page.evaluate(() => {
    const c = document.getElementById("scene");
    const g = document.createElement("canvas");
    g.width = c.width; g.height = c.height;
    const x = g.getContext("2d");
    x.drawImage(c, 0, 0);
    const d = x.getImageData(0, 0, g.width, g.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4 * 97) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return seen.size;
  });
  if (spread < 8) problems.push(`the 3D canvas has only ${spread} colours: nothing drawn`);
} finally {
  await context.close();
  await rm(profile, { recursive: true, force: true });
}
if (problems.length) { for (const p of problems) console.error(`FAIL: ${p}`); process.exit(1); }
console.log(`page check passed: no console error, no outside request, canvas and plots changed; screenshots in ${out}`);
