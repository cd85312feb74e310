// Measures the player's frame rate in Chromium: plays the morph for a few seconds and reports the
// rate of new frames shown, from the page's own times (the bench, not a test), and whether a
// worker built them (PLAYER_URL?noworker: the page's own thread).
// usage: node fps.mjs PLAYER_URL [SECONDS] [SCREENSHOT.png]
// Plays at speed 1 (the whole morph in 5 s) from t = 0.
import { chromium } from 'playwright-core';

const [url, seconds = '5', shot] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
         '--disable-component-update', '--disable-sync', '--no-first-run',
         '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});
const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
await page.goto(url);
await page.waitForFunction(() => window.metamorph && window.metamorph.ready, null, { timeout: 120000 });
const error = await page.evaluate(() => window.metamorph.error);
if (error) { console.error(error); process.exit(1); }
await page.evaluate(() => { document.getElementById('speed').value = '1'; document.getElementById('speed').dispatchEvent(new Event('change')); window.metamorph.setTime(0); window.metamorph.play(); });
await page.waitForTimeout(Number(seconds) * 1000);
const times = await page.evaluate(() => window.metamorph.frameTimes.slice());
const updates = await page.evaluate(() => window.metamorph.updateTimes.slice()).then((u) => u.sort((a, b) => a - b));
const t = await page.evaluate(() => window.metamorph.t);
const worker = await page.evaluate(() => window.metamorph.worker);
times.sort((a, b) => a - b);
const median = times[Math.floor(times.length / 2)], p90 = times[Math.floor(times.length * 0.9)];
const mean = times.reduce((a, b) => a + b, 0) / times.length;
console.log(JSON.stringify({ frames: times.length, fps_mean: 1 / mean, fps_median: 1 / median, fps_p10: 1 / p90, update_ms_median: updates[Math.floor(updates.length / 2)], t_reached: t, worker }));
if (shot) { await page.evaluate(() => { window.metamorph.pause(); window.metamorph.setTime(0.5); }); await page.waitForTimeout(300); await page.screenshot({ path: shot }); }
await browser.close();
