// The page `smclab animate` writes (docs/animate.md): the arm of one run as links and joints,
// the tool's path and its reference, with play, pause, a time slider and the joint values and
// torques beside it. The run's frames are the JSON in <script id="smclab-animation">, computed
// by smclab from the model's kinematics (src/exp/animation.cpp); this file only draws them.
// Bundled with three.js into one script (viewer/package.json, `npm run build`), so the page
// fetches nothing when it is opened.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('smclab-animation').textContent);
const n = data.joints.length;
const frames = data.t.length;
const duration = data.t[frames - 1];

// --- the scene: z up, as the arm's world frame --------------------------------------------------
const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01 * data.reach, 50 * data.reach);
camera.up.set(0, 0, 1);
const centre = new THREE.Vector3(...data.centre);
camera.position.set(centre.x + 1.5 * data.reach, centre.y - 1.7 * data.reach,
                    centre.z + 0.9 * data.reach);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(centre);
controls.update();
controls.addEventListener('change', render);

scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(2 * data.reach, -1.5 * data.reach, 4 * data.reach);
scene.add(sun);
const grid = new THREE.GridHelper(4 * data.reach, 20, 0xb8bcc6, 0xd8dbe2);
grid.rotation.x = Math.PI / 2;  // the x–y plane: the floor under a z-up arm
scene.add(grid);
scene.add(new THREE.AxesHelper(0.25 * data.reach));

// --- the arm: a cylinder per segment of the skeleton, a short one per joint along its axis -------
const radius = 0.03 * data.reach;
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 20);  // along y, height 1
const linkMaterial = new THREE.MeshStandardMaterial({ color: 0x5b6b82, roughness: 0.55 });
const jointMaterial = new THREE.MeshStandardMaterial({ color: 0xe07b39, roughness: 0.4 });
const ghostMaterial = new THREE.MeshStandardMaterial({
  color: 0x2f9e6e, transparent: true, opacity: 0.28, depthWrite: false,
});
const up = new THREE.Vector3(0, 1, 0);

function makeArm(material, withJoints) {
  const segments = [];
  for (let i = 0; i + 1 < data.points_per_frame; ++i) {
    const mesh = new THREE.Mesh(unitCylinder, material);
    scene.add(mesh);
    segments.push(mesh);
  }
  const joints = [];
  if (withJoints) {
    for (let j = 0; j < n; ++j) {
      const mesh = new THREE.Mesh(unitCylinder, jointMaterial);
      mesh.scale.set(1.5 * radius, 4 * radius, 1.5 * radius);
      scene.add(mesh);
      joints.push(mesh);
    }
  }
  return { segments, joints };
}

const arm = makeArm(linkMaterial, true);
const ghost = makeArm(ghostMaterial, false);
const tool = new THREE.Mesh(new THREE.SphereGeometry(1.3 * radius, 20, 12),
                            new THREE.MeshStandardMaterial({ color: 0xc0392b }));
scene.add(tool);

const a = new THREE.Vector3();
const b = new THREE.Vector3();
function placeSegment(mesh, points, k, r) {
  a.fromArray(points, 3 * k);
  b.fromArray(points, 3 * k + 3);
  const length = a.distanceTo(b);
  mesh.visible = length > 1e-9;
  if (!mesh.visible) return;
  mesh.position.addVectors(a, b).multiplyScalar(0.5);
  mesh.quaternion.setFromUnitVectors(up, b.sub(a).normalize());
  mesh.scale.set(r, length, r);
}

function placeArm(which, points, axes) {
  which.segments.forEach((mesh, k) => placeSegment(mesh, points, k, radius));
  which.joints.forEach((mesh, j) => {
    mesh.position.fromArray(points, 3 * data.joint_point[j]);
    mesh.quaternion.setFromUnitVectors(up, a.fromArray(axes, 3 * j));
  });
}

// --- the paths: the reference whole, the tool's up to the time shown ---------------------------
function pathLine(xyz, color, dashed) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(xyz, 3));
  const material = dashed
    ? new THREE.LineDashedMaterial({ color, dashSize: 0.02 * data.reach, gapSize: 0.012 * data.reach })
    : new THREE.LineBasicMaterial({ color });
  const line = new THREE.Line(geometry, material);
  if (dashed) line.computeLineDistances();
  scene.add(line);
  return line;
}
pathLine(data.ref_path, 0x2f9e6e, true);
const toolPath = pathLine(data.tool_path, 0xc0392b, false);

// --- the panel: time, play and pause, and each joint's values ------------------------------------
const slider = document.getElementById('time');
const play = document.getElementById('play');
const clock = document.getElementById('clock');
const toolError = document.getElementById('tool-error');
const speed = document.getElementById('speed');
slider.max = String(frames - 1);
const rows = [];
const table = document.getElementById('joints');
for (let j = 0; j < n; ++j) {
  const tr = document.createElement('tr');
  tr.innerHTML = `<th>${j + 1}</th><td class="name"></td><td></td><td></td><td></td><td></td>` +
                 '<td><div class="bar"><div></div></div></td>';
  tr.children[1].textContent = data.joints[j] || '—';
  table.appendChild(tr);
  rows.push(tr);
}
const fmt = (x, digits) => (Number.isFinite(x) ? x.toFixed(digits) : '—');

let frame = 0;
function show(k) {
  frame = Math.max(0, Math.min(frames - 1, k));
  placeArm(arm, data.points[frame], data.axes[frame]);
  placeArm(ghost, data.ref_points[frame], data.axes[frame]);
  tool.position.fromArray(data.points[frame], 3 * (data.points_per_frame - 1));
  const t = data.t[frame];
  let shown = 0;  // the tool's path up to t
  while (shown < data.path_t.length && data.path_t[shown] <= t) ++shown;
  toolPath.geometry.setDrawRange(0, Math.max(shown, 1));
  slider.value = String(frame);
  clock.textContent = `t = ${t.toFixed(3)} s of ${duration.toFixed(3)} s`;
  const last = 3 * (data.points_per_frame - 1);  // the tool's point, at q and at q_d
  a.fromArray(data.points[frame], last);
  b.fromArray(data.ref_points[frame], last);
  toolError.textContent = `tool |p − p_d| = ${(1000 * a.distanceTo(b)).toFixed(3)} mm`;
  for (let j = 0; j < n; ++j) {
    const q = data.q[frame][j];
    const qd = data.q_ref[frame][j];
    const tau = data.tau[frame][j];
    const cells = rows[j].children;
    cells[2].textContent = fmt(q, 4);
    cells[3].textContent = fmt(qd, 4);
    cells[4].textContent = fmt((qd - q) * 1000, 3);
    cells[5].textContent = fmt(tau, 2);
    const limit = data.tau_max[j];
    const share = limit > 0 ? Math.min(1, Math.abs(tau) / limit) : 0;
    const bar = cells[6].firstChild.firstChild;
    bar.style.width = `${(100 * share).toFixed(1)}%`;
    bar.className = share >= 0.999 ? 'saturated' : '';
  }
  render();
}

// Playback in the run's time, scaled by the speed chosen.
let playing = false;
let startWall = 0;
let startTime = 0;
function frameAt(t) {  // the last frame at or before t
  let lo = 0;
  let hi = frames - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (data.t[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
function tick(now) {
  if (!playing) return;
  const t = startTime + Number(speed.value) * (now - startWall) / 1000;
  if (t >= duration) {
    show(frames - 1);
    setPlaying(false);
    return;
  }
  show(frameAt(t));
  requestAnimationFrame(tick);
}
function setPlaying(on) {
  playing = on;
  play.textContent = on ? 'Pause' : 'Play';
  if (!on) return;
  if (frame >= frames - 1) frame = 0;
  startWall = performance.now();
  startTime = data.t[frame];
  requestAnimationFrame(tick);
}
play.addEventListener('click', () => setPlaying(!playing));
slider.addEventListener('input', () => {
  setPlaying(false);
  show(Number(slider.value));
});
speed.addEventListener('change', () => { if (playing) setPlaying(true); });

function resize() {
  const w = view.clientWidth;
  const h = view.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  render();
}
function render() {
  renderer.render(scene, camera);
}
window.addEventListener('resize', resize);
resize();
show(0);

// What a script (the browser test, tests/viewer/) drives the page by.
window.smclabViewer = {
  ready: true,
  frames,
  duration,
  seek(t) { setPlaying(false); show(frameAt(t)); return data.t[frame]; },
  frame: () => frame,
  playing: () => playing,
};
