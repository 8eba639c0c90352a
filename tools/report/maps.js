// SPDX-License-Identifier: MIT
// The policy maps: for each table, the greedy action over 32 x 32 (psi, theta) bins (colour =
// the two servos' target levels, from a 2D palette) and its value (a viridis-like ramp), with
// the learned flight's posture path drawn on the flown policy's maps and a tooltip per cell.

// Corners of the action palette: (servo 1 level, servo 2 level) = (low, low), (high, low),
// (low, high), (high, high); levels in between mix bilinearly, so neighbours look alike.
const ACTION_CORNERS = [[38, 84, 196], [222, 62, 38], [34, 168, 110], [246, 200, 40]];
const VALUE_STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];

function actionRgb(a, levels) {
  const l1 = Math.floor(a / levels) / (levels - 1 || 1), l2 = (a % levels) / (levels - 1 || 1);
  const [c00, c10, c01, c11] = ACTION_CORNERS;
  return [0, 1, 2].map((k) => Math.round(
    c00[k] * (1 - l1) * (1 - l2) + c10[k] * l1 * (1 - l2) + c01[k] * (1 - l1) * l2 + c11[k] * l1 * l2));
}

function valueRgb(u) {
  const x = Math.min(Math.max(u, 0), 1) * (VALUE_STOPS.length - 1);
  const i = Math.min(Math.floor(x), VALUE_STOPS.length - 2), f = x - i;
  return [0, 1, 2].map((k) => Math.round(VALUE_STOPS[i][k] * (1 - f) + VALUE_STOPS[i + 1][k] * f));
}

// States whose actions all have the same value: the table has no preference there.
const NO_PREFERENCE_RGB = [222, 226, 232];
const rgbCss = (c) => `rgb(${c[0]},${c[1]},${c[2]})`;
const MAP_PAD = { left: 46, top: 26, right: 10, bottom: 36 };

function setupCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  canvas.width = Math.round(w * dpr);
  canvas.height = Math.round(h * dpr);
  const g = canvas.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { g, w, h };
}

// Draws one map: cell colours from colourOf(state index in map order), axes in degrees, the
// unreachable |theta| > 90 rows veiled, and the posture path.
function drawMap(canvas, map, title, colourOf, path) {
  const { g, w, h } = setupCanvas(canvas);
  const n = map.bins;
  const side = Math.min(w - MAP_PAD.left - MAP_PAD.right, h - MAP_PAD.top - MAP_PAD.bottom);
  const cell = side / n, x0 = MAP_PAD.left, y0 = MAP_PAD.top;
  g.fillStyle = '#fff';
  g.fillRect(0, 0, w, h);
  for (let it = 0; it < n; ++it) {
    for (let ip = 0; ip < n; ++ip) {
      g.fillStyle = rgbCss(colourOf(it * n + ip));
      // Row it = theta bin from -180; drawn with theta increasing upwards.
      g.fillRect(x0 + ip * cell, y0 + (n - 1 - it) * cell, Math.ceil(cell), Math.ceil(cell));
    }
  }
  g.fillStyle = 'rgba(255,255,255,0.62)';
  g.fillRect(x0, y0, side, side / 4);
  g.fillRect(x0, y0 + (3 * side) / 4, side, side / 4);
  g.fillStyle = '#5d6675';
  g.font = '11px system-ui, "DejaVu Sans", sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.fillText('|theta| > 90°: not a posture', x0 + side / 2, y0 + side / 8);
  g.strokeStyle = '#30343b';
  g.strokeRect(x0 + 0.5, y0 + 0.5, side - 1, side - 1);
  g.fillStyle = '#1d2330';
  g.font = '600 13px system-ui, "DejaVu Sans", sans-serif';
  g.textAlign = 'left';
  g.fillText(title, x0, 12);
  g.font = '11px system-ui, "DejaVu Sans", sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'top';
  for (let v = -180; v <= 180; v += 90) g.fillText(`${v}`, x0 + ((v + 180) / 360) * side, y0 + side + 4);
  g.fillText('psi (deg)', x0 + side / 2, y0 + side + 19);
  g.textAlign = 'right';
  g.textBaseline = 'middle';
  for (let v = -180; v <= 180; v += 90) g.fillText(`${v}`, x0 - 5, y0 + ((180 - v) / 360) * side);
  g.save();
  g.translate(11, y0 + side / 2);
  g.rotate(-Math.PI / 2);
  g.textAlign = 'center';
  g.fillText('theta (deg)', 0, 0);
  g.restore();
  if (path && path.length) {
    const P = ([psi, th]) => [x0 + ((psi + 180) / 360) * side, y0 + ((180 - th) / 360) * side];
    g.lineWidth = 2.5;
    for (const [colour, width] of [['#ffffff', 4.5], ['#111111', 2]]) {
      g.strokeStyle = colour;
      g.lineWidth = width;
      g.beginPath();
      path.forEach((p, i) => {
        const [x, y] = P(p);
        if (i === 0 || Math.abs(p[0] - path[i - 1][0]) > 180) g.moveTo(x, y); else g.lineTo(x, y);
      });
      g.stroke();
    }
    const [sx, sy] = P(path[0]), [ex, ey] = P(path[path.length - 1]);
    g.fillStyle = '#ffffff'; g.strokeStyle = '#111'; g.lineWidth = 2;
    g.beginPath(); g.arc(sx, sy, 5, 0, 2 * Math.PI); g.fill(); g.stroke();
    g.beginPath(); g.moveTo(ex - 5, ey - 5); g.lineTo(ex + 5, ey + 5); g.moveTo(ex + 5, ey - 5); g.lineTo(ex - 5, ey + 5);
    g.lineWidth = 3; g.stroke();
  }
  return { x0, y0, side, cell };
}

function drawActionLegend(canvas, map) {
  const { g, w } = setupCanvas(canvas);
  const L = map.levels, cell = 24, x0 = 62, y0 = 40;
  g.fillStyle = '#fff';
  g.fillRect(0, 0, w, canvas.clientHeight);
  g.fillStyle = '#1d2330';
  g.font = '600 12px system-ui, "DejaVu Sans", sans-serif';
  g.textAlign = 'left';
  g.textBaseline = 'middle';
  g.fillText('action = target angles', 4, 10);
  g.font = '11px system-ui, "DejaVu Sans", sans-serif';
  g.fillText('servo 2 target (deg) →', x0, y0 - 18);
  for (let l1 = 0; l1 < L; ++l1) {
    for (let l2 = 0; l2 < L; ++l2) {
      g.fillStyle = rgbCss(actionRgb(l1 * L + l2, L));
      g.fillRect(x0 + l2 * cell, y0 + l1 * cell, cell - 1, cell - 1);
    }
    g.fillStyle = '#1d2330';
    g.textAlign = 'right';
    g.fillText(`${map.levels_deg[0][l1]}`, x0 - 5, y0 + l1 * cell + cell / 2);
  }
  g.textAlign = 'center';
  for (let l2 = 0; l2 < L; ++l2) g.fillText(`${map.levels_deg[1][l2]}`, x0 + l2 * cell + cell / 2, y0 + L * cell + 9);
  g.save();
  g.translate(12, y0 + (L * cell) / 2);
  g.rotate(-Math.PI / 2);
  g.fillText('servo 1 target (deg)', 0, 0);
  g.restore();
  const yFlat = y0 + L * cell + 30;
  g.fillStyle = rgbCss(NO_PREFERENCE_RGB);
  g.fillRect(x0, yFlat, cell - 1, cell - 1);
  g.fillStyle = '#1d2330';
  g.textAlign = 'left';
  g.fillText('no preference', x0 + cell + 6, yFlat + 6);
  g.fillText('(never learned)', x0 + cell + 6, yFlat + 19);
  g.fillText('path: the flight above', 4, yFlat + 44);
  g.fillText('o start, x landing', 4, yFlat + 58);
}

function renderPolicyMaps(data, container, tip) {
  const flown = data.flights[1];
  // The flown policy's posture path while falling (plant psi, theta).
  const path = [];
  flown.phase.forEach((p, i) => { if (p === 1) path.push([flown.psi_deg[i], flown.theta_deg[i]]); });
  const flownName = data.meta.policy;
  for (const map of data.policy_maps) {
    const row = document.createElement('div');
    row.className = 'map-row';
    const h = document.createElement('h3');
    row.append(h);
    container.append(row);
    if (!map.available) {
      h.textContent = `${map.name}: not available (${map.reason})`;
      continue;
    }
    h.textContent = `${map.name} (${map.origin}, ${map.num_states} states in ${map.num_dims} dims` +
      (map.num_dims > 2 ? '; other dims at 0: joints neutral, at rest' : '') + ')';
    const mine = map.name === flownName || map.origin === data.meta.policy_origin ? path : null;
    const vmin = Math.min(...map.value), vmax = Math.max(...map.value);
    const canvases = ['action', 'value'].map((kind) => {
      const c = document.createElement('canvas');
      c.className = 'map';
      c.id = `map-${map.name.replace(/[^a-z0-9]/gi, '_')}-${kind}`;
      row.append(c);
      return c;
    });
    const legend = document.createElement('canvas');
    legend.className = 'map-legend';
    row.append(legend);
    const flat = (s) => map.flat[s] === 1;
    // A deployable table (actions only) has no values: its value map is left blank.
    const hasValues = map.has_values !== false;
    const geo = drawMap(canvases[0], map, 'greedy action',
                        (s) => (flat(s) ? NO_PREFERENCE_RGB : actionRgb(map.action[s], map.levels)), mine);
    drawMap(canvases[1], map,
            hasValues ? `its value (${vmin.toFixed(2)} … ${vmax.toFixed(2)})` : 'no values (deployable table: actions only)',
            (s) => (flat(s) || !hasValues ? NO_PREFERENCE_RGB : valueRgb((map.value[s] - vmin) / (vmax - vmin || 1))), mine);
    drawActionLegend(legend, map);
    for (const c of canvases) {
      c.addEventListener('mousemove', (e) => {
        const r = c.getBoundingClientRect();
        const ip = Math.floor((e.clientX - r.left - geo.x0) / geo.cell);
        const it = map.bins - 1 - Math.floor((e.clientY - r.top - geo.y0) / geo.cell);
        if (ip < 0 || it < 0 || ip >= map.bins || it >= map.bins) { tip.hidden = true; return; }
        const s = it * map.bins + ip, a = map.action[s], w = 360 / map.bins;
        tip.hidden = false;
        tip.style.left = `${e.clientX + 14}px`;
        tip.style.top = `${e.clientY + 14}px`;
        tip.textContent = `psi ${-180 + ip * w}…${-180 + (ip + 1) * w}°, theta ${-180 + it * w}…${-180 + (it + 1) * w}°\n`;
        tip.innerText = tip.textContent + `action ${a}: servo 1 → ${map.levels_deg[0][Math.floor(a / map.levels)]}°, ` +
          `servo 2 → ${map.levels_deg[1][a % map.levels]}°` + (hasValues ? `\nvalue ${map.value[s].toFixed(3)}` : '');
      });
      c.addEventListener('mouseleave', () => { tip.hidden = true; });
    }
  }
}
