// The player shows exactly the frames: in Debian's Chromium (playwright-core), for every case the
// page's window.metamorph.mesh() after setTime(t) is compared with the PLY `metamorph extract
// --at t` wrote: the same vertex count and order, the same triangles (index for index), positions
// equal up to 1e-12 of the bounding-box diagonal (bit-identical but for an ulp where glibc's
// sin / acos / pow are not correctly rounded, in the rigid and normalized interpolation; the
// page's are: src/libm.js, docs/viewer.md), first as
// loaded, then after setTime(t). For the case named by `screenshot`, the middle view as loaded
// (t = 0) is compared with the source mesh
// (read from the morph file, not replayed) drawn in its place with the same camera: a wrong
// surface fails even where the numbers were not compared.
// usage: node frames_test.mjs PLAYER_URL CASES.json [SHOTS_DIR]
//   CASES.json: {"cases": [{"name", "morph" (URL relative to the page), "bitIdentical" (positions
//                exactly equal: linear interpolation), "frames": [{"t", "ply"}]}],
//                "screenshot": NAME}
//   SHOTS_DIR (or $METAMORPH_VIEWER_SHOTS): writes viewer-loaded.png (as loaded), viewer-t0.png,
//   viewer-t0.5.png, viewer-t1.png (after setTime) of the screenshot case there.
import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { readPly, compareFrames } from './frame_compare.mjs';

const [playerUrl, casesFile, shotsArg] = process.argv.slice(2);
const shots = shotsArg || process.env.METAMORPH_VIEWER_SHOTS || '';
const { cases, screenshot } = JSON.parse(readFileSync(casesFile, 'utf8'));
const TOLERANCE = 1e-12;       // of the diagonal
const MAX_PIXELS_DIFFERING = 0.01;  // of the pixels the surface covers in either picture
const failures = [];
const fail = (message) => { failures.push(message); console.error('FAIL: ' + message); };

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
         '--disable-component-update', '--disable-sync', '--no-first-run',
         '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});

/// Pixels (RGBA) of the middle viewport after the page drew `which` ('morph' or 'source').
async function middlePixels(page, which) {
  await page.evaluate((w) => window.metamorph.show(w), which);
  await page.waitForFunction(() => window.metamorph.rendered, null, { timeout: 20000 });
  return page.evaluate(() => {
    const canvas = document.querySelector('#view canvas'), vp = window.metamorph.viewport();
    const copy = document.createElement('canvas');
    copy.width = vp.width; copy.height = vp.height;
    const g = copy.getContext('2d');
    g.drawImage(canvas, vp.x, vp.y, vp.width, vp.height, 0, 0, vp.width, vp.height);
    return Array.from(g.getImageData(0, 0, vp.width, vp.height).data);
  });
}

/// The page as loaded shows t = 0 (no setTime yet: the state right after loading is what a user
/// sees first, and what a stale-state bug spoils).
async function comparePictures(page, name) {
  const morph = await middlePixels(page, 'morph');
  const source = await middlePixels(page, 'source');
  await page.evaluate(() => window.metamorph.show('morph'));
  const background = source.slice(0, 3);  // (a corner: the clear colour)
  let differing = 0, covered = 0;  // covered: pixels either picture draws the surface on
  for (let i = 0; i < source.length; i += 4) {
    let d = 0, a = 0, b = 0;
    for (let k = 0; k < 3; ++k) {
      d = Math.max(d, Math.abs(morph[i + k] - source[i + k]));
      a = Math.max(a, Math.abs(morph[i + k] - background[k]));
      b = Math.max(b, Math.abs(source[i + k] - background[k]));
    }
    if (d > 24) ++differing;
    if (a > 24 || b > 24) ++covered;
  }
  const pixels = source.length / 4, share = differing / Math.max(1, covered);
  console.log(`${name}: middle view as loaded (t = 0) vs the source in its place: ${(100 * share).toFixed(2)} % of the surface's ${covered} pixels differ`);
  if (covered < 0.02 * pixels) fail(`${name}: the pictures are nearly empty (${covered} pixels)`);
  if (share > MAX_PIXELS_DIFFERING)
    fail(`${name}: the middle view at t = 0 does not look like the source (${(100 * share).toFixed(1)} % of its pixels differ)`);
}

try {
  const page = await browser.newPage({ viewport: { width: 1000, height: 640 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  for (const c of cases) {
    await page.goto(`${playerUrl}?morph=${encodeURIComponent(c.morph)}`);
    await page.waitForFunction(() => window.metamorph && (window.metamorph.error || window.metamorph.rendered), null, { timeout: 60000 });
    const error = await page.evaluate(() => window.metamorph.error);
    if (error) { fail(`${c.name}: the player failed: ${error}`); continue; }
    if (c.name === screenshot) {
      if (shots) await page.screenshot({ path: join(shots, 'viewer-loaded.png') });
      await comparePictures(page, c.name);
    }
    const lines = [];
    // First the frame as loaded (t = 0, before any setTime), then each t set like the slider does.
    const loaded = c.frames.find((f) => f.t === 0);
    for (const { t, ply } of [...(loaded ? [{ t: 'as loaded', ply: loaded.ply }] : []), ...c.frames]) {
      const got = await page.evaluate((time) => {
        if (time !== 'as loaded') window.metamorph.setTime(time);
        return window.metamorph.mesh();
      }, t);
      const r = compareFrames(got, readPly(ply));
      const what = `${c.name} at t = ${t}`;
      if (r.vertices[0] !== r.vertices[1]) fail(`${what}: ${r.vertices[0]} vertices, the frame has ${r.vertices[1]}`);
      else if (r.faces[0] !== r.faces[1]) fail(`${what}: ${r.faces[0]} triangles, the frame has ${r.faces[1]}`);
      else if (r.firstFaceDiff >= 0) fail(`${what}: triangle ${r.firstFaceDiff} differs from the frame's`);
      if (!(r.maxRelative <= TOLERANCE)) fail(`${what}: positions differ by ${r.maxRelative.toExponential(2)} of the diagonal`);
      else if (c.bitIdentical && r.coordinatesDiffering) fail(`${what}: ${r.coordinatesDiffering} coordinates are not bit-identical (linear interpolation)`);
      lines.push(`t=${t}: ${r.vertices[1]} v, ${r.faces[1]} f, ${r.coordinatesDiffering ? `${r.coordinatesDiffering} coordinates off by <= ${r.maxRelative.toExponential(1)}` : 'bit-identical'}`);
    }
    console.log(`${c.name}: ${lines.join('; ')}`);
    if (c.name === screenshot) {
      // While playing, the frames come from a worker: what it gave the GPU must be the frame
      // at the time shown (mesh() builds that one on the page's own thread).
      await page.evaluate(() => { window.metamorph.setTime(0.2); window.metamorph.play(); });
      await page.waitForFunction(() => window.metamorph.t > 0.3, null, { timeout: 20000 }).catch(() => {});
      const played = await page.evaluate(() => {
        window.metamorph.pause();
        const shown = window.metamorph.shown();
        return { t: window.metamorph.t, worker: window.metamorph.worker, shown, exact: window.metamorph.mesh() };
      });
      const floats = { positions: Array.from(Float32Array.from(played.exact.positions)), faces: played.exact.faces };
      const r = compareFrames(played.shown, floats);
      if (!(played.t > 0.2)) fail(`${c.name}: playing did not advance (t = ${played.t})`);
      if (!r.same || r.maxRelative !== 0) fail(`${c.name}: the frame shown while playing (t = ${played.t}) is not the frame at that time`);
      console.log(`${c.name}: played to t = ${played.t.toFixed(3)} (frames from ${played.worker ? 'the worker' : 'the page'}): shown = exact frame`);
      if (shots)
        for (const t of [0, 0.5, 1]) {
          await page.evaluate((time) => { window.metamorph.rendered = false; window.metamorph.setTime(time); }, t);
          await page.waitForFunction(() => window.metamorph.rendered, null, { timeout: 20000 });
          await page.screenshot({ path: join(shots, `viewer-t${t}.png`) });
        }
    }
  }
  if (errors.length) fail('page errors: ' + errors.join('; '));
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(`${failures.length} failure(s)`);
  process.exit(1);
}
console.log('every frame compared equals its extracted frame');
