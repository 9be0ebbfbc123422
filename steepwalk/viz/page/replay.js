// The replay page of one steepwalk run (steepwalk.viz.replay_html writes it with the data inline).
// World frame: z up, walking along +x; metres, newtons, seconds. Nothing is fetched.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const meta = JSON.parse(document.getElementById('sw-meta').textContent);
const bytes = decodeBase64(document.getElementById('sw-data').textContent.trim());
const A = {};
for (const [name, d] of Object.entries(meta.arrays)) {
  const Typed = { f4: Float32Array, u4: Uint32Array, u1: Uint8Array }[d.dtype];
  A[name] = new Typed(bytes.buffer, d.offset, d.size);
}
const N = meta.n_frames, NV = meta.visuals.length, NF = meta.legs.length;
const params = new URLSearchParams(location.search);
const flag = (key, fallback) => (params.has(key) ? params.get(key) !== '0' : fallback);

function decodeBase64(text) {
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text);
  const raw = atob(text);
  const out = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; i++) out[i] = raw.charCodeAt(i);
  return out;
}

// -- renderer, camera, lights ---------------------------------------------------------------
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdfe5ec);
const camera = new THREE.PerspectiveCamera(40, 1, 0.02, 200);
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x7a8490, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1.5, -2.5, 4.0);
scene.add(sun);

function mesh(vertices, triangles, material) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(vertices, 3));
  g.setIndex(new THREE.BufferAttribute(triangles, 1));
  g.computeVertexNormals();
  return new THREE.Mesh(g, material);
}
function segments(points, color, opacity = 1) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(points, 3));
  const m = new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity });
  return new THREE.LineSegments(g, m);
}

// -- terrain --------------------------------------------------------------------------------
scene.add(mesh(A.terrain_v, A.terrain_t, new THREE.MeshStandardMaterial({
  color: 0xc2b59b, roughness: 0.95, side: THREE.DoubleSide,
  polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
})));
scene.add(segments(A.grid, 0x7f735f, 0.7));

// -- robot ----------------------------------------------------------------------------------
const robot = new THREE.Group();
const materials = meta.meshes.map((m) => new THREE.MeshStandardMaterial({
  color: new THREE.Color(m.rgba[0], m.rgba[1], m.rgba[2]), roughness: 0.6, metalness: 0.1,
  flatShading: true,
}));
const geometries = meta.meshes.map((m, i) => mesh(A[`mesh${i}_v`], A[`mesh${i}_t`]).geometry);
const links = meta.visuals.map((v) => {
  const m = new THREE.Mesh(geometries[v.mesh], materials[v.mesh]);
  robot.add(m);
  return m;
});
const feet = meta.legs.map(() => {
  const m = new THREE.Mesh(new THREE.SphereGeometry(meta.foot_radius_m, 16, 12),
    new THREE.MeshStandardMaterial({ color: 0x202020, roughness: 0.5 }));
  robot.add(m);
  return m;
});
scene.add(robot);

// -- contacts: forces and friction pyramids ---------------------------------------------------
// An arrow of unit length along +z, scaled per frame (shaft and head keep their thickness).
const shaftGeometry = new THREE.CylinderGeometry(1, 1, 1, 10).rotateX(Math.PI / 2).translate(0, 0, 0.5);
const headGeometry = new THREE.ConeGeometry(1, 1, 14).rotateX(Math.PI / 2).translate(0, 0, 0.5);
const zAxis = new THREE.Vector3(0, 0, 1);
function arrow(color) {
  const material = new THREE.MeshStandardMaterial({ color, roughness: 0.5 });
  const group = new THREE.Group();
  group.shaft = new THREE.Mesh(shaftGeometry, material);
  group.head = new THREE.Mesh(headGeometry, material);
  group.add(group.shaft, group.head);
  scene.add(group);
  return group;
}
function pointArrow(a, origin, vector, radius) {
  const length = vector.length();
  a.visible = length > 1e-3;
  if (!a.visible) return;
  const head = Math.min(0.06, 0.35 * length);
  a.position.copy(origin);
  a.quaternion.setFromUnitVectors(zAxis, vector.clone().divideScalar(length));
  a.shaft.scale.set(radius, radius, length - head);
  a.head.scale.set(2.4 * radius, 2.4 * radius, head);
  a.head.position.set(0, 0, length - head);
}
const measured = meta.legs.map(() => arrow(0xd62728)), planned = meta.legs.map(() => arrow(0x1f62b4));

function pyramid(edges, nEdges, face, color, fill, every) {
  // Apex at the origin, edges scaled to the pyramid's height along the normal; the rim, every
  // `every`-th edge as a line, and (fill) the faces, translucent.
  const h = meta.pyramid_height_m, group = new THREE.Group();
  const ends = [], lines = [];
  for (let k = 0; k < nEdges; k++) {
    const o = 3 * (face * nEdges + k);
    ends.push([h * edges[o], h * edges[o + 1], h * edges[o + 2]]);
  }
  for (let k = 0; k < nEdges; k++) {
    const a = ends[k], b = ends[(k + 1) % nEdges];
    if (k % every === 0) lines.push(0, 0, 0, ...a);
    lines.push(...a, ...b);
  }
  group.add(segments(new Float32Array(lines), color, 0.9));
  if (fill) {
    const v = new Float32Array([0, 0, 0, ...ends.flat()]);
    const t = [];
    for (let k = 0; k < nEdges; k++) t.push(0, 1 + k, 1 + ((k + 1) % nEdges));
    group.add(mesh(v, new Uint32Array(t), new THREE.MeshBasicMaterial({
      color, transparent: true, opacity: 0.18, side: THREE.DoubleSide, depthWrite: false,
    })));
  }
  return group;
}
const nFaces = meta.n_faces;
const cones = meta.legs.map(() => {
  const perFace = [];
  for (let f = 0; f < nFaces; f++) {
    const g = new THREE.Group();
    g.add(pyramid(A.pyr_controller, meta.facets, f, 0x1f62b4, true, 1));
    g.add(pyramid(A.pyr_true, meta.true_cone_facets, f, 0x555555, false, meta.true_cone_facets / 8));
    scene.add(g);
    perFace.push(g);
  }
  return perFace;
});

// -- CoM, its target, the support polygon -----------------------------------------------------
const ball = (r, color, opacity, order) => {
  const m = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 14), new THREE.MeshBasicMaterial(
    { color, depthTest: false, transparent: true, opacity }));
  m.renderOrder = order;
  scene.add(m);
  return m;
};
// Drawn over everything (no depth test): the CoM is inside the trunk.
const target = ball(0.05, 0xff7f0e, 0.45, 10), com = ball(0.028, 0x1b9e3a, 1.0, 11);
const dropGeometry = new THREE.BufferGeometry();
dropGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(12), 3));
const drops = new THREE.LineSegments(dropGeometry,
  new THREE.LineDashedMaterial({ color: 0x1b9e3a, dashSize: 0.03, gapSize: 0.02 }));
scene.add(drops);
const supportGeometry = new THREE.BufferGeometry();
supportGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * NF), 3));
const support = new THREE.LineLoop(supportGeometry, new THREE.LineBasicMaterial({ color: 0x333333 }));
scene.add(support);

// -- the panels -----------------------------------------------------------------------------
const $ = (id) => document.getElementById(id);
$('title').textContent = `${meta.scenario}: ${meta.outcome}`;
$('decimation').textContent = meta.decimation_note;
$('feet').innerHTML = '<tr><th>foot</th><th>stance</th><th>f_n (N)</th><th>|f_t|/f_n</th></tr>'
  + meta.legs.map((l) => `<tr><td>${l}</td><td id="st-${l}"></td><td id="fn-${l}"></td>`
    + `<td id="ft-${l}"></td></tr>`).join('');
const swatch = (color, text) => `<div><span class="sw" style="background:${color}"></span>${text}</div>`;
$('legend').innerHTML = [
  swatch('#d62728', `measured ground force (${meta.force_scale_m_per_n * 1000} mm per N)`),
  swatch('#1f62b4', 'QP force; controller\'s pyramid: '
    + `&mu; = ${meta.mu_controller}, ${meta.facets} faces, ${meta.pyramid_convention}`),
  swatch('#555555', `true friction cone: &mu; = ${meta.mu_true}`),
  swatch('#1b9e3a', 'CoM (true)'),
  swatch('#ff7f0e', 'CoM target'),
  swatch('#333333', 'support polygon (stance feet)'),
  `<div class="note">terrain: ${meta.terrain.kind}, &theta; = ${meta.terrain.theta_deg} deg, `
    + `${meta.terrain.length_m} m</div>`,
].join('');
const slider = $('slider');
slider.max = String(N - 1);
const speeds = [0.25, 1, 4, 16, 64];
$('speed').innerHTML = speeds.map((s) => `<option value="${s}"${s === meta.default_speed ? ' selected' : ''}>${s}x</option>`).join('');

// -- one frame ------------------------------------------------------------------------------
const v3 = (arr, i) => new THREE.Vector3(arr[3 * i], arr[3 * i + 1], arr[3 * i + 2]);
let frame = -1, simTime = A.time[0], playing = flag('play', false);
const last = new THREE.Vector3();
function show(i) {
  frame = i;
  const showRobot = $('show-robot').checked, showForces = $('show-forces').checked;
  const showQp = $('show-qp').checked, showPyramids = $('show-pyramids').checked;
  robot.visible = showRobot;
  for (let j = 0; j < NV; j++) {
    const p = 3 * (i * NV + j), q = 4 * (i * NV + j);
    links[j].position.set(A.vis_p[p], A.vis_p[p + 1], A.vis_p[p + 2]);
    links[j].quaternion.set(A.vis_q[q], A.vis_q[q + 1], A.vis_q[q + 2], A.vis_q[q + 3]);
  }
  const stancePoints = [];
  let stanceZ = 0;
  for (let k = 0; k < NF; k++) {
    const r = i * NF + k, leg = meta.legs[k], inStance = A.stance[r] === 1;
    feet[k].position.copy(v3(A.feet, r));
    const origin = v3(A.contact, r);
    pointArrow(measured[k], origin, v3(A.f_meas, r).multiplyScalar(meta.force_scale_m_per_n), 0.007);
    pointArrow(planned[k], origin, v3(A.f_des, r).multiplyScalar(meta.force_scale_m_per_n), 0.005);
    measured[k].visible &&= showForces;
    planned[k].visible &&= showQp;
    for (let f = 0; f < nFaces; f++) {
      cones[k][f].visible = showPyramids && inStance && A.face[r] === f;
      cones[k][f].position.copy(origin);
    }
    if (inStance) { stancePoints.push(origin); stanceZ += origin.z; }
    $(`st-${leg}`).textContent = inStance ? 'stance' : 'swing';
    $(`fn-${leg}`).textContent = A.fn[r].toFixed(0);
    $(`ft-${leg}`).textContent = A.fn[r] > 1 ? (A.ft[r] / A.fn[r]).toFixed(3) : '-';
  }
  const c = v3(A.com, i), cd = v3(A.com_des, i);
  com.position.copy(c);
  target.position.copy(cd);
  stanceZ = stancePoints.length ? stanceZ / stancePoints.length : c.z;
  const drop = dropGeometry.attributes.position;
  drop.setXYZ(0, c.x, c.y, c.z); drop.setXYZ(1, c.x, c.y, stanceZ);
  drop.setXYZ(2, cd.x, cd.y, cd.z); drop.setXYZ(3, cd.x, cd.y, stanceZ);
  drop.needsUpdate = true;
  drops.computeLineDistances();
  const sp = supportGeometry.attributes.position;
  stancePoints.forEach((p, k) => sp.setXYZ(k, p.x, p.y, p.z));
  supportGeometry.setDrawRange(0, stancePoints.length);
  sp.needsUpdate = true;
  support.visible = stancePoints.length >= 2;
  if ($('follow').checked && last.lengthSq() > 0) {
    const delta = c.clone().sub(last);
    camera.position.add(delta);
    controls.target.add(delta);
  }
  last.copy(c);
  const state = meta.gait_states[A.gait[i]] ?? '?';
  $('gait').textContent = `gait: ${state}`;
  const t = A.time[i];
  $('time').textContent = `t = ${t.toFixed(2)} / ${A.time[N - 1].toFixed(2)} s`;
  $('clock').textContent = `frame ${i + 1} of ${N}`;
  slider.value = String(i);
}

function frameAt(t) {
  let lo = 0, hi = N - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (A.time[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

// -- layout, controls, loop ---------------------------------------------------------------------
function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', () => { resize(); renderer.render(scene, camera); });
if (!flag('hud', true)) for (const id of ['hud', 'legend']) $(id).hidden = true;
for (const id of ['show-robot', 'show-forces', 'show-qp', 'show-pyramids']) {
  $(id).addEventListener('change', () => show(frame));
}
$('show-robot').checked = flag('robot', true);
$('show-forces').checked = flag('forces', true);
$('show-pyramids').checked = flag('pyramids', true);
slider.addEventListener('input', () => { simTime = A.time[Number(slider.value)]; show(Number(slider.value)); });
const playButton = $('play');
const setPlaying = (on) => { playing = on; playButton.textContent = on ? 'Pause' : 'Play'; };
playButton.addEventListener('click', () => {
  if (!playing && frame === N - 1) simTime = A.time[0];
  setPlaying(!playing);
});
window.addEventListener('keydown', (e) => {
  if (e.key === ' ') { e.preventDefault(); playButton.click(); }
});

resize();
if (params.has('t')) simTime = Number(params.get('t'));
const first = frameAt(simTime), c0 = v3(A.com, first);
camera.position.set(c0.x - 2.4, c0.y - 1.2, c0.z + 1.0);
controls.target.copy(c0);
controls.update();
show(first);
renderer.render(scene, camera);
setPlaying(playing);
const status = $('sw-status');
status.dataset.readyMs = performance.now().toFixed(0);
status.dataset.frames = String(N);
status.textContent = 'ready';

let wall = performance.now();
renderer.setAnimationLoop(() => {
  const now = performance.now();
  if (playing) {
    simTime += ((now - wall) / 1000) * Number($('speed').value);
    if (simTime >= A.time[N - 1]) { simTime = A.time[N - 1]; setPlaying(false); }
    const i = frameAt(simTime);
    if (i !== frame) show(i);
  }
  wall = now;
  controls.update();
  renderer.render(scene, camera);
});
