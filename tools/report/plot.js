// SPDX-License-Identifier: MIT
// Line plots drawn on a 2D canvas (no plotting library): ticks, lines, steps, dashes, marked
// points with labels, shaded bands and a time cursor. The legend sits in the title row, outside
// the plot area, so the browser test can look for each series' own pixels inside the area
// (window.felisReport.plots[id] gives the area and every series' colour).

const PLOT_FONT = '12px system-ui, "DejaVu Sans", sans-serif';

function niceTicks(lo, hi, count) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / count;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw * 0.999);
  const ticks = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return ticks;
}

function formatTick(v) {
  const a = Math.abs(v);
  if (a >= 1000) return v.toFixed(0);
  if (a === 0) return '0';
  return String(Number(v.toPrecision(3)));
}

function hexToRgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

class LinePlot {
  // opts: {title, xlabel, ylabel, series: [{name, x, y, color, dash, step, width}],
  //        markers: [{x, y, color, label}], bands: [{x0, x1, color, label}],
  //        xmin, xmax, ymin, ymax}
  constructor(canvas, opts) {
    this.canvas = canvas;
    this.opts = opts;
    this.cursor = null;
    this.draw();
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  setCursor(x) {
    this.cursor = x;
    this.draw();
  }

  range() {
    const o = this.opts;
    let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
    for (const s of o.series) {
      for (let i = 0; i < s.x.length; ++i) {
        const x = s.x[i], y = s.y[i];
        if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
        xmin = Math.min(xmin, x); xmax = Math.max(xmax, x);
        ymin = Math.min(ymin, y); ymax = Math.max(ymax, y);
      }
    }
    for (const m of o.markers || []) { ymin = Math.min(ymin, m.y); ymax = Math.max(ymax, m.y); }
    if (!Number.isFinite(xmin)) { xmin = 0; xmax = 1; ymin = 0; ymax = 1; }
    if (ymax - ymin < 1e-9) { ymin -= 1; ymax += 1; }
    const pad = (ymax - ymin) * 0.06;
    return {
      xmin: o.xmin ?? xmin, xmax: o.xmax ?? xmax,
      ymin: o.ymin ?? ymin - pad, ymax: o.ymax ?? ymax + pad,
    };
  }

  draw() {
    const c = this.canvas, o = this.opts;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(200, c.clientWidth), h = Math.max(120, c.clientHeight);
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    const g = c.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    g.fillStyle = '#ffffff';
    g.fillRect(0, 0, w, h);
    // The legend goes beside the title, or on a row of its own when they would overlap.
    g.font = PLOT_FONT;
    const legendW = o.series.reduce((sum, s) => sum + g.measureText(s.name).width + 42, 0);
    g.font = '600 13px system-ui, "DejaVu Sans", sans-serif';
    const titleW = g.measureText(o.title).width;
    const twoRows = 62 + titleW + 24 + legendW > w - 16;
    const top = twoRows ? 46 : 30, legendY = twoRows ? 31 : 13;
    const area = { x: 62, y: top, w: w - 62 - 16, h: h - top - 38 };
    const r = this.range();
    const X = (x) => area.x + ((x - r.xmin) / (r.xmax - r.xmin || 1)) * area.w;
    const Y = (y) => area.y + (1 - (y - r.ymin) / (r.ymax - r.ymin || 1)) * area.h;

    g.font = PLOT_FONT;
    g.textBaseline = 'middle';
    // Title and legend (outside the area).
    g.fillStyle = '#1d2330';
    g.font = '600 13px system-ui, "DejaVu Sans", sans-serif';
    g.textAlign = 'left';
    g.fillText(o.title, area.x, 13);
    g.font = PLOT_FONT;
    let lx = area.x + area.w;
    g.textAlign = 'right';
    for (const s of [...o.series].reverse()) {
      g.fillStyle = '#1d2330';
      g.fillText(s.name, lx, legendY);
      lx -= g.measureText(s.name).width + 6;
      g.strokeStyle = s.color;
      g.lineWidth = 2.5;
      g.setLineDash(s.dash || []);
      g.beginPath(); g.moveTo(lx - 22, legendY); g.lineTo(lx, legendY); g.stroke();
      g.setLineDash([]);
      lx -= 36;
    }

    // Bands (phases), grid, ticks.
    g.save();
    g.beginPath(); g.rect(area.x, area.y, area.w, area.h); g.clip();
    for (const b of o.bands || []) {
      g.fillStyle = b.color;
      g.fillRect(X(b.x0), area.y, X(b.x1) - X(b.x0), area.h);
      if (b.label) {
        // A narrow band (the landing) gets its label to the left of its end.
        const narrow = X(b.x1) - X(b.x0) < g.measureText(b.label).width + 8;
        g.fillStyle = '#7a8290';
        g.textAlign = narrow ? 'right' : 'left';
        g.fillText(b.label, narrow ? X(b.x1) - 4 : X(b.x0) + 4, area.y + area.h - 10);
      }
    }
    g.restore();
    g.strokeStyle = '#e6e9ee';
    g.lineWidth = 1;
    g.fillStyle = '#5d6675';
    g.textAlign = 'right';
    for (const t of niceTicks(r.ymin, r.ymax, 5)) {
      const y = Math.round(Y(t)) + 0.5;
      g.beginPath(); g.moveTo(area.x, y); g.lineTo(area.x + area.w, y); g.stroke();
      g.fillText(formatTick(t), area.x - 6, y);
    }
    g.textAlign = 'center';
    g.textBaseline = 'top';
    for (const t of niceTicks(r.xmin, r.xmax, 8)) {
      const x = Math.round(X(t)) + 0.5;
      g.beginPath(); g.moveTo(x, area.y); g.lineTo(x, area.y + area.h); g.stroke();
      g.fillText(formatTick(t), x, area.y + area.h + 5);
    }
    g.fillText(o.xlabel || '', area.x + area.w / 2, area.y + area.h + 21);
    g.save();
    g.translate(14, area.y + area.h / 2);
    g.rotate(-Math.PI / 2);
    g.textBaseline = 'middle';
    g.fillText(o.ylabel || '', 0, 0);
    g.restore();
    g.strokeStyle = '#9aa1ad';
    g.strokeRect(area.x + 0.5, area.y + 0.5, area.w - 1, area.h - 1);

    // Series.
    g.save();
    g.beginPath(); g.rect(area.x, area.y, area.w, area.h); g.clip();
    for (const s of o.series) {
      g.strokeStyle = s.color;
      g.lineWidth = s.width || 2;
      g.setLineDash(s.dash || []);
      g.beginPath();
      let pen = false, lastY = 0;
      for (let i = 0; i < s.x.length; ++i) {
        if (!Number.isFinite(s.y[i])) { pen = false; continue; }
        const x = X(s.x[i]), y = Y(s.y[i]);
        if (!pen) g.moveTo(x, y);
        else if (s.step) { g.lineTo(x, lastY); g.lineTo(x, y); }
        else g.lineTo(x, y);
        pen = true; lastY = y;
      }
      g.stroke();
    }
    g.setLineDash([]);
    // Markers: dark ring, white centre (so they add few pixels of any series' colour).
    for (const m of o.markers || []) {
      const x = X(m.x), y = Y(m.y);
      g.fillStyle = '#ffffff'; g.strokeStyle = '#1d2330'; g.lineWidth = 2;
      g.beginPath(); g.arc(x, y, 4.5, 0, 2 * Math.PI); g.fill(); g.stroke();
      if (m.label) {
        g.font = '600 12px system-ui, "DejaVu Sans", sans-serif';
        g.textBaseline = 'middle';
        g.textAlign = x > area.x + area.w - 150 ? 'right' : 'left';
        const dx = g.textAlign === 'right' ? -9 : 9;
        // Keep the label inside the area: flip it to the other side of the point if needed.
        let ly = y + (m.dy || 0);
        if (ly < area.y + 9 || ly > area.y + area.h - 9) ly = y - (m.dy || 0);
        ly = Math.min(Math.max(ly, area.y + 9), area.y + area.h - 9);
        g.lineWidth = 3; g.strokeStyle = 'rgba(255,255,255,0.9)';
        g.strokeText(m.label, x + dx, ly);
        g.fillStyle = '#1d2330';
        g.fillText(m.label, x + dx, ly);
        g.font = PLOT_FONT;
      }
    }
    if (this.cursor !== null && this.cursor >= r.xmin && this.cursor <= r.xmax) {
      g.strokeStyle = '#30343b'; g.lineWidth = 1; g.setLineDash([3, 3]);
      const x = Math.round(X(this.cursor)) + 0.5;
      g.beginPath(); g.moveTo(x, area.y); g.lineTo(x, area.y + area.h); g.stroke();
      g.setLineDash([]);
    }
    g.restore();

    window.felisReport.plots[c.id] = {
      area: { x: area.x * dpr, y: area.y * dpr, w: area.w * dpr, h: area.h * dpr },
      series: o.series.map((s) => ({ name: s.name, color: s.color, rgb: hexToRgb(s.color), n: s.x.length })),
    };
  }
}
