// The configurator in Debian's headless chromium (puppeteer-core, no browser download): the page is
// served, a preset renders (one closed-form part and the conjugate circular spline) closed and within
// 0.1 % of native OpenSCAD 2021.01's volume, an invalid slider value shows the library's error beside
// its control, the zip holds every part + design.toml + design.json, and a screenshot is taken.
// FOURARC_SLOW=1: every part of every preset. FOURARC_UPDATE_SCREENSHOT=1 writes docs/images/configurator.png.
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";
import { stlClosed, stlTriangles, stlVolume } from "../src/stl.js";
import { serve } from "../tools/serve.mjs";
import { ROOT, SLOW, browserSkipReason, nativeVolume, unzip, which } from "./helpers.mjs";

const skip = browserSkipReason();
const PRESETS = Object.keys(JSON.parse(fs.readFileSync(path.join(ROOT, "web", "controls.json"), "utf8")).presets);
const PARTS = ["wave_generator", "flex_spline", "circular_spline", "motor_mount", "housing", "output_flange", "end_cover"];
const FAST = [["robot_joint_40", "motor_mount"], ["robot_joint_40", "circular_spline"]];
const CASES = SLOW ? PRESETS.flatMap((p) => PARTS.map((part) => [p, part])) : FAST;
let server, browser, page, url, downloads;
const timings = {};

before(async () => {
  if (skip) return;
  const { default: puppeteer } = await import("puppeteer-core");
  server = await serve(0);
  url = `http://127.0.0.1:${server.address().port}/web/`;
  browser = await puppeteer.launch({ executablePath: which("chromium"), headless: true,
                                     args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"] });
  page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  page.on("pageerror", (err) => console.error("page error:", err.message));
  downloads = fs.mkdtempSync(path.join(os.tmpdir(), "fourarc-dl-"));
  const cdp = await page.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.fourarc?.ready === true, { timeout: 60_000 });
  timings.ready = (Date.now() - t0) / 1000;
  await page.evaluate(() => window.fourarc.updated);
  timings.firstPart = (Date.now() - t0) / 1000;
});

after(async () => {
  await browser?.close();
  server?.close();
  if (!skip) console.log(`# web timings: ${JSON.stringify(timings)}`);
});

async function renderInPage(preset, part) {
  return page.evaluate(async (preset, part) => {
    await window.fourarc.loadPreset(preset);
    const t0 = performance.now();
    const entry = await window.fourarc.renderPart(part);
    return { stl: Array.from(entry.stl), seconds: (performance.now() - t0) / 1000 };
  }, preset, part);
}

for (const [preset, part] of CASES) {
  test(`${preset}/${part}: closed, volume within 0.1 % of native 2021.01`, { skip: skip ?? false, timeout: 900_000 },
    async () => {
      const { stl, seconds } = await renderInPage(preset, part);
      timings[`${preset}/${part}`] = Number(seconds.toFixed(2));
      const tris = stlTriangles(new Uint8Array(stl));
      assert.ok(stlClosed(tris), `${preset}/${part}: the STL is not closed`);
      const volume = stlVolume(tris);
      const native = nativeVolume(preset, part);
      if (native === null) return void console.log(`# ${preset}/${part}: no native OpenSCAD to compare`);
      const rel = (volume - native) / native;
      console.log(`# ${preset}/${part}: web ${volume.toFixed(2)} native ${native.toFixed(2)} mm3 (${rel.toExponential(1)}), ${seconds.toFixed(1)} s`);
      assert.ok(Math.abs(rel) < 1e-3, `${preset}/${part}: web ${volume} vs native ${native}`);
    });
}

test("an invalid slider value shows the library's error beside the control", { skip: skip ?? false }, async () => {
  await page.evaluate(() => window.fourarc.loadPreset("robot_joint_40"));
  await page.evaluate(() => {
    const el = document.getElementById("in-zc");
    el.value = "81";
    el.dispatchEvent(new Event("change"));
  });
  await page.evaluate(() => window.fourarc.updated);
  const error = await page.$eval("#err-zc", (el) => el.textContent);
  assert.match(error, /^zc: zc - zf = 1 must be a positive multiple of 2/);
  assert.ok(await page.$eval("#row-zc", (el) => el.classList.contains("bad")));
  await page.evaluate(() => window.fourarc.loadPreset("robot_joint_40"));
  assert.equal(await page.$eval("#err-zc", (el) => el.textContent), "");
});

test("the zip holds every part, design.toml and design.json (= fourarc design --json)", { skip: skip ?? false, timeout: 900_000 },
  async () => {
    await page.evaluate(() => window.fourarc.loadPreset("robot_joint_40"));
    const t0 = Date.now();
    await page.click("#download-zip");
    const file = path.join(downloads, "robot_joint_40.zip");
    while (!fs.existsSync(file)) {
      assert.ok(Date.now() - t0 < 600_000, "no zip downloaded");
      await new Promise((r) => setTimeout(r, 250));
    }
    await new Promise((r) => setTimeout(r, 500));
    timings.zip = (Date.now() - t0) / 1000;
    const entries = unzip(new Uint8Array(fs.readFileSync(file)));
    assert.deepEqual(Object.keys(entries).sort(), [...PARTS.map((p) => `${p}.stl`), "design.json", "design.toml"].sort());
    for (const p of PARTS) assert.ok(stlClosed(stlTriangles(entries[`${p}.stl`])), `${p}.stl is not closed`);
    const design = JSON.parse(new TextDecoder().decode(entries["design.json"]));
    const fourarc = path.join(ROOT, ".venv", "bin", "fourarc");
    if (!fs.existsSync(fourarc)) return void console.log("# no .venv/bin/fourarc to compare design.json with");
    const tomlPath = path.join(downloads, "design.toml");
    fs.writeFileSync(tomlPath, entries["design.toml"]);
    for (const config of [path.join(ROOT, "examples", "robot_joint_40.toml"), tomlPath]) {
      const python = JSON.parse(execFileSync(fourarc, ["design", "--config", config, "--json"], { encoding: "utf8" }));
      assert.deepEqual(design.inputs, python.inputs, `${config}: inputs differ`);
      // less the two rating keys of `fourarc rate`, as fourarc build's design.json
      assert.deepEqual(Object.keys(design.results), Object.keys(python.results).filter((k) => !["rated_torque_Nm", "limited_by"].includes(k)),
                       `${config}: results keys`);
      assert.deepEqual(Object.keys(design.as_assembled), Object.keys(python.as_assembled), `${config}: as_assembled keys`);
      // Python's design warnings come first, then the mesh check's (which the page leaves out)
      assert.deepEqual(design.warnings, python.warnings.slice(0, design.warnings.length), `${config}: warnings`);
      for (const [k, v] of Object.entries(design.results)) {
        assert.ok(k in python.results, `${k} is not in fourarc design --json`);
        const w = python.results[k];
        assert.ok(v === w || Math.abs(v - w) <= 1e-9 * Math.max(1, Math.abs(w)), `${k}: page ${v}, python ${w}`);
      }
    }
  });

test("screenshot of the exploded assembly", { skip: skip ?? false, timeout: 900_000 }, async () => {
  await page.evaluate(async () => {
    await window.fourarc.loadPreset("robot_joint_40");
    const explode = document.getElementById("explode");
    explode.value = "25";
    explode.dispatchEvent(new Event("input"));
    const part = document.getElementById("part");
    part.value = "assembly";
    part.dispatchEvent(new Event("change"));
    await window.fourarc.updated;
  });
  const frames = await page.evaluate(() => window.fourarc.frames);
  await new Promise((r) => setTimeout(r, 300));
  assert.equal(await page.evaluate(() => window.fourarc.frames), frames, "the preview redrew with nothing changed");
  const target = process.env.FOURARC_UPDATE_SCREENSHOT ? path.join(ROOT, "docs", "images", "configurator.png")
    : path.join(ROOT, "build", "web", "configurator.png");
  fs.mkdirSync(path.dirname(target), { recursive: true });
  await page.screenshot({ path: target });
  assert.ok(fs.statSync(target).size > 20_000, "the screenshot is nearly empty");
});
