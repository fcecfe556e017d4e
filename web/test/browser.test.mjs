// The configurator in Debian's headless chromium (puppeteer-core, no browser download): the page is
// served, a preset renders (one closed-form part and the conjugate circular spline) closed and within
// 0.1 % of native OpenSCAD 2021.01's volume; hostile values and a value past each end of every control
// are refused beside their control, naming it, with no part on screen and the zip refused; a library
// refusal clears the earlier design's preview and answers; unset values are "auto" boxes showing what
// they resolve to; the essentials come first; the answers are the preset's generated figures or, for
// a custom design, the commands; the zips (a preset's and a custom design's) hold what a maker prints
// from, dated today, and their design.toml round-trips through `fourarc design`; a screenshot is taken.
// FOURARC_SLOW=1 (make test-slow): every part of every preset, each of the hostile values, a value
// past each end of every control, and the custom zip; by default two parts and a few values of each kind
// (web/test/validate.test.mjs refuses every value without a browser). FOURARC_UPDATE_SCREENSHOT=1 writes docs/images/configurator.png.
// FOURARC_WEB_BENCH=1 (bench/bench_web.py): every part of robot_joint_40, and a zip of a parameter set none of whose parts
// is rendered yet, then the same zip again, timed by the page (the "# web timings" line; nothing is asserted on them).
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";
import { stlClosed, stlTriangles, stlVolume } from "../src/stl.js";
import { serve } from "../tools/serve.mjs";
import { ROOT, SLOW, browserSkipReason, nativeVolume, nativeVolumeOf, unzip, which, zipDates } from "./helpers.mjs";

const skip = browserSkipReason();
const PRESETS = Object.keys(JSON.parse(fs.readFileSync(path.join(ROOT, "web", "controls.json"), "utf8")).presets);
const SPEC = JSON.parse(fs.readFileSync(path.join(ROOT, "web", "controls.json"), "utf8"));
const ANSWERS = JSON.parse(fs.readFileSync(path.join(ROOT, "web", "answers.json"), "utf8"));
const FOURARC = path.join(ROOT, ".venv", "bin", "fourarc");
const PYTHON = path.join(ROOT, ".venv", "bin", "python");
const PARTS = ["wave_generator", "flex_spline", "circular_spline", "motor_mount", "housing", "output_flange", "end_cover"];
const FAST = [["robot_joint_40", "motor_mount"], ["robot_joint_40", "circular_spline"]];
const BENCH = Boolean(process.env.FOURARC_WEB_BENCH);
const CASES = SLOW ? PRESETS.flatMap((p) => PARTS.map((part) => [p, part]))
  : BENCH ? PARTS.map((part) => ["robot_joint_40", part]) : FAST;
let server, browser, page, url, downloads;
const timings = {};

// the native renders to compare with, one at a time from the start: they run on the core the page leaves idle
let nativeQueue = Promise.resolve();
function inTurn(render) {
  const volume = nativeQueue.then(render);
  nativeQueue = volume.catch(() => null);
  return volume;
}
// (in bench mode each starts only when its test asks, after the page's render: the page's timings are then
// taken with nothing else running; beside it, a native render stretched the conjugate ring's 6 s to 11)
const NATIVE = {};
function nativeOf(preset, part) {
  const key = `${preset}/${part}`;
  if (!NATIVE[key]) {
    NATIVE[key] = inTurn(() => nativeVolume(preset, part));
    NATIVE[key].catch(() => null);  // awaited (and reported) by its test
  }
  return NATIVE[key];
}
if (!skip && !BENCH) for (const [preset, part] of CASES) nativeOf(preset, part);

before(async () => {
  if (skip) return;
  const { default: puppeteer } = await import("puppeteer-core");
  server = await serve(0);
  url = `http://127.0.0.1:${server.address().port}/web/`;
  // a render takes minutes on a loaded machine: past puppeteer's default 180 s protocol timeout
  browser = await puppeteer.launch({ executablePath: which("chromium"), headless: true, protocolTimeout: 900_000,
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
      const native = await nativeOf(preset, part);
      if (native === null) return void console.log(`# ${preset}/${part}: no native OpenSCAD to compare`);
      const rel = (volume - native) / native;
      console.log(`# ${preset}/${part}: web ${volume.toFixed(2)} native ${native.toFixed(2)} mm3 (${rel.toExponential(1)}), ${seconds.toFixed(1)} s`);
      assert.ok(Math.abs(rel) < 1e-3, `${preset}/${part}: web ${volume} vs native ${native}`);
    });
}

/** Type `text` into a control (its text field for a number), let the page react; what it shows then. */
async function typeInto(name, text, tryZip = true) {
  return page.evaluate(async (name, text, tryZip) => {
    const el = document.getElementById(`num-${name}`) ?? document.getElementById(`in-${name}`);
    el.value = text;
    el.dispatchEvent(new Event("change"));
    await window.fourarc.updated;
    const errors = {};
    for (const e of document.querySelectorAll(".error")) if (e.textContent) errors[e.id.slice(4)] = e.textContent;
    // (a design that passes would render every part for the zip: only asked where a refusal is expected)
    const zip = tryZip ? await window.fourarc.zipAll().then(() => "made", (err) => err.message) : null;
    return { errors, zip, meshes: window.fourarc.meshes(), report: document.getElementById("report").textContent,
             answers: document.getElementById("answers").textContent, design: window.fourarc.design };
  }, name, text, tryZip);
}

/** The page after nothing was refused: no error shown. */
async function loaded(preset = "robot_joint_40") {
  await page.evaluate((p) => window.fourarc.loadPreset(p), preset);
  const errors = await page.$$eval(".error", (els) => els.map((e) => e.textContent).filter(Boolean));
  assert.deepEqual(errors, [], `${preset}: errors on load`);
}

test("the issue's hostile values are refused beside their control, no part shown, zip refused", { skip: skip ?? false, timeout: 600_000 },
  async () => {
    const all = [["band_width", "0.001", /^band_width: 0\.001 is below the minimum 3 mm$/],
                 ["df", "0", /^df: 0 is below the minimum/], ["df", "1e9", /^df: 1e\+09 is above the maximum/],
                 ["zc", "100000", /^zc: 100000 is above the maximum 400$/], ["zc", "-5", /^zc: -5 is below the minimum 20$/],
                 ["zc", "abc", /^zc: expected a whole number, got 'abc'$/], ["zc", "", /^zc: must be set$/],
                 ["zc", "82.5", /^zc: expected a whole number, got '82.5'$/]];
    // each case reloads the preset (a design check): by default one below a minimum, one above a maximum, a non-number
    const cases = SLOW ? all : [all[0], all[3], all[5]];
    for (const [name, text, want] of cases) {
      await loaded();
      const s = await typeInto(name, text);
      assert.deepEqual(Object.keys(s.errors), [name], `${name} = ${text}: errors ${JSON.stringify(s.errors)}`);
      assert.match(s.errors[name], want, `${name} = ${text}`);
      assert.equal(s.meshes, 0, `${name} = ${text}: a part is still shown`);
      assert.equal(s.design, null, `${name} = ${text}: a design is still reported`);
      assert.equal(s.report + s.answers, "", `${name} = ${text}: the report or answers stayed`);
      assert.equal(s.zip, `the zip is refused: ${s.errors[name]}`, `${name} = ${text}`);
    }
  });

test("a value past each end of every control is refused beside it, naming it", { skip: skip ?? false, timeout: 600_000 },
  async () => {
    await loaded();
    const refused = new Set();
    let count = 0;
    // by default one control of each kind (int, float, an optional float left auto, text); every control in the slow tier
    const kinds = ["int", "float", "unset", "text"];
    const controls = SLOW ? SPEC.controls
      : kinds.map((k) => SPEC.controls.find((c) => (k === "unset" ? "unset" in c : c.kind === k && !("unset" in c))));
    for (const c of controls) {
      const low = "unset" in c ? c.valid_min : c.min;
      const texts = c.kind === "text" ? ["x".repeat(c.max_length + 1)]
        : c.kind === "choice" ? [] : [String(Number((low - c.step).toPrecision(12))), String(Number((c.max + c.step).toPrecision(12)))];
      for (const text of texts) {
        if ("unset" in c) await page.evaluate((n) => { const b = document.getElementById(`auto-${n}`); if (b.checked) b.click(); }, c.name);
        const s = await typeInto(c.name, text);
        assert.match(s.errors[c.name] ?? "", new RegExp(`^${c.name}: `), `${c.name} = ${text.slice(0, 20)}: ${JSON.stringify(s.errors)}`);
        if (c.kind !== "text") assert.match(s.errors[c.name], /is (below the minimum|above the maximum)/, c.name);
        assert.equal(s.meshes, 0, `${c.name} = ${text}: a part is shown`);
        assert.match(s.zip, /^the zip is refused: /, `${c.name} = ${text}`);
        refused.add(c.name);
        assert.deepEqual(Object.keys(s.errors).sort(), [...refused].sort(), "each refused value, and only those, marked");
        count++;
      }
      // left refused: every later control's message must still be its own
    }
    console.log(`# ${count} values past the ends of ${controls.length} controls refused`);
    assert.ok(SLOW ? count > 100 : count === 7, `${count} values`);
    await loaded();
  });

test("a library refusal names its parameter and clears the earlier design", { skip: skip ?? false, timeout: 600_000 }, async () => {
  await loaded();
  const before = await page.evaluate(() => ({ meshes: window.fourarc.meshes(), answers: document.getElementById("answers").textContent }));
  assert.ok(before.meshes > 0 && before.answers.startsWith("ratio 40:1"), JSON.stringify(before));
  const s = await typeInto("zc", "81");
  assert.match(s.errors.zc ?? "", /^zc: zc - zf = 1 must be a positive multiple of 2/);
  assert.ok(await page.$eval("#row-zc", (el) => el.classList.contains("bad")));
  assert.equal(s.meshes, 0, "the earlier design's part is still shown");
  assert.equal(s.report + s.answers, "", "the earlier design's ratio is still shown");
  assert.match(s.zip, /^the zip is refused: zc: /);
  await loaded();
  assert.equal(await page.$eval("#err-zc", (el) => el.textContent), "");
});

test("unset values are auto boxes showing what the library resolves them to", { skip: skip ?? false, timeout: 600_000 }, async () => {
  await loaded();
  const shown = await page.evaluate(() => Object.fromEntries(["cup_length", "flank_clearance", "addendum_flex"].map((n) => [n, {
    auto: document.getElementById(`auto-${n}`).checked, disabled: document.getElementById(`num-${n}`).disabled,
    value: document.getElementById(`num-${n}`).value }])));
  const preset = SPEC.presets.robot_joint_40;
  assert.deepEqual(shown.cup_length, { auto: true, disabled: true, value: String(0.8 * Number(preset.df)) });  // unset: 0.8 df
  assert.deepEqual(shown.flank_clearance, { auto: true, disabled: true, value: String(Number(preset.clearance)) });
  assert.deepEqual(shown.addendum_flex, { auto: true, disabled: true, value: String(Number(preset.addendum)) });
  assert.ok(!(await page.$eval("#row-cup_length", (el) => el.textContent)).includes("= unset"), "the doc still says '-1 = unset'");
  // unticked: the resolved value to edit, sent as a value
  const checked = await page.evaluate(async () => {
    document.getElementById("auto-cup_length").click();
    await window.fourarc.updated;
    return { field: document.getElementById("num-cup_length").value, sent: window.fourarc.checked().cup_length };
  });
  assert.deepEqual(checked, { field: "72", sent: "72" });
});

test("the essentials come first; the schema's tabs follow, folded", { skip: skip ?? false }, async () => {
  await loaded();
  const layout = await page.evaluate(() => ({
    essentials: [...document.querySelectorAll("#essentials .row")].map((r) => r.id.slice(4)),
    folds: [...document.querySelectorAll("#panes details")].map((d) => [d.dataset.tab, d.open, d.querySelectorAll(".row").length]) }));
  assert.deepEqual(layout.essentials, ["preset", ...SPEC.essentials]);
  assert.deepEqual(layout.essentials.slice(1).sort(), ["bearing", "df", "layout", "material", "tooth", "zc", "zf"]);
  assert.deepEqual(layout.folds.map((f) => f[0]), SPEC.tabs);
  assert.ok(layout.folds.every((f) => f[1] === false), "a tab is unfolded on load");
  assert.equal(layout.folds.reduce((n, f) => n + f[2], 0), SPEC.controls.length - SPEC.essentials.length);
});

test("the answers: a preset's generated figures; a custom design's commands, no number", { skip: skip ?? false, timeout: 600_000 },
  async () => {
    await loaded();
    const text = await page.$eval("#answers", (el) => el.textContent);
    const a = ANSWERS.presets.robot_joint_40;
    const lay = await page.evaluate(() => window.fourarc.layout);
    const ratio = await page.evaluate(() => window.fourarc.design.results.ratio);
    assert.ok(text.startsWith(`ratio ${ratio}:1 (zc 82, zf 80 teeth)\nsize: housing ${lay.housing_d.toFixed(1)} mm across, ` +
                              `${lay.height.toFixed(1)} mm from the motor face`), text);
    assert.ok(text.includes(`rated torque: ${a.rating.rated_torque_Nm.toFixed(2)} N m (limited by ${a.rating.limited_by})`), text);
    assert.ok(text.includes(`backlash as assembled at this preset's clearances: ${a.rating.backlash_arcmin.toFixed(1)} arcmin`), text);
    assert.ok(!/undefined|NaN|null/.test(text), text);
    assert.ok(text.includes(`total ${" ".repeat(10)} ${a.bom.print_estimate.total.hours.toFixed(1).padStart(5)} h`), text);
    for (const b of a.bom.bought) assert.ok(text.includes(`${b.count} x ${b.item}`), b.item);
    const custom = await typeInto("band_width", "12", false);
    assert.match(custom.answers, new RegExp(`^ratio ${ratio}:1`));
    assert.ok(custom.answers.includes("fourarc rate --fast --config design.toml"), custom.answers);
    assert.ok(!/N m|arcmin| h /.test(custom.answers), `a number the page cannot compute: ${custom.answers}`);
  });

/** The zip the page's button saves, read back: {entries, dates}. */
async function downloadZip(name) {
  const file = path.join(downloads, name);
  fs.rmSync(file, { force: true });
  const t0 = Date.now();
  await page.click("#download-zip");
  while (!fs.existsSync(file)) {
    assert.ok(Date.now() - t0 < 600_000, "no zip downloaded");
    await new Promise((r) => setTimeout(r, 250));
  }
  await new Promise((r) => setTimeout(r, 500));
  const bytes = new Uint8Array(fs.readFileSync(file));
  return { entries: unzip(bytes), dates: zipDates(bytes), seconds: (Date.now() - t0) / 1000 };
}

/** PrusaSlicer's profile `fourarc print` writes for a part (fourarc.parts.printing.profile_ini). */
function pythonIni(part, material, bed) {
  return execFileSync(PYTHON, ["-c", "import sys\nfrom fourarc.parts.printing import machine_for, part_material, profile_ini\n" +
    "p, m, b = sys.argv[1:]\nsys.stdout.write(profile_ini(p, part_material(p, m), machine_for(float(b))))", part, material, String(bed)],
  { encoding: "utf8", env: { ...process.env, PYTHONPATH: path.join(ROOT, "generator") } });
}

const text = (bytes) => new TextDecoder().decode(bytes);

function assertDatedNow(dates) {
  for (const [name, d] of Object.entries(dates)) assert.ok(Math.abs(d - Date.now()) < 86_400_000, `${name} dated ${d.toISOString()}`);
}

test("bench: the zip of a parameter set with no part rendered yet, then the same zip again (from the page's cache)",
  { skip: skip ?? (BENCH ? false : "bench only (FOURARC_WEB_BENCH=1)"), timeout: 900_000 }, async () => {
    // a part row is the page's first render of it (the part on screen at load was rendered before its row asked)
    const renders = await page.evaluate(() => window.fourarc.timings.renders);
    for (const part of PARTS) {
      const first = renders.find((r) => r.preset === "robot_joint_40" && r.part === part);
      if (first) timings[`robot_joint_40/${part}`] = Number(first.seconds.toFixed(2));
    }
    await loaded();
    // robot_joint_40 under another title: the same parts, but a parameter set the page has rendered nothing of
    const before = await typeInto("title", "bench zip", false);
    assert.deepEqual(before.errors, {});
    const first = await downloadZip("custom.zip");
    timings.zipFresh = first.seconds;
    timings.zipFreshAgain = (await downloadZip("custom.zip")).seconds;
    for (const p of PARTS) assert.ok(stlClosed(stlTriangles(first.entries[`${p}.stl`])), `${p}.stl is not closed`);
  });

test("the preset zip: parts, profiles, BOM (text and CSV), assembly steps, rating; design.json = fourarc design --json",
  { skip: skip ?? false, timeout: 900_000 }, async () => {
    await loaded();
    const { entries, dates, seconds } = await downloadZip("robot_joint_40.zip");
    timings.zip = seconds;
    timings.zipAgain = (await downloadZip("robot_joint_40.zip")).seconds;  // the parts from the page's cache
    const a = ANSWERS.presets.robot_joint_40;
    assert.deepEqual(Object.keys(entries).sort(), [...PARTS.flatMap((p) => [`${p}.stl`, `${p}.ini`]), "design.json", "design.toml",
                                                  "bom.txt", "bom.csv", "assembly.txt", "rating.json", "README.txt"].sort());
    assertDatedNow(dates);
    for (const p of PARTS) assert.ok(stlClosed(stlTriangles(entries[`${p}.stl`])), `${p}.stl is not closed`);
    assert.equal(text(entries["bom.txt"]), a.bom_text);
    assert.equal(text(entries["bom.csv"]), a.bom_csv);
    assert.equal(text(entries["assembly.txt"]), a.assembly);
    assert.deepEqual(JSON.parse(text(entries["rating.json"])), a.rating);
    const design = JSON.parse(text(entries["design.json"]));
    if (!fs.existsSync(FOURARC)) return void console.log("# no .venv/bin/fourarc to compare design.json with");
    for (const p of PARTS) assert.equal(text(entries[`${p}.ini`]), pythonIni(p, "petg", 256), `${p}.ini`);
    const tomlPath = path.join(downloads, "design.toml");
    fs.writeFileSync(tomlPath, entries["design.toml"]);
    for (const config of [path.join(ROOT, "examples", "robot_joint_40.toml"), tomlPath]) {
      const python = JSON.parse(execFileSync(FOURARC, ["design", "--config", config, "--json"], { encoding: "utf8" }));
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

// slow tier (five design checks and fourteen renders); by default the preset zip above round-trips its design.toml
test("a custom zip: design.toml round-trips through fourarc design, the parts are built from it, the profiles at its bed",
  { skip: skip ?? (SLOW ? false : "slow tier (FOURARC_SLOW=1, make test-slow)"), timeout: 1_800_000 }, async () => {
    await loaded();
    // involute teeth: closed-form circular spline, the quicker render of every part
    for (const [name, value] of [["tooth", "involute"], ["band_width", "12.5"], ["material", "pla"], ["bed_size", "220"]]) {
      const s = await typeInto(name, value, false);
      assert.deepEqual(s.errors, {}, `${name} = ${value}`);
    }
    await page.evaluate(async () => { document.getElementById("auto-cup_length").click(); await window.fourarc.updated; });
    const checked = await page.evaluate(() => window.fourarc.checked());
    const nativeFlex = inTurn(() => nativeVolumeOf(checked, "flex_spline"));  // beside the zip's renders
    nativeFlex.catch(() => null);
    const { entries, dates } = await downloadZip("custom.zip");
    assertDatedNow(dates);
    assert.deepEqual(Object.keys(entries).sort(), [...PARTS.flatMap((p) => [`${p}.stl`, `${p}.ini`]), "design.json", "design.toml",
                                                  "README.txt"].sort());
    const readme = text(entries["README.txt"]);
    for (const c of ["bom", "assembly", "rating"]) assert.ok(readme.includes(ANSWERS.commands[c]), `README.txt: ${c}`);
    const toml = text(entries["design.toml"]);
    assert.match(toml, /^band_width = 12\.5$/m);
    assert.match(toml, /^cup_length = 72\.0$/m);
    const design = JSON.parse(text(entries["design.json"]));
    if (!fs.existsSync(FOURARC)) return void console.log("# no .venv/bin/fourarc to compare with");
    assert.equal(text(entries["flex_spline.ini"]), pythonIni("flex_spline", "pla", 220));
    assert.equal(text(entries["housing.ini"]), pythonIni("housing", "pla", 220));
    const tomlPath = path.join(downloads, "custom.toml");
    fs.writeFileSync(tomlPath, toml);
    const python = JSON.parse(execFileSync(FOURARC, ["design", "--config", tomlPath, "--json"], { encoding: "utf8" }));
    assert.deepEqual(design.inputs, python.inputs);
    assert.equal(python.inputs.band_width, 12.5);
    // the flex spline in the zip is the one these values make (native OpenSCAD from the same set)
    const native = await nativeFlex;
    if (native === null) return;
    const volume = stlVolume(stlTriangles(entries["flex_spline.stl"]));
    assert.ok(Math.abs(volume - native) / native < 1e-3, `flex spline: zip ${volume}, native ${native}`);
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
