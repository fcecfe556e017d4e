// The configurator page: controls from controls.json (generated from the schema with the
// Customizer entry), renders in Web Workers (src/worker.js), a three.js preview, downloads.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { assertMessage, designToml, parseReport } from "./design.js";
import { stlTriangles, stlVolume } from "./stl.js";
import { zip } from "./zip.js";

const PRINTED = ["wave_generator", "flex_spline", "circular_spline", "motor_mount", "housing", "output_flange",
                 "end_cover"];
// pulled apart along the axis in this order, as the native fourarc_assembly()
const EXPLODE_ORDER = ["motor_mount", "circular_spline", "wave_generator", "flex_spline", "housing", "output_flange",
                       "end_cover"];
const COLORS = { motor_mount: 0x696969, circular_spline: 0x4682b4, wave_generator: 0xc0c0c0, flex_spline: 0xffa500,
                 housing: 0xb0c4de, output_flange: 0xff6347, end_cover: 0x9fb6d6 };
const $ = (id) => document.getElementById(id);
const started = performance.now();
const api = { timings: { renders: [] }, errors: {}, design: null };
window.fourarc = api;

// ---- workers: a small pool, one job each at a time, a fresh OpenSCAD instance per job
const poolSize = Math.max(1, Math.min(2, navigator.hardwareConcurrency || 1));
const workers = Array.from({ length: poolSize }, () => ({ w: new Worker("src/worker.js", { type: "module" }), busy: false }));
const queue = [];
let nextId = 1;
const pending = new Map();
for (const slot of workers) {
  slot.w.onmessage = ({ data }) => {
    slot.busy = false;
    pending.get(data.id)(data);
    pending.delete(data.id);
    pump();
  };
}
function pump() {
  for (const slot of workers) {
    if (slot.busy || !queue.length) continue;
    const { message, resolve } = queue.shift();
    slot.busy = true;
    pending.set(message.id, resolve);
    slot.w.postMessage(message);
  }
}
function runJob(kind, values) {
  return new Promise((resolve) => { queue.push({ message: { id: nextId++, kind, values }, resolve }); pump(); });
}

// ---- controls
const spec = await (await fetch("controls.json")).json();
api.spec = spec;
const values = {};
let presetName = spec.presets.robot_joint_40 ? "robot_joint_40" : Object.keys(spec.presets)[0];

function setStatus(text, bad = false) { $("status").textContent = text; $("status").className = bad ? "bad" : ""; }
let busyCount = 0;
function busy(delta, text) {
  busyCount += delta;
  $("progress").hidden = busyCount <= 0;
  if (text) $("progress-text").textContent = text;
}

function buildControls() {
  const tabs = $("tabs");
  const panes = $("panes");
  for (const [k, tab] of spec.tabs.entries()) {
    const button = document.createElement("button");
    button.type = "button";
    button.textContent = tab;
    button.onclick = () => {
      for (const b of tabs.children) b.classList.toggle("on", b === button);
      for (const p of panes.children) p.hidden = p.dataset.tab !== tab;
    };
    button.classList.toggle("on", k === 0);
    tabs.append(button);
    const pane = document.createElement("div");
    pane.dataset.tab = tab;
    pane.hidden = k !== 0;
    panes.append(pane);
  }
  for (const c of spec.controls) {
    const row = document.createElement("div");
    row.className = "row";
    row.id = `row-${c.name}`;
    const label = document.createElement("label");
    label.textContent = c.name + (c.unit ? ` [${c.unit}]` : "");
    row.append(label);
    if (c.kind === "choice") {
      const select = document.createElement("select");
      select.id = `in-${c.name}`;
      for (const choice of c.choices) select.append(new Option(choice, choice));
      select.onchange = () => changed(c.name, select.value);
      row.append(select);
    } else if (c.kind === "text") {
      const input = document.createElement("input");
      input.id = `in-${c.name}`;
      input.maxLength = c.max_length;
      input.onchange = () => changed(c.name, input.value);
      row.append(input);
    } else {
      const range = document.createElement("input");
      range.type = "range";
      const number = document.createElement("input");
      number.type = "number";
      range.id = `in-${c.name}`;
      number.id = `num-${c.name}`;
      for (const el of [range, number]) { el.min = c.min; el.max = c.max; el.step = c.step; }
      range.oninput = () => { number.value = range.value; };
      range.onchange = () => changed(c.name, range.value);
      number.onchange = () => { range.value = number.value; changed(c.name, number.value); };
      row.append(range, " ", number);
    }
    const doc = document.createElement("span");
    doc.className = "doc";
    doc.textContent = c.doc + ("unset" in c ? ` (${c.unset} = unset)` : "");
    const error = document.createElement("span");
    error.className = "error";
    error.id = `err-${c.name}`;
    row.append(doc, error);
    $("panes").querySelector(`[data-tab="${c.tab}"]`).append(row);
  }
  for (const name of Object.keys(spec.presets)) $("preset").append(new Option(name, name));
  $("preset").append(new Option("(custom)", ""));
  for (const part of spec.parts) $("part").append(new Option(part, part));
  $("part").value = spec.default_part;
}

function showValues() {
  for (const c of spec.controls) {
    const v = values[c.name];
    const el = $(`in-${c.name}`);
    el.value = v;
    if ($(`num-${c.name}`)) $(`num-${c.name}`).value = v;
  }
}

function loadPreset(name) {
  presetName = name;
  for (const c of spec.controls) values[c.name] = String(c.default);
  Object.assign(values, spec.presets[name]);
  $("preset").value = name;
  showValues();
}

function showError(found, lines) {
  for (const c of spec.controls) { $(`err-${c.name}`).textContent = ""; $(`row-${c.name}`).classList.remove("bad"); }
  api.errors = {};
  if (!found) {
    if (lines) setStatus(lines[lines.length - 1] || "OpenSCAD failed", true);
    return;
  }
  api.errors[found.param] = found.message;
  const row = $(`row-${found.param}`);
  if (row) {
    $(`err-${found.param}`).textContent = found.message;
    row.classList.add("bad");
    const tab = row.parentElement.dataset.tab;
    [...$("tabs").children].find((b) => b.textContent === tab)?.click();
  }
  setStatus(found.message, true);
}

// ---- design check, renders, cache
const cache = new Map();   // `${valuesKey}|${part}` -> {stl, seconds, volume}
const key = () => JSON.stringify(values);
let generation = 0;

async function checkDesign() {
  const mine = ++generation;
  busy(+1, "checking the design");
  const result = await runJob("design", { ...values, part: "flex_spline", explode: "0" });
  busy(-1);
  if (mine !== generation) return null;
  if (!result.ok) {
    showError(assertMessage(result.log), result.log);
    api.design = null;
    return null;
  }
  showError(null);
  const report = parseReport(result.data, spec.controls, values);
  api.design = report.design;
  api.layout = report.layout;
  const r = report.design.results;
  $("report").textContent = `ratio ${r.ratio}:1   R0 ${r.R0.toFixed(4)}   R1 ${r.R1.toFixed(4)}   E ${r.E.toFixed(4)}   ` +
    `mt ${r.mt.toFixed(4)}   Zt ${r.Zt.toFixed(4)}\noutput bearing ${report.layout.output_bearing}   ` +
    `strain ${(100 * r.strain_max).toFixed(3)} % (limit ${(100 * r.strain_limit).toFixed(1)} %)` +
    report.design.warnings.map((w) => `\nwarning: ${w}`).join("");
  return report;
}

async function renderPart(part) {
  const k = `${key()}|${part}`;
  if (cache.has(k)) return cache.get(k);
  busy(+1, `rendering ${part}`);
  const t0 = performance.now();
  const result = await runJob("part", { ...values, part, explode: "0" });
  busy(-1);
  if (!result.ok) {
    showError(assertMessage(result.log), result.log);
    throw new Error(`${part}: ${result.errors[result.errors.length - 1] || "OpenSCAD failed"}`);
  }
  const entry = { stl: result.data, seconds: (performance.now() - t0) / 1000, openscadSeconds: result.seconds,
                  volume: stlVolume(stlTriangles(result.data)) };
  api.timings.renders.push({ part, preset: presetName, seconds: entry.seconds });
  cache.set(k, entry);
  return entry;
}

// ---- preview (redraws only on change)
const canvas = $("canvas");
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f4f4);
const camera = new THREE.PerspectiveCamera(35, 1, 1, 5000);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1, -2, 3);
scene.add(sun);
const orbit = new OrbitControls(camera, canvas);
const group = new THREE.Group();
scene.add(group);
let frames = 0;
function draw() { frames++; api.frames = frames; renderer.render(scene, camera); }
orbit.addEventListener("change", draw);
function resize() {
  const { clientWidth: w, clientHeight: h } = canvas;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  draw();
}
new ResizeObserver(resize).observe(canvas);

function meshOf(stl, part) {
  const tris = stlTriangles(stl);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(tris, 3));
  geometry.computeVertexNormals();
  const material = new THREE.MeshStandardMaterial({ color: COLORS[part] ?? 0xcccccc, metalness: 0.1, roughness: 0.6,
                                                    side: THREE.DoubleSide, flatShading: true });
  return new THREE.Mesh(geometry, material);
}

/** Assembly places as generator/fourarc/parts/drive.py placements(): [z, flipped] per part. */
function placements(layout, inputs) {
  return {
    motor_mount: [0, false], circular_spline: [inputs.mount_thickness, false], wave_generator: [layout.band_z, false],
    flex_spline: [layout.band_z + layout.cup_length, true], housing: [layout.z_top, true],
    output_flange: [layout.z_diaphragm, false],
    end_cover: layout.race ? [layout.z_cover_top, true] : [layout.z_top, false],
  };
}

let shown = [];
function show(items, mode) {
  group.clear();
  shown = items.map(({ part, stl }) => ({ part, mesh: meshOf(stl, part) }));
  for (const s of shown) group.add(s.mesh);
  arrange(mode);
  const box = new THREE.Box3().setFromObject(group);
  const size = box.getSize(new THREE.Vector3()).length();
  const centre = box.getCenter(new THREE.Vector3());
  orbit.target.copy(centre);
  camera.position.copy(centre).add(new THREE.Vector3(0.8, -1.4, 0.7).multiplyScalar(size * 1.05));
  camera.near = size / 100;
  camera.far = size * 20;
  camera.updateProjectionMatrix();
  orbit.update();
  draw();
}
let arrangement = "single";
function arrange(mode = arrangement) {
  arrangement = mode;
  $("explode-box").hidden = mode !== "assembly";
  const explode = Number($("explode").value);
  const place = api.design ? placements(api.layout, api.design.inputs) : {};
  const gap = (api.layout?.housing_d ?? 100) + 5;
  const grid = { motor_mount: [0, 0], circular_spline: [1, 0], flex_spline: [2, 0], wave_generator: [0, 1],
                 housing: [1, 1], output_flange: [2, 1], end_cover: [0, 2] };
  for (const { part, mesh } of shown) {
    mesh.position.set(0, 0, 0);
    mesh.scale.set(1, 1, 1);
    if (mode === "assembly") {
      const [z, flip] = place[part];
      mesh.scale.z = flip ? -1 : 1;
      mesh.position.z = z + explode * EXPLODE_ORDER.indexOf(part);
    } else if (mode === "all") {
      mesh.position.x = gap * grid[part][0];
      mesh.position.y = gap * grid[part][1];
    }
  }
}
$("explode").oninput = () => { arrange(); draw(); };

// ---- actions
async function update() {
  const report = await checkDesign();
  if (!report) return;
  const part = $("part").value;
  try {
    if (part === "all" || part === "assembly") {
      const items = [];
      for (const p of await Promise.all(PRINTED.map(async (p) => ({ part: p, ...(await renderPart(p)) })))) items.push(p);
      show(items, part);
      $("download-stl").disabled = true;
      setStatus(`${part}: ${items.length} parts`);
    } else {
      const entry = await renderPart(part);
      show([{ part, stl: entry.stl }], "single");
      $("download-stl").disabled = false;
      setStatus(`${part}: ${entry.volume.toFixed(1)} mm³, ${entry.seconds.toFixed(1)} s`);
    }
  } catch (err) {
    setStatus(String(err.message || err), true);
  }
}

function changed(name, value) {
  values[name] = String(value);
  $("preset").value = "";
  presetName = "custom";
  api.updated = update();
}

function save(name, bytes, type) {
  const url = URL.createObjectURL(new Blob([bytes], { type }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

async function zipAll() {
  const report = await checkDesign();
  if (!report) throw new Error("the design has an error");
  const parts = await Promise.all(PRINTED.map(async (p) => [`${p}.stl`, (await renderPart(p)).stl]));
  const name = presetName || "custom";
  return zip([...parts, ["design.toml", designToml(spec.controls, values, name)],
              ["design.json", JSON.stringify(report.design, null, 2) + "\n"]]);
}
api.zipAll = zipAll;
api.renderPart = renderPart;
api.values = values;
api.loadPreset = (name) => { loadPreset(name); return (api.updated = update()); };

$("preset").onchange = () => { if ($("preset").value) api.loadPreset($("preset").value); };
$("part").onchange = () => { api.updated = update(); };
$("render").onclick = () => { api.updated = update(); };
$("download-stl").onclick = async () => {
  const part = $("part").value;
  save(`${presetName || "custom"}_${part}.stl`, (await renderPart(part)).stl, "model/stl");
};
$("download-zip").onclick = async () => {
  busy(+1, "rendering every part for the zip");
  try { save(`${presetName || "custom"}.zip`, await zipAll(), "application/zip"); setStatus("zip saved"); }
  catch (err) { setStatus(String(err.message || err), true); }
  finally { busy(-1); }
};

buildControls();
loadPreset(presetName);
api.readySeconds = (performance.now() - started) / 1000;
api.ready = true;
api.updated = update();
