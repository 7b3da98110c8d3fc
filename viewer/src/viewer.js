// The 3-D flight viewer of `mambosim view`: the runs embedded in the page (a JSON script element
// written by the command) flown in three.js, with linked uPlot time series. Bundled at build time
// (viewer/CMakeLists.txt) into one script that the command inlines: the page fetches nothing.
//
// Frames: mambosim's inertial frame is NED (x north, y east, z down) and the body frame FRD;
// three.js is y-up. A NED vector (x, y, z) is drawn at (y, −z, −x): east right, up up, north into
// the screen, a right-handed proper rotation M, so an attitude R_IB is drawn as M R Mᵀ.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import "./viewer.css";

const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"];
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4, 8];
const DEG = 180 / Math.PI;

const toScene = (x, y, z) => new THREE.Vector3(y, -z, -x);
const M = new THREE.Matrix4().set(0, 1, 0, 0, 0, 0, -1, 0, -1, 0, 0, 0, 0, 0, 0, 1);
const MT = M.clone().transpose();

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k === "style") e.style.cssText = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function fmtNumber(v, unit) {
  if (v === null || v === undefined || !Number.isFinite(v)) return "n/a";
  const a = Math.abs(v);
  if (unit === "m" && a < 0.01) return `${(v * 1000).toPrecision(3)} mm`;
  return `${v.toPrecision(4)} ${unit}`;
}

/// Index i with t[i] ≤ time < t[i+1] (clamped), and the fraction between them.
function locate(t, time) {
  const n = t.length;
  if (time <= t[0]) return [0, 0];
  if (time >= t[n - 1]) return [n - 1, 0];
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= time) lo = mid; else hi = mid;
  }
  return [lo, (time - t[lo]) / (t[hi] - t[lo])];
}

function lerpColumn(col, i, f) {
  return f === 0 || i + 1 >= col.length ? col[i] : col[i] + f * (col[i + 1] - col[i]);
}

class Run {
  constructor(data, index) {
    this.data = data;
    this.index = index;
    this.color = PALETTE[index % PALETTE.length];
    this.c = data.columns;
    this.t = this.c.t;
    this.hasEstimate = "est_x" in this.c;
    this.hasWind = "wind_x" in this.c;
    this.visible = true;
  }
  sample(time) {
    const [i, f] = locate(this.t, time);
    const v = (name) => lerpColumn(this.c[name], i, f);
    const q = new THREE.Quaternion(v("qx"), v("qy"), v("qz"), v("qw")).normalize();
    return {
      i, f,
      p: [v("x"), v("y"), v("z")],
      ref: [v("ref_x"), v("ref_y"), v("ref_z")],
      q,
      rotor: [1, 2, 3, 4].map((k) => v(`rotor_speed${k}`)),
      est: this.hasEstimate ? [v("est_x"), v("est_y"), v("est_z")] : null,
    };
  }
}

// ------------------------------------------------------------------ the 3-D scene

/// The vehicle in its body frame (FRD, mapped by M): an X of two arms, the body, four rotor discs
/// whose colour shows their speed (blue at the command minimum → red at the maximum), spinning
/// blades, and a nose marker on the front.
function makeVehicle(run) {
  const v = run.data.vehicle;
  const arm = v.arm_length, r = v.rotor_radius, h = v.rotor_height || 0;
  const group = new THREE.Group();
  const body = new THREE.Group();
  group.add(body);
  const bodyMat = new THREE.MeshStandardMaterial({ color: run.color, roughness: 0.6 });
  const dark = new THREE.MeshStandardMaterial({ color: 0x333333, roughness: 0.8 });
  // Rotor i at its FRD position: 1 front-left, 2 front-right, 3 rear-right, 4 rear-left.
  const s = arm / Math.SQRT2;
  const rotorsFRD = [[s, -s, h], [s, s, h], [-s, s, h], [-s, -s, h]];
  const core = new THREE.Mesh(new THREE.BoxGeometry(0.035, 0.02, 0.06), bodyMat);
  body.add(core);  // box sides along three's x (east ← body y), y (up ← −body z), z (← −body x)
  for (const [a, b] of [[0, 2], [1, 3]]) {
    const pa = toScene(...rotorsFRD[a]), pb = toScene(...rotorsFRD[b]);
    const len = pa.distanceTo(pb);
    const m = new THREE.Mesh(new THREE.BoxGeometry(0.006, 0.004, len), dark);
    m.position.copy(pa.clone().add(pb).multiplyScalar(0.5));
    m.lookAt(pb);
    body.add(m);
  }
  const nose = new THREE.Mesh(new THREE.ConeGeometry(0.008, 0.025, 12), new THREE.MeshStandardMaterial({ color: 0xffcc00 }));
  nose.position.copy(toScene(0.045, 0, 0));
  nose.rotation.x = -Math.PI / 2;  // the cone's +y axis along −z (north, the body's front)
  body.add(nose);
  const rotors = rotorsFRD.map((pos) => {
    const g = new THREE.Group();
    g.position.copy(toScene(...pos));
    const disc = new THREE.Mesh(new THREE.CylinderGeometry(r, r, 0.002, 24),
      new THREE.MeshBasicMaterial({ color: 0x2060ff, transparent: true, opacity: 0.55 }));
    const blade = new THREE.Mesh(new THREE.BoxGeometry(2 * r * 0.95, 0.003, 0.006), dark);
    blade.position.y = 0.002;
    g.add(disc, blade);
    body.add(g);
    return { disc, blade };
  });
  return { group, body, rotors };
}

function lineGeometry(points) {
  const g = new THREE.BufferGeometry();
  const a = new Float32Array(points.length * 3);
  points.forEach((p, k) => a.set([p.x, p.y, p.z], 3 * k));
  g.setAttribute("position", new THREE.BufferAttribute(a, 3));
  return g;
}

class Scene3D {
  constructor(container, runs) {
    this.runs = runs;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xf4f6f8);
    container.append(this.renderer.domElement);
    this.container = container;
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(3, 6, 2);
    this.scene.add(sun);

    const box = new THREE.Box3();
    this.objects = runs.map((run) => {
      const c = run.c;
      const pts = c.t.map((_, k) => toScene(c.x[k], c.y[k], c.z[k]));
      pts.forEach((p) => box.expandByPoint(p));
      const geom = lineGeometry(pts);
      const faint = new THREE.Line(geom, new THREE.LineBasicMaterial({ color: run.color, transparent: true, opacity: 0.25 }));
      const trail = new THREE.Line(geom, new THREE.LineBasicMaterial({ color: run.color }));
      const vehicle = makeVehicle(run);
      this.scene.add(faint, trail, vehicle.group);
      let estMarker = null;
      if (run.hasEstimate) {  // where the controller believes the vehicle is
        estMarker = new THREE.Mesh(new THREE.OctahedronGeometry(0.02),
          new THREE.MeshBasicMaterial({ color: run.color, wireframe: true }));
        this.scene.add(estMarker);
      }
      return { faint, trail, vehicle, estMarker };
    });
    // One reference per scenario (runs of one scenario share it), black and dashed.
    this.references = new Map();
    runs.forEach((run) => {
      const key = run.data.scenario;
      if (this.references.has(key)) return;
      const c = run.c;
      const pts = c.t.map((_, k) => toScene(c.ref_x[k], c.ref_y[k], c.ref_z[k]));
      pts.forEach((p) => box.expandByPoint(p));
      const line = new THREE.Line(lineGeometry(pts), new THREE.LineDashedMaterial({ color: 0x000000, dashSize: 0.05, gapSize: 0.035 }));
      line.computeLineDistances();
      const marker = new THREE.Mesh(new THREE.SphereGeometry(0.012, 12, 8), new THREE.MeshBasicMaterial({ color: 0x000000 }));
      this.scene.add(line, marker);
      this.references.set(key, { run, line, marker });
    });
    box.expandByPoint(new THREE.Vector3(0, 0, 0));
    this.box = box;
    const size = box.getSize(new THREE.Vector3());
    const centre = box.getCenter(new THREE.Vector3());
    const span = Math.max(size.x, size.z, 1);
    const grid = new THREE.GridHelper(Math.ceil(span + 1), Math.ceil(span + 1) * 4, 0x999999, 0xdddddd);
    grid.position.set(centre.x, 0, centre.z);  // the ground: altitude 0 (NED z = 0)
    this.scene.add(grid);
    const axes = [[toScene(1, 0, 0), 0xd62728], [toScene(0, 1, 0), 0x2ca02c], [toScene(0, 0, -1), 0x1f77b4]];
    for (const [dir, color] of axes)  // north red, east green, up blue, at the origin
      this.scene.add(new THREE.ArrowHelper(dir, new THREE.Vector3(0, 0, 0), 0.3, color, 0.06, 0.03));

    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 200);
    const dist = Math.max(size.length(), 1) * 0.95;
    this.camera.position.set(centre.x + dist * 0.55, centre.y + dist * 0.55, centre.z + dist * 0.75);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(centre);
    this.controls.update();
    this.controls.addEventListener("change", () => this.render());
    this.vehicleScale = 3;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }
  resize() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    if (!w || !h) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }
  update(time, spinPhase) {
    this.runs.forEach((run, k) => {
      const o = this.objects[k];
      const s = run.sample(time);
      const veh = o.vehicle;
      veh.group.position.copy(toScene(...s.p));
      const R = new THREE.Matrix4().makeRotationFromQuaternion(s.q);
      const Rs = new THREE.Matrix4().multiplyMatrices(M, R).multiply(MT);
      veh.group.quaternion.setFromRotationMatrix(Rs);
      veh.group.scale.setScalar(this.vehicleScale);
      const v = run.data.vehicle;
      const wMin = v.rotor_speed_min, wMax = v.rotor_speed_max;
      s.rotor.forEach((w, r) => {
        const u = Math.min(Math.max((w - wMin) / Math.max(wMax - wMin, 1e-9), 0), 1);
        veh.rotors[r].disc.material.color.setRGB(0.15 + 0.85 * u, 0.25 * (1 - u), 1 - u);
        // Blades turn at 1/100 of the rotor speed (the true 1,800 rad/s would strobe), each
        // rotor its own way round.
        veh.rotors[r].blade.rotation.y = (r % 2 === 0 ? 1 : -1) * w * 0.01 * spinPhase;
      });
      o.trail.geometry.setDrawRange(0, s.i + 1);
      o.trail.visible = o.faint.visible = veh.group.visible = run.visible;
      if (o.estMarker) {
        o.estMarker.position.copy(toScene(...s.est));
        o.estMarker.visible = run.visible;
      }
      o.sample = s;
    });
    for (const ref of this.references.values()) {
      const s = ref.run.sample(time);
      ref.marker.position.copy(toScene(...s.ref));
    }
    this.render();
  }
  render() {
    this.renderer.render(this.scene, this.camera);
  }
}

// ------------------------------------------------------------------ the time series

/// The runs' columns on one time axis (runs of one scenario share their grid; others are joined,
/// with gaps where a run has no sample).
function joined(runs, seriesOf) {
  const tables = runs.map((run) => [run.t, ...seriesOf(run)]);
  return tables.length === 1 ? tables[0] : uPlot.join(tables);
}

function timeMarkerPlugin(viewer) {
  return {
    hooks: {
      draw: (u) => {
        const x = u.valToPos(viewer.time, "x", true);
        const ctx = u.ctx;
        ctx.save();
        ctx.setLineDash([]);
        ctx.strokeStyle = "#000";
        ctx.lineWidth = 1.5 * (window.devicePixelRatio || 1);
        ctx.beginPath();
        ctx.moveTo(x, u.bbox.top);
        ctx.lineTo(x, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      },
      ready: (u) => {
        u.over.addEventListener("click", (e) => viewer.setTime(u.posToVal(e.offsetX, "x")));
      },
    },
  };
}

/// Tick labels of a log axis: 0.1, 0.01, 1e-3, 1e-4 ... (uPlot's default rounds small ones to 0).
function logTicks(u, vals) {
  return vals.map((v) => (v == null ? "" : v >= 0.01 ? String(+v.toPrecision(2)) : v.toExponential(0)));
}

function logWorthy(values) {
  let lo = Infinity, hi = 0;
  for (const v of values) if (v > 0) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  return hi > 0 && hi / lo > 300;
}

class Charts {
  constructor(container, viewer) {
    this.viewer = viewer;
    this.container = container;
    this.plots = [];
  }
  width() {
    return Math.max(this.container.clientWidth - 24, 280);
  }
  add(title, data, series, opts = {}) {
    const box = el("div", { class: "chart" });
    this.container.append(box);
    const plot = new uPlot({
      title,
      width: this.width(),
      height: opts.height || 150,
      cursor: { sync: { key: "mambosim" }, drag: { x: false, y: false } },
      legend: { show: true, live: true },
      scales: { x: { time: false }, y: opts.log ? { distr: 3 } : {} },
      axes: [{ size: 28 }, { label: opts.unit || "", size: 64, values: opts.log ? logTicks : undefined }],
      series: [{ label: "t" }, ...series],
      plugins: [timeMarkerPlugin(this.viewer)],
    }, data, box);
    this.plots.push(plot);
    return plot;
  }
  build(runs, detail) {
    for (const p of this.plots) p.destroy();
    this.plots = [];
    this.container.replaceChildren();
    const shown = runs.filter((r) => r.visible);
    if (!shown.length) return;
    const perRun = () => shown.map((r) => ({ label: r.data.label, stroke: r.color, width: 1.4 }));

    const errs = shown.map((r) => r.t.map((_, k) => Math.hypot(r.c.ex[k], r.c.ey[k], r.c.ez[k])));
    const log = logWorthy(errs.flat());
    const floor = 1e-6;  // a log axis cannot show the zero error of a start on the reference
    this.add(log ? "position error |p − p_ref| (log scale)" : "position error |p − p_ref|",
      joined(shown, (r) => [errs[shown.indexOf(r)].map((v) => (log ? Math.max(v, floor) : v))]), perRun(), { unit: "m", log });
    for (const [name, label] of [["roll", "roll φ"], ["pitch", "pitch θ"], ["yaw", "yaw ψ"]]) {
      const series = perRun();
      const data = joined(shown, (r) => [r.c[name].map((v) => v * DEG)]);
      if (name === "yaw") {  // the reference yaw of each scenario, dashed black
        const refs = [...new Map(shown.map((r) => [r.data.scenario, r])).values()];
        refs.forEach((r) => {
          const ref = joined(shown, (x) => [x === r ? x.c.ref_yaw.map((v) => v * DEG) : x.t.map(() => null)]);
          data.push(ref[shown.indexOf(r) + 1]);
          series.push({ label: `reference (${r.data.scenario})`, stroke: "#000", dash: [6, 4], width: 1.2 });
        });
      }
      this.add(label, data, series, { unit: "deg" });
    }
    const run = detail;
    if (!run || !run.visible) return;
    const v = run.data.vehicle;
    const cmd = [1, 2, 3, 4].map((k) => run.c[`cmd${k}`]);
    const limits = [run.t.map(() => v.command_min), run.t.map(() => v.command_max)];
    this.add(`motor commands (${run.data.label})`, [run.t, ...cmd, ...limits],
      [...["#1f77b4", "#d62728", "#2ca02c", "#9467bd"].map((c, k) => ({ label: `motor ${k + 1}`, stroke: c, width: 1.2 })),
       { label: "min", stroke: "#e00", dash: [2, 3], width: 1 }, { label: "max", stroke: "#e00", dash: [2, 3], width: 1 }],
      { unit: "command" });
    if (run.hasEstimate) {  // what the controller saw against the truth, per axis, and the difference
      const c = run.c;
      const axes = [["x", 1, "north x"], ["y", 1, "east y"], ["z", -1, "altitude −z"]];
      for (const [axis, sign, label] of axes)
        this.add(`estimate vs truth: ${label} (${run.data.label})`,
          [run.t, c[axis].map((q) => sign * q), c[`est_${axis}`].map((q) => sign * q)],
          [{ label: "truth", stroke: "#222", width: 1.4 }, { label: "estimate", stroke: run.color, width: 1.4, dash: [5, 3] }],
          { unit: "m" });
      this.add(`estimation error, estimate − truth (${run.data.label})`,
        [run.t, ...axes.map(([axis, sign]) => c[axis].map((q, k) => sign * (c[`est_${axis}`][k] - q)))],
        axes.map(([, , label], k) => ({ label, stroke: ["#d62728", "#2ca02c", "#1f77b4"][k], width: 1.2 })),
        { unit: "m" });
    }
    if (run.hasWind) {
      const c = run.c;
      this.add(`wind (${run.data.label})`, [run.t, c.wind_x, c.wind_y, c.wind_z],
        [{ label: "north", stroke: "#d62728" }, { label: "east", stroke: "#2ca02c" }, { label: "down", stroke: "#1f77b4" }],
        { unit: "m/s" });
    }
  }
  resize() {
    for (const p of this.plots) p.setSize({ width: this.width(), height: p.height });
  }
  redraw() {
    for (const p of this.plots) p.redraw(false, false);
  }
}

// ------------------------------------------------------------------ the page

class Viewer {
  constructor(payload) {
    this.runs = payload.runs.map((r, k) => new Run(r, k));
    this.time = 0;
    this.duration = Math.max(...this.runs.map((r) => r.t[r.t.length - 1]));
    this.start = Math.min(...this.runs.map((r) => r.t[0]));
    this.speed = 1;
    this.playing = false;
    this.spin = 0;
    this.detail = this.runs[0];

    const app = document.getElementById("app");
    const legend = el("div", { class: "legend" });
    const view3d = el("div", { class: "view3d" });
    const charts = el("div", { class: "charts" });
    const controls = el("div", { class: "controls" });
    const title = [...new Set(this.runs.map((r) => r.data.scenario))].join(", ");
    app.append(el("header", {}, el("h1", {}, `mambosim: ${title}`), legend),
      el("main", {}, view3d, charts), controls);

    this.runs.forEach((run) => {
      const m = run.data.metrics || {};
      const box = el("input", { type: "checkbox", checked: "" });
      box.addEventListener("change", () => { run.visible = box.checked; this.rebuildCharts(); this.update(); });
      legend.append(el("label", { class: "entry", title: run.data.dir },
        box, el("span", { class: "swatch", style: `background:${run.color}` }),
        `${run.data.label} — ${run.data.status}, RMSE 3-D ${fmtNumber(m.rmse_position_3d_m, "m")}` +
        (m.estimation_rmse_position_3d_m != null ? `, estimate ${fmtNumber(m.estimation_rmse_position_3d_m, "m")} off` : "")));
    });
    legend.append(el("span", { class: "entry" }, el("span", { class: "swatch ref" }), "reference"));

    this.playButton = el("button", { class: "play", onclick: () => (this.playing ? this.pause() : this.play()) }, "▶ play");
    const speed = el("select", { title: "playback speed" }, ...SPEEDS.map((s) => {
      const o = el("option", { value: String(s) }, `${s}×`);
      if (s === 1) o.selected = true;
      return o;
    }));
    speed.addEventListener("change", () => { this.speed = Number(speed.value); });
    this.slider = el("input", { type: "range", class: "slider", min: String(this.start), max: String(this.duration), step: "any", value: String(this.start) });
    this.slider.addEventListener("input", () => this.setTime(Number(this.slider.value)));
    this.clock = el("span", { class: "clock" });
    const detail = el("select", { title: "run shown in the per-run plots" },
      ...this.runs.map((r, k) => el("option", { value: String(k) }, r.data.label)));
    detail.addEventListener("change", () => { this.detail = this.runs[Number(detail.value)]; this.rebuildCharts(); });
    const scale = el("select", { title: "vehicle size" },
      ...[1, 3, 10].map((s) => {
        const o = el("option", { value: String(s) }, s === 1 ? "vehicle at true size" : `vehicle enlarged ×${s}`);
        if (s === 3) o.selected = true;
        return o;
      }));
    scale.addEventListener("change", () => { this.scene.vehicleScale = Number(scale.value); this.update(); });
    controls.append(this.playButton, speed, this.slider, this.clock,
      el("label", {}, "per-run plots: ", detail), scale,
      el("span", { class: "hint" }, "drag: rotate · wheel: zoom · right-drag: pan · click a plot: jump there · time axis of the plots: t [s]"));

    this.scene = new Scene3D(view3d, this.runs);
    this.charts = new Charts(charts, this);
    this.rebuildCharts();
    new ResizeObserver(() => this.charts.resize()).observe(charts);
    this.setTime(this.start);
    this.lastFrame = null;
    this.lastChartDraw = 0;
    requestAnimationFrame((ts) => this.frame(ts));
  }
  rebuildCharts() {
    this.charts.build(this.runs, this.detail);
  }
  setTime(t) {
    this.time = Math.min(Math.max(t, this.start), this.duration);
    this.slider.value = String(this.time);
    this.update();
    this.charts.redraw();
  }
  update() {
    this.clock.textContent = `t = ${this.time.toFixed(2)} s / ${this.duration.toFixed(2)} s`;
    this.scene.update(this.time, this.time);
  }
  play() {
    if (this.time >= this.duration) this.time = this.start;
    this.playing = true;
    this.playButton.textContent = "❚❚ pause";
  }
  pause() {
    this.playing = false;
    this.playButton.textContent = "▶ play";
    this.charts.redraw();
  }
  frame(ts) {
    if (this.playing && this.lastFrame !== null) {
      const t = this.time + ((ts - this.lastFrame) / 1000) * this.speed;
      this.time = Math.min(t, this.duration);
      this.slider.value = String(this.time);
      this.update();
      if (ts - this.lastChartDraw > 100) { this.charts.redraw(); this.lastChartDraw = ts; }
      if (this.time >= this.duration) this.pause();
    }
    this.lastFrame = ts;
    requestAnimationFrame((x) => this.frame(x));
  }
}

function main() {
  const payload = JSON.parse(document.getElementById("mambosim-data").textContent);
  const viewer = new Viewer(payload);
  // What a test (or a curious user in the console) reads back: the vehicle where the page drew it,
  // converted back to NED.
  window.mambosimViewer = {
    viewer,
    runs: viewer.runs.map((r) => r.data.label),
    duration: viewer.duration,
    time: () => viewer.time,
    setTime: (t) => viewer.setTime(t),
    play: () => viewer.play(),
    pause: () => viewer.pause(),
    charts: () => viewer.charts.plots.length,
    vehiclePosition: (k) => {
      const p = viewer.scene.objects[k].vehicle.group.position;
      return [-p.z, p.x, -p.y];
    },
    rotorSpeeds: (k) => viewer.scene.objects[k].sample.rotor,
    ready: true,
  };
  document.body.dataset.ready = "true";
}

main();
