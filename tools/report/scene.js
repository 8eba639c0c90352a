// SPDX-License-Identifier: MIT
// The 3D replay: three.js (inlined by `felis demo` as module text, turned into blob: modules
// here so the page needs no network and no file next to it), the robot's boxes posed from the
// recorded frames, the ground, a height ruler, labels, and an orbit camera.

async function loadThree() {
  const libs = window.FELIS_LIBS;
  const asUrl = (text) => URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
  const core = asUrl(libs.three_core);
  const moduleText = libs.three_module.replace(/(['"])\.\/three\.core\.js\1/g, JSON.stringify(core));
  const three = asUrl(moduleText);
  const orbitText = libs.orbit_controls.replace(/from\s*(['"])three\1/g, 'from ' + JSON.stringify(three));
  const THREE = await import(three);
  const { OrbitControls } = await import(asUrl(orbitText));
  return { THREE, OrbitControls };
}

// Body colours (front, bracket, rear) and their feet, shared with the legend.
const BODY_COLOURS = {
  front: { body: '#e8803f', foot: '#7a3510' },
  bracket: { body: '#8d939d', foot: '#8d939d' },
  rear: { body: '#3f82e0', foot: '#173d78' },
};
// Where each flight is drawn: side by side along world y (the drops themselves start at x = y = 0).
const FLIGHT_OFFSET_Y_M = { 2: [-0.16, 0.16], 3: [-0.3, 0, 0.3] };
// The height ruler stands to the right of the robots as the default camera sees them.
const RULER_X_M = 0.1, RULER_Y_M = 0.55;

class Replay {
  constructor(THREE, OrbitControls, canvas, data, onTime) {
    this.THREE = THREE;
    this.canvas = canvas;
    this.data = data;
    this.onTime = onTime;
    this.time = 0;
    this.playing = false;
    this.speed = 0.25;
    this.follow = true;
    this.dirty = true;
    this.tEnd = Math.max(...data.flights.map((f) => f.t_s[f.t_s.length - 1]));

    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.shadowMap.enabled = true;
    this.renderer = renderer;
    const scene = new THREE.Scene();
    scene.background = new THREE.Color('#e9eef4');
    this.scene = scene;
    const camera = new THREE.PerspectiveCamera(38, 1, 0.01, 50);
    camera.up.set(0, 0, 1);
    this.camera = camera;
    this.controls = new OrbitControls(camera, canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.resetCamera();

    scene.add(new THREE.HemisphereLight('#ffffff', '#7d8590', 1.6));
    const sun = new THREE.DirectionalLight('#ffffff', 2.2);
    sun.position.set(0.35, -0.25, 3);  // nearly overhead: a shadow under each robot reads as its height
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    Object.assign(sun.shadow.camera, { left: -1, right: 1, top: 1, bottom: -1, near: 0.1, far: 6 });
    scene.add(sun);
    this.addGround();
    const offsets = FLIGHT_OFFSET_Y_M[data.flights.length] || data.flights.map((_, i) => 0.3 * i);
    this.robots = data.flights.map((f, i) => this.addRobot(f, offsets[i]));

    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    this.setTime(0);
    const loop = (now) => {
      if (this.playing) {
        const dt = this.lastNow === undefined ? 0 : (now - this.lastNow) / 1000;
        let t = this.time + dt * this.speed;
        if (t >= this.tEnd) { t = this.tEnd; this.setPlaying(false); }
        this.setTime(t);
      }
      this.lastNow = now;
      if (this.dirty) { this.renderer.render(this.scene, this.camera); this.dirty = false; this.frames = (this.frames || 0) + 1; }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  resetCamera() {
    // A three-quarter view from the front-right, a little above: the roll about the long
    // (x) axis reads clearly and both robots fit side by side.
    const z = this.controls.target.z || 0.9;
    this.controls.target.set(0, 0, z);
    this.camera.position.set(0.5, -0.46, z + 0.2);
    this.controls.update();
    this.dirty = true;
  }

  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    if (!w || !h) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  // A text label facing the camera: heightM tall in the world, or, with fixed, a constant
  // fraction of the view's height whatever its distance.
  textSprite(text, heightM, colour, fixed = false) {
    const THREE = this.THREE;
    const c = document.createElement('canvas');
    const g = c.getContext('2d');
    const px = 44;
    g.font = `600 ${px}px system-ui, "DejaVu Sans", sans-serif`;
    c.width = Math.ceil(g.measureText(text).width) + 24;
    c.height = px + 20;
    g.font = `600 ${px}px system-ui, "DejaVu Sans", sans-serif`;
    g.fillStyle = 'rgba(255,255,255,0.85)';
    g.fillRect(0, 0, c.width, c.height);
    g.fillStyle = colour;
    g.textBaseline = 'middle';
    g.fillText(text, 12, c.height / 2);
    const tex = new THREE.CanvasTexture(c);
    tex.colorSpace = THREE.SRGBColorSpace;
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, sizeAttenuation: !fixed }));
    sprite.scale.set((heightM * c.width) / c.height, heightM, 1);
    sprite.renderOrder = 10;
    return sprite;
  }

  addGround() {
    const THREE = this.THREE;
    const ground = new THREE.Mesh(new THREE.PlaneGeometry(20, 20),
                                  new THREE.MeshStandardMaterial({ color: '#cfd6de', roughness: 0.95 }));
    ground.receiveShadow = true;
    this.scene.add(ground);
    const grid = new THREE.GridHelper(6, 60, '#9aa4b1', '#b7bfca');
    grid.rotation.x = Math.PI / 2;  // three's grid lies in x-z; the world here is z up
    grid.position.z = 0.0005;
    this.scene.add(grid);
    // A height ruler beside the drops: a pole with a tick every 0.1 m, labelled every 0.5 m.
    const pole = new THREE.Mesh(new THREE.BoxGeometry(0.006, 0.006, 1.2),
                                new THREE.MeshStandardMaterial({ color: '#4a5260' }));
    pole.position.set(RULER_X_M, RULER_Y_M, 0.6);
    this.scene.add(pole);
    for (let i = 1; i <= 12; ++i) {
      const tick = new THREE.Mesh(new THREE.BoxGeometry(i % 5 ? 0.03 : 0.06, 0.004, 0.004),
                                  new THREE.MeshStandardMaterial({ color: '#4a5260' }));
      tick.position.set(RULER_X_M, RULER_Y_M, i * 0.1);
      this.scene.add(tick);
      if (i % 5 === 0) {
        const label = this.textSprite(`${(i * 0.1).toFixed(1)} m`, 0.022, '#4a5260');
        label.position.set(RULER_X_M, RULER_Y_M, i * 0.1 + 0.03);
        this.scene.add(label);
      }
    }
  }

  addRobot(flight, offsetY) {
    const THREE = this.THREE;
    const meshes = this.data.model.boxes.map((b) => {
      const colours = BODY_COLOURS[b.link] || BODY_COLOURS.bracket;
      const [hx, hy, hz] = b.half_extents_m;
      const geo = new THREE.BoxGeometry(2 * hx, 2 * hy, 2 * hz);
      const mesh = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({
        color: b.is_foot ? colours.foot : colours.body, roughness: 0.55, metalness: 0.05,
      }));
      mesh.castShadow = true;
      mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geo),
                                      new THREE.LineBasicMaterial({ color: '#22262d' })));
      this.scene.add(mesh);
      return mesh;
    });
    const landing = flight.landing;
    const label = this.textSprite(flight.label.split(':')[0], 0.045,
                                  landing.on_feet ? '#1d7d3a' : '#b3261e', true);
    this.scene.add(label);
    return { flight, meshes, offsetY, label, q: new THREE.Quaternion(), q2: new THREE.Quaternion() };
  }

  // Frame of a flight at time t: index and the fraction towards the next frame.
  frameAt(flight, t) {
    const ts = flight.t_s;
    if (t <= ts[0]) return { i: 0, f: 0 };
    if (t >= ts[ts.length - 1]) return { i: ts.length - 1, f: 0 };
    let lo = 0, hi = ts.length - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (ts[mid] <= t) lo = mid; else hi = mid; }
    return { i: lo, f: (t - ts[lo]) / (ts[hi] - ts[lo]) };
  }

  setTime(t) {
    this.time = Math.min(Math.max(t, 0), this.tEnd);
    let zSum = 0;
    for (const r of this.robots) {
      const { i, f } = this.frameAt(r.flight, this.time);
      const a = r.flight.poses[i], b = r.flight.poses[Math.min(i + 1, r.flight.poses.length - 1)];
      let zTop = 0, cx = 0, cy = 0, cz = 0;
      r.meshes.forEach((m, k) => {
        const o = 7 * k;
        const lerp = (j) => a[o + j] + (b[o + j] - a[o + j]) * f;
        m.position.set(lerp(0), lerp(1) + r.offsetY, lerp(2));
        r.q.set(a[o + 4], a[o + 5], a[o + 6], a[o + 3]);
        r.q2.set(b[o + 4], b[o + 5], b[o + 6], b[o + 3]);
        m.quaternion.slerpQuaternions(r.q, r.q2, f);
        cx += m.position.x; cy += m.position.y; cz += m.position.z;
        zTop = Math.max(zTop, m.position.z);
      });
      const n = r.meshes.length;
      r.label.position.set(cx / n, cy / n, zTop + 0.07);
      r.phase = r.flight.phase[i];
      zSum += cz / n;
    }
    if (this.follow) {
      const z = Math.max(0.12, zSum / this.robots.length);
      const dz = z - this.controls.target.z;
      this.controls.target.z += dz;
      this.camera.position.z += dz;
      this.controls.update();
    }
    this.dirty = true;
    if (this.onTime) this.onTime(this.time);
  }

  setPlaying(on) {
    if (on && this.time >= this.tEnd) this.setTime(0);
    this.playing = on;
    this.lastNow = undefined;
    if (this.onPlaying) this.onPlaying(on);
  }
}
