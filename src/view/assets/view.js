// The page script of `utto view`: builds the scene from the inlined arrays and draws it with
// three.js. The URL hash selects the colouring and a point (view.html#colour=uncertainty&pick=12).
import * as THREE from 'three';
import { OrbitControls } from 'three/OrbitControls';

const meta = JSON.parse(document.getElementById('meta').textContent);
const $ = (id) => document.getElementById(id);
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

function decode(name) {
  const info = meta.arrays[name];
  if (!info) return null;
  const text = $('array-' + name).textContent.trim();
  let bytes;
  if (Uint8Array.fromBase64) {
    bytes = Uint8Array.fromBase64(text);
  } else {
    const bin = atob(text);
    bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  }
  const types = { f32: Float32Array, u32: Uint32Array, u16: Uint16Array, u8: Uint8Array, unit8: Uint8Array, i8: Int8Array };
  return new types[info.type](bytes.buffer, bytes.byteOffset, info.length);
}

const startMs = performance.now();  // after the page's HTML and modules were parsed
const data = {};
for (const name of Object.keys(meta.arrays)) data[name] = decode(name);
const decodedMs = performance.now();
const n = meta.vertices;
const classes = meta.classes;
const grey = [128, 128, 128];

// Colourings: each gives per-vertex RGB and a legend.
const titles = {
  label: 'label', confidence: 'confidence', uncertainty: 'uncertainty', ground_truth: 'ground-truth label',
  correct: 'right / wrong', backbone: 'backbone-only label', height: 'height',
};

function classColours(field, rgb) {
  const counts = new Uint32Array(classes.length + 1);
  for (let v = 0; v < n; ++v) {
    const c = field[v];
    counts[c]++;
    const col = c > 0 ? classes[c - 1].color : grey;
    rgb[3 * v] = col[0]; rgb[3 * v + 1] = col[1]; rgb[3 * v + 2] = col[2];
  }
  const items = [];
  for (let c = 1; c <= classes.length; ++c) {
    if (counts[c] > 0) items.push({ name: classes[c - 1].name, color: classes[c - 1].color, share: counts[c] / n });
  }
  items.sort((a, b) => b.share - a.share);
  if (counts[0] > 0) items.push({ name: 'not in the label set', color: grey, share: counts[0] / n, other: true });
  return { items };
}

function rampColours(values, rgb, scale) {
  for (let v = 0; v < n; ++v) {
    const t = meta.turbo[Math.max(0, Math.min(255, Math.round(scale(values, v))))];
    rgb[3 * v] = t[0]; rgb[3 * v + 1] = t[1]; rgb[3 * v + 2] = t[2];
  }
}

function colour(mode, rgb) {
  if (mode === 'label' || mode === 'ground_truth' || mode === 'backbone') return classColours(data[mode], rgb);
  if (mode === 'confidence' || mode === 'uncertainty') {
    rampColours(data[mode], rgb, (a, v) => a[v]);
    return { ramp: ['0', '1'] };
  }
  if (mode === 'correct') {
    const right = [46, 158, 79], wrong = [214, 64, 64];
    const counts = [0, 0, 0];
    for (let v = 0; v < n; ++v) {
      const g = data.ground_truth[v], p = data.label[v];
      const k = g === 0 ? 2 : (g === p ? 0 : 1);
      counts[k]++;
      const col = k === 0 ? right : (k === 1 ? wrong : grey);
      rgb[3 * v] = col[0]; rgb[3 * v + 1] = col[1]; rgb[3 * v + 2] = col[2];
    }
    const items = [{ name: 'right', color: right, share: counts[0] / n }, { name: 'wrong', color: wrong, share: counts[1] / n }];
    if (counts[2] > 0) items.push({ name: 'no reference class', color: grey, share: counts[2] / n, other: true });
    return { items };
  }
  const p = data.positions;
  let lo = Infinity, hi = -Infinity;
  for (let v = 0; v < n; ++v) { lo = Math.min(lo, p[3 * v + 2]); hi = Math.max(hi, p[3 * v + 2]); }
  const span = Math.max(hi - lo, 1e-6);
  rampColours(p, rgb, (a, v) => 255 * (a[3 * v + 2] - lo) / span);
  return { ramp: [lo.toFixed(2) + ' m', hi.toFixed(2) + ' m'] };
}

// Scene.
// Multisampling costs a software renderer (headless browsers, no GPU) several times the frame time.
const renderer = new THREE.WebGLRenderer({ antialias: n < 100000, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(window.innerWidth, window.innerHeight);
$('canvas').appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2026);
const geometry = new THREE.BufferGeometry();
geometry.setAttribute('position', new THREE.BufferAttribute(data.positions, 3));
// Colourings write 8-bit sRGB into `rgb`; the attribute holds their linear values (three.js
// treats vertex colours as linear).
const rgb = new Uint8Array(3 * n);
const linear = new Float32Array(3 * n);
const toLinear = new Float32Array(256).map((_, i) => new THREE.Color().setRGB(i / 255, 0, 0, THREE.SRGBColorSpace).r);
const colourAttr = new THREE.BufferAttribute(linear, 3);
geometry.setAttribute('color', colourAttr);
let object;
const isMesh = !!data.faces && data.faces.length > 0;
if (isMesh) {
  geometry.setIndex(new THREE.BufferAttribute(data.faces, 1));
  if (data.normals) {
    geometry.setAttribute('normal', new THREE.BufferAttribute(data.normals, 3, true));
  } else {
    geometry.computeVertexNormals();
  }
  // Back faces hidden by default: a room is seen from outside through its near walls and ceiling.
  object = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.FrontSide }));
} else {
  object = new THREE.Points(geometry, new THREE.PointsMaterial({ vertexColors: true, size: 2, sizeAttenuation: false }));
}
scene.add(object);
geometry.computeBoundingSphere();
geometry.computeBoundingBox();
const centre = geometry.boundingSphere.center.clone();
const radius = Math.max(geometry.boundingSphere.radius, 0.1);

scene.add(new THREE.HemisphereLight(0xffffff, 0x505060, 1.6));
const camera = new THREE.PerspectiveCamera(50, window.innerWidth / window.innerHeight, radius / 500, radius * 20);
camera.up.set(0, 0, 1);
camera.position.copy(centre).add(new THREE.Vector3(-0.9, -1.3, 1.2).multiplyScalar(radius));
const headlight = new THREE.DirectionalLight(0xffffff, 1.4);
camera.add(headlight);
scene.add(camera);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(centre);
controls.update();

// Trajectory: a polyline through the camera positions, a sphere at the first.
if (meta.trajectory.length > 1) {
  const pts = meta.trajectory.map((p) => new THREE.Vector3(p[0], p[1], p[2]));
  scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0x3fd0ff })));
  const start = new THREE.Mesh(new THREE.SphereGeometry(radius / 80), new THREE.MeshBasicMaterial({ color: 0x3fd0ff }));
  start.position.copy(pts[0]);
  scene.add(start);
}

// Goals: an arrow per candidate along its yaw, tagged "query #rank".
const tags = [];
const goalLines = [];
for (const q of meta.goals) {
  const head = q.class ? `${esc(q.query)} → ${esc(q.class)} (cosine ${q.cosine.toFixed(2)})` : esc(q.query);
  if (q.candidates.length === 0) {
    goalLines.push(`<li>${head}: <span class="muted">${esc(q.no_match || 'no candidates')}</span></li>`);
    continue;
  }
  goalLines.push(`<li>${head}: ${q.candidates.length} candidate${q.candidates.length > 1 ? 's' : ''}</li>`);
  for (const c of q.candidates) {
    const colourHex = c.reachable ? 0xffc23d : 0x9a9a9a;
    const origin = new THREE.Vector3(c.x, c.y, c.z + 0.05);
    const dir = new THREE.Vector3(Math.cos(c.yaw), Math.sin(c.yaw), 0);
    scene.add(new THREE.ArrowHelper(dir, origin, 0.6, colourHex, 0.22, 0.14));
    const pole = new THREE.BufferGeometry().setFromPoints([origin, origin.clone().add(new THREE.Vector3(0, 0, 0.5))]);
    scene.add(new THREE.Line(pole, new THREE.LineBasicMaterial({ color: colourHex })));
    const tag = document.createElement('div');
    tag.className = 'goal-tag';
    tag.textContent = `${q.query} #${c.rank}${c.reachable ? '' : ' (unreachable)'}`;
    $('tags').appendChild(tag);
    tags.push({ el: tag, at: origin.clone().add(new THREE.Vector3(0, 0, 0.5)) });
  }
}
if (goalLines.length > 0) {
  $('goals').hidden = false;
  $('goals').innerHTML = `<b>Goals</b><ul>${goalLines.join('')}</ul>`;
}

// Panels.
$('scene-title').textContent = meta.title;
const counts = meta.vertices === meta.source_vertices
  ? `${meta.vertices.toLocaleString('en')} vertices`
  : `${meta.vertices.toLocaleString('en')} of ${meta.source_vertices.toLocaleString('en')} vertices (decimated for the page)`;
$('counts').textContent = counts + (isMesh ? `, ${meta.faces.toLocaleString('en')} triangles` : ', points') +
  (meta.label_set ? `, label set ${meta.label_set}` : '');
$('notes').innerHTML = meta.notes.map((s) => `<div>${esc(s)}</div>`).join('');
const select = $('colouring');
for (const m of meta.colourings) {
  const o = document.createElement('option');
  o.value = m;
  o.textContent = titles[m] || m;
  select.appendChild(o);
}

function showLegend(mode, legend) {
  let html = `<b>${esc(titles[mode] || mode)}</b>`;
  if (legend.items) {
    html += '<ul>' + legend.items.map((it) => {
      const c = it.color;
      return `<li class="${it.other ? 'muted' : 'legend-class'}"><span class="swatch" style="background:rgb(${c[0]},${c[1]},${c[2]})"></span>` +
        `<span class="name">${esc(it.name)}</span> <span class="muted">${(100 * it.share).toFixed(1)}%</span></li>`;
    }).join('') + '</ul>';
  } else {
    const stops = [0, 64, 128, 192, 255].map((i) => `rgb(${meta.turbo[i].join(',')})`).join(',');
    html += `<div class="ramp" style="background:linear-gradient(to right,${stops})"></div>` +
      `<div class="muted" style="display:flex;justify-content:space-between;width:150px"><span>${esc(legend.ramp[0])}</span><span>${esc(legend.ramp[1])}</span></div>`;
  }
  $('legend').innerHTML = html;
}

function pct(x) { return (100 * x).toFixed(1) + '%'; }
function className(field, v) { const c = field[v]; return c > 0 ? classes[c - 1].name : 'not in the label set'; }

const marker = new THREE.Mesh(new THREE.SphereGeometry(radius / 120), new THREE.MeshBasicMaterial({ color: 0xffffff }));
marker.visible = false;
scene.add(marker);

function showInfo(v) {
  if (!(v >= 0 && v < n)) return;
  const p = data.positions;
  marker.position.set(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
  marker.visible = true;
  const rows = [`<b>vertex ${v}</b> <span class="muted">(${p[3 * v].toFixed(2)}, ${p[3 * v + 1].toFixed(2)}, ${p[3 * v + 2].toFixed(2)})</span>`];
  if (data.label) rows.push(`class: <b id="info-class">${esc(className(data.label, v))}</b>`);
  if (data.top_class) {
    const top = [];
    for (let k = 0; k < 3; ++k) {
      const c = data.top_class[3 * v + k];
      if (c > 0) top.push(`${esc(classes[c - 1].name)} ${pct(data.top_prob[3 * v + k] / 255)}`);
    }
    rows.push(`top 3: ${top.join(', ')}`);
  }
  if (data.uncertainty) rows.push(`uncertainty: ${(data.uncertainty[v] / 255).toFixed(2)}`);
  if (data.confidence) rows.push(`confidence: ${(data.confidence[v] / 255).toFixed(2)}`);
  if (data.ground_truth) rows.push(`ground truth: ${esc(className(data.ground_truth, v))}`);
  if (data.backbone) rows.push(`backbone only: ${esc(className(data.backbone, v))}`);
  $('info').innerHTML = rows.map((r) => `<div>${r}</div>`).join('');
  $('info').hidden = false;
  render();
}

function parseHash() {
  const out = {};
  for (const part of location.hash.replace(/^#/, '').split('&')) {
    const [k, val] = part.split('=');
    if (k) out[decodeURIComponent(k)] = decodeURIComponent(val || '');
  }
  return out;
}

function render() {
  renderer.render(scene, camera);
  const w = window.innerWidth, h = window.innerHeight;
  const q = new THREE.Vector3();
  for (const t of tags) {
    q.copy(t.at).project(camera);
    const visible = q.z > -1 && q.z < 1;
    t.el.style.display = visible ? '' : 'none';
    t.el.style.left = `${(q.x + 1) / 2 * w}px`;
    t.el.style.top = `${(1 - q.y) / 2 * h}px`;
  }
}

function setColouring(mode) {
  if (!meta.colourings.includes(mode)) mode = meta.colourings[0];
  select.value = mode;
  const legend = colour(mode, rgb);
  for (let i = 0; i < rgb.length; ++i) linear[i] = toLinear[rgb[i]];
  colourAttr.needsUpdate = true;
  showLegend(mode, legend);
  const present = legend.items ? legend.items.filter((it) => !it.other).map((it) => it.name) : [];
  document.body.dataset.colouring = mode;
  document.title = `utto view: ${meta.title} [${mode}]` + (present.length ? ` legend: ${present.join(', ')}` : '');
  render();
}

$('backfaces').disabled = !isMesh;
$('backfaces').addEventListener('change', () => {
  object.material.side = $('backfaces').checked ? THREE.DoubleSide : THREE.FrontSide;
  object.material.needsUpdate = true;
  render();
});
select.addEventListener('change', () => {
  const h = parseHash();
  h.colour = select.value;
  history.replaceState(null, '', '#' + Object.entries(h).map(([k, v]) => `${k}=${encodeURIComponent(v)}`).join('&'));
  setColouring(select.value);
});
window.addEventListener('hashchange', () => setColouring(parseHash().colour));
controls.addEventListener('change', render);
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
  render();
});

// Click (a press and release without dragging) picks the nearest vertex of the hit.
const raycaster = new THREE.Raycaster();
raycaster.params.Points.threshold = radius / 150;
let down = null;
renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
  const ndc = new THREE.Vector2(e.clientX / window.innerWidth * 2 - 1, 1 - e.clientY / window.innerHeight * 2);
  raycaster.setFromCamera(ndc, camera);
  const hit = raycaster.intersectObject(object)[0];
  if (!hit) return;
  let v = hit.index;
  if (hit.face) {
    const p = data.positions;
    let best = Infinity;
    for (const k of [hit.face.a, hit.face.b, hit.face.c]) {
      const d = (p[3 * k] - hit.point.x) ** 2 + (p[3 * k + 1] - hit.point.y) ** 2 + (p[3 * k + 2] - hit.point.z) ** 2;
      if (d < best) { best = d; v = k; }
    }
  }
  showInfo(v);
});

const builtMs = performance.now();
const hash = parseHash();
setColouring(hash.colour);
if (hash.pick !== undefined) showInfo(Number(hash.pick));
// The first frame is on screen once its pixels can be read back.
const gl = renderer.getContext();
gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
const frameMs = performance.now();
document.body.dataset.firstFrameMs = frameMs.toFixed(0);
// Where the time went: parsing the page, decoding the arrays, building the scene, the first frame.
document.body.dataset.stagesMs = [startMs, decodedMs - startMs, builtMs - decodedMs, frameMs - builtMs].map((t) => t.toFixed(0)).join(',');
document.body.dataset.ready = '1';
