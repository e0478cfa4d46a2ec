// The playground: generates carries through motiond's HTTP/JSON API and plays
// them in 3D (three.js) as markers and as the rigged character of their GLB;
// classifies a dropped C3D or Vicon CSV; offers CSV, BVH and GLB downloads.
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

async function api(path, body) {
  const response = await fetch(path, { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                       body: JSON.stringify(body) });
  const answer = await response.json();
  if (!response.ok) throw new Error((answer.status || response.status) + ': ' + answer.message);
  return answer;
}

// ------------------------------------------------------------------ markers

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
  const view = $('view').value;
  const request = {
    labels: { weight: $('weight').value, balance: $('balance').value },
    seed: String(Math.max(0, Math.floor(Number($('seed').value) || 0))),
    count: Math.max(1, Math.min(16, Math.floor(Number($('count').value) || 1))),
    animation: { formats: ['ANIMATION_FORMAT_GLB', 'ANIMATION_FORMAT_BVH'], frameRateHz: 30 },
  };
  status('generating ...');
  const answer = await api('/v1/generate', request);
  clear();
  const stem = `carry-${request.labels.weight}-${request.labels.balance}-seed${request.seed}`;
  for (let i = 0; i < answer.sequences.length; ++i) {
    const x = i * SPACING_M;
    if (view !== 'skeleton') players.push(markerPlayer(answer.sequences[i], x));
    const animation = (answer.animations || [])[i];
    if (animation && animation.glb && view !== 'markers') players.push(await characterPlayer(animation.glb, x));
    download(`${stem}-${i}.csv`, sequenceToViconCsv(answer.sequences[i]), 'text/csv');
    if (animation && animation.bvh) download(`${stem}-${i}.bvh`, animation.bvh, 'text/plain');
    if (animation && animation.glb) download(`${stem}-${i}.glb`, base64Bytes(animation.glb), 'model/gltf-binary');
  }
  clock.start();
  last = 0;
  status(`${answer.sequences.length} motion(s) from ${answer.modelName} version ${answer.modelVersion}`);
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
document.body.dataset.ready = 'true';
