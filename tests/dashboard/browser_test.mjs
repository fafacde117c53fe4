// The dashboard end to end: a simulated search over loopback DDS, lookout_dashboard started
// before it (and a second one after it ended), and the page loaded in headless Chromium. The
// test waits until the found-objects table lists every object the search reports in
// results.json, checks that the map and the camera frame are drawn, saves screenshots, and
// then restarts the search (split across processes this time) to see the page follow it.
import { spawn } from "node:child_process";
import { randomBytes } from "node:crypto";
import fs from "node:fs";
import { createRequire } from "node:module";
import os from "node:os";
import path from "node:path";

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
const require = createRequire(path.join(args.work, "package.json"));
const { chromium } = require("playwright-core");

const started = Date.now();
const log = (...m) => console.log(`[${((Date.now() - started) / 1000).toFixed(1)} s]`, ...m);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const children = [];

function start(name, cmd, argv) {
  const out = fs.openSync(path.join(args.work, name + ".log"), "w");
  const child = spawn(cmd, argv, { stdio: ["ignore", out, out] });
  child.logName = name;
  child.exited = new Promise((resolve) => child.on("exit", (code, signal) => resolve(code ?? signal)));
  children.push(child);
  log(`started ${name}: ${cmd} ${argv.join(" ")}`);
  return child;
}
const logText = (name) => fs.readFileSync(path.join(args.work, name + ".log"), "utf8");

async function waitFor(what, fn, timeoutMs, everyMs = 200) {
  const until = Date.now() + timeoutMs;
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() > until) throw new Error(`timed out after ${timeoutMs / 1000} s waiting for ${what}`);
    await sleep(everyMs);
  }
}

async function startDashboard(name, token) {
  const d = start(name, args.dashboard, ["--listen", "127.0.0.1:0", "--token", token]);
  const url = await waitFor(`${name} to listen`, () => {
    const m = logText(name).match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
    return m && m[1];
  }, 20000);
  log(`${name} serves ${url}`);
  return { process: d, url };
}

function searchRun(name, launch, objects, runDir) {
  fs.rmSync(runDir, { recursive: true, force: true });
  // The search stays up when done (latched topics stay available) until the test stops it.
  return start(name, args.container, [
    path.join(args.source, "launch_scripts", launch),
    "--set", `search.objects:=[${objects.join(",")}]`,
    "--set", `search.run_dir:=${runDir}`,
    "--set", "search.shutdown_when_done:=false",
    "--duration", "500"]);
}

function results(runDir) {
  try {
    return JSON.parse(fs.readFileSync(path.join(runDir, "results.json"), "utf8"));
  } catch {
    return null;  // not written yet, or being rewritten
  }
}

async function searchDone(child, runDir) {
  return waitFor(`${child.logName} to finish (results.json state "done")`, async () => {
    if (child.exitCode !== null) throw new Error(`${child.logName} exited early:\n${logText(child.logName)}`);
    const r = results(runDir);
    return r && r.state === "done" ? r : null;
  }, 400000, 250);
}

async function stop(child) {
  if (child.exitCode === null && child.signalCode === null) child.kill("SIGINT");
  const code = await Promise.race([child.exited, sleep(15000).then(() => "timeout")]);
  if (code === "timeout") child.kill("SIGKILL");
  return code;
}

// What the page shows, read from its DOM and canvases.
async function pageView(page) {
  return page.evaluate(() => {
    function drawn(id) {
      const c = document.getElementById(id);
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      const colors = new Set();
      let differing = 0;
      for (let i = 0; i < d.length; i += 4) {
        const rgb = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
        if (colors.size < 1000) colors.add(rgb);
        if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 30) differing++;
      }
      return { width: c.width, height: c.height, colors: colors.size, differing: differing / (d.length / 4) };
    }
    return {
      rows: [...document.querySelectorAll("#found-table tbody tr")].map((tr) => tr.dataset.object),
      map: drawn("map"),
      camera: drawn("camera"),
      frameSeq: document.getElementById("camera").dataset.frameSeq || null,
      connection: document.getElementById("connection").textContent,
      state: document.getElementById("search-state").textContent,
    };
  });
}

async function waitForTable(page, names, what) {
  const want = [...names].sort().join(",");
  await waitFor(`${what}: the found-objects table to list ${want}`, async () => {
    const v = await pageView(page);
    return [...v.rows].sort().join(",") === want;
  }, 60000, 250);
}

function checkDrawn(view, what) {
  if (!(view.map.colors >= 5 && view.map.differing > 0.02)) {
    throw new Error(`${what}: the map canvas looks blank: ${JSON.stringify(view.map)}`);
  }
  if (!view.frameSeq) throw new Error(`${what}: no camera frame was drawn`);
  // A frame zoomed onto a plain wall is nearly uniform, so only the colour count is asked: the
  // sensor noise of a real frame gives many, an undrawn canvas has one.
  if (!(view.camera.colors >= 50)) {
    throw new Error(`${what}: the camera canvas looks blank: ${JSON.stringify(view.camera)}`);
  }
}

async function fetchState(url, token) {
  const r = await fetch(url + "api/state", { headers: { Authorization: `Bearer ${token}` } });
  if (!r.ok) throw new Error(`GET api/state: ${r.status}`);
  return r.json();
}

let browser = null;
let profile = null;
async function main() {
  const token = randomBytes(16).toString("hex");
  const a = await startDashboard("dashboard", token);

  // Requests without the token, or with a wrong one, are refused.
  for (const [headers, query, code] of [[{}, "", 401], [{}, "?token=wrong-token", 403],
                                        [{ Authorization: "Bearer wrong-token" }, "", 403]]) {
    const r = await fetch(a.url + "api/state" + query, { headers });
    if (r.status !== code) throw new Error(`expected ${code} for ${JSON.stringify(headers)} ${query}, got ${r.status}`);
  }
  log("requests without the right token are refused (401 / 403)");

  // A fresh profile (Chromium's --user-data-dir) for every run.
  profile = fs.mkdtempSync(path.join(os.tmpdir(), "lookout-chromium-"));
  browser = await chromium.launchPersistentContext(profile, {
    executablePath: args.chromium,
    headless: true,
    viewport: { width: 1366, height: 768 },  // a laptop screen
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--disable-dev-shm-usage"],
  });
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  // Anything the page asks of another host would be a CDN: there must be none.
  const foreign = [];
  page.on("request", (r) => { if (!r.url().startsWith(a.url)) foreign.push(r.url()); });
  await page.goto(a.url + "?token=" + token);
  log("page loaded before the search started");

  // 1. The search, in one container; the page is open from the start.
  const run1 = path.join(args.work, "run1");
  const objects1 = ["book", "rice"];
  const search1 = searchRun("search1", "sim_search.launch.yaml", objects1, run1);
  await waitFor("the page to go live", async () => (await pageView(page)).connection === "live", 30000);
  const r1 = await searchDone(search1, run1);
  const found1 = r1.found.map((f) => f.object);
  log(`search 1 done: found ${found1.join(", ") || "nothing"} of ${objects1.join(", ")}`);
  if (found1.length === 0) throw new Error("search 1 found nothing: the table would have nothing to show");
  await waitForTable(page, found1, "dashboard started before the search");
  let view = await pageView(page);
  checkDrawn(view, "dashboard started before the search");
  const state1 = await fetchState(a.url, token);
  if (!state1.plan || state1.plan.views.length === 0) throw new Error("no plan in the state");
  if (!(state1.plan.views_done > 0)) throw new Error("no view marked done: " + JSON.stringify(state1.plan).slice(0, 400));
  if (state1.path.length < 2) throw new Error("no robot path in the state");
  for (const f of r1.found) {
    const shown = state1.found.find((s) => s.object === f.object);
    const d = Math.hypot(shown.position[0] - f.position[0], shown.position[1] - f.position[1]);
    if (d > 1e-6) throw new Error(`${f.object}: the dashboard shows ${shown.position}, results.json says ${f.position}`);
  }
  await page.screenshot({ path: path.join(args.work, "dashboard.png"), fullPage: true });
  log(`table, map (${view.map.colors} colours) and camera frame ${view.frameSeq} drawn; screenshot dashboard.png`);

  // 2. A dashboard started after the search ended shows the same: map, plan and found objects
  //    are latched.
  const b = await startDashboard("dashboard_late", token);
  const late = await browser.newPage();
  late.on("pageerror", (e) => errors.push(String(e)));
  await late.goto(b.url + "?token=" + token);
  await waitForTable(late, found1, "dashboard started after the search");
  const lateState = await fetchState(b.url, token);
  if (!lateState.map || !lateState.graph || !lateState.plan) {
    throw new Error("the late dashboard lacks the map, graph or plan");
  }
  // Status and the views searched are latched too (the plan marks them done).
  if (!lateState.status || lateState.status.state !== "done") {
    throw new Error("the late dashboard lacks the final status: " + JSON.stringify(lateState.status));
  }
  if (!(lateState.plan.views_done > 0)) {
    throw new Error("the late dashboard shows no views done: " + JSON.stringify(lateState.plan.views_done));
  }
  await waitFor("the late page to draw the map", async () => {
    const v = await pageView(late);
    return v.map.colors >= 5 && v.map.differing > 0.02;
  }, 20000);
  await late.screenshot({ path: path.join(args.work, "dashboard_late.png"), fullPage: true });
  log("a dashboard started after the search shows the same found objects, map and plan");
  await late.close();
  await stop(b.process);

  // 3. The search restarted, split across processes, while the dashboard runs: the page drops
  //    the old search and follows the new one.
  const epoch = state1.search_epoch;
  if ((await stop(search1)) !== 0) throw new Error("search 1 did not stop cleanly:\n" + logText("search1"));
  const run2 = path.join(args.work, "run2");
  const objects2 = ["book"];
  const search2 = searchRun("search2", "sim_search_split.launch.yaml", objects2, run2);
  const r2 = await searchDone(search2, run2);
  const found2 = r2.found.map((f) => f.object);
  log(`search 2 (split launch) done: found ${found2.join(", ") || "nothing"}`);
  await waitForTable(page, found2, "after the search was restarted");
  const state2 = await fetchState(a.url, token);
  if (!(state2.search_epoch > epoch)) throw new Error(`the restart was not noticed (epoch ${state2.search_epoch})`);
  view = await pageView(page);
  checkDrawn(view, "after the restart");
  await page.screenshot({ path: path.join(args.work, "dashboard_restarted.png"), fullPage: true });
  await stop(search2);

  if (foreign.length) throw new Error("the page asked for resources elsewhere: " + foreign.join(", "));
  if (errors.length) throw new Error("the page reported errors: " + errors.join("; "));
  const dashLog = logText("dashboard");
  if (/\[(error|critical)\]/.test(dashLog)) throw new Error("the dashboard logged errors:\n" + dashLog);
  log("ok: screenshots in " + args.work);
}

let failed = false;
try {
  await main();
} catch (e) {
  failed = true;
  console.error("FAILED:", e.message);
  for (const c of children) {
    try { console.error(`--- ${c.logName}.log (last lines) ---\n` + logText(c.logName).split("\n").slice(-25).join("\n")); } catch { /* none */ }
  }
} finally {
  if (browser) await browser.close().catch(() => {});
  for (const c of children) await stop(c);
  if (profile) fs.rmSync(profile, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
