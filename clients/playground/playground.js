// The playground: generates carries through motiond's HTTP/JSON API and plays
// them in 3D (three.js) as markers and as the rigged character of their GLB;
// picks the generator version (the served default, or a label or version that
// ListModels reports), the size and, for a scene-conditioned generator, where
// the bowl goes (drawn as two tables); classifies a dropped C3D or Vicon CSV;
// offers CSV, BVH and GLB downloads.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { sequenceToViconCsv } from '/static/vicon_csv.js';

const $ = (id) => document.getElementById(id);
const BONES = [['LFHD', 'RFHD'], ['RFHD', 'RBHD'], ['RBHD', 'LBHD'], ['LBHD', 'LFHD'], ['C7', 'LSHO'], ['C7', 'RSHO'],
               ['LSHO', 'LHND'], ['RSHO', 'RHND'], ['LASI', 'RASI'], ['RASI', 'RPSI'], ['RPSI', 'LPSI'],
               ['LPSI', 'LASI'], ['LASI', 'LTOE'], ['RASI', 'RTOE'], ['C7', 'LPSI'], ['C7', 'RPSI']];
const SPACING_M = 1.6;  // motions side by side

// ------------------------------------------------------------------ scene

const canvas = $('view3d');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xe9ecf1);
const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 100);
camera.position.set(3.5, 2.2, 4.0);
const controls = new OrbitControls(camera, canvas);
controls.target.set(1.2, 0.8, 0);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(3, 6, 4);
scene.add(sun);
scene.add(new THREE.GridHelper(12, 24, 0x99a0aa, 0xc8ccd4));
const shown = new THREE.Group();
scene.add(shown);
const tables = new THREE.Group();  // the requested scene: the start and the destination table
scene.add(tables);
const clock = new THREE.Clock();
let players = [];  // {update(t)}
let mixers = [];

function resize() {
  const { clientWidth: w, clientHeight: h } = canvas.parentElement;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

// Lab coordinates (z up, metres) to three.js (y up).
const toScene = (x, y, z) => new THREE.Vector3(x, z, -y);

function status(text, error = false) {
  $('status').textContent = text;
  $('status').className = error ? 'error' : '';
}

// POST body as JSON to path (GET without a body), the answer's JSON; a refusal throws "STATUS: message".
async function api(path, body) {
  const response = await fetch(path, body === undefined ? { method: 'GET' } : {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  const answer = await response.json();
  if (!response.ok) throw new Error((answer.status || response.status) + ': ' + answer.message);
  return answer;
}

// ------------------------------------------------------------------ markers

// The BOWL marker's last sample (lab x, y, z in metres), or null without a BOWL marker.
function bowlEnd(sequence) {
  const m = sequence.markerNames.indexOf('BOWL');
  if (m < 0 || !sequence.frames) return null;
  const at = (sequence.frames - 1) * sequence.markerNames.length * 3 + 3 * m;
  return [0, 1, 2].map((k) => Number(sequence.positions[at + k]));
}

function markerPlayer(sequence, offsetX) {
  const names = sequence.markerNames;
  const index = Object.fromEntries(names.map((n, i) => [n, i]));
  const group = new THREE.Group();
  group.position.x = offsetX;
  const body = new THREE.MeshStandardMaterial({ color: 0x2f5d9a });
  const bowl = new THREE.MeshStandardMaterial({ color: 0xd0782a });
  const spheres = names.map((n) => {
    const m = new THREE.Mesh(new THREE.SphereGeometry(n === 'BOWL' ? 0.05 : 0.025, 12, 8), n === 'BOWL' ? bowl : body);
    group.add(m);
    return m;
  });
  const pairs = BONES.filter(([a, b]) => a in index && b in index);
  const lineGeometry = new THREE.BufferGeometry();
  lineGeometry.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(pairs.length * 6), 3));
  group.add(new THREE.LineSegments(lineGeometry, new THREE.LineBasicMaterial({ color: 0x1b2a40 })));
  shown.add(group);
  const width = names.length * 3;
  const p = sequence.positions.map(Number);
  return {
    update(t) {
      const f = Math.floor(t * sequence.frameRateHz) % sequence.frames;
      const at = (m) => toScene(p[f * width + 3 * m], p[f * width + 3 * m + 1], p[f * width + 3 * m + 2]);
      spheres.forEach((s, m) => s.position.copy(at(m)));
      const line = lineGeometry.attributes.position;
      pairs.forEach(([a, b], k) => {
        const u = at(index[a]);
        const v = at(index[b]);
        line.setXYZ(2 * k, u.x, u.y, u.z);
        line.setXYZ(2 * k + 1, v.x, v.y, v.z);
      });
      line.needsUpdate = true;
    },
  };
}

// ------------------------------------------------------------------ the rigged character

function base64Bytes(text) {
  const raw = atob(text);
  const bytes = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
  return bytes;
}

async function characterPlayer(glbBase64, offsetX) {
  const gltf = await new GLTFLoader().parseAsync(base64Bytes(glbBase64).buffer, '');
  const root = gltf.scene;
  root.position.x = offsetX;
  shown.add(root);
  // The helper draws the bones where they are in the world: a child of the scene, not of the offset root.
  shown.add(new THREE.SkeletonHelper(root));
  const mixer = new THREE.AnimationMixer(root);
  for (const clip of gltf.animations) mixer.clipAction(clip).play();
  mixers.push(mixer);
  return { update() {} };
}

// ------------------------------------------------------------------ the scene: model version, size, destination

// The version choice: '' (the server's default generator and version) or "MODEL/label:NAME",
// "MODEL/number:N" (MODEL empty: the default generator) as the request's model and version.
function versionChoice(value) {
  if (!value) return {};
  const slash = value.lastIndexOf('/');
  const model = slash < 0 ? '' : value.slice(0, slash);
  const [kind, what] = value.slice(slash + 1).split(/:(.*)/s);
  const choice = model ? { model } : {};
  choice.version = kind === 'label' ? { label: what } : { number: what };
  return choice;
}

function versionOption(value, text, data = {}) {
  const o = document.createElement('option');
  o.value = value;
  o.textContent = text;
  Object.assign(o.dataset, data);
  return o;
}

// What the chosen version may be asked (its GeneratorVersionSchema from /v1/models): the size
// choice offers its sizes, and the table heights its trained range. Unknown (the fixed choice):
// every size and the fields' own limits.
const schemas = new Map();  // version option value -> { labels, sceneInputs }

function applySchema() {
  const schema = schemas.get($('version').value);
  if (!schema) return;
  const size = (schema.labels || []).find((l) => l.name === 'size');
  const chosen = $('size').value;
  $('size').textContent = '';
  $('size').appendChild(versionOption('', '(not sent)'));
  for (const v of size ? size.values : []) $('size').appendChild(versionOption(v, v));
  $('size').value = size && size.values.includes(chosen) ? chosen : '';
  const ranges = Object.fromEntries((schema.sceneInputs || []).map((r) => [r.name, r]));
  for (const [id, name] of [['start-height', 'start_table_height_m'], ['end-height', 'end_table_height_m']]) {
    const r = ranges[name];
    $(id).min = r ? String(r.min ?? 0) : '';
    $(id).max = r ? String(r.max ?? 0) : '';
    $(id).title = r ? `trained range ${r.min ?? 0}-${r.max ?? 0} m` : 'this version has no scene inputs';
  }
  // A version without scene inputs takes no destination: the choice is off until one that has them.
  const scene = Object.keys(ranges).length > 0;
  $('destination').disabled = !scene;
  if (!scene) $('destination').checked = false;
  $('destination').title = scene ? '' : 'this version has no scene inputs';
  document.body.dataset.scene = scene ? 'yes' : 'no';
  drawTables();
}

// The generators' labels and serving versions from ListModels (GET /v1/models). Without the
// route the page keeps its fixed choice (the served default or the label "previous").
async function listVersions() {
  const select = $('version');
  try {
    const { models = [] } = await api('/v1/models');
    const generators = models.filter((m) => m.kind === 'generator');
    if (!generators.length) throw new Error('no generator');
    select.textContent = '';
    select.appendChild(versionOption('', 'served default'));
    const byDefault = generators.find((g) => g.defaultGenerator);
    const schemaOf = (g, v) => (g.versionSchemas || []).find((s) => String(s.version) === String(v));
    const defaultSchema = byDefault && schemaOf(byDefault, byDefault.version);
    if (defaultSchema) schemas.set('', defaultSchema);
    for (const g of generators) {
      const group = document.createElement('optgroup');
      group.label = g.name;
      const serving = (g.servingVersions || []).map(String);
      if (serving.includes(String(g.version))) {
        group.appendChild(versionOption(`${g.name}/number:${g.version}`, `${g.name} default (v${g.version})`,
                                        { model: g.name, number: String(g.version) }));
      }
      for (const [label, v] of Object.entries(g.versionLabels || {}).sort()) {
        if (!serving.includes(String(v))) continue;
        group.appendChild(versionOption(`${g.name}/label:${label}`, `${g.name} label ${label} (v${v})`,
                                        { model: g.name, label, number: String(v) }));
      }
      for (const v of serving) {
        if (v === String(g.version)) continue;
        group.appendChild(versionOption(`${g.name}/number:${v}`, `${g.name} v${v}`, { model: g.name, number: v }));
      }
      select.appendChild(group);
      for (const o of group.querySelectorAll('option')) {
        const schema = schemaOf(g, o.dataset.number);
        if (schema) schemas.set(o.value, schema);
      }
    }
    document.body.dataset.versions = 'listed';
    applySchema();
  } catch (e) {
    select.title = `the versions could not be listed (${e.message}); the fixed choice is offered`;
    document.body.dataset.versions = 'fixed';
  }
}

// The destination fieldset's numbers, or null when it is not checked. A field that is not a
// number throws; the ranges are the generator's to check (its error names the field and range).
function destination() {
  if (!$('destination').checked) return null;
  const read = (id) => {
    const v = Number($(id).value);
    if ($(id).value.trim() === '' || !Number.isFinite(v)) throw new Error(`${$(id).labels[0].textContent}: not a number`);
    return v;
  };
  return { x: read('end-x'), y: read('end-y'), startHeight: read('start-height'), endHeight: read('end-height') };
}

// A table: a box whose top is height metres above the floor, centred under lab (x, y).
function table(x, y, height, color) {
  const top = 0.5;
  const mesh = new THREE.Mesh(new THREE.BoxGeometry(top, height, top),
                              new THREE.MeshStandardMaterial({ color, transparent: true, opacity: 0.75 }));
  mesh.position.copy(toScene(x, y, height / 2));
  return mesh;
}

// The tables of the destination as the form holds it: at the bowl's start (the lab origin: the
// playground does not place the start) and at the destination, at their heights.
function drawTables() {
  for (const child of [...tables.children]) {
    tables.remove(child);
    child.geometry.dispose();
    child.material.dispose();
  }
  let d = null;
  try { d = destination(); } catch { /* drawn again once the fields are numbers */ }
  for (const input of $('scene').querySelectorAll('.pair input')) input.disabled = !$('destination').checked;
  if (d) {
    if (d.startHeight > 0) tables.add(table(0, 0, d.startHeight, 0x8a6a4a));
    if (d.endHeight > 0) tables.add(table(d.x, d.y, d.endHeight, 0x4a8a5a));
  }
  document.body.dataset.tables = String(tables.children.length);
}

for (const id of ['destination', 'end-x', 'end-y', 'start-height', 'end-height']) {
  $(id).addEventListener('input', drawTables);
  $(id).addEventListener('change', drawTables);
}
drawTables();

// ------------------------------------------------------------------ generate

function clear() {
  for (const child of [...shown.children]) shown.remove(child);
  players = [];
  mixers = [];
  $('downloads').textContent = '';
}

function download(name, data, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([data], { type }));
  a.download = name;
  a.textContent = name;
  $('downloads').appendChild(a);
}

async function generate() {
  delete document.body.dataset.generated;
  delete document.body.dataset.bowlEnds;
  const view = $('view').value;
  const request = {
    labels: { weight: $('weight').value, balance: $('balance').value },
    seed: String(Math.max(0, Math.floor(Number($('seed').value) || 0))),
    count: Math.max(1, Math.min(16, Math.floor(Number($('count').value) || 1))),
    animation: { formats: ['ANIMATION_FORMAT_GLB', 'ANIMATION_FORMAT_BVH'], frameRateHz: 30 },
    ...versionChoice($('version').value),
  };
  if ($('size').value) request.labels.size = $('size').value;
  const to = destination();
  if (to) {
    request.placement = { bowlEndXM: to.x, bowlEndYM: to.y, startTableHeightM: to.startHeight,
                          endTableHeightM: to.endHeight };
  }
  drawTables();
  status('generating ...');
  const answer = await api('/v1/generate', request);
  clear();
  const size = request.labels.size ? `-${request.labels.size}` : '';
  const stem = `carry-${request.labels.weight}-${request.labels.balance}${size}-v${answer.modelVersion}-seed${request.seed}`;
  for (let i = 0; i < answer.sequences.length; ++i) {
    // With a destination every motion goes from the same start to the same table: drawn where
    // the server put it. Without one, side by side.
    const x = to ? 0 : i * SPACING_M;
    if (view !== 'skeleton') players.push(markerPlayer(answer.sequences[i], x));
    const animation = (answer.animations || [])[i];
    if (animation && animation.glb && view !== 'markers') players.push(await characterPlayer(animation.glb, x));
    download(`${stem}-${i}.csv`, sequenceToViconCsv(answer.sequences[i]), 'text/csv');
    if (animation && animation.bvh) download(`${stem}-${i}.bvh`, animation.bvh, 'text/plain');
    if (animation && animation.glb) download(`${stem}-${i}.glb`, base64Bytes(animation.glb), 'model/gltf-binary');
  }
  clock.start();
  last = 0;
  const ends = answer.sequences.map(bowlEnd);
  const where = to && ends[0] ? `; bowl ends at (${ends[0][0].toFixed(2)}, ${ends[0][1].toFixed(2)}) m` : '';
  status(`${answer.sequences.length} motion(s) from ${answer.modelName} version ${answer.modelVersion}${where}`);
  document.body.dataset.model = `${answer.modelName} ${answer.modelVersion}`;
  document.body.dataset.bowlEnds = JSON.stringify(ends);
  document.body.dataset.generated = String(answer.sequences.length);
}

$('generate').addEventListener('click', () => generate().catch((e) => status(e.message, true)));

// ------------------------------------------------------------------ classify

function showLabels(results) {
  const rows = results.map((r) => {
    const p = Object.fromEntries(r.classes.map((c, i) => [c, r.probabilities[i]]));
    const bars = r.classes.map((c) => `<tr><td>${c}</td><td style="width:60%"><div class="bar" style="width:${
      (100 * p[c]).toFixed(1)}%"></div></td><td>${(100 * p[c]).toFixed(1)} %</td></tr>`).join('');
    return `<h2>${r.task}: <span class="label" data-task="${r.task}">${r.label}</span></h2><table>${bars}</table>`;
  });
  $('labels').innerHTML = rows.join('');
}

// A file's bytes as base64 (a JSON bytes field), in slices that String.fromCharCode can take.
function base64Of(buffer) {
  const bytes = new Uint8Array(buffer);
  let text = '';
  for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(text);
}

// The capture file's format by its extension: .c3d as C3D, anything else as a Vicon CSV.
function captureFormat(name) {
  return /\.c3d$/i.test(name) ? 'c3d' : 'vicon-csv';
}

// The dropped file goes to the server as it is (Sequence.file): the server reads C3D and Vicon
// CSV with the readers the lab's tools use.
async function classifyFile(file) {
  status(`classifying ${file.name} ...`);
  const format = captureFormat(file.name);
  const content = base64Of(await file.arrayBuffer());
  const answer = await api('/v1/classify', { sequences: [{ id: file.name, file: { format, content } }] });
  showLabels(answer.results[0].results);
  status(`${file.name} (${format === 'c3d' ? 'C3D' : 'Vicon CSV'}, ${file.size} bytes) classified`);
  document.body.dataset.classified = file.name;
}

const drop = $('drop');
drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('over'); });
drop.addEventListener('dragleave', () => drop.classList.remove('over'));
drop.addEventListener('drop', (e) => {
  e.preventDefault();
  drop.classList.remove('over');
  if (e.dataTransfer.files.length) classifyFile(e.dataTransfer.files[0]).catch((err) => status(err.message, true));
});
$('file').addEventListener('change', (e) => {
  if (e.target.files.length) classifyFile(e.target.files[0]).catch((err) => status(err.message, true));
});

// ------------------------------------------------------------------ loop

let last = 0;
renderer.setAnimationLoop(() => {
  const t = clock.getElapsedTime();
  const dt = Math.max(0, t - last);
  last = t;
  for (const p of players) p.update(t);
  for (const m of mixers) m.update(dt);
  controls.update();
  renderer.render(scene, camera);
});
$('version').addEventListener('change', applySchema);
listVersions();
document.body.dataset.ready = 'true';
