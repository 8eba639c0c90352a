// SPDX-License-Identifier: MIT
// Where the robot can land from: over a grid of drop orientations (roll 0..180 x pitch
// -90..90 deg; negative rolls are the mirror images), the physical bound's tilt (the best
// open-loop landing found in the case's robot), the extended policy's tilt, and the gap between
// them, from config/policies/sphere.json (`felis eval --bound --initial rollgrid:15` under
// mpirun). Uses setupCanvas and rgbCss from maps.js (same module).

// Tilt ramp: green on its feet (0), yellow at the on-feet limit (30), red past 90 deg.
const TILT_STOPS = [[0, [26, 152, 80]], [30, [254, 224, 76]], [60, [244, 109, 67]], [90, [165, 0, 38]]];
const NOT_LANDED_RGB = [120, 120, 120];
const SPHERE_PAD = { left: 48, top: 26, right: 10, bottom: 40 };

function tiltRgb(t) {
  if (!Number.isFinite(t)) return NOT_LANDED_RGB;
  const x = Math.min(Math.max(t, 0), 90);
  let i = 0;
  while (i < TILT_STOPS.length - 2 && x > TILT_STOPS[i + 1][0]) ++i;
  const [t0, c0] = TILT_STOPS[i], [t1, c1] = TILT_STOPS[i + 1];
  const f = (x - t0) / (t1 - t0);
  return [0, 1, 2].map((k) => Math.round(c0[k] * (1 - f) + c1[k] * f));
}

// One map over (psi0, theta0): value(case) -> tilt-like degrees; returns the cell geometry.
function drawSphereMap(canvas, grid, title, value) {
  const { g, w, h } = setupCanvas(canvas);
  const nx = grid.psis.length, ny = grid.thetas.length;
  const cell = Math.min((w - SPHERE_PAD.left - SPHERE_PAD.right) / nx,
                        (h - SPHERE_PAD.top - SPHERE_PAD.bottom) / ny);
  const x0 = SPHERE_PAD.left, y0 = SPHERE_PAD.top;
  g.fillStyle = '#fff';
  g.fillRect(0, 0, w, h);
  let drawn = 0;
  for (const c of grid.cases) {
    const ix = grid.psis.indexOf(c.psi0_deg), iy = grid.thetas.indexOf(c.theta0_deg);
    g.fillStyle = rgbCss(tiltRgb(value(c)));
    g.fillRect(x0 + ix * cell, y0 + (ny - 1 - iy) * cell, Math.ceil(cell), Math.ceil(cell));
    ++drawn;
  }
  g.fillStyle = '#5d6675';
  g.font = '11px system-ui, "DejaVu Sans", sans-serif';
  g.textAlign = 'center';
  g.fillText(title, x0 + (nx * cell) / 2, 14);
  for (let ix = 0; ix < nx; ix += 2) g.fillText(`${grid.psis[ix]}`, x0 + (ix + 0.5) * cell, y0 + ny * cell + 13);
  g.fillText('roll psi0, deg', x0 + (nx * cell) / 2, y0 + ny * cell + 28);
  g.textAlign = 'right';
  for (let iy = 0; iy < ny; iy += 2) g.fillText(`${grid.thetas[iy]}`, x0 - 4, y0 + (ny - 1 - iy + 0.6) * cell);
  g.save();
  g.translate(12, y0 + (ny * cell) / 2);
  g.rotate(-Math.PI / 2);
  g.textAlign = 'center';
  g.fillText('pitch theta0, deg', 0, 0);
  g.restore();
  return { x0, y0, cell, nx, ny, drawn };
}

function drawTiltLegend(canvas) {
  const { g, w } = setupCanvas(canvas);
  const x0 = 10, width = w - 20;
  for (let i = 0; i < width; ++i) {
    g.fillStyle = rgbCss(tiltRgb((90 * i) / width));
    g.fillRect(x0 + i, 4, 1, 14);
  }
  g.fillStyle = '#5d6675';
  g.font = '11px system-ui, "DejaVu Sans", sans-serif';
  g.textAlign = 'center';
  for (const t of [0, 30, 60, 90]) g.fillText(`${t}°${t === 90 ? '+' : ''}`, x0 + (t / 90) * width, 32);
}

function renderSphere(data, container, summary, tip) {
  const s = data.sphere;
  window.felisReport.sphere = { available: false, drawn: 0 };
  if (!s || !s.available) {
    summary.textContent = `Not available: ${s ? s.reason : 'no data'}.`;
    return;
  }
  const cases = s.cases;
  const grid = {
    cases,
    psis: [...new Set(cases.map((c) => c.psi0_deg))].sort((a, b) => a - b),
    thetas: [...new Set(cases.map((c) => c.theta0_deg))].sort((a, b) => a - b),
  };
  const tilt = (c) => (c.landed ? c.tilt_deg : NaN);
  const bound = (c) => (c.bound_tilt_deg >= 180 ? NaN : c.bound_tilt_deg);
  const maps = [
    ['physics allows: the bound\'s tilt', bound],
    ['the extended policy\'s tilt', tilt],
    ['the policy\'s gap to the bound', (c) => (c.landed ? c.tilt_deg - c.bound_tilt_deg : NaN)],
  ];
  let drawn = 0;
  for (const [title, value] of maps) {
    const canvas = document.createElement('canvas');
    canvas.className = 'sphere-map';
    container.append(canvas);
    const geo = drawSphereMap(canvas, grid, title, value);
    drawn += geo.drawn;
    canvas.addEventListener('mousemove', (e) => {
      const r = canvas.getBoundingClientRect();
      const ix = Math.floor((e.clientX - r.left - geo.x0) / geo.cell);
      const iy = geo.ny - 1 - Math.floor((e.clientY - r.top - geo.y0) / geo.cell);
      const c = cases.find((k) => k.psi0_deg === grid.psis[ix] && k.theta0_deg === grid.thetas[iy]);
      if (!c) { tip.hidden = true; return; }
      tip.hidden = false;
      tip.style.left = `${e.clientX + 14}px`;
      tip.style.top = `${e.clientY + 14}px`;
      tip.innerText = `drop psi0 ${c.psi0_deg}°, theta0 ${c.theta0_deg}°\n` +
        `bound ${c.bound_tilt_deg.toFixed(1)}°, policy ` +
        (c.landed ? `${c.tilt_deg.toFixed(1)}° ${c.on_feet ? '(on its feet)' : '(not on its feet)'}` : 'never landed');
    });
    canvas.addEventListener('mouseleave', () => { tip.hidden = true; });
  }
  const legend = document.createElement('canvas');
  legend.className = 'sphere-legend';
  container.append(legend);
  drawTiltLegend(legend);
  const n = cases.length;
  const reachable = cases.filter((c) => c.bound_tilt_deg < 30).length;
  const feet = cases.filter((c) => c.on_feet).length;
  summary.textContent = `${n} drops (${grid.psis.length} rolls x ${grid.thetas.length} pitches, ` +
    `${s.origin}): the bound lands under 30° from ${reachable}; the extended policy lands on its ` +
    `feet from ${feet}. Grey: never landed.`;
  window.felisReport.sphere = { available: true, cases: n, drawn, reachable, on_feet: feet };
}
