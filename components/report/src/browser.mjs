// Headless Chromium (Debian's /usr/bin/chromium, driven by playwright-core): opens a report
// page from disk, collects console errors and page errors, checks through the DOM that every
// figure rendered plot content, and saves screenshots. Used for the PNGs of `tandem report`
// and by the browser test.
import { mkdtemp, rm } from "node:fs/promises";
import { existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

export const FIGURES = ["fig7", "fig8", "fig9", "fig10"];

export function chromiumPath() {
  const p = process.env.TANDEM_CHROMIUM ?? "/usr/bin/chromium";
  if (!existsSync(p)) throw new Error(`no Chromium at ${p} (deploy/install-deps.sh installs Debian's chromium; TANDEM_CHROMIUM names another)`);
  return p;
}

/// Opens `page.html`, waits for the drawing to finish, and returns
/// { consoleErrors, figures: [{ id, traces, points, paths }], page, close }.
export async function openReport(htmlPath) {
  const profile = await mkdtemp(join(tmpdir(), "tandem-report-chromium-"));
  // A fresh profile, and nothing that reaches the network by itself.
  // A fresh profile (playwright passes it as --user-data-dir), and nothing that reaches the
  // network by itself.
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath(),
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
      "--disable-sync", "--no-first-run"],
  }).catch(async (e) => {
    await rm(profile, { recursive: true, force: true });
    throw e;
  });
  const close = async () => {
    await context.close();
    await rm(profile, { recursive: true, force: true });
  };
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    const consoleErrors = [];
    page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
    // A page error ends the wait for the drawing at once: the page will not finish.
    let pageFailed;
    const failed = new Promise((resolveFailed) => { pageFailed = resolveFailed; });
    page.on("pageerror", (e) => { consoleErrors.push(`page error: ${e.message}`); pageFailed(); });
    page.on("requestfailed", (r) => consoleErrors.push(`request failed: ${r.url()}`));
    // Offline: any request that leaves the file system is refused and counted as an error.
    await page.route((url) => !url.href.startsWith("file:"), (route) => {
      consoleErrors.push(`network request: ${route.request().url()}`);
      return route.abort();
    });
    await page.goto(pathToFileURL(resolve(htmlPath)).href, { waitUntil: "load" });
    await Promise.race([
      page.waitForFunction(() => document.body.dataset.rendered === "yes", null, { timeout: 120000 }).catch(() => {
        consoleErrors.push("the page did not finish drawing within 120 s");
      }),
      failed,
    ]);
    const figures = await page.evaluate((ids) => ids.map((id) => {
      const root = document.getElementById(id);
      if (!root) return { id, missing: true, traces: 0, points: 0, paths: 0 };
      // Plot content: drawn line paths (a move and at least one line segment), and marker points.
      const paths = [...root.querySelectorAll(".scatterlayer .trace path.js-line")].filter((p) => /M[-\d.e]+,[-\d.e]+L/.test(p.getAttribute("d") ?? ""));
      const points = root.querySelectorAll(".scatterlayer .trace .points path").length;
      return { id, missing: false, traces: root.querySelectorAll(".scatterlayer .trace").length, paths: paths.length, points };
    }), FIGURES);
    return { consoleErrors, figures, page, close };
  } catch (e) {
    await close();
    throw e;
  }
}

/// One PNG per figure (fig7.png ...) and the whole page, into `dir`.
export async function capture(report, dir) {
  const written = [];
  for (const id of FIGURES) {
    const el = await report.page.$(`#${id}`);
    if (!el) continue;
    const file = join(dir, `${id}.png`);
    await el.screenshot({ path: file });
    written.push(file);
  }
  return written;
}
