// morph.glb in three.js's stock GLTFLoader (with its MeshoptDecoder), in Debian's Chromium driven
// by playwright-core, played by a stock AnimationMixer: at rest and at the middle of every
// checked frame's time step exactly one mesh is shown (world scale 1, every other 0), it is that
// frame, and its positions and triangles are exactly (float32) those of `metamorph extract --at
// t` of the morph file, parsed here from its PLY. --screenshot: pictures of the first, middle and
// last frame (PREFIX<folder>-<file>-frame_NNNN.png).
// usage: node gltf_three.mjs --cli METAMORPH [--screenshot PREFIX]
//            { --morph FILE.morph --frames N [--step SECONDS] [--check all|K] FILE.glb... }...
// Each --morph starts a group (one browser for all): its files must hold t = i/N for i = 0..N of
// that morph file; --step: the expected seconds per frame (default 2 / (N + 1)); --check K: K
// frames spread over the morph (first and last included), default all.
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { createServer } from 'node:http';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';

const fail = (message) => { console.error('FAIL: ' + message); process.exit(1); };
const args = {}, files = [];  // files: { file, morph, frames, step, check }
let group = null;
for (let i = 2; i < process.argv.length; ++i) {
  const a = process.argv[i];
  if (a === '--cli' || a === '--screenshot') args[a.slice(2)] = process.argv[++i];
  else if (a === '--morph') group = { morph: process.argv[++i], check: 'all' };
  else if (a.startsWith('--')) group[a.slice(2)] = process.argv[++i];
  else if (group) files.push({ ...group, file: a });
  else fail(`${a}: give --morph FILE.morph first`);
}
const three = join(dirname(fileURLToPath(import.meta.url)), '..', 'node_modules', 'three');

const page = `<!doctype html><html><body style="margin:0">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from '/three/examples/jsm/loaders/GLTFLoader.js';
import { MeshoptDecoder } from '/three/examples/jsm/libs/meshopt_decoder.module.js';
let gltf, mixer;
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setSize(640, 480);
document.body.appendChild(renderer.domElement);
const meshes = () => gltf.scene.children.filter((o) => o.isMesh);
const base64 = (array) => {
  const bytes = new Uint8Array(array.buffer, array.byteOffset, array.byteLength);
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
};
window.load = async (url) => {
  const loader = new GLTFLoader();
  loader.setMeshoptDecoder(MeshoptDecoder);
  gltf = await loader.loadAsync(url);
  gltf.scene.updateMatrixWorld(true);
  const rest = meshes().filter((m) => m.getWorldScale(new THREE.Vector3()).x !== 0).map((m) => m.name);
  mixer = new THREE.AnimationMixer(gltf.scene);
  mixer.clipAction(gltf.animations[0]).play();
  return { names: meshes().map((m) => m.name), ts: meshes().map((m) => m.userData.t), rest,
           animations: gltf.animations.length, duration: gltf.animations[0].duration };
};
// The meshes shown at time s: [name, scale x, y, z] of every mesh whose scale is not 0.
window.at = (s) => {
  mixer.setTime(s);
  gltf.scene.updateMatrixWorld(true);
  return meshes().map((m) => [m.name, ...m.getWorldScale(new THREE.Vector3()).toArray()])
                 .filter((row) => row[1] !== 0 || row[2] !== 0 || row[3] !== 0);
};
window.geometry = (name) => {
  const g = gltf.scene.getObjectByName(name).geometry;
  return { positions: base64(g.attributes.position.array), index: base64(g.index.array),
           normals: g.attributes.normal ? g.attributes.normal.count : 0 };
};
window.render = () => {
  // Framed on the shown mesh: the hidden ones (scale 0) would add the origin to the box.
  const box = new THREE.Box3();
  for (const m of meshes()) if (m.getWorldScale(new THREE.Vector3()).x !== 0) box.expandByObject(m, true);
  const center = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
  const camera = new THREE.PerspectiveCamera(35, 640 / 480, size / 100, size * 10);
  camera.position.copy(center).add(new THREE.Vector3(0.3, 0.25, 1).multiplyScalar(1.1 * size));
  camera.lookAt(center);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(1, 2, 3);
  scene.add(sun, gltf.scene);
  renderer.render(scene, camera);
  scene.remove(gltf.scene);
};
window.ready = true;
</script></body></html>`;

const server = createServer((request, response) => {
  const url = decodeURIComponent(new URL(request.url, 'http://x').pathname);
  let file = null, type = 'application/octet-stream';
  if (url === '/') { response.writeHead(200, { 'Content-Type': 'text/html' }); response.end(page); return; }
  if (url.startsWith('/three/')) { file = join(three, normalize(url.slice(7)).replace(/^(\.\.[/\\])+/, '')); type = 'text/javascript'; }
  if (url.startsWith('/glb/')) file = files[Number(url.slice(5))]?.file;
  try {
    const body = readFileSync(file);
    response.writeHead(200, { 'Content-Type': type }); response.end(body);
  } catch { response.writeHead(404); response.end(); }
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const origin = `http://127.0.0.1:${server.address().port}`;

// The reference: `metamorph extract --at t` as binary PLY (double x y z; uchar n, int indices).
const scratch = mkdtempSync(join(tmpdir(), 'gltf-three-'));
const extracted = new Map();
const reference = (morph, t) => {
  const key = `${morph} ${t}`;
  if (extracted.has(key)) return extracted.get(key);
  const file = join(scratch, `frame_${extracted.size}.ply`);
  execFileSync(args.cli, ['extract', morph, '--at', String(t), '-o', file]);
  const bytes = readFileSync(file);
  const end = bytes.indexOf('end_header\n') + 'end_header\n'.length;
  const header = bytes.subarray(0, end).toString();
  const vertices = Number(/element vertex (\d+)/.exec(header)[1]);
  const faces = Number(/element face (\d+)/.exec(header)[1]);
  const positions = new Float32Array(3 * vertices), index = new Uint32Array(3 * faces);
  for (let i = 0; i < 3 * vertices; ++i) positions[i] = bytes.readDoubleLE(end + 8 * i);
  let at = end + 24 * vertices;
  for (let f = 0; f < faces; ++f, at += 13) {
    if (bytes[at] !== 3) fail(`${file}: face ${f} is not a triangle`);
    for (let c = 0; c < 3; ++c) index[3 * f + c] = bytes.readInt32LE(at + 1 + 4 * c);
  }
  extracted.set(key, { positions, index });
  return extracted.get(key);
};
const sameArrays = (a, b) => a.length === b.length && a.every((v, i) => Object.is(v, b[i]));

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--use-angle=swiftshader',
         '--enable-unsafe-swiftshader', '--disable-background-networking',
         '--disable-component-update', '--disable-sync', '--no-first-run'],
});
try {
  const tab = await browser.newPage({ viewport: { width: 640, height: 480 } });
  const errors = [];
  tab.on('pageerror', (e) => errors.push(e.message));
  await tab.goto(origin + '/');
  await tab.waitForFunction(() => window.ready === true, null, { timeout: 30000 });
  for (let g = 0; g < files.length; ++g) {
    const { file, morph } = files[g];
    const intervals = Number(files[g].frames), count = intervals + 1;
    const step = files[g].step ? Number(files[g].step) : 2 / count;
    const check = files[g].check;
    const info = await tab.evaluate((url) => window.load(url), `/glb/${g}`);
    const names = Array.from({ length: count }, (_, i) => `frame_${String(i).padStart(4, '0')}`);
    if (!sameArrays(info.names, names)) fail(`${file}: meshes ${info.names.slice(0, 5)}... (${info.names.length}), expected ${count}`);
    info.ts.forEach((t, i) => {
      if (t !== (i === intervals ? 1 : i / intervals)) fail(`${file}: ${names[i]} has t = ${t}, expected ${i}/${intervals}`);
    });
    if (info.animations !== 1) fail(`${file}: ${info.animations} animations`);
    if (Math.abs(info.duration - count * step) > 1e-5 * count * step) fail(`${file}: duration ${info.duration}, expected ${count * step}`);
    if (!sameArrays(info.rest, [names[0]])) fail(`${file}: at rest ${info.rest} is shown, expected ${names[0]} alone`);
    const checked = check === 'all' || Number(check) >= count
      ? names.map((_, i) => i)
      : [...new Set(Array.from({ length: Number(check) }, (_, j) => Math.round(j * intervals / (Number(check) - 1))))];
    let vertices = 0;
    for (const i of checked) {
      const shown = await tab.evaluate((s) => window.at(s), (i + 0.5) * step);
      if (shown.length !== 1 || shown[0][0] !== names[i] || shown[0].slice(1).some((s) => s !== 1))
        fail(`${file}: at ${((i + 0.5) * step).toFixed(4)} s shown ${JSON.stringify(shown)}, expected ${names[i]} at scale 1`);
      const mesh = await tab.evaluate((name) => window.geometry(name), names[i]);
      const positions = new Float32Array(Buffer.from(mesh.positions, 'base64').buffer.slice(0));
      const index = new Uint32Array(Buffer.from(mesh.index, 'base64').buffer.slice(0));
      const expected = reference(morph, info.ts[i]);
      if (!sameArrays(positions, expected.positions)) fail(`${file}: ${names[i]} positions differ from extract --at ${info.ts[i]}`);
      if (!sameArrays(index, expected.index)) fail(`${file}: ${names[i]} triangles differ from extract --at ${info.ts[i]}`);
      if (mesh.normals !== positions.length / 3) fail(`${file}: ${names[i]} has ${mesh.normals} normals`);
      vertices += positions.length / 3;
    }
    for (const i of args.screenshot ? [0, Math.floor(count / 2), count - 1] : []) {
      await tab.evaluate((s) => { window.at(s); window.render(); }, (i + 0.5) * step);
      const shot = `${args.screenshot}${basename(dirname(file))}-${basename(file, '.glb')}-${names[i]}.png`;
      const png = await tab.locator('canvas').screenshot({ path: shot });
      if (new Set(png.subarray(100, 20000)).size < 40) fail(`${file}: the rendered picture looks blank`);
    }
    console.log(`three.js ok: ${file}: ${count} frames, ${checked.length} checked (${vertices} vertices ` +
                `equal to extract --at t), one shown per time step, ${info.duration.toFixed(3)} s`);
  }
  if (errors.length) fail('page errors: ' + errors.join('; '));
} finally {
  await browser.close();
  server.close();
  rmSync(scratch, { recursive: true, force: true });
}
