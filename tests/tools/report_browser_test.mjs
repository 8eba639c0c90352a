// SPDX-License-Identifier: MIT
// Browser test of the demo report: `felis demo --serve 0` writes and serves the page on
// loopback, headless Chromium (Debian's, driven by playwright-core) opens it, and the page is
// checked as a person would see it: no console errors, the 3D view draws the robots' colours,
// moving the scrubber changes the drawn frame, every plot shows every series' own colour
// inside its plot area, Table II has its 21 rows, the maps over every drop orientation show the
// committed sphere.json's cases, and the landing shown equals what
// `felis drop --policy paper --noise off --json` reports. Screenshots go to the output directory.
//
// node report_browser_test.mjs --felis BIN --out DIR --report-dir tools/report --policies DIR
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, existsSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
for (const k of ['felis', 'out', 'report-dir', 'policies']) {
  if (!args[k]) { console.error(`missing --${k}`); process.exit(2); }
}
// What this test runs on must be there and new enough, or it says so (not a stack trace from
// deep inside playwright-core): the installed playwright-core's own `engines` says which node.
const require = createRequire(path.join(path.resolve(args['report-dir']), 'package.json'));
let playwrightPackage;
try {
  playwrightPackage = require('playwright-core/package.json');
} catch {
  console.error(`playwright-core is not installed in ${args['report-dir']}: run \`npm ci\` there ` +
                '(tools/setup-debian.sh does)');
  process.exit(1);
}
const needNode = /^>=\s*(\d+)(?:\.(\d+))?/.exec(playwrightPackage.engines?.node ?? '');
if (needNode) {
  const [major, minor] = process.versions.node.split('.').map(Number);
  const wantMajor = Number(needNode[1]), wantMinor = Number(needNode[2] ?? 0);
  if (major < wantMajor || (major === wantMajor && minor < wantMinor)) {
    console.error(`node ${process.versions.node} is too old for playwright-core ` +
                  `${playwrightPackage.version}, which needs node ${playwrightPackage.engines.node}: ` +
                  'install a newer nodejs, or pin a playwright-core in tools/report/package.json ' +
                  'whose engines allow this one');
    process.exit(1);
  }
}
const chromiumPath = '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.error(`${chromiumPath} missing: the test drives Debian's chromium (tools/setup-debian.sh installs it)`);
  process.exit(1);
}
const { chromium } = require('playwright-core');

let failed = 0, passed = 0;
function check(ok, what, detail = '') {
  if (ok) { passed++; console.log(`ok   ${what}`); } else { failed++; console.log(`FAIL ${what} ${detail}`); }
  if (process.env.FELIS_TEST_VERBOSE) console.log(`     ${detail}`);
}

mkdirSync(args.out, { recursive: true });
const expected = JSON.parse(execFileSync(args.felis, ['drop', '--policy', 'paper', '--noise', 'off', '--json']).toString());

// Start the demo with a kernel-chosen port; it prints the address once the page is written.
const demo = spawn(args.felis, ['demo', '--out', path.join(args.out, 'demo'), '--serve', '0'],
                   { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  let out = '';
  const timer = setTimeout(() => reject(new Error(`no address from felis demo: ${out}`)), 45000);
  demo.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
    if (m) { clearTimeout(timer); resolve(m[1]); }
  });
  demo.on('exit', (code) => reject(new Error(`felis demo exited ${code}: ${out}`)));
});
console.log(`report at ${url}`);

const profile = mkdtempSync(path.join(tmpdir(), 'felis-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: chromiumPath,
  headless: true,
  viewport: { width: 1280, height: 900 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync',
         // WebGL without a GPU: SwiftShader, which Chromium now wants asked for by name.
         '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const errors = [];
try {
  const page = context.pages()[0] || await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.felisReport && window.felisReport.ready, null, { timeout: 30000 });
  check(await page.evaluate(() => !!window.felisReport.replay), '3D replay started',
        await page.evaluate(() => document.getElementById('scene-error').textContent));

  // Pause, then pose the replay at a time via the scrubber as a user would drag it.
  await page.click('#play');
  await page.evaluate(() => window.felisReport.replay.setPlaying(false));
  const scrubTo = async (t) => {
    await page.evaluate((t) => {
      const s = document.getElementById('scrubber');
      s.value = String(t);
      s.dispatchEvent(new Event('input', { bubbles: true }));
    }, t);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  };
  // Pixels of the 3D canvas: the robots' body colours (orange front, blue rear) are hues that
  // the grey ground and the pale background do not have.
  const sceneStats = () => page.evaluate(() => {
    const src = document.getElementById('scene');
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let orange = 0, blue = 0, nonBackground = 0, hash = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], gr = d[i + 1], b = d[i + 2];
      if (r > gr + 30 && r > b + 60) orange++;
      if (b > r + 60 && b > gr + 20) blue++;
      if (Math.abs(r - 0xe9) + Math.abs(gr - 0xee) + Math.abs(b - 0xf4) > 24) nonBackground++;
      hash = (hash * 31 + r + 7 * gr + 13 * b) >>> 0;
    }
    return { orange, blue, nonBackground, hash, pixels: d.length / 4, data: Array.from(d.filter((_, i) => i % 4 !== 3)) };
  });
  // The camera stays put (follow off), so what changes between frames is the robots.
  await scrubTo(0.2);
  await page.uncheck('#follow');
  await scrubTo(0.2);
  const held = await sceneStats();
  await page.locator('#viewport').screenshot({ path: path.join(args.out, 'scene-held.png') });
  await scrubTo(0.6);
  const falling = await sceneStats();
  await page.locator('#viewport').screenshot({ path: path.join(args.out, 'scene-falling.png') });
  check(falling.orange > 200 && falling.blue > 200, 'the robots are still in view 0.3 s into the fall',
        `orange ${falling.orange}, blue ${falling.blue}`);
  check(await page.evaluate(() => Math.abs(window.felisReport.replay.time - 0.6) < 1e-9),
        'the scrubber sets the replay time');
  check(held.nonBackground > held.pixels * 0.05, '3D canvas draws non-background pixels',
        `${held.nonBackground} of ${held.pixels}`);
  check(held.orange > 200 && held.blue > 200, '3D canvas shows the front (orange) and rear (blue) bodies',
        `orange ${held.orange}, blue ${held.blue}`);
  let changed = 0;
  for (let i = 0; i < held.data.length; i += 3) {
    if (Math.abs(held.data[i] - falling.data[i]) + Math.abs(held.data[i + 1] - falling.data[i + 1]) +
        Math.abs(held.data[i + 2] - falling.data[i + 2]) > 30) changed++;
  }
  check(changed > 1000, 'moving the scrubber changes the drawn frame', `${changed} pixels changed`);
  // And the late view, camera following, for the screenshots.
  await page.check('#follow');
  await scrubTo(1.1);
  await page.locator('#viewport').screenshot({ path: path.join(args.out, 'scene-late.png') });

  // Plots: each expected series' colour appears inside the plot area (legends are outside it).
  const extendedCurve = existsSync(path.join(args.policies, 'extended-learning.csv'));
  const expectedSeries = {
    'plot-actions': ['servo 1 target', 'servo 2 target', 'joint 1', 'joint 2'],
    'plot-commands': ['servo 1 command', 'servo 2 command'],
    'plot-posture': ['psi', 'theta', 'psi (firmware)', 'theta (firmware)', 'psi unlearned'],
    'plot-reward': ['paper', ...(extendedCurve ? ['extended'] : [])],
    'plot-tilt': ['paper', ...(extendedCurve ? ['extended'] : [])],
    'plot-feet': ['paper', ...(extendedCurve ? ['extended'] : [])],
  };
  for (const [id, names] of Object.entries(expectedSeries)) {
    const found = await page.evaluate(([id, names]) => {
      const info = window.felisReport.plots[id];
      if (!info) return { missing: 'plot' };
      const c = document.getElementById(id);
      const a = info.area;
      const d = c.getContext('2d').getImageData(Math.round(a.x), Math.round(a.y), Math.round(a.w), Math.round(a.h)).data;
      const out = {};
      for (const name of names) {
        const s = info.series.find((x) => x.name === name);
        if (!s) { out[name] = -1; continue; }
        let n = 0;
        for (let i = 0; i < d.length; i += 4) {
          if (Math.abs(d[i] - s.rgb[0]) + Math.abs(d[i + 1] - s.rgb[1]) + Math.abs(d[i + 2] - s.rgb[2]) < 24) n++;
        }
        out[name] = n;
      }
      return out;
    }, [id, names]);
    for (const name of names) {
      check(found[name] > 150, `plot ${id} draws series "${name}"`, JSON.stringify(found));
    }
  }

  // Table II: the 21 drops of the grid, in order, each with the paper policy's landing.
  const rows = await page.$$eval('#table2 tbody tr.case-row', (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
  const grid = [];
  for (const psi of [180, 135, 90, 45, -45, -90, -135]) for (const theta of [0, 15, -15]) grid.push([psi, theta]);
  check(rows.length === grid.length, `Table II has ${grid.length} rows`, `got ${rows.length}`);
  check(rows.every((r, i) => r[0] === `${grid[i][0]}°` && r[1] === `${grid[i][1]}°`), 'Table II rows are the grid in order',
        JSON.stringify(rows.slice(0, 3)));
  check(rows.every((r) => /^-?\d+\.\d°$/.test(r[2]) && /^(yes|no)$/.test(r[5])), 'Table II shows the paper policy\'s landings',
        JSON.stringify(rows[0]));

  // The landing shown equals `felis drop --policy paper --noise off --json` (same policy, 180 deg, ideal IMU as the demo default).
  const card = await page.evaluate(() => {
    const c = document.getElementById('landing-1');
    return { psi: Number(c.dataset.psiDeg), theta: Number(c.dataset.thetaDeg), tilt: Number(c.dataset.tiltDeg),
             text: c.querySelector('.big').textContent, onFeet: c.dataset.onFeet };
  });
  check(card.psi === expected.psi_deg && card.theta === expected.theta_deg && card.tilt === expected.tilt_deg &&
        card.onFeet === String(expected.on_feet), 'landing data equals felis drop --policy paper --noise off --json',
        `${JSON.stringify(card)} vs ${JSON.stringify(expected)}`);
  // Two decimals; a value that rounds to zero reads 0.00, never -0.00.
  const fmt2 = (v) => (Number(v.toFixed(2)) === 0 ? '0.00' : v.toFixed(2));
  check(card.text.includes(`psi ${fmt2(expected.psi_deg)}°`) && card.text.includes(`theta ${fmt2(expected.theta_deg)}°`),
        'landing text shows those angles', card.text);

  // The landings over every drop orientation: as many cells per map as the committed file has
  // cases, each map painted in the tilt ramp's colours (not blank).
  const sphereFile = path.join(args.policies, 'sphere.json');
  const sphere = await page.evaluate(() => {
    const maps = [...document.querySelectorAll('canvas.sphere-map')];
    const coloured = maps.map((c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - d[i + 1]) > 40) ++n;  // not grey
      return n;
    });
    return { ...window.felisReport.sphere, maps: maps.length, coloured };
  });
  if (existsSync(sphereFile)) {
    const want = JSON.parse(readFileSync(sphereFile, 'utf8')).cases.length;
    check(sphere.available && sphere.cases === want && sphere.drawn === 3 * want && sphere.maps === 3,
          `the sphere maps show each of the ${want} committed drops, three times`, JSON.stringify(sphere));
    check(sphere.coloured.every((n) => n > 1000), 'each sphere map is painted', JSON.stringify(sphere.coloured));
  } else {
    check(!sphere.available && sphere.maps === 0, 'no sphere maps without config/policies/sphere.json',
          JSON.stringify(sphere));
  }

  await page.screenshot({ path: path.join(args.out, 'report-full.png'), fullPage: true });
  for (const id of ['fig7-section', 'table-section', 'learning-section', 'sphere-section', 'map-section']) {
    await page.locator(`#${id}`).screenshot({ path: path.join(args.out, `${id}.png`) });
  }
  check(errors.length === 0, 'no console errors', errors.join(' | '));
} finally {
  await context.close();
  demo.kill('SIGTERM');
  rmSync(profile, { recursive: true, force: true });
}
console.log(`screenshots in ${args.out}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
