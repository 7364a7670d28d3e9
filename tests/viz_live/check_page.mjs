// fuzzynav-viz's built-in page in a real browser: Debian's Chromium, headless, driven by
// puppeteer-core (issue 21).
//   node check_page.mjs --url http://127.0.0.1:PORT/ --robot ROBOT --chromium PATH
//                       --screenshot FILE [--timeout-s S]
// Opens the page and checks that: it connects; the robot's row appears with a state
// (tr[data-robot=ROBOT] .state) that reaches "active"; the world canvas (#world) changes between
// two frames taken a second apart, and the page's frame counter (body[data-frames]) goes on; the
// timing plot (#timing) is drawn; the page requested nothing but its own server (no CDN) and
// threw no error. Saves a screenshot of the whole page to FILE.
import puppeteer from "puppeteer-core";

import { checker, parseArgs, sleep } from "./common.mjs";

const args = parseArgs();
const url = args.url;
const robot = args.robot ?? "robot1";
const check = checker("check_page", Number(args["timeout-s"] ?? 60) * 1000);
const { fail } = check;

const origin = new URL(url);
const browser = await puppeteer.launch({
  executablePath: args.chromium ?? "/usr/bin/chromium",
  headless: true,
  // As root in a container: no sandbox; no GPU; /dev/shm may be small.
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,860"],
  defaultViewport: { width: 1280, height: 860 },
});
try {
  const page = await browser.newPage();
  const foreign = [];
  page.on("request", (req) => {
    const u = new URL(req.url());
    if (u.host !== origin.host && u.protocol !== "data:") foreign.push(req.url());
  });
  page.on("pageerror", (e) => fail(`page error: ${e.message}`));
  page.on("console", (m) => {
    if (m.type() === "error") fail(`console error: ${m.text()}`);
  });
  const response = await page.goto(url, { waitUntil: "load", timeout: 15000 });
  if (!response.ok()) fail(`GET ${url}: HTTP ${response.status()}`);
  const csp = response.headers()["content-security-policy"] ?? "";
  if (!csp.includes("'self'")) fail(`no Content-Security-Policy limiting the page to itself: "${csp}"`);

  await page.waitForFunction(() => document.querySelector("#connection")?.textContent?.includes("connected") &&
    !document.querySelector("#connection").textContent.includes("disconnected"), { timeout: 15000 });
  const row = `tr[data-robot="${robot}"] .state`;
  await page.waitForSelector(row, { timeout: 20000 });
  await page.waitForFunction((sel) => document.querySelector(sel)?.textContent?.trim() === "active", { timeout: 20000 }, row);
  const state = await page.$eval(row, (e) => e.textContent.trim());
  console.log(`check_page: ${robot} listed, state "${state}"`);

  // Two frames of the world canvas a second apart, once planner views arrive.
  await page.waitForFunction(() => Number(document.body.dataset.frames ?? 0) >= 3, { timeout: 20000 });
  const frame = () => page.$eval("#world", (c) => ({ data: c.toDataURL("image/png"), w: c.width, h: c.height }));
  const framesA = await page.evaluate(() => Number(document.body.dataset.frames));
  const a = await frame();
  await sleep(1500);
  const b = await frame();
  const framesB = await page.evaluate(() => Number(document.body.dataset.frames));
  if (!(a.w > 100 && a.h > 100)) fail(`world canvas ${a.w}x${a.h}`);
  if (a.data === b.data) fail("the world canvas did not change between two frames 1.5 s apart");
  if (!(framesB > framesA)) fail(`frame counter did not advance (${framesA} -> ${framesB})`);
  console.log(`check_page: world canvas ${a.w}x${a.h} changed; frames ${framesA} -> ${framesB}`);
  // The timing plot has something drawn: not every pixel the same.
  const plotted = await page.$eval("#timing", (c) => {
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < d.length && colours.size < 4; i += 4 * 7) colours.add(`${d[i]},${d[i + 1]},${d[i + 2]},${d[i + 3]}`);
    return colours.size;
  });
  if (plotted < 3) fail("the timing plot looks empty");
  await page.screenshot({ path: args.screenshot, fullPage: true });
  console.log(`check_page: screenshot ${args.screenshot}`);
  if (foreign.length) fail(`requests beyond the viewer: ${foreign.join(", ")}`);
} catch (e) {
  fail(`exception: ${e.stack ?? e}`);
} finally {
  await browser.close();
}
check.finish();
