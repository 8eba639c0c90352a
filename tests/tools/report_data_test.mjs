// SPDX-License-Identifier: MIT
// The demo report's data match the run: the landings embedded in report.html equal what
// `felis drop --json` reports for the same policy and seed (learned and unlearned), its
// Table II equals `felis eval --policy paper --initial grid --json`, the page is self-contained
// (three.js inlined, no external script or style), absent policies are said to be absent, and
// bad --policy / --serve arguments fail with a clear message.
//
// node report_data_test.mjs --felis BIN --out DIR --policies config/policies
import { execFileSync, spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
let failed = 0, passed = 0;
function check(ok, what, detail = '') {
  if (ok) { passed++; console.log(`ok   ${what}`); } else { failed++; console.log(`FAIL ${what} ${detail}`); }
}
const felis = (...a) => JSON.parse(execFileSync(args.felis, a, { stdio: ['ignore', 'pipe', 'ignore'] }).toString());
mkdirSync(args.out, { recursive: true });

// The report as a person gets it from the defaults, and its embedded data.
const outDir = path.join(args.out, 'demo');
execFileSync(args.felis, ['demo', '--out', outDir], { stdio: ['ignore', 'inherit', 'ignore'] });
const file = path.join(outDir, 'report.html');
const html = readFileSync(file, 'utf8');
console.log(`report.html: ${(statSync(file).size / 1e6).toFixed(2)} MB`);
const dataLine = html.split('\n').find((l) => l.startsWith('window.FELIS_DATA = '));
const data = JSON.parse(dataLine.slice('window.FELIS_DATA = '.length).replace(/;$/, ''));

// The demo flies with an ideal IMU by default (the paper's simulator): compare like with like.
const learned = felis('drop', '--policy', 'paper', '--noise', 'off', '--json');
const unlearned = felis('drop', '--noise', 'off', '--json');
for (const [i, want, what] of [[1, learned, 'learned (paper)'], [0, unlearned, 'unlearned']]) {
  const got = data.flights[i].landing;
  const same = ['psi_deg', 'theta_deg', 'tilt_deg', 'fall_time_s', 'on_feet', 'landed', 'first_contact']
    .every((k) => got[k] === want[k]);
  check(same, `${what} landing equals felis drop --json`, `${JSON.stringify(got)} vs ${JSON.stringify(want)}`);
}
check(data.meta.psi0_deg === 180 && data.meta.theta0_deg === 0 && data.meta.seed === 1 &&
      data.meta.sensor_noise === false,
      'the replayed drop is the default one (180 deg, seed 1, ideal IMU)');
const n = data.flights[1].t_s.length;
check(n > 100 && data.flights[1].poses.every((p) => p.length === 7 * data.model.boxes.length),
      `replay frames hold every box (${data.model.boxes.length} boxes, ${n} frames)`);
check(data.model.boxes.filter((b) => b.is_foot).length === 4, 'four feet are marked');

const evalGrid = felis('eval', '--policy', 'paper', '--initial', 'grid', '--noise', 'off', '--json');
const table = data.table.policies.find((p) => p.name === 'paper');
check(table.available && table.cases.length === evalGrid.cases.length && table.cases.every((c, i) => {
  const e = evalGrid.cases[i];
  return ['psi0_deg', 'theta0_deg', 'psi_deg', 'theta_deg', 'tilt_deg', 'on_feet'].every((k) => c[k] === e[k]);
}), `Table II (paper) equals felis eval --initial grid (${evalGrid.cases.length} cases)`);

const hasExtended = existsSync(path.join(args.policies, 'extended.qtab'));
const ext = data.table.policies.find((p) => p.name === 'extended');
check(ext.available === hasExtended && (hasExtended || /not found/.test(ext.reason)),
      `extended policy ${hasExtended ? 'shown' : 'said to be absent'}`, JSON.stringify(ext.reason));
const hasBounds = existsSync(path.join(args.policies, 'bounds.json'));
check(data.table.bounds.available === hasBounds, `bounds ${hasBounds ? 'shown' : 'n/a'}`);
const sphereFile = path.join(args.policies, 'sphere.json');
const sphereCases = existsSync(sphereFile) ? JSON.parse(readFileSync(sphereFile, 'utf8')).cases : null;
check(data.sphere.available === (sphereCases !== null) &&
      (!sphereCases || (data.sphere.cases.length === sphereCases.length &&
                        data.sphere.cases.every((c, i) => c.bound_tilt_deg === sphereCases[i].bound_tilt_deg &&
                                                          c.tilt_deg === sphereCases[i].tilt_deg))),
      `sphere maps ${sphereCases ? `hold the ${sphereCases.length} cases of sphere.json` : 'n/a'}`);
const map = data.policy_maps.find((m) => m.name === 'paper');
check(map.available && map.action.length === 32 * 32 && map.value.length === 32 * 32 &&
      map.action.every((a) => Number.isInteger(a) && a >= 0 && a < 25), 'paper policy map: 32 x 32 actions and values');
const curve = data.learning.find((c) => c.name === 'paper');
const csvRows = readFileSync(path.join(args.policies, 'paper-learning.csv'), 'utf8').trim().split('\n').length - 1;
check(curve.available && curve.episodes === csvRows, `paper learning curve: all ${csvRows} episodes`);

check(!/<script[^>]+src=/i.test(html) && !/<link[^>]+stylesheet/i.test(html), 'no external script or style');
check(/REVISION = '\d+'/.test(html) && html.includes('class OrbitControls'), 'three.js and OrbitControls inlined');
check(!html.includes(path.resolve(args.policies)), 'no absolute paths of this machine');

// Bad arguments: clear errors, non-zero exits.
const bad = path.join(args.out, 'corrupt.qtab');
writeFileSync(bad, 'FQTB this is not a table');
for (const [argv, text] of [[['demo', '--policy', path.join(args.out, 'missing.qtab'), '--out', outDir], 'missing.qtab'],
                            [['demo', '--policy', bad, '--out', outDir], 'corrupt.qtab'],
                            [['demo', '--serve', '70000'], '--serve'],
                            [['demo', '--out', '/proc/felis-cannot-write'], '/proc/felis-cannot-write']]) {
  const r = spawnSync(args.felis, argv, { encoding: 'utf8' });
  check(r.status !== 0 && (r.stderr + r.stdout).includes(text), `felis ${argv.join(' ')} fails naming ${text}`,
        `exit ${r.status}: ${r.stderr}`);
}
// Without the npm packages (no `npm ci` in tools/report) the command says what to run.
const bare = path.join(args.out, 'report-without-npm');
mkdirSync(bare, { recursive: true });
const reportDir = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../tools/report');
for (const f of ['report.html', 'report.css', 'plot.js', 'scene.js', 'maps.js', 'sphere.js', 'report.js']) {
  copyFileSync(path.join(reportDir, f), path.join(bare, f));
}
const r = spawnSync(args.felis, ['demo', '--out', outDir], { encoding: 'utf8', env: { ...process.env, FELIS_REPORT_DIR: bare } });
check(r.status !== 0 && r.stderr.includes('npm ci'), 'without the npm packages felis demo says to run npm ci',
      `exit ${r.status}: ${r.stderr}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
