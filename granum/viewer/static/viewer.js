// granum view: particles as sphere impostors (one point sprite per particle, one draw call,
// sized from the projection so a sphere of radius r covers the pixels it would), walls as
// translucent triangles, the series on a 2D canvas. Plain WebGL2, no library.
"use strict";

const BACKGROUND = [32 / 255, 34 / 255, 38 / 255];
// viridis at nine evenly spaced points (sRGB 0-255); shader and colour bar share them
const STOPS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];
const FOV = 40 * Math.PI / 180;

const $ = (id) => document.getElementById(id);
const status = $("status");
const canvas = $("scene");
const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });
const params = new URLSearchParams(location.search);

const view = {
  index: null, frame: -1, field: params.get("field") || "", particles: 0, triangles: 0,
  wallFrame: null, time: 0, range: [0, 0], playing: false, loading: false, queued: null,
  camera: null, firstDrawn: false, series: null,
  // the colour range: over the whole run so far (default) or the frame shown (?range=frame)
  rangeOver: params.get("range") === "frame" ? "frame" : "run", rangeShown: "",
  frameRange: [0, 0], runRange: null, rangeLoading: null,
};

function fail(message) {
  status.dataset.state = "error";
  status.dataset.error = message;
  status.textContent = "error: " + message;
}

// ---- matrices (column-major, as WebGL wants them) ----
function perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
  return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1,
    0, 0, 2 * far * near * nf, 0];
}
function lookAt(eye, target, up) {
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0]];
  const unit = (a) => { const l = Math.hypot(...a) || 1; return a.map((x) => x / l); };
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const z = unit(sub(eye, target)), x = unit(cross(up, z)), y = cross(z, x);
  return [x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
    -dot(x, eye), -dot(y, eye), -dot(z, eye), 1];
}
function multiply(a, b) {
  const out = new Array(16).fill(0);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++)
    for (let k = 0; k < 4; k++) out[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return out;
}

// ---- shaders ----
function program(vertex, fragment) {
  const compile = (type, text) => {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, text);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(shader));
    return shader;
  };
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl.VERTEX_SHADER, vertex));
  gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fragment));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
  return p;
}

const COLORMAP = `
uniform vec3 u_stops[${STOPS.length}];
vec3 colormap(float t) {
  float x = clamp(t, 0.0, 1.0) * float(${STOPS.length - 1});
  int i = min(int(floor(x)), ${STOPS.length - 2});
  return mix(u_stops[i], u_stops[i + 1], x - float(i));
}`;

const sphereProgram = gl && program(`#version 300 es
in vec3 a_position; in float a_radius; in float a_value;
uniform mat4 u_vp; uniform mat4 u_view; uniform float u_scale; uniform vec2 u_range;
out float v_t; out float v_z; out float v_radius;
void main() {
  vec4 clip = u_vp * vec4(a_position, 1.0);
  v_z = (u_view * vec4(a_position, 1.0)).z;
  v_radius = a_radius;
  gl_Position = clip;
  // diameter in pixels: 2 r × (focal length in pixels) / depth
  gl_PointSize = max(2.0 * a_radius * u_scale / clip.w, 1.0);
  float span = u_range.y - u_range.x;
  v_t = span > 0.0 ? (a_value - u_range.x) / span : 0.5;
}`, `#version 300 es
precision highp float;
in float v_t; in float v_z; in float v_radius; out vec4 color;
uniform mat4 u_projection;
${COLORMAP}
void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(p, p);
  if (r2 > 1.0) discard;
  float nz = sqrt(1.0 - r2);
  // lit from the camera: the centre has exactly the colour-bar colour of its value
  color = vec4(colormap(v_t) * (0.3 + 0.7 * nz), 1.0);
  // the depth of the sphere's surface, not of a flat disc: touching spheres show where
  // they meet (the camera looks along -z in view space, so the near surface is at z + r nz)
  float z = v_z + v_radius * nz;
  float ndc = (u_projection[2][2] * z + u_projection[3][2]) / -z;
  gl_FragDepth = 0.5 * ndc + 0.5;
}`);

const wallProgram = gl && program(`#version 300 es
in vec3 a_position; uniform mat4 u_vp; out vec3 v_world;
void main() { v_world = a_position; gl_Position = u_vp * vec4(a_position, 1.0); }`,
`#version 300 es
precision highp float;
in vec3 v_world; uniform vec3 u_eye; out vec4 color;
void main() {
  vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
  float light = 0.55 + 0.45 * abs(dot(n, normalize(u_eye - v_world)));
  color = vec4(vec3(0.72, 0.76, 0.82) * light, 0.28);
}`);

const buffers = gl && {
  position: gl.createBuffer(), radius: gl.createBuffer(), value: gl.createBuffer(),
  wallVertices: gl.createBuffer(), wallTriangles: gl.createBuffer(),
};
const sphereVao = gl && gl.createVertexArray();
const wallVao = gl && gl.createVertexArray();

function attribute(vao, prog, name, buffer, size) {
  gl.bindVertexArray(vao);
  const location = gl.getAttribLocation(prog, name);
  gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
  gl.enableVertexAttribArray(location);
  gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
}
if (gl) {
  attribute(sphereVao, sphereProgram, "a_position", buffers.position, 3);
  attribute(sphereVao, sphereProgram, "a_radius", buffers.radius, 1);
  attribute(sphereVao, sphereProgram, "a_value", buffers.value, 1);
  attribute(wallVao, wallProgram, "a_position", buffers.wallVertices, 3);
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.wallTriangles);
  gl.bindVertexArray(null);
}

// ---- binary frames: uint32 header length, JSON header, float32/uint32 arrays ----
async function binary(url) {
  const reply = await fetch(url);
  if (!reply.ok) throw new Error((await reply.json()).error || reply.statusText);
  const data = await reply.arrayBuffer();
  const length = new DataView(data).getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(data, 4, length)));
  return { header, data, offset: 4 + length };
}

function bounds(points, box) {
  for (let i = 0; i < points.length; i += 3)
    for (let k = 0; k < 3; k++) {
      box[0][k] = Math.min(box[0][k], points[i + k]);
      box[1][k] = Math.max(box[1][k], points[i + k]);
    }
  return box;
}

// The camera looks at the centre of what the first frame holds (particles and walls), from
// azimuth -60°, elevation 25°, z up, far enough that the bounding sphere fits the view.
function frameCamera(box) {
  // nothing to look at yet (a run before its first particle, no walls): a provisional view,
  // framed again on the first frame that holds something
  view.provisional = !isFinite(box[0][0]);
  if (view.provisional) box = [[-1, -1, -1], [1, 1, 1]];
  const target = [0, 1, 2].map((k) => (box[0][k] + box[1][k]) / 2);
  const radius = Math.max(Math.hypot(...[0, 1, 2].map((k) => box[1][k] - box[0][k])) / 2, 1e-9);
  view.camera = { target, distance: 1.15 * radius / Math.sin(FOV / 2), azimuth: -60,
    elevation: 25, radius };
}

function matrices() {
  const c = view.camera, a = c.azimuth * Math.PI / 180, e = c.elevation * Math.PI / 180;
  const eye = [c.target[0] + c.distance * Math.cos(e) * Math.cos(a),
    c.target[1] + c.distance * Math.cos(e) * Math.sin(a),
    c.target[2] + c.distance * Math.sin(e)];
  const near = Math.max(c.distance - 2 * c.radius, c.distance * 1e-3);
  const projection = perspective(FOV, canvas.width / canvas.height, near, c.distance + 2 * c.radius);
  const viewMatrix = lookAt(eye, c.target, [0, 0, 1]);
  return { eye, projection, viewMatrix, viewProjection: multiply(projection, viewMatrix) };
}

function resize() {
  const ratio = window.devicePixelRatio || 1;
  const w = Math.round(canvas.clientWidth * ratio), h = Math.round(canvas.clientHeight * ratio);
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
}

function draw() {
  if (!view.camera) return;
  resize();
  const m = matrices();
  gl.viewport(0, 0, canvas.width, canvas.height);
  gl.clearColor(...BACKGROUND, 1);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  // walls first, translucent, writing no depth: particles are then drawn over them, so a bed
  // inside a hopper or drum stays visible through the machine
  if (view.triangles > 0) {
    gl.useProgram(wallProgram);
    gl.uniformMatrix4fv(gl.getUniformLocation(wallProgram, "u_vp"), false, m.viewProjection);
    gl.uniform3fv(gl.getUniformLocation(wallProgram, "u_eye"), m.eye);
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.disable(gl.DEPTH_TEST);
    gl.depthMask(false);
    gl.bindVertexArray(wallVao);
    gl.drawElements(gl.TRIANGLES, 3 * view.triangles, gl.UNSIGNED_INT, 0);
  }
  gl.disable(gl.BLEND);
  gl.enable(gl.DEPTH_TEST);
  gl.depthMask(true);
  if (view.particles > 0) {
    gl.useProgram(sphereProgram);
    gl.uniformMatrix4fv(gl.getUniformLocation(sphereProgram, "u_vp"), false, m.viewProjection);
    gl.uniformMatrix4fv(gl.getUniformLocation(sphereProgram, "u_view"), false, m.viewMatrix);
    gl.uniformMatrix4fv(gl.getUniformLocation(sphereProgram, "u_projection"), false, m.projection);
    gl.uniform1f(gl.getUniformLocation(sphereProgram, "u_scale"), m.projection[5] * canvas.height / 2);
    gl.uniform2f(gl.getUniformLocation(sphereProgram, "u_range"), view.range[0], view.range[1]);
    gl.uniform3fv(gl.getUniformLocation(sphereProgram, "u_stops"), STOPS.flat().map((x) => x / 255));
    gl.bindVertexArray(sphereVao);
    gl.drawArrays(gl.POINTS, 0, view.particles);
  }
  gl.bindVertexArray(null);
  const pixel = new Uint8Array(4);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel); // waits for the drawing
  const rect = canvas.getBoundingClientRect();
  Object.assign(status.dataset, {
    state: "ready", frame: view.frame, time: view.time, particles: view.particles,
    triangles: view.triangles, wallFrame: view.wallFrame === null ? "" : view.wallFrame,
    field: view.field, range: JSON.stringify(view.range), rangeOver: view.rangeShown,
    rangeWanted: view.rangeOver,
    viewProjection: JSON.stringify(m.viewProjection),
    camera: JSON.stringify({ ...view.camera, eye: m.eye, fov_degrees: FOV * 180 / Math.PI }),
    canvas: JSON.stringify([rect.left, rect.top, rect.width, rect.height]),
    pixelRatio: window.devicePixelRatio || 1,
    maxPointSize: gl.getParameter(gl.ALIASED_POINT_SIZE_RANGE)[1],
  });
  if (!view.firstDrawn) {
    view.firstDrawn = true;
    status.dataset.firstFrameMs = performance.now().toFixed(1); // since the page was requested
  }
  status.textContent = `frame ${view.frame}: ${view.particles} particles, ${view.triangles} wall triangles`;
  drawPlot();
}

async function loadFrame(frame) {
  if (view.loading) { view.queued = frame; return; }
  view.loading = true;
  try {
    const field = encodeURIComponent(view.field);
    const time = view.index.frames[frame];
    const [p, w] = await Promise.all([binary(`/api/particles?frame=${frame}&field=${field}`),
      binary(`/api/walls?time=${time}`)]);
    const n = p.header.count;
    const positions = new Float32Array(p.data, p.offset, 3 * n);
    gl.bindBuffer(gl.ARRAY_BUFFER, buffers.position);
    gl.bufferData(gl.ARRAY_BUFFER, positions, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.ARRAY_BUFFER, buffers.radius);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(p.data, p.offset + 12 * n, n), gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.ARRAY_BUFFER, buffers.value);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(p.data, p.offset + 16 * n, n), gl.DYNAMIC_DRAW);
    const vertices = new Float32Array(w.data, w.offset, 3 * (w.header.vertices || 0));
    if (w.header.triangles > 0) {
      gl.bindBuffer(gl.ARRAY_BUFFER, buffers.wallVertices);
      gl.bufferData(gl.ARRAY_BUFFER, vertices, gl.DYNAMIC_DRAW);
      gl.bindVertexArray(wallVao);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER,
        new Uint32Array(w.data, w.offset + 12 * w.header.vertices, 3 * w.header.triangles), gl.DYNAMIC_DRAW);
      gl.bindVertexArray(null);
    }
    if (!view.camera || view.provisional) {
      const inf = Infinity, box = bounds(positions, [[inf, inf, inf], [-inf, -inf, -inf]]);
      const largest = new Float32Array(p.data, p.offset + 12 * n, n).reduce((a, r) => Math.max(a, r), 0);
      for (let k = 0; k < 3; k++) { box[0][k] -= largest; box[1][k] += largest; } // whole spheres
      frameCamera(bounds(vertices, box));
    }
    Object.assign(view, { frame, particles: n, triangles: w.header.triangles, time: p.header.time,
      wallFrame: w.header.frame, frameRange: [p.header.min, p.header.max], field: p.header.field });
    $("slider").value = frame;
    $("time").textContent = `t = ${p.header.time.toPrecision(4)} s (frame ${frame + 1}/${view.index.frames.length})`;
    showRange();
    draw();
    if (view.rangeOver === "run" && !runRangeCurrent()) loadRunRange();
  } catch (error) {
    fail(String(error.message || error));
  } finally {
    view.loading = false;
  }
  if (view.queued !== null) { const next = view.queued; view.queued = null; loadFrame(next); }
  else if (view.playing) setTimeout(step, 60);
}

// ---- the colour range: the whole run's (default: a speed has one colour in every frame,
// so a settling bed does not look as fast as a falling one) or the frame's own ----
function runRangeCurrent() {
  const r = view.runRange;
  return r !== null && r.field === view.field && r.frames === view.index.frames.length;
}

function showRange() {
  // the whole run's range once the server has it; until then (the first draw of a large
  // run, a field just chosen) the frame's own, and the bar says so
  const run = view.rangeOver === "run" && view.runRange !== null && view.runRange.field === view.field;
  view.range = run ? [view.runRange.min, view.runRange.max] : view.frameRange;
  view.rangeShown = run ? "run" : "frame";
  $("cmin").textContent = view.range[0].toPrecision(3);
  $("cmax").textContent = view.range[1].toPrecision(3);
  const frames = run ? view.runRange.frames : 0;
  $("crange").textContent = run ? `whole run (${frames} frame${frames === 1 ? "" : "s"})` :
    (view.rangeOver === "run" ? "this frame (reading the run…)" : "this frame");
}

async function loadRunRange() {
  const field = view.field, frames = view.index.frames.length;
  if (view.rangeLoading === `${field}/${frames}`) return;
  view.rangeLoading = `${field}/${frames}`;
  try {
    const reply = await fetch(`/api/range?field=${encodeURIComponent(field)}`);
    if (!reply.ok) throw new Error((await reply.json()).error || reply.statusText);
    const range = await reply.json();
    if (range.field !== view.field) return; // another field was chosen meanwhile
    view.runRange = range;
    showRange();
    draw();
  } catch (error) {
    fail(String(error.message || error));
  } finally {
    view.rangeLoading = null;
  }
}

function step() {
  if (!view.playing) return;
  const last = view.index.frames.length - 1;
  if (view.frame >= last && !$("follow").checked) { setPlaying(false); return; }
  if (view.frame < last) loadFrame(view.frame + 1); else setTimeout(step, 500);
}
function setPlaying(on) {
  view.playing = on;
  $("play").textContent = on ? "pause" : "play";
  if (on) step();
}

function colorbar() {
  const c = $("colorbar"), ctx = c.getContext("2d");
  const gradient = ctx.createLinearGradient(0, 0, c.width, 0);
  STOPS.forEach((s, i) => gradient.addColorStop(i / (STOPS.length - 1), `rgb(${s.join(",")})`));
  ctx.fillStyle = gradient;
  ctx.fillRect(0, 0, c.width, c.height);
}

// ---- the time series ----
async function loadSeries() {
  if (!view.index.has_series) return;
  view.series = await (await fetch("/api/series")).json();
  const select = $("column");
  const chosen = select.value;
  const plotted = view.series.columns.filter((c) => c !== "time" && c !== "step");
  if (select.options.length !== plotted.length) {
    select.innerHTML = "";
    for (const name of plotted) select.add(new Option(name + (view.series.units[name] ? ` (${view.series.units[name]})` : ""), name));
    select.value = plotted.includes(chosen) ? chosen :
      (plotted.includes("kinetic_energy") ? "kinetic_energy" : plotted[0] || "");
  }
  drawPlot();
}

function drawPlot() {
  const c = $("plot"), ctx = c.getContext("2d"), s = view.series, name = $("column").value;
  ctx.clearRect(0, 0, c.width, c.height);
  if (!s || !name || !s.data.time) return;
  const x = s.data.time, y = s.data[name], pad = 36;
  const finite = (a) => a.filter((v) => v !== null && isFinite(v));
  const [x0, x1] = [Math.min(...finite(x)), Math.max(...finite(x))];
  let [y0, y1] = [Math.min(...finite(y)), Math.max(...finite(y))];
  if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
  const px = (v) => pad + (v - x0) / ((x1 - x0) || 1) * (c.width - pad - 8);
  const py = (v) => c.height - 20 - (v - y0) / (y1 - y0) * (c.height - 30);
  ctx.strokeStyle = "#888"; ctx.strokeRect(pad, 10, c.width - pad - 8, c.height - 30);
  ctx.fillStyle = "#333"; ctx.font = "10px sans-serif";
  ctx.fillText(y1.toPrecision(3), 2, 14); ctx.fillText(y0.toPrecision(3), 2, c.height - 20);
  ctx.fillText(`${x0.toPrecision(3)} s`, pad, c.height - 6);
  ctx.fillText(`${x1.toPrecision(3)} s`, c.width - 50, c.height - 6);
  ctx.strokeStyle = "#1f5fbf"; ctx.beginPath();
  let pen = false;
  for (let i = 0; i < x.length; i++) {
    if (y[i] === null || x[i] === null) { pen = false; continue; }
    if (pen) ctx.lineTo(px(x[i]), py(y[i])); else ctx.moveTo(px(x[i]), py(y[i]));
    pen = true;
  }
  ctx.stroke();
  ctx.strokeStyle = "#d33"; ctx.beginPath();
  ctx.moveTo(px(view.time), 10); ctx.lineTo(px(view.time), c.height - 20); ctx.stroke();
}

// ---- following a run in progress: re-read the index every 2 s ----
async function refresh() {
  try {
    const index = await (await fetch("/api/index")).json();
    const grew = index.frames.length !== view.index.frames.length;
    view.index = index;
    $("slider").max = Math.max(index.frames.length - 1, 0);
    if (view.frame >= index.frames.length && index.frames.length) {
      loadFrame(index.frames.length - 1); // the run was started again: fewer frames now
    } else if (grew) {
      await loadSeries();
      if ($("follow").checked && !view.playing) loadFrame(index.frames.length - 1);
    }
  } catch (error) { /* the server stopped: keep showing what we have */ }
  setTimeout(refresh, 2000);
}

async function start() {
  if (!gl) { fail("this browser has no WebGL2"); return; }
  colorbar();
  view.index = await (await fetch("/api/index")).json();
  $("folder").textContent = view.index.folder;
  const select = $("field");
  for (const f of view.index.fields) select.add(new Option(f.components > 1 ? `${f.name} (magnitude)` : f.name, f.name));
  const names = view.index.fields.map((f) => f.name);
  view.field = names.includes(view.field) ? view.field : (names.includes("velocity") ? "velocity" : names[0] || "");
  select.value = view.field;
  select.onchange = () => { view.field = select.value; loadFrame(view.frame); };
  $("range").value = view.rangeOver;
  $("range").onchange = () => {
    view.rangeOver = $("range").value;
    showRange();
    draw();
    if (view.rangeOver === "run" && !runRangeCurrent()) loadRunRange();
  };
  $("slider").max = Math.max(view.index.frames.length - 1, 0);
  $("slider").oninput = () => loadFrame(Number($("slider").value));
  $("play").onclick = () => setPlaying(!view.playing);
  $("column").onchange = drawPlot;
  const series = loadSeries(); // meanwhile the first frame loads
  if (!view.index.frames.length) {
    status.dataset.state = "empty";
    status.textContent = "no particle frames yet (waiting for the run)";
    $("follow").checked = true;
  } else {
    const wanted = params.has("frame") ? Number(params.get("frame")) : 0;
    await loadFrame(Math.min(Math.max(wanted, 0), view.index.frames.length - 1));
  }
  await series;
  setTimeout(refresh, 2000);
}

// turning and zooming redraw what is loaded; nothing is fetched
let drag = null;
canvas.addEventListener("pointerdown", (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
canvas.addEventListener("pointerup", () => { drag = null; });
canvas.addEventListener("pointermove", (e) => {
  if (!drag || !view.camera) return;
  view.camera.azimuth -= 0.4 * (e.clientX - drag[0]);
  view.camera.elevation = Math.max(-89, Math.min(89, view.camera.elevation + 0.4 * (e.clientY - drag[1])));
  drag = [e.clientX, e.clientY];
  draw();
});
canvas.addEventListener("wheel", (e) => {
  if (!view.camera) return;
  e.preventDefault();
  view.camera.distance *= Math.exp(0.001 * e.deltaY);
  draw();
}, { passive: false });
window.addEventListener("resize", draw);

start().catch((error) => fail(String(error.message || error)));
