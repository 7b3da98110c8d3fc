// The page `mambosim view` writes, in a real browser: Debian's Chromium, headless, driven through
// the DevTools protocol by puppeteer-core (viewer/package.json).
//
//   NODE_PATH=<build>/viewer/node_modules node viewer_browser.js VIEW.html SCREENSHOT.png EXPECT.json
//
// EXPECT.json (written by viewer_browser_check.py from the runs' own timeseries files) holds the
// run labels the page must show, how many time-series charts, and, per run, its position at a few
// times. Checked: the page loads with no console error, no page error and no request for anything
// but itself; every run is in the legend; the WebGL canvas is not blank (its screenshot has many
// distinct colours and pixels of each run's colour); moving the time slider (as a user does, with
// input events) moves each vehicle to where its time series says it was at that time; play
// advances time. The screenshot is kept.
"use strict";
const fs = require("fs");
const path = require("path");
const puppeteer = require("puppeteer-core");

const [html, shot, expectFile] = process.argv.slice(2);
const expect = JSON.parse(fs.readFileSync(expectFile, "utf8"));
const failures = [];
const fail = (m) => { failures.push(m); console.error(`FAIL: ${m}`); };

function chromium() {
  for (const p of [process.env.CHROMIUM, "/usr/bin/chromium", "/usr/bin/chromium-browser"])
    if (p && fs.existsSync(p)) return p;
  return null;
}

(async () => {
  const exe = chromium();
  if (!exe) { console.error("no chromium (scripts/setup-deps installs it)"); process.exit(77); }
  const browser = await puppeteer.launch({
    executablePath: exe,
    headless: true,
    // --no-sandbox: Chromium refuses to start as root with its sandbox (CI runs as root);
    // SwiftShader: WebGL without a GPU.
    args: ["--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--ignore-gpu-blocklist",
           "--window-size=1400,900"],
  });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 900 });
    const url = "file://" + path.resolve(html);
    page.on("console", (m) => {
      console.log(`console.${m.type()}: ${m.text()}`);
      if (m.type() === "error") fail(`console error: ${m.text()}`);
    });
    page.on("pageerror", (e) => fail(`page error: ${e.message}`));
    page.on("request", (r) => { if (r.url() !== url) fail(`the page requested ${r.url()}`); });
    await page.goto(url, { waitUntil: "load" });
    await page.waitForFunction(() => window.mambosimViewer && window.mambosimViewer.ready, { timeout: 60000 });

    const labels = await page.evaluate(() => window.mambosimViewer.runs);
    if (JSON.stringify(labels) !== JSON.stringify(expect.labels))
      fail(`runs loaded: ${JSON.stringify(labels)}, expected ${JSON.stringify(expect.labels)}`);
    const legend = await page.$eval(".legend", (e) => e.textContent);
    for (const l of expect.labels) if (!legend.includes(l)) fail(`the legend does not show ${l}`);
    const charts = await page.evaluate(() => window.mambosimViewer.charts());
    if (charts !== expect.charts) fail(`${charts} charts, expected ${expect.charts}`);

    // The slider, moved as a user moves it: keyboard focus and an input event with a new value.
    const slider = await page.$("input.slider");
    for (const probe of expect.probes) {
      await slider.evaluate((s, t) => { s.value = String(t); s.dispatchEvent(new Event("input", { bubbles: true })); }, probe.t);
      const now = await page.evaluate(() => window.mambosimViewer.time());
      if (Math.abs(now - probe.t) > 1e-9) fail(`slider to ${probe.t} s: the page is at ${now} s`);
      for (let k = 0; k < probe.positions.length; ++k) {
        const p = await page.evaluate((i) => window.mambosimViewer.vehiclePosition(i), k);
        const want = probe.positions[k];
        const gap = Math.hypot(p[0] - want[0], p[1] - want[1], p[2] - want[2]);
        // The page interpolates between its decimated samples: within the distance flown
        // between two of them (expect.tolerance_m).
        if (!(gap <= expect.tolerance_m))
          fail(`t = ${probe.t} s, run ${k}: vehicle drawn at ${p.map((v) => v.toFixed(4))}, its time series says ${want.map((v) => v.toFixed(4))} (${gap.toExponential(2)} m off)`);
      }
    }
    const first = expect.probes[0], last = expect.probes[expect.probes.length - 1];
    const moved = Math.hypot(...first.positions[0].map((v, i) => v - last.positions[0][i]));
    if (moved < 0.05) fail(`the probes are too close together to show motion (${moved} m)`);

    // Play: time advances by itself.
    await slider.evaluate((s) => { s.value = "0"; s.dispatchEvent(new Event("input", { bubbles: true })); });
    await page.click("button.play");
    const advanced = await page.waitForFunction(() => window.mambosimViewer.time() > 0.2, { timeout: 30000 })
      .then(() => true, () => false);
    const played = await page.evaluate(() => window.mambosimViewer.time());
    await page.click("button.play");  // pause
    if (!advanced) fail(`play: time did not advance (${played} s after 30 s)`);
    const paused = await page.evaluate(() => window.mambosimViewer.time());
    await new Promise((r) => setTimeout(r, 500));
    if (await page.evaluate(() => window.mambosimViewer.time()) !== paused) fail("pause: time still advances");

    // The screenshot at a time where every run is in the air, then the pixel check of its canvas.
    await slider.evaluate((s, t) => { s.value = String(t); s.dispatchEvent(new Event("input", { bubbles: true })); }, expect.screenshot_t);
    if (expect.scroll_to)  // bring the named chart into view for the screenshot
      await page.evaluate((title) => {
        const c = [...document.querySelectorAll(".chart")].find((e) => e.querySelector(".u-title")?.textContent.includes(title));
        if (c) c.scrollIntoView({ block: "start" });
      }, expect.scroll_to);
    await new Promise((r) => setTimeout(r, 300));
    await page.screenshot({ path: shot });
    const stats = await page.evaluate((colors) => {
      const c = document.querySelector(".view3d canvas");
      const gl = c.getContext("webgl2") || c.getContext("webgl");
      const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
      const px = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      const distinct = new Set();
      const near = colors.map(() => 0);
      const rgb = colors.map((hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16)));
      let background = 0;
      for (let i = 0; i < px.length; i += 4) {
        distinct.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
        if (px[i] === 0xf4 && px[i + 1] === 0xf6 && px[i + 2] === 0xf8) background++;
        rgb.forEach((c, k) => { if (Math.abs(px[i] - c[0]) + Math.abs(px[i + 1] - c[1]) + Math.abs(px[i + 2] - c[2]) < 60) near[k]++; });
      }
      return { w, h, distinct: distinct.size, background: background / (w * h), near };
    }, expect.colors);
    console.log(`canvas ${stats.w}x${stats.h}: ${stats.distinct} distinct colours, ${(100 * stats.background).toFixed(1)} % background, pixels per run colour ${stats.near}`);
    if (stats.w < 300 || stats.h < 200) fail(`canvas only ${stats.w}x${stats.h}`);
    if (stats.distinct < 50) fail(`the canvas is blank or nearly (${stats.distinct} distinct colours)`);
    if (stats.background > 0.995 || stats.background < 0.2) fail(`background covers ${(100 * stats.background).toFixed(1)} % of the canvas`);
    stats.near.forEach((n, k) => { if (n < 30) fail(`run ${k} (${expect.colors[k]}) has ${n} pixels of its colour on the canvas`); });
  } finally {
    await browser.close();
  }
  if (failures.length) process.exit(1);
  console.log(`viewer in Chromium: ${expect.labels.length} runs, ${expect.probes.length} slider positions checked, screenshot ${shot}`);
})().catch((e) => { console.error(e); process.exit(1); });
