// The page `smclab animate` writes, opened in a real browser (Debian's chromium, headless,
// driven by playwright-core from viewer/package.json): the canvas draws, the arm is in
// different places at two times (the pixels differ), play moves the time on, and the console
// has no errors and no request leaves the page (nothing is fetched).
// usage: node tests/viewer/browser_test.mjs PAGE.html [SCREENSHOT.png]
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../viewer/package.json'));
const { chromium } = require('playwright-core');

const [page_path, screenshot] = process.argv.slice(2);
if (!page_path) {
  console.error('usage: node tests/viewer/browser_test.mjs PAGE.html [SCREENSHOT.png]');
  process.exit(2);
}
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };

const browser = await chromium.launch({
  executablePath: process.env.SMCLAB_CHROMIUM || '/usr/bin/chromium',
  // No GPU here: WebGL through SwiftShader, as a headless machine has it.
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const requests = [];
  page.on('request', (r) => { if (!r.url().startsWith('file:')) requests.push(r.url()); });
  await page.goto(pathToFileURL(path.resolve(page_path)).href);
  await page.waitForFunction(() => window.smclabViewer && window.smclabViewer.ready,
                             null, { timeout: 20000 });

  // The canvas's pixels at time t, as counts of what differs from the background and from
  // another picture (read back in the page: a 2-D canvas over the WebGL one's image).
  const picture = (t) => page.evaluate(async (time) => {
    const shown = window.smclabViewer.seek(time);
    const gl = document.querySelector('#view canvas');
    const url = gl.toDataURL('image/png');
    const img = new Image();
    await new Promise((ok) => { img.onload = ok; img.src = url; });
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return { shown, width: c.width, height: c.height,
             pixels: Array.from(g.getImageData(0, 0, c.width, c.height).data) };
  }, t);
  const duration = await page.evaluate(() => window.smclabViewer.duration);
  const a = await picture(0);
  const b = await picture(duration);
  check(a.width > 100 && a.height > 100, `the canvas is ${a.width}×${a.height}`);
  const background = [0xf4, 0xf5, 0xf7];
  let drawn = 0;
  let differ = 0;
  for (let i = 0; i < a.pixels.length; i += 4) {
    const off = Math.abs(a.pixels[i] - background[0]) + Math.abs(a.pixels[i + 1] - background[1]) +
                Math.abs(a.pixels[i + 2] - background[2]);
    if (off > 30) ++drawn;
    const d = Math.abs(a.pixels[i] - b.pixels[i]) + Math.abs(a.pixels[i + 1] - b.pixels[i + 1]) +
              Math.abs(a.pixels[i + 2] - b.pixels[i + 2]);
    if (d > 30) ++differ;
  }
  const total = a.pixels.length / 4;
  check(drawn > 0.005 * total, `the canvas draws: ${drawn} of ${total} pixels are not background`);
  check(differ > 200, `the arm moves: ${differ} pixels differ between t = 0 and t = ${b.shown}`);

  // Play moves the time on; the slider and the clock follow.
  await page.evaluate(() => window.smclabViewer.seek(0));
  await page.click('#play');
  await page.waitForTimeout(600);
  const playing = await page.evaluate(() => [window.smclabViewer.playing(),
                                             window.smclabViewer.frame()]);
  check(playing[0] && playing[1] > 0, `play: playing ${playing[0]}, at frame ${playing[1]}`);
  await page.click('#play');
  const clock = await page.textContent('#clock');
  check(/^t = [0-9.]+ s of [0-9.]+ s$/.test(clock), `the clock reads '${clock}'`);
  const toolError = await page.textContent('#tool-error');
  check(/^tool \|p − p_d\| = [0-9.]+ mm$/.test(toolError), `the tool's error reads '${toolError}'`);
  const rows = await page.$$eval('#joints tr', (r) => r.length);
  check(rows > 0, 'the joint table is empty');
  if (screenshot) await page.screenshot({ path: screenshot });
  check(errors.length === 0, `the console has errors: ${errors.join(' | ')}`);
  check(requests.length === 0, `the page fetched ${requests.join(', ')}`);
  console.log(`browser test: ${drawn} pixels drawn, ${differ} differ between t = 0 and ` +
              `t = ${b.shown} s, ${rows} joints, ${errors.length} console errors`);
} finally {
  await browser.close();
}
if (failures.length > 0) {
  for (const f of failures) console.error(`browser test: FAILED: ${f}`);
  process.exit(1);
}
