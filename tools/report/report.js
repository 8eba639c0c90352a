// SPDX-License-Identifier: MIT
// The report page: landing cards, Fig. 7 plots, Table II, learning curves, the landings over
// every drop orientation (sphere.js) and policy maps
// from window.FELIS_DATA (written by `felis demo`), and the 3D replay (scene.js). Loaded after
// plot.js and scene.js in the same module. window.felisReport is what the browser test reads.

const D = window.FELIS_DATA;
window.felisReport = { plots: {}, ready: false };
const $ = (id) => document.getElementById(id);
const el = (tag, attrs = {}, text) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
};
// Degrees for display; a value that rounds to zero shows as 0, not -0.
const deg = (v, digits = 1) => {
  if (!Number.isFinite(v)) return 'n/a';
  const s = v.toFixed(digits);
  return `${Number(s) === 0 ? (0).toFixed(digits) : s}°`;
};
const POLICY_COLOURS = ['#d9542b', '#2b6cd9', '#1e9e5a', '#8e24aa'];

function renderMeta() {
  const m = D.meta;
  $('meta').textContent =
    `Drop from psi0 = ${m.psi0_deg}°, theta0 = ${m.theta0_deg}°, ${m.height_m} m, ` +
    `g = ${m.gravity_m_s2.toFixed(3)} m/s² (g/4), held ${m.hold_s} s then released; ` +
    `PD Kp = ${m.kp_per_s}, Kd = ${m.kd}; action levels ${m.action_levels_deg.join(', ')}° per servo. ` +
    `Learned robot: the firmware controller flying ${m.policy_origin} ` +
    (m.sensor_noise ? `(IMU noise and bias, seed ${m.seed}). ` : '(ideal IMU, as the paper\'s simulator). ') +
    `Generated ${m.generated}.`;
  $('three-version').textContent = `r${String(window.FELIS_LIBS.three_version).split('.')[1]}`;
  const legend = $('legend');
  for (const [name, c] of [['front body', BODY_COLOURS.front.body], ['rear body', BODY_COLOURS.rear.body],
                           ['bracket', BODY_COLOURS.bracket.body], ['front feet', BODY_COLOURS.front.foot],
                           ['rear feet', BODY_COLOURS.rear.foot]]) {
    const sw = el('span', { class: 'sw' });
    sw.style.background = c;
    legend.append(sw, document.createTextNode(name));
  }
}

function renderLandings() {
  D.flights.forEach((f, i) => {
    const L = f.landing;
    const card = el('div', {
      class: 'card landing', id: `landing-${i}`,
      'data-psi-deg': String(L.psi_deg), 'data-theta-deg': String(L.theta_deg),
      'data-tilt-deg': String(L.tilt_deg), 'data-on-feet': String(L.on_feet),
    });
    card.append(el('h3', {}, f.label));
    const big = el('div', { class: 'big mono' });
    big.append(el('span', { class: 'psi' }, `psi ${deg(L.psi_deg, 2)}`), document.createTextNode('  '),
               el('span', { class: 'theta' }, `theta ${deg(L.theta_deg, 2)}`), document.createTextNode('  '),
               el('span', { class: 'tilt' }, `tilt ${deg(L.tilt_deg, 2)}`));
    card.append(big);
    const v = el('div', { class: `verdict ${L.on_feet ? 'yes' : 'no'}` },
                 L.landed ? (L.on_feet ? 'landed on its feet' : 'landed, not on its feet') : 'never touched the ground');
    card.append(v, el('div', { class: 'hint' },
      `first contact ${L.first_contact || 'none'} after ${L.fall_time_s.toFixed(3)} s of fall; ` +
      `angular momentum drift ${L.angmom_drift.toExponential(1)} kg m²/s`));
    $('landings').append(card);
  });
}

// Phase bands of a flight (phase codes 0 held, 1 falling, 2 landed).
function phaseBands(f) {
  const bands = [];
  const colours = ['rgba(120,130,145,0.10)', null, 'rgba(217,84,43,0.08)'];
  const labels = ['held', null, 'landed'];
  let start = 0;
  for (let i = 1; i <= f.phase.length; ++i) {
    if (i === f.phase.length || f.phase[i] !== f.phase[start]) {
      const p = f.phase[start];
      if (colours[p]) bands.push({ x0: f.t_s[start], x1: f.t_s[Math.min(i, f.t_s.length - 1)], color: colours[p], label: labels[p] });
      start = i;
    }
  }
  return bands;
}

// The value of angle a (deg) on the branch nearest ref: a + 360 k.
const sameBranch = (a, ref) => a + 360 * Math.round((ref - a) / 360);

// An angle series made continuous (no jumps of a turn), its first value on ref's branch.
function unwrapDeg(a, ref) {
  const out = new Array(a.length);
  for (let i = 0; i < a.length; ++i) out[i] = i === 0 ? sameBranch(a[0], ref) : sameBranch(a[i], out[i - 1]);
  return out;
}

function renderFig7() {
  const [un, le] = D.flights;
  const t = le.t_s, bands = phaseBands(le);
  const tLand = D.meta.hold_s + le.landing.fall_time_s;
  const plots = [];
  plots.push(new LinePlot($('plot-actions'), {
    title: 'Actions: the policy\'s target angles, and the joints', xlabel: 'time (s)', ylabel: 'angle (deg)', bands,
    series: [
      { name: 'servo 1 target', x: t, y: le.target1_deg, color: '#d9542b', step: true, width: 2.5 },
      { name: 'servo 2 target', x: t, y: le.target2_deg, color: '#2b6cd9', step: true, width: 2.5 },
      { name: 'joint 1', x: t, y: le.joint1_deg, color: '#f0a04b', dash: [5, 3] },
      { name: 'joint 2', x: t, y: le.joint2_deg, color: '#5fb7e8', dash: [5, 3] },
    ],
  }));
  plots.push(new LinePlot($('plot-commands'), {
    title: 'Servo commands from the PD driver (velocity-like, the paper\'s "voltage")', xlabel: 'time (s)',
    ylabel: 'command (rad/s)', bands,
    series: [
      { name: 'servo 1 command', x: t, y: le.cmd1_rad_s, color: '#c2185b', step: true },
      { name: 'servo 2 command', x: t, y: le.cmd2_rad_s, color: '#00897b', step: true },
    ],
  }));
  // psi is continuous through +-180 deg here (unwrapped), so a roll over the top reads as one
  // motion; the firmware's estimate and the unlearned robot start on the same branch.
  const L = le.landing;
  const psi = unwrapDeg(le.psi_deg, le.psi_deg[0]);
  const landIdx = Math.max(0, le.t_s.findIndex((x) => x >= tLand));
  const psiLand = sameBranch(L.psi_deg, psi[landIdx]);
  const plotted = Math.abs(psiLand - L.psi_deg) > 1e-9 ? ` (plotted as ${psiLand.toFixed(1)}°)` : '';
  plots.push(new LinePlot($('plot-posture'), {
    title: 'Posture: psi (unwrapped) and theta, plant and firmware estimate', xlabel: 'time (s)',
    ylabel: 'angle (deg)', bands,
    series: [
      { name: 'psi', x: t, y: psi, color: '#8e24aa', width: 2.5 },
      { name: 'theta', x: t, y: le.theta_deg, color: '#1e9e5a', width: 2.5 },
      { name: 'psi (firmware)', x: t, y: unwrapDeg(le.est_psi_deg, psi[0]), color: '#e08bd9', dash: [6, 4] },
      { name: 'theta (firmware)', x: t, y: le.est_theta_deg, color: '#8fd19e', dash: [6, 4] },
      { name: 'psi unlearned', x: un.t_s, y: unwrapDeg(un.psi_deg, psi[0]), color: '#a0522d', width: 2 },
    ],
    markers: L.landed ? [
      { x: tLand, y: psiLand, label: `landing psi ${L.psi_deg.toFixed(2)}°${plotted}`, dy: psiLand > L.theta_deg ? -12 : 12 },
      { x: tLand, y: L.theta_deg, label: `landing theta ${L.theta_deg.toFixed(2)}°`, dy: psiLand > L.theta_deg ? 12 : -12 },
    ] : [],
  }));
  return plots;
}

function renderTable() {
  const T = D.table, pols = T.policies;
  const table = $('table2');
  const bound = (c) => {
    if (!T.bounds.available) return NaN;
    const b = T.bounds.cases.find((x) => Math.abs(x.psi0_deg - c.psi0_deg) < 1e-6 && Math.abs(x.theta0_deg - c.theta0_deg) < 1e-6);
    return b ? b.bound_tilt_deg : NaN;
  };
  const head1 = el('tr'), head2 = el('tr');
  head1.append(el('th', { colspan: 2, class: 'group' }, 'initial'));
  head2.append(el('th', {}, 'psi0'), el('th', {}, 'theta0'));
  for (const p of pols) {
    head1.append(el('th', { colspan: 4, class: 'group first-of-group' }, `${p.name} policy`));
    head2.append(el('th', { class: 'first-of-group' }, 'psi'), el('th', {}, 'theta'), el('th', {}, 'tilt'), el('th', {}, 'on feet'));
  }
  head1.append(el('th', { class: 'group first-of-group' }, 'bound'));
  head2.append(el('th', { class: 'first-of-group' }, 'tilt'));
  const thead = el('thead');
  thead.append(head1, head2);
  const tbody = el('tbody');
  T.grid.forEach((g, i) => {
    const tr = el('tr', { class: 'case-row' });
    tr.append(el('td', {}, deg(g.psi0_deg, 0)), el('td', {}, deg(g.theta0_deg, 0)));
    for (const p of pols) {
      if (!p.available) {
        if (i === 0) tr.append(el('td', { class: 'na first-of-group', colspan: 4, rowspan: T.grid.length }, 'not available'));
        continue;
      }
      const c = p.cases[i];
      tr.append(el('td', { class: 'first-of-group' }, deg(c.psi_deg)), el('td', {}, deg(c.theta_deg)),
                el('td', {}, deg(c.tilt_deg)), el('td', { class: c.on_feet ? 'yes' : 'no' }, c.on_feet ? 'yes' : 'no'));
    }
    const b = bound(g);
    tr.append(el('td', { class: Number.isFinite(b) ? 'first-of-group' : 'na first-of-group' }, Number.isFinite(b) ? deg(b) : 'n/a'));
    tbody.append(tr);
  });
  const foot = el('tr');
  foot.append(el('td', { colspan: 2 }, 'on its feet'));
  for (const p of pols) {
    if (!p.available) { foot.append(el('td', { colspan: 4, class: 'na first-of-group' }, '')); continue; }
    // A case that never landed has no tilt: the median counts it as the worst, 180 deg.
    const tilts = p.cases.map((c) => (c.landed ? c.tilt_deg : 180)).sort((a, b) => a - b);
    const med = tilts.length % 2 ? tilts[(tilts.length - 1) / 2] : (tilts[tilts.length / 2 - 1] + tilts[tilts.length / 2]) / 2;
    foot.append(el('td', { colspan: 4, class: 'first-of-group' }, `${p.on_feet} / ${p.cases.length}, median tilt ${deg(med)}`));
  }
  foot.append(el('td', { class: 'first-of-group' }, ''));
  const tfoot = el('tfoot');
  tfoot.append(foot);
  table.append(thead, tbody, tfoot);
  const notes = $('table-notes');
  notes.append(el('p', {}, 'Each drop is flown by the firmware controller with the quantized table, with IMU noise and bias ' +
    '(the case seeds of felis eval --initial grid). Tilt: the larger angle of the two bodies from feet-down. ' +
    'On its feet: first contact by a foot and tilt under 30°.'));
  for (const p of pols) if (!p.available) notes.append(el('p', {}, `${p.name}: ${p.reason}.`));
  notes.append(el('p', {}, T.bounds.available
    ? `Bound: best landing tilt found by felis plan's open-loop search (${T.bounds.origin}).`
    : `Bound: n/a (${T.bounds.reason}; felis plan computes it).`));
}

// A pale version of a colour, for the raw curve under its mean.
function lighten(hex) {
  const n = parseInt(hex.slice(1), 16);
  const mix = (v) => Math.round(v + (255 - v) * 0.6).toString(16).padStart(2, '0');
  return `#${mix((n >> 16) & 255)}${mix((n >> 8) & 255)}${mix(n & 255)}`;
}

function renderLearning() {
  const curves = D.learning.filter((c) => c.available);
  const notes = $('learning-notes');
  for (const c of D.learning) {
    notes.append(el('p', {}, c.available
      ? `${c.name}: ${c.episodes} episodes (${c.origin}), light: the mean of each ${c.bin_episodes} consecutive episodes; dark: its moving mean over ${15 * c.bin_episodes} episodes.`
      : `${c.name}: no learning curve (${c.reason}).`));
  }
  // Each training: its binned curve, light, and a moving mean over 15 bins on top.
  const series = (key) => curves.flatMap((c) => {
    const colour = POLICY_COLOURS[D.learning.indexOf(c) % POLICY_COLOURS.length];
    const y = c[key], k = 7;
    const mean = y.map((_, i) => {
      const lo = Math.max(0, i - k), hi = Math.min(y.length, i + k + 1);
      let sum = 0;
      for (let j = lo; j < hi; ++j) sum += y[j];
      return sum / (hi - lo);
    });
    return [
      { name: `${c.name} (per ${c.bin_episodes} ep.)`, x: c.episode, y, color: lighten(colour), width: 1 },
      { name: c.name, x: c.episode, y: mean, color: colour, width: 2.5 },
    ];
  });
  new LinePlot($('plot-reward'), { title: 'Reward per episode', xlabel: 'episode', ylabel: 'reward', series: series('reward') });
  new LinePlot($('plot-tilt'), { title: 'Landing tilt', xlabel: 'episode', ylabel: 'tilt (deg)', series: series('tilt_deg') });
  new LinePlot($('plot-feet'), { title: 'Landed on its feet', xlabel: 'episode', ylabel: 'fraction', series: series('on_feet_rate'), ymin: -0.03, ymax: 1.03 });
}

function main() {
  renderMeta();
  renderLandings();
  const fig7 = renderFig7();
  renderTable();
  renderLearning();
  renderSphere(D, $('sphere-maps'), $('sphere-summary'), $('sphere-tip'));
  renderPolicyMaps(D, $('maps'), $('map-tip'));
  return fig7;
}

const fig7 = main();
let replay = null;
try {
  const { THREE, OrbitControls } = await loadThree();
  replay = new Replay(THREE, OrbitControls, $('scene'), D, (t) => {
    $('scrubber').value = String(t);
    $('time-label').textContent = `${t.toFixed(3)} s`;
    const phases = ['held', 'falling', 'landed'];
    // The time and, per robot, its posture at this frame (plant values).
    const lines = [`t = ${t.toFixed(3)} s` + (t < D.meta.hold_s ? ' (held)' : '')];
    if (replay) {
      for (const r of replay.robots) {
        const i = replay.frameAt(r.flight, t).i, f = r.flight;
        lines.push(`${f.label.split(':')[0].padEnd(10)} psi ${deg(f.psi_deg[i]).padStart(7)} ` +
                   `theta ${deg(f.theta_deg[i]).padStart(6)} tilt ${deg(f.tilt_deg[i]).padStart(6)}`);
      }
    }
    $('overlay-time').textContent = lines.join('\n');
    $('phase-label').textContent = replay ? replay.robots.map((r) => `${r.flight.label.split(':')[0]} ${phases[r.phase]}`).join(', ') : '';
    for (const p of fig7) p.setCursor(t);
  });
  const scrub = $('scrubber');
  scrub.max = String(replay.tEnd);
  scrub.addEventListener('input', () => { replay.setPlaying(false); replay.setTime(Number(scrub.value)); });
  replay.onPlaying = (on) => { $('play').textContent = on ? 'Pause' : 'Play'; };
  $('play').addEventListener('click', () => replay.setPlaying(!replay.playing));
  $('speed').addEventListener('change', (e) => { replay.speed = Number(e.target.value); });
  $('follow').addEventListener('change', (e) => { replay.follow = e.target.checked; replay.setTime(replay.time); });
  $('reset-camera').addEventListener('click', () => { replay.resetCamera(); replay.setTime(replay.time); });
  document.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); replay.setPlaying(!replay.playing); }
  });
  window.felisReport.replay = replay;
  replay.setTime(0);
  replay.setPlaying(true);
} catch (e) {
  const box = $('scene-error');
  box.hidden = false;
  box.textContent = `The 3D view could not start (${e.message}). The plots and tables below do not need it.`;
  console.error(e);
}
window.felisReport.ready = true;
