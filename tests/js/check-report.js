// node check-report.js REPORT.html SHOT-PREFIX: opens the run report from disk in headless
// Chromium (Debian's /usr/bin/chromium, or $CHROMIUM; WebGL through SwiftShader), driven by
// playwright-core, and checks what a person would see:
//   - the 3D view becomes ready (window.evomotionReport.ready) with no console error, no page
//     error and no request that leaves the file (the report is self-contained);
//   - the canvas is not blank: at least 2% of its pixels differ from the page's background
//     colour, it shows at least 30 distinct colours, and the figure is in view (at least 0.2%
//     of the pixels each of the root's blue and the other bodies' yellow);
//   - while playing, two screenshots a second apart differ (the figure moves);
//   - after Pause, two screenshots half a second apart are identical, and scrubbing to the
//     middle shows that time;
//   - scrubbed back to 0 s, the floor covers at least 20% of the canvas and shows its 1 m
//     squares (edges between floor-coloured neighbours), and the red start ring is in view;
//   - for an archive report (window.evomotionArchive, docs/archive.md): a click on the heat
//     map's cell of the second fittest elite loads that cell's motion (a second load, ready
//     again, the caption naming it) and the canvas still shows the figure.
// Saves SHOT-PREFIX-1.png and SHOT-PREFIX-2.png (the two playing screenshots of the canvas) and
// SHOT-PREFIX-start.png (at 0 s)
// for a person to look at. Prints one line per check; exits 1 on the first failure.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { chromium } = require('playwright-core');

const [report, prefix] = process.argv.slice(2);
const t0 = Date.now();
const at = () => ((Date.now() - t0) / 1000).toFixed(1) + ' s';
if (!report || !prefix) {
  console.error('usage: node check-report.js REPORT.html SHOT-PREFIX');
  process.exit(2);
}

function fail(message) {
  console.log('FAIL: ' + message);
  process.exitCode = 1;
  throw new Error(message);
}

// Pixel statistics of a PNG, decoded by the page itself (a 2D canvas).
async function stats(page, png, background) {
  return page.evaluate(async ([b64, bg]) => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + b64;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let off = 0, blue = 0, yellow = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      // The figure: the root box is blue, the other bodies yellow (docs/gltf.md), however lit.
      if (d[i + 2] > d[i] + 60 && d[i + 2] > d[i + 1] + 30) blue++;
      if (d[i] > d[i + 2] + 60 && d[i + 1] > d[i + 2] + 50) yellow++;
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 24) off++;
      colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    }
    // The floor: among horizontally adjacent pixel pairs that are both floor-coloured
    // (grey-green: channels within 45 of each other, not the background), those whose
    // brightness differs by more than 36 (the edges between its 1 m squares; a plain lit plane
    // changes by 1 or 2 from one pixel to the next); and the start marker's red pixels.
    const floorish = (i) => Math.abs(d[i] - d[i + 1]) < 45 && Math.abs(d[i + 1] - d[i + 2]) < 45 &&
      Math.abs(d[i] - d[i + 2]) < 45 &&
      Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 24;
    const l = (k) => d[k] + d[k + 1] + d[k + 2];
    let pairs = 0, edges = 0, red = 0, floor = 0;
    for (let y = 0; y < c.height; ++y)
      for (let x = 0; x < c.width; ++x) {
        const i = 4 * (y * c.width + x);
        if (d[i] > d[i + 1] + 70 && d[i] > d[i + 2] + 70) red++;
        if (!floorish(i)) continue;
        floor++;
        if (x + 1 < c.width && floorish(i + 4)) {
          pairs++;
          if (Math.abs(l(i) - l(i + 4)) > 36) edges++;
        }
      }
    return { pixels: d.length / 4, off, colours: colours.size, blue, yellow, floor, pairs, edges, red };
  }, [png.toString('base64'), background]);
}

async function differing(page, a, b) {
  return page.evaluate(async ([x, y]) => {
    const load = async (s) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + s;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      c.getContext('2d').drawImage(img, 0, 0);
      return c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    };
    const p = await load(x), q = await load(y);
    if (p.length !== q.length) return -1;
    let n = 0;
    for (let i = 0; i < p.length; i += 4)
      if (p[i] !== q[i] || p[i + 1] !== q[i + 1] || p[i + 2] !== q[i + 2]) n++;
    return n;
  }, [a.toString('base64'), b.toString('base64')]);
}

(async () => {
  const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(executablePath)) fail(`${executablePath} not found (tools/install-deps installs Debian's chromium)`);
  const userDir = fs.mkdtempSync(path.join(os.tmpdir(), 'evomotion-chromium-'));
  let context;
  try {
    context = await chromium.launchPersistentContext(userDir, {
      executablePath,
      headless: true,
      args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox', '--disable-background-networking',
             '--no-first-run'],
      viewport: { width: 640, height: 600 },
    });
    const page = context.pages()[0] || (await context.newPage());
    const problems = [];
    page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
    page.on('pageerror', (e) => problems.push('page error: ' + e.message));
    page.on('request', (r) => {
      const u = r.url();
      if (!u.startsWith('file:') && !u.startsWith('data:') && !u.startsWith('blob:')) problems.push('request to ' + u);
    });
    await page.goto('file://' + path.resolve(report));
    await page.waitForFunction(() => window.evomotionReport && (window.evomotionReport.ready || window.evomotionReport.error),
                               null, { timeout: 20000 });
    const state = await page.evaluate(() => Object.assign({}, window.evomotionReport));
    if (state.error) fail('the report says: ' + state.error);
    console.log(`${at()} ready: ${state.frames} keyframes, ${state.duration.toFixed(2)} s of motion`);
    if (!(state.duration > 0.5)) fail('the motion is shorter than 0.5 s');
    const canvas = page.locator('#canvas');
    const background = [0xdd, 0xe3, 0xea];
    const first = await canvas.screenshot();
    await page.waitForTimeout(1000);
    const second = await canvas.screenshot();
    fs.writeFileSync(prefix + '-1.png', first);
    fs.writeFileSync(prefix + '-2.png', second);
    const s = await stats(page, first, background);
    console.log(`${at()} canvas: ${s.pixels} pixels, ${(100 * s.off / s.pixels).toFixed(1)}% not background, ` +
                `${s.colours} colours, ${s.blue} blue and ${s.yellow} yellow (the figure)`);
    if (s.off < 0.02 * s.pixels || s.colours < 30) fail('the canvas is blank');
    if (s.blue < 0.002 * s.pixels || s.yellow < 0.002 * s.pixels) fail('the figure is not in view');
    const moved = await differing(page, first, second);
    console.log(`${at()} playing: ${moved} pixels changed in a second`);
    if (!(moved > 0.0005 * s.pixels)) fail('two screenshots a second apart are the same while playing');

    await page.click('#play');
    const paused = await page.evaluate(() => window.evomotionReport.playing);
    if (paused) fail('Pause did not stop the motion');
    await page.waitForTimeout(200);
    const p1 = await canvas.screenshot();
    await page.waitForTimeout(500);
    const p2 = await canvas.screenshot();
    const still = await differing(page, p1, p2);
    console.log(`${at()} paused: ${still} pixels changed in half a second`);
    if (still !== 0) fail('the view still changes after Pause');
    const mid = state.duration / 2;
    await page.locator('#scrub').fill(String(mid));
    const t = await page.evaluate(() => window.evomotionReport.time);
    const clock = await page.textContent('#clock');
    console.log(`${at()} scrubbed to ${t.toFixed(3)} s: clock "${clock}"`);
    if (Math.abs(t - mid) > state.duration / Math.max(state.frames - 1, 1) + 1e-6) fail('scrubbing did not move the time');
    // The floor and the start: scrubbed back to 0 s, the figure stands over the red start ring
    // on a floor of visible 1 m squares, and the page says what they are.
    await page.locator('#scrub').fill('0');
    await page.waitForTimeout(300);
    const start = await canvas.screenshot();
    fs.writeFileSync(prefix + '-start.png', start);
    const f = await stats(page, start, background);
    console.log(`${at()} at 0 s: floor ${(100 * f.floor / f.pixels).toFixed(1)}% of the canvas, ` +
                `${(100 * f.edges / Math.max(f.pairs, 1)).toFixed(2)}% of its neighbouring pixels across a square's edge, ` +
                `${f.red} red pixels (the start)`);
    if (f.floor < 0.2 * f.pixels) fail('the floor covers less than 20% of the canvas');
    if (f.edges < 0.01 * f.pairs) fail('the floor shows no squares');
    if (f.red < 0.0005 * f.pixels) fail('the start is not marked');
    const note = await page.textContent('#floor-note');
    if (!/1 m/.test(note) || !/start/.test(note)) fail('the page does not say what the floor squares and the red ring are');
    if (await page.evaluate(() => !!window.evomotionArchive)) {
      const cell = await page.evaluate(() => {
        const rows = document.querySelectorAll('tr.playable');
        return rows.length > 1 ? Number(rows[1].getAttribute('data-cell')) : null;
      });
      if (cell === null) fail('the archive report has fewer than two playable cells');
      await page.click(`svg [data-cell="${cell}"]`);
      await page.waitForFunction(() => window.evomotionReport.ready && window.evomotionReport.loads === 2,
                                 null, { timeout: 20000 });
      const shown = await page.evaluate(() => window.evomotionArchive.cell);
      const caption = await page.textContent('#playing');
      console.log(`${at()} clicked cell ${cell}: showing cell ${shown}, "${caption}"`);
      if (shown !== cell || !caption.includes('cell ' + cell)) fail('the click did not play the cell');
      await page.waitForTimeout(300);
      const s2 = await stats(page, await canvas.screenshot(), background);
      if (s2.blue < 0.002 * s2.pixels || s2.yellow < 0.002 * s2.pixels) fail('the clicked cell\'s figure is not in view');
    }
    if (problems.length) fail(problems.join('; '));
    console.log(`${at()} report check passed`);
  } catch (e) {
    if (!process.exitCode) {
      console.log('FAIL: ' + (e && e.message ? e.message : e));
      process.exitCode = 1;
    }
  } finally {
    if (context) await context.close();
    fs.rmSync(userDir, { recursive: true, force: true });
  }
})();
