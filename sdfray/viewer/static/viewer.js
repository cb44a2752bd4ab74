// sdfray viewer: draws the scene's WebGL2 shader (the same GLSL library and uniforms as the
// headless renderer) on a full-screen triangle and builds the controls panel from the scene's
// controls description. One plain ES module, no build step. Served by `sdfray view` (live
// reload over a websocket) or inlined by `sdfray export --html` (no server).

const VERTEX = `#version 300 es
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
`;
const SCALES = [1, 0.5, 0.25];
const $ = (sel) => document.querySelector(sel);

// ---- state ------------------------------------------------------------------------------
const S = {
  payload: null,        // the last good scene payload
  controls: new Map(),  // path -> control description
  defaults: {},         // path -> the scene file's value
  values: {},           // path -> current value (the view mode is the "view" path)
  camera: null,         // {position, target, up, fov}
  cameraDefault: null,
  scale: 1,
  fixedSize: null,      // [w, h] from the hash (size=WxH), else the stage's size
  dragging: false,
  interactUntil: 0,
  error: null,
  hashApplied: false,
};
let P = null;           // {prog, uniforms}
let ws = null;
const embedded = document.getElementById('sdfray-embed');
// Inside a notebook widget (widget.js beside this file) the host page drives the scene
// through `window.sdfray` (receive, setCamera, onChange); with renderer "server" this page
// draws no GL: the host shows the kernel's frames over the canvas.
const hostEl = document.getElementById('sdfray-host');
const host = hostEl ? JSON.parse(hostEl.textContent) : null;
const serverRendered = !!host && host.renderer === 'server';

const canvas = $('#canvas');
const gl = serverRendered ? null : canvas.getContext('webgl2', {
  alpha: false, antialias: false, depth: false, stencil: false, premultipliedAlpha: false,
  preserveDrawingBuffer: false, powerPreference: 'high-performance',
});

// ---- small helpers ----------------------------------------------------------------------
const sub = (a, b) => a.map((x, i) => x - b[i]);
const add = (a, b) => a.map((x, i) => x + b[i]);
const mul = (a, s) => a.map((x) => x * s);
const dot = (a, b) => a.reduce((s, x, i) => s + x * b[i], 0);
const len = (a) => Math.sqrt(dot(a, a));
const norm = (a) => mul(a, 1 / len(a));
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
const clone = (x) => JSON.parse(JSON.stringify(x));

function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const k of kids) if (k) e.append(k);
  return e;
}

// sRGB <-> linear, as sdfray/scene/color.py (colour pickers speak sRGB, the shader linear)
const srgbToLinear = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
function linearToHex(rgb) {
  return '#' + rgb.map((c) => {
    c = clamp(c, 0, 1);
    const s = c <= 0.0031308 ? c * 12.92 : 1.055 * c ** (1 / 2.4) - 0.055;
    return Math.round(s * 255).toString(16).padStart(2, '0');
  }).join('');
}
const hexToLinear = (hex) => [1, 3, 5].map((i) => srgbToLinear(parseInt(hex.slice(i, i + 2), 16) / 255));

function fmt(v, c) {
  if (v === null || v === undefined) return '';
  if (c && c.kind === 'int') return String(Math.round(v));
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(2);
  return String(Number(v.toPrecision(4)));
}

// ---- GL ---------------------------------------------------------------------------------
function compileShader(type, src) {
  const sh = gl.createShader(type);
  gl.shaderSource(sh, src);
  gl.compileShader(sh);
  if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) {
    const logText = gl.getShaderInfoLog(sh) || 'unknown error';
    gl.deleteShader(sh);
    throw new Error(withSourceLines(logText, src));
  }
  return sh;
}

function withSourceLines(logText, src) {
  const lines = src.split('\n');
  const out = [logText.trim()];
  const m = /0:(\d+)/.exec(logText);
  if (m) {
    const n = +m[1];
    for (let i = Math.max(1, n - 2); i <= Math.min(lines.length, n + 2); i++) {
      out.push(`${String(i).padStart(5)}${i === n ? ' > ' : '   '}${lines[i - 1]}`);
    }
  }
  return out.join('\n');
}

function buildProgram(src) {
  api.compiles += 1;
  const vs = compileShader(gl.VERTEX_SHADER, VERTEX);
  const fs = compileShader(gl.FRAGMENT_SHADER, src);
  const prog = gl.createProgram();
  gl.attachShader(prog, vs);
  gl.attachShader(prog, fs);
  gl.linkProgram(prog);
  gl.deleteShader(vs);
  gl.deleteShader(fs);
  if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) {
    const logText = gl.getProgramInfoLog(prog);
    gl.deleteProgram(prog);
    throw new Error(logText || 'link failed');
  }
  const uniforms = {};
  const n = gl.getProgramParameter(prog, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < n; i++) {
    const info = gl.getActiveUniform(prog, i);
    uniforms[info.name.replace(/\[0\]$/, '')] = {
      loc: gl.getUniformLocation(prog, info.name), type: info.type, size: info.size,
    };
  }
  return { prog, uniforms };
}

function setUniform(info, value) {
  const flat = Array.isArray(value) ? value.flat(2) : [value];
  const f = (n) => new Float32Array(flat.slice(0, n * info.size));
  const i = (n) => new Int32Array(flat.slice(0, n * info.size).map((x) => Math.round(+x)));
  switch (info.type) {
    case gl.FLOAT: gl.uniform1fv(info.loc, f(1)); break;
    case gl.FLOAT_VEC2: gl.uniform2fv(info.loc, f(2)); break;
    case gl.FLOAT_VEC3: gl.uniform3fv(info.loc, f(3)); break;
    case gl.FLOAT_VEC4: gl.uniform4fv(info.loc, f(4)); break;
    case gl.INT: case gl.BOOL: gl.uniform1iv(info.loc, i(1)); break;
    case gl.INT_VEC2: gl.uniform2iv(info.loc, i(2)); break;
    case gl.INT_VEC3: gl.uniform3iv(info.loc, i(3)); break;
    case gl.INT_VEC4: gl.uniform4iv(info.loc, i(4)); break;
    case gl.SAMPLER_2D: case gl.INT_SAMPLER_2D: gl.uniform1iv(info.loc, i(1)); break;   // a unit
    default: break;
  }
}

// ---- instance data ------------------------------------------------------------------------
// An instance set's copies are three textures (sdfray/grid.py): data RGBA32F, grid cells
// RGBA32I, candidate lists R32I, on the units the payload names (its u_inst<j>* samplers). The
// payload lists them; their bytes come inline, gzipped, as base64 (export, notebook) or, from
// the server, as one binary websocket frame each right after the payload: a 32-byte header
// ("SDFI", then little-endian uint32 version, set, texture, width, height, format code, byte
// length) and the texels. Frames wait until every texture of the payload's version has arrived.
const INST_FORMATS = {
  rgba32f: { internal: 'RGBA32F', format: 'RGBA', type: 'FLOAT', Array: Float32Array, channels: 4 },
  rgba32i: { internal: 'RGBA32I', format: 'RGBA_INTEGER', type: 'INT', Array: Int32Array, channels: 4 },
  r32i: { internal: 'R32I', format: 'RED_INTEGER', type: 'INT', Array: Int32Array, channels: 1 },
};
const INST_CODES = ['rgba32f', 'rgba32i', 'r32i'];
const FRAME_HEADER = 32;
const I = {
  textures: new Map(),   // "set:texture" -> {tex, unit, digest}: uploaded
  pending: new Map(),    // "set:texture" -> its description: still to arrive
  version: null,         // the payload version the pending textures belong to
};
const instKey = (d) => `${d.set}:${d.texture}`;

// The payload's textures: kept where the bytes are the same (digest), else waited for (or
// decoded, when inline). An error string when this machine's WebGL2 cannot hold them.
function expectInstances(payload) {
  const list = payload.instances || [];
  const maxSize = gl.getParameter(gl.MAX_TEXTURE_SIZE);
  const units = gl.getParameter(gl.MAX_TEXTURE_IMAGE_UNITS);
  for (const d of list) {
    if (!INST_FORMATS[d.format]) return `instance texture ${instKey(d)}: unknown format ${d.format}`;
    if (d.width > maxSize || d.height > maxSize) {
      return `instance set ${d.set} needs a ${d.width}×${d.height} texture; this WebGL2 allows ${maxSize}`;
    }
    if (d.unit >= units) return `instance set ${d.set} needs texture unit ${d.unit}; this WebGL2 has ${units}`;
  }
  I.pending.clear();
  I.version = payload.version;
  const wanted = new Set(list.map(instKey));
  for (const [key, t] of I.textures) if (!wanted.has(key)) { gl.deleteTexture(t.tex); I.textures.delete(key); }
  for (const d of list) {
    const have = I.textures.get(instKey(d));
    if (have && have.digest === d.digest) { have.unit = d.unit; continue; }
    I.pending.set(instKey(d), d);
    if (d.base64) inflateInstance(d);
  }
  return null;
}

// An inline texture: base64 of its gzipped bytes (encoding "gzip"; plain bytes otherwise),
// inflated by the browser's own DecompressionStream; waited for as a server frame is.
async function inflateInstance(d) {
  let bytes = fromBase64(d.base64);
  if (d.encoding === 'gzip') {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
    bytes = new Uint8Array(await new Response(stream).arrayBuffer());
  }
  if (I.pending.get(instKey(d)) !== d) return;   // a newer payload replaced it meanwhile
  if (bytes.byteLength !== d.bytes) {
    console.warn(`sdfray: instance texture ${instKey(d)} does not match the scene's description`);
    return;
  }
  uploadInstance(d, bytes.buffer, 0);
  I.pending.delete(instKey(d));
  if (!I.pending.size) requestRender();
}

function fromBase64(text) {
  const s = atob(text);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

function uploadInstance(d, buffer, offset) {
  const f = INST_FORMATS[d.format];
  const texels = new f.Array(buffer, offset, d.width * d.height * f.channels);
  let t = I.textures.get(instKey(d));
  if (!t) { t = { tex: gl.createTexture() }; I.textures.set(instKey(d), t); }
  gl.activeTexture(gl.TEXTURE0 + d.unit);
  gl.bindTexture(gl.TEXTURE_2D, t.tex);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl[f.internal], d.width, d.height, 0, gl[f.format], gl[f.type], texels);
  // read with texelFetch: no filtering, no mipmaps (integer textures allow no other)
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  gl.activeTexture(gl.TEXTURE0);
  Object.assign(t, { unit: d.unit, digest: d.digest });
  api.instanceUploads += 1;
}

// One binary frame from the server: a texture of the payload just loaded (or a stale one,
// of a version already replaced: ignored).
function onInstanceFrame(buffer) {
  api.binaryFrames += 1;
  if (!gl) return;
  const v = new DataView(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, Math.min(4, buffer.byteLength)));
  if (buffer.byteLength < FRAME_HEADER || magic !== 'SDFI') { console.warn('sdfray: bad binary frame'); return; }
  const [version, set, texture, width, height, code, bytes] = [0, 1, 2, 3, 4, 5, 6].map((i) => v.getUint32(4 + 4 * i, true));
  if (version !== I.version) return;
  const d = I.pending.get(`${set}:${texture}`);
  if (!d) return;
  if (d.width !== width || d.height !== height || d.format !== INST_CODES[code] || d.bytes !== bytes
      || buffer.byteLength !== FRAME_HEADER + bytes) {
    console.warn(`sdfray: instance texture ${set}:${texture} does not match the scene's description`);
    return;
  }
  uploadInstance(d, buffer, FRAME_HEADER);
  I.pending.delete(`${set}:${texture}`);
  if (!I.pending.size) requestRender();
}

function bindInstances() {
  for (const t of I.textures.values()) {
    gl.activeTexture(gl.TEXTURE0 + t.unit);
    gl.bindTexture(gl.TEXTURE_2D, t.tex);
  }
  gl.activeTexture(gl.TEXTURE0);
}

// The uniforms for the current state: the scene's own values, then every control's binding
// (the ops mirror sdfray.codegen.scene_uniforms; see sdfray/viewer/controls.py).
const val = (path) => S.values[path];
function applyBind(u, b, c) {
  const v = val(c.path);
  const put = (x) => { if (b.i === null || b.i === undefined) u[b.u] = x; else u[b.u][b.i] = x; };
  switch (b.op) {
    case 'set': put(v); break;
    case 'vec4': put([...v, b.w]); break;
    case 'product': { const a = val(b.paths[0]); const s = val(b.paths[1]); put(a.map((x) => x * s)); break; }
    case 'fallback': { let x = val(b.paths[0]); if (x === null || x === undefined) x = val(b.paths[1]); put(x); break; }
    case 'bit': u[b.u] = v ? (u[b.u] | b.bit) : (u[b.u] & ~b.bit); break;
    case 'index': u[b.u] = b.options.indexOf(v); break;
    default: throw new Error(`unknown binding ${b.op}`);
  }
}

function computeUniforms(w, h) {
  const u = clone(S.payload.uniforms);
  for (const c of S.controls.values()) for (const b of c.bind) applyBind(u, b, c);
  const cam = S.camera;
  Object.assign(u, {
    u_resolution: [w, h], u_tileOffset: [0, 0], u_tileSize: [w, h],
    u_camPos: cam.position, u_camTarget: cam.target, u_camUp: cam.up, u_fov: cam.fov,
  });
  return u;
}

function bufferSize(scale) {
  if (S.fixedSize) return S.fixedSize.map((x) => Math.max(1, Math.round(x * scale)));
  const r = $('#stage').getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  return [Math.max(1, Math.round(r.width * dpr * scale)), Math.max(1, Math.round(r.height * dpr * scale))];
}

// ---- frames: adaptive resolution, one frame in flight -------------------------------------
// A change (a drag, the wheel, a slider, a key) renders at the largest scale of LADDER, up to
// the chosen scale S.scale, whose frame time fits the budget, so interaction stays at >= 10
// frames/s even on a CPU rasteriser; when nothing changes the next frames refine up to S.scale
// (see nextScale). The GPU draws one frame at a time: input meanwhile only marks the state
// dirty and the next frame draws the newest state, so stale frames never queue up.
const LADDER = [1, 1 / 2, 1 / 4, 1 / 8, 1 / 16];
const FIRST_SCALE = 1 / 4;        // nothing measured yet: a cheap first frame measures the machine
const WHEEL_MS = 250;             // a wheel turn counts as interaction this long
const REFINE_SHARE = 1 / 8;        // the time a preview after a drag may take, of the sharp frame's
const F = {
  budgetMs: 100,                  // an interactive frame's time: 10 frames/s
  times: new Map(),               // scale -> its last frame (as `last`)
  dirty: false,                   // the state changed since the last frame began
  shownScale: 0,                  // the scale of the picture on screen
  scheduled: false,               // a requestAnimationFrame is pending
  inFlight: null,                 // {scale, w, h, t0, sync}: the frame the GPU is drawing
  started: 0,
  finished: 0,
  maxInFlight: 0,
  last: null,                     // {scale, width, height, pixels, ms}: the last finished frame
};

const interacting = () => S.dragging || performance.now() < S.interactUntil;
const targetLadder = () => LADDER.filter((s) => s <= S.scale);

// A frame's time grows with its pixels. The lower of this scale's last time and the last
// frame's, each in proportion to the pixels: one slow frame (the shader's first draw compiles
// it, another program took the CPU) must not keep a scale out for good.
function predictMs(scale) {
  const [w, h] = bufferSize(scale);
  const atScale = (t) => (t ? (t.ms * w * h) / t.pixels : Infinity);
  return Math.min(atScale(F.times.get(scale)), atScale(F.last));
}

function interactiveScale() {
  const ladder = targetLadder();
  if (!F.last) return Math.max(FIRST_SCALE, ladder[ladder.length - 1]);
  return ladder.find((s) => predictMs(s) <= F.budgetMs) ?? ladder[ladder.length - 1];
}

// The scale of the next frame, or 0 when the picture on screen is current and sharp. Idle, a
// coarse picture sharpens first to the largest step that costs at most REFINE_SHARE of the
// chosen scale's frame (a quarter of its size: 1/16 of its time; half its size would delay the
// sharp picture by a quarter), then to the chosen scale.
function nextScale() {
  if (F.dirty) return interactiveScale();
  if (interacting() || F.shownScale >= S.scale) return 0;
  const preview = targetLadder().find((s) => s > F.shownScale && (s / S.scale) ** 2 <= REFINE_SHARE);
  return Math.max(preview ?? S.scale, interactiveScale());
}

function requestRender() {
  F.dirty = true;
  if (api.onChange) api.onChange();
  scheduleFrame();
}

function scheduleFrame() {
  if (!P || I.pending.size || F.scheduled || F.inFlight || !nextScale()) return;
  F.scheduled = true;
  requestAnimationFrame(beginFrame);
}

function beginFrame() {
  F.scheduled = false;
  const scale = P && !F.inFlight && !I.pending.size ? nextScale() : 0;
  if (!scale) return;
  F.dirty = false;
  const frame = submit(scale);
  frame.sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
  gl.flush();
  F.inFlight = frame;
  pollFrame(frame);
}

// A fence's status changes only between tasks: look again shortly.
function pollFrame(frame) {
  if (F.inFlight !== frame) return;   // capture() finished it
  if (gl.getSyncParameter(frame.sync, gl.SYNC_STATUS) !== gl.SIGNALED) { setTimeout(pollFrame, 1, frame); return; }
  finishFrame();
  beginFrame();   // the next one, if any, now: waiting for the display's next frame costs fps
}

// The outlier pass (sdfray/library/outliers.glsl): with aa > 1 in the beauty view the picture
// is drawn into a float texture first (u_aaStage 0), and each round (u_aaStage 1) reads the
// picture so far from u_first, on the last texture unit (the instance sets take theirs from 0
// up), into the other texture, the last round onto the canvas. Without EXT_color_buffer_float
// the picture is drawn once, without the pass.
const floatTargets = !!gl && !!gl.getExtension('EXT_color_buffer_float');
const PICTURES = { w: 0, h: 0, tex: [], fbo: [], unit: gl ? gl.getParameter(gl.MAX_TEXTURE_IMAGE_UNITS) - 1 : 0 };
function pictureTarget(k, w, h) {   // bind picture k's framebuffer, sized w x h
  if (!PICTURES.tex.length) {
    for (let i = 0; i < 2; i++) { PICTURES.tex.push(gl.createTexture()); PICTURES.fbo.push(gl.createFramebuffer()); }
  }
  if (PICTURES.w !== w || PICTURES.h !== h) {
    gl.activeTexture(gl.TEXTURE0 + PICTURES.unit);   // not an instance set's unit
    for (let i = 0; i < 2; i++) {
      gl.bindTexture(gl.TEXTURE_2D, PICTURES.tex[i]);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, w, h, 0, gl.RGBA, gl.FLOAT, null);
      for (const p of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D, p, gl.NEAREST);
      gl.bindTexture(gl.TEXTURE_2D, null);
      gl.bindFramebuffer(gl.FRAMEBUFFER, PICTURES.fbo[i]);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, PICTURES.tex[i], 0);
    }
    gl.activeTexture(gl.TEXTURE0);
    PICTURES.w = w; PICTURES.h = h;
  }
  gl.bindFramebuffer(gl.FRAMEBUFFER, PICTURES.fbo[k]);
}

function submit(scale) {
  const [w, h] = bufferSize(scale);
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  gl.viewport(0, 0, w, h);
  gl.useProgram(P.prog);
  const u = computeUniforms(w, h);
  // the shader skips the rounds where aa_outliers is off (aaOutlierPass)
  const pass = floatTargets && u.u_aa > 1 && u.u_view === 0 && 'u_aaStage' in P.uniforms;
  const rounds = pass ? u.u_aaOutlierRounds : 0;
  u.u_aaStage = 0;
  u.u_first = PICTURES.unit;
  for (const [name, info] of Object.entries(P.uniforms)) if (name in u) setUniform(info, u[name]);
  bindInstances();
  const t0 = performance.now();
  for (let stage = 0; stage <= rounds; stage++) {
    if (stage < rounds) pictureTarget(stage % 2, w, h);
    else gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    // round r reads picture (r - 1) % 2; stage 0 reads none (nor holds the one it writes)
    gl.activeTexture(gl.TEXTURE0 + PICTURES.unit);
    gl.bindTexture(gl.TEXTURE_2D, stage ? PICTURES.tex[(stage + 1) % 2] : null);
    gl.activeTexture(gl.TEXTURE0);
    if (stage === 1) setUniform(P.uniforms.u_aaStage, 1);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }
  F.started += 1;
  F.maxInFlight = Math.max(F.maxInFlight, F.started - F.finished);
  return { scale, w, h, t0, sync: null };
}

function finishFrame() {
  const f = F.inFlight;
  F.inFlight = null;
  if (f.sync) gl.deleteSync(f.sync);
  const ms = performance.now() - f.t0;
  F.last = { scale: f.scale, width: f.w, height: f.h, pixels: f.w * f.h, ms };
  F.times.set(f.scale, F.last);
  F.finished += 1;
  F.shownScale = f.scale;
  showFrameTimes();
  if (api.onFrame) api.onFrame({ ...F.last });
}

// Draw now at the chosen scale and wait for it (capture): the in-flight frame finishes first.
const px1 = new Uint8Array(4);
function drawNow() {
  if (I.pending.size) throw new Error('the instance data is still arriving');
  if (F.inFlight) { gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px1); finishFrame(); }
  F.dirty = false;
  F.inFlight = submit(S.scale);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px1);   // waits for the frame
  const { w, h } = F.inFlight;
  finishFrame();
  return [w, h];
}

const SCALE_NAMES = new Map([[1, '1'], [1 / 2, '½'], [1 / 4, '¼'], [1 / 8, '⅛'], [1 / 16, '1/16']]);
const fmtMs = (ms) => (ms >= 1000 ? `${(ms / 1000).toFixed(1)} s` : `${ms.toFixed(ms < 10 ? 1 : 0)} ms`);
function showFrameTimes() {
  const times = [...F.times].sort((a, b) => a[0] - b[0]).map(([s, t]) => `${SCALE_NAMES.get(s)}: ${fmtMs(t.ms)}`);
  $('#fps').textContent = `${times.join(' · ')} · ${F.last.width}×${F.last.height}`;
}

// ---- scenes and state -------------------------------------------------------------------
function loadScene(payload) {
  let program = null;   // the same shader (only values changed) keeps its program
  try {
    if (gl) program = P && S.payload && S.payload.hash === payload.hash ? P : buildProgram(payload.shader);
  } catch (err) {
    showOverlay('Shader error', `The generated WebGL2 shader failed to compile (a bug in sdfray):\n${err.message}`);
    return;
  }
  if (P && P !== program) {
    gl.deleteProgram(P.prog);
    F.times.clear();   // a new shader: its frame times are still to be measured
    F.last = null;
  }
  P = program;
  const instError = gl ? expectInstances(payload) : null;
  if (instError) {   // nothing to draw: the program without its data would show a wrong picture
    gl.deleteProgram(P.prog);
    P = null;
    showOverlay('Scene too large for this browser', instError);
    return;
  }
  const controls = new Map();
  for (const s of payload.controls.sections) for (const c of s.controls) controls.set(c.path, c);
  const defaults = {};
  for (const [p, c] of controls) defaults[p] = clone(c.value);
  const old = S.payload;
  const values = {};
  for (const [p, v] of Object.entries(defaults)) {
    // keep what the user set unless the file changed that value
    values[p] = old && p in S.values && p in S.defaults && same(S.defaults[p], v) ? S.values[p] : clone(v);
  }
  const camDefault = clone(payload.camera);
  if (!old || !same(S.cameraDefault, camDefault)) S.camera = clone(camDefault);
  Object.assign(S, { payload, controls, defaults, values, cameraDefault: camDefault });
  $('#scene-name').textContent = payload.name;
  if (!embedded && !host) setStatus(payload.watching ? 'live · reloads when the file is saved' : 'live · built-in scene', 'live');
  document.title = `${payload.name} · sdfray view`;
  const keys = (controls.get('view')?.keys || []).filter(Boolean);
  const digits = keys.filter((k) => /\d/.test(k)), letters = keys.filter((k) => !/\d/.test(k));
  if (keys.length) $('#hint-views').textContent = [digits.length ? `${digits[0]}–${digits.at(-1)}` : '',
    ...letters].filter(Boolean).join(' ') + ' view modes';  // "1–0 q w e view modes"
  prepareTime(payload, controls);
  buildPanel(payload.controls);
  buildTransport();
  if (!S.hashApplied) { applyHash(); S.hashApplied = true; }
  hideOverlay();
  api.version = payload.version;
  requestRender();
}

function setValue(path, v, source) {
  if (!S.controls.has(path)) throw new Error(`no control ${path}`);
  S.values[path] = v;
  syncControl(path, source);
  if (path === 'time') applyTime(v);   // every animated value follows the clock
  requestRender();
  writeHashSoon();
}

function sceneValues() {
  const out = {};
  for (const [p, c] of S.controls) if (c.scene !== false) out[p] = clone(S.values[p]);
  return out;
}

// ---- the panel --------------------------------------------------------------------------
const rows = new Map();   // path -> {sync(source)}

function buildPanel(desc) {
  const root = $('#sections');
  const open = {};
  for (const d of root.querySelectorAll('details')) open[d.dataset.section] = d.open;
  root.replaceChildren();
  rows.clear();
  for (const section of desc.sections) {
    if (!section.controls.length) continue;
    const body = el('div', { class: `section-body section-${section.id}` });
    const details = el('details', { class: 'section', 'data-section': section.id,
      open: section.id in open ? open[section.id] : section.open },
    el('summary', { text: section.title }), body);
    let group = null;
    let groupBody = body;
    for (const c of section.controls) {
      if (c.group && c.group !== group) {
        group = c.group;
        groupBody = el('div', { class: 'group' }, el('div', { class: 'group-title', text: group }));
        body.append(groupBody);
      }
      groupBody.append(buildControl(c));
    }
    root.append(details);
  }
}

function sliderPos(c, v) {
  if (!c.log) return v;
  return (1000 * Math.log(v / c.min)) / Math.log(c.max / c.min);
}
function sliderValue(c, pos) {
  if (!c.log) return c.kind === 'int' ? Math.round(pos) : pos;
  const v = c.min * (c.max / c.min) ** (pos / 1000);
  return c.kind === 'int' ? Math.round(v) : Number(v.toPrecision(4));
}
function rangeAttrs(c) {
  return c.log ? { min: 0, max: 1000, step: 1 } : { min: c.min, max: c.max, step: c.step };
}

function numberPair(c, get, set, axis) {
  const range = el('input', { type: 'range', ...rangeAttrs(c), 'aria-label': `${c.label}${axis ? ' ' + axis : ''}`, 'data-axis': axis });
  const num = el('input', { type: 'number', class: 'num', step: 'any', 'aria-label': `${c.label}${axis ? ' ' + axis : ''} value`, 'data-axis': axis });
  range.addEventListener('input', () => set(sliderValue(c, +range.value), 'range'));
  range.addEventListener('pointerdown', () => { S.dragging = true; });
  num.addEventListener('change', () => {
    let v = parseFloat(num.value);
    if (!Number.isFinite(v)) { sync(); return; }
    v = clamp(c.kind === 'int' ? Math.round(v) : v, c.min, c.max);
    set(v, 'number');
  });
  function sync(source) {
    const v = get();
    if (source !== 'range') range.value = String(sliderPos(c, v));
    if (source !== 'number' || +num.value !== v) num.value = fmt(v, c);
  }
  return { range, num, sync };
}

// One term of a toggle's needs: "shading.name" (on), "!shading.name" (off), "shading.aa>1".
const needPath = (term) => term.replace(/^!/, '').split('>')[0];
function needMet(term) {
  const v = S.values[needPath(term)];
  if (term.includes('>')) return +v > +term.split('>')[1];
  return term.startsWith('!') ? !v : !!v;
}

function buildControl(c) {
  const path = c.path;
  const title = [c.help, c.uniform ? `uniform ${c.uniform}` : '', c.scene === false ? '' : path].filter(Boolean).join('\n');
  if (c.kind === 'toggle') {
    const box = el('input', { type: 'checkbox' });
    box.addEventListener('change', () => setValue(path, box.checked, 'input'));
    const row = el('label', { class: 'row toggle', 'data-path': path, title }, box, el('span', { text: c.label }));
    const needs = c.needs || [];
    rows.set(path, { sync: () => {
      box.checked = !!S.values[path];
      // dimmed where flipping it would change nothing (the AA toggles at aa 1, ...)
      const moot = needs.filter((term) => !needMet(term));
      row.classList.toggle('moot', moot.length > 0);
      row.title = moot.length ? `${title}\nno effect unless ${moot.join(', ')}` : title;
    } });
    rows.get(path).sync();
    return row;
  }
  if (c.kind === 'select') {
    const sel = el('select', { 'aria-label': c.label });
    c.options.forEach((o, i) => sel.append(el('option', { value: o, text: `${c.keys && c.keys[i] ? c.keys[i] + '  ' : ''}${c.labels ? c.labels[i] : o}` })));
    sel.addEventListener('change', () => {
      // a preset sets every value it names; their controls follow
      if (c.presets) for (const [p, v] of Object.entries(c.presets[sel.value])) if (S.controls.has(p)) setValue(p, v, 'preset');
      setValue(path, sel.value, 'input');
    });
    const row = el('div', { class: 'row select', 'data-path': path, title }, el('label', { text: c.label }), sel);
    rows.set(path, { sync: () => { sel.value = S.values[path]; } });
    rows.get(path).sync();
    return row;
  }
  if (c.kind === 'color') {
    const pick = el('input', { type: 'color', 'aria-label': c.label });
    const hex = el('span', { class: 'hex' });
    pick.addEventListener('input', () => setValue(path, hexToLinear(pick.value), 'input'));
    const row = el('div', { class: 'row color', 'data-path': path, title }, el('label', { text: c.label }), pick, hex);
    rows.set(path, { sync: () => { const h = linearToHex(S.values[path]); pick.value = h; hex.textContent = h; } });
    rows.get(path).sync();
    return row;
  }
  if (c.kind === 'vec3') {
    const row = el('div', { class: 'row vec3', 'data-path': path, title }, el('label', { class: 'vec-label', text: c.label }));
    const pairs = ['x', 'y', 'z'].map((axis, k) => {
      const pair = numberPair(c, () => S.values[path][k], (v, source) => {
        const next = S.values[path].slice();
        next[k] = v;
        setValue(path, next, source);
      }, axis);
      row.append(el('div', { class: `axis axis-${axis}` }, el('span', { class: 'axis-name', text: axis }), pair.range, pair.num));
      return pair;
    });
    rows.set(path, { sync: (source) => pairs.forEach((p) => p.sync(source)) });
    rows.get(path).sync();
    return row;
  }
  // range / int, maybe nullable (a light's shadow k that follows shading.shadow_k)
  const effective = () => {
    const v = S.values[path];
    return v === null || v === undefined ? S.values[c.fallback] : v;
  };
  const pair = numberPair(c, effective, (v, source) => setValue(path, v, source));
  let auto = null;
  let label = el('label', { text: c.label });
  if (c.nullable) {   // "auto": follow the shared value (a light's k -> shading.shadow_k)
    auto = el('button', { type: 'button', class: 'auto', title: `follow ${c.fallback}`, text: 'auto' });
    auto.addEventListener('click', () => setValue(path, null, 'input'));
    label = el('div', { class: 'label-cell' }, label, auto);
  }
  const row = el('div', { class: 'row range', 'data-path': path, title }, label, pair.range, pair.num);
  rows.set(path, { sync: (source) => {
    pair.sync(source);
    if (auto) auto.classList.toggle('on', S.values[path] === null || S.values[path] === undefined);
  } });
  rows.get(path).sync();
  return row;
}

function syncControl(path, source) {
  rows.get(path)?.sync(source);
  // light k sliders showing the shared value follow it
  for (const [p, c] of S.controls) if (c.fallback === path) rows.get(p)?.sync();
  // toggles that need other settings dim or light up with them
  for (const [p, c] of S.controls) if (c.needs?.some((t) => needPath(t) === path)) rows.get(p)?.sync();
}

function syncAll() { for (const p of S.controls.keys()) rows.get(p)?.sync(); syncScale(); }

function syncScale() {
  for (const b of document.querySelectorAll('#scale button')) b.classList.toggle('on', +b.dataset.scale === S.scale);
}

// ---- overlay and status -----------------------------------------------------------------
function showOverlay(title, text) {
  S.error = text;
  api.error = text;
  $('#overlay-title').textContent = title;
  $('#overlay-text').textContent = text;
  $('#overlay').hidden = false;
}
function hideOverlay() {
  S.error = null;
  api.error = null;
  $('#overlay').hidden = true;
}
function setStatus(text, kind) {
  const s = $('#status');
  s.textContent = text;
  s.className = `status ${kind || ''}`;
}
function setSaveStatus(text, kind) {
  const s = $('#save-status');
  s.textContent = text;
  s.className = `save-status ${kind || ''}`;
}

// ---- camera -----------------------------------------------------------------------------
function orbit(dx, dy) {
  const c = S.camera;
  const off = sub(c.position, c.target);
  const r = len(off);
  let yaw = Math.atan2(off[0], off[2]);
  let pitch = Math.asin(clamp(off[1] / r, -1, 1));
  yaw -= dx * 0.008;
  pitch = clamp(pitch + dy * 0.008, -1.55, 1.55);
  c.position = add(c.target, [r * Math.cos(pitch) * Math.sin(yaw), r * Math.sin(pitch), r * Math.cos(pitch) * Math.cos(yaw)]);
}
function pan(dx, dy) {
  const c = S.camera;
  const fwd = norm(sub(c.target, c.position));
  const right = norm(cross(fwd, c.up));
  const up = cross(right, fwd);
  const r = len(sub(c.position, c.target));
  const k = (2 * r * Math.tan((c.fov * Math.PI) / 360)) / Math.max(1, canvas.clientHeight);
  const d = add(mul(right, -dx * k), mul(up, dy * k));
  c.position = add(c.position, d);
  c.target = add(c.target, d);
}
function zoom(delta) {
  const c = S.camera;
  const off = sub(c.position, c.target);
  const r = len(off);
  const nr = clamp(r * Math.exp(delta * 0.0015), 0.05, 1e4);
  c.position = add(c.target, mul(off, nr / r));
}
function resetCamera() {
  if (!S.cameraDefault) return;
  S.camera = clone(S.cameraDefault);
  requestRender();
  writeHashSoon();
}

let drag = null;
canvas.addEventListener('pointerdown', (e) => {
  if (!S.camera) return;
  canvas.setPointerCapture(e.pointerId);
  canvas.focus();
  drag = { x: e.clientX, y: e.clientY, mode: e.button === 2 || e.button === 1 || e.shiftKey ? 'pan' : 'orbit' };
  S.dragging = true;
});
canvas.addEventListener('pointermove', (e) => {
  if (!drag) return;
  const dx = e.clientX - drag.x;
  const dy = e.clientY - drag.y;
  drag.x = e.clientX;
  drag.y = e.clientY;
  if (drag.mode === 'pan') pan(dx, dy); else orbit(dx, dy);
  requestRender();
});
// a slider or the picture being dragged renders at an interactive scale until the pointer
// lets go; then the picture refines (the state itself did not change)
const endSliderDrag = () => { if (S.dragging && !drag) { S.dragging = false; scheduleFrame(); } };
window.addEventListener('pointerup', endSliderDrag);
window.addEventListener('pointercancel', endSliderDrag);
const endDrag = () => {
  if (!drag) return;
  drag = null;
  S.dragging = false;
  scheduleFrame();
  writeHashSoon();
};
canvas.addEventListener('pointerup', endDrag);
canvas.addEventListener('pointercancel', endDrag);
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('dblclick', resetCamera);
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  if (!S.camera) return;
  zoom(e.deltaMode === 1 ? e.deltaY * 33 : e.deltaY);
  S.interactUntil = performance.now() + WHEEL_MS;
  setTimeout(scheduleFrame, WHEEL_MS + 1);   // refine once the wheel rests
  requestRender();
  writeHashSoon();
}, { passive: false });

document.addEventListener('keydown', (e) => {
  const t = e.target;   // digits typed into a number box or a list are theirs; after a slider not
  const typing = t && (t.tagName === 'SELECT' || t.tagName === 'TEXTAREA'
    || (t.tagName === 'INPUT' && !['range', 'checkbox', 'color', 'button'].includes(t.type)));
  if (typing) return;
  if (e.ctrlKey || e.metaKey || e.altKey || !S.payload) return;
  const view = S.controls.get('view');   // its keys come with the panel: one per view mode
  const i = view && view.keys ? view.keys.indexOf(e.key.toLowerCase()) : -1;
  if (e.key.length === 1 && i >= 0) setValue('view', view.options[i], 'key');
});

// ---- the URL hash: a shareable link to this state ----------------------------------------
function encodeValue(v) {
  if (v === null) return 'auto';
  if (typeof v === 'boolean') return v ? '1' : '0';
  if (Array.isArray(v)) return v.join(',');
  return String(v);
}
function decodeValue(c, text) {
  if (c.kind === 'toggle') return text === '1' || text === 'true';
  if (c.kind === 'select') return c.options.includes(text) ? text : undefined;
  if (text === 'auto' && c.nullable) return null;
  const nums = text.split(',').map(Number);
  if (!nums.every(Number.isFinite)) return undefined;
  if (Array.isArray(c.value)) return nums.length === c.value.length ? nums : undefined;
  return nums.length === 1 ? nums[0] : undefined;
}

function readHashBasics() {
  const p = new URLSearchParams(location.hash.slice(1));
  const size = /^(\d+)x(\d+)$/.exec(p.get('size') || '');
  S.fixedSize = size ? [clamp(+size[1], 1, 8192), clamp(+size[2], 1, 8192)] : null;
  document.body.classList.toggle('fixed-size', !!S.fixedSize);
  const scale = +p.get('scale');
  if (SCALES.includes(scale)) S.scale = scale;
  if (p.get('panel') === '0') document.body.classList.add('no-panel');
  syncScale();
  return p;
}

function applyHash() {
  const p = readHashBasics();
  for (const [key, text] of p) {
    const c = S.controls.get(key);
    if (!c) continue;
    const v = decodeValue(c, text);
    if (v !== undefined) S.values[key] = v;
  }
  const cam = (p.get('cam') || '').split(',').map(Number);
  if (cam.length === 6 && cam.every(Number.isFinite) && S.camera) {
    S.camera.position = cam.slice(0, 3);
    S.camera.target = cam.slice(3, 6);
  }
  const fov = +p.get('fov');
  if (fov > 0 && fov < 180 && S.camera) S.camera.fov = fov;
  syncAll();
}

let hashTimer = 0;
function writeHashSoon() { clearTimeout(hashTimer); hashTimer = setTimeout(writeHash, 150); }
function writeHash() {
  if (!S.payload) return;
  const p = new URLSearchParams();
  if (S.fixedSize) p.set('size', S.fixedSize.join('x'));
  if (S.scale !== 1) p.set('scale', String(S.scale));
  if (document.body.classList.contains('no-panel')) p.set('panel', '0');
  for (const [path, v] of Object.entries(S.values)) if (!same(v, S.defaults[path])) p.set(path, encodeValue(v));
  const c = S.camera;
  const d = S.cameraDefault;
  if (!same(c.position, d.position) || !same(c.target, d.target)) p.set('cam', [...c.position, ...c.target].join(','));
  if (c.fov !== d.fov) p.set('fov', String(c.fov));
  const text = p.toString();
  if (location.hash.slice(1) !== text) history.replaceState(null, '', text ? `#${text}` : location.pathname + location.search);
}
window.addEventListener('hashchange', () => { applyHash(); requestRender(); });

// ---- toolbar ----------------------------------------------------------------------------
for (const b of document.querySelectorAll('#scale button')) {
  b.addEventListener('click', () => { S.scale = +b.dataset.scale; syncScale(); requestRender(); writeHashSoon(); });
}
$('#reset-camera').addEventListener('click', resetCamera);
$('#save').addEventListener('click', save);
$('#download-mesh').addEventListener('click', () => downloadMesh('stl', api.meshResolution));
if (embedded || host) $('#download-mesh').hidden = true;   // meshes are made by the server

// the shape with the current values as a closed mesh, made by the server (POST /api/mesh)
async function downloadMesh(format = 'stl', resolution = 256) {
  if (!S.payload) return;
  const { type, ...state } = saveMessage();
  setSaveStatus(`meshing at ${resolution}³…`);
  try {
    const r = await fetch('/api/mesh', { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                        body: JSON.stringify({ ...state, format, resolution }) });
    if (!r.ok) {
      const m = await r.json().catch(() => ({ message: `mesh failed (HTTP ${r.status})` }));
      setSaveStatus(m.message, 'bad');
      return;
    }
    const name = (/filename="([^"]+)"/.exec(r.headers.get('Content-Disposition') || '') || [])[1] || `mesh.${format}`;
    const a = el('a', { href: URL.createObjectURL(await r.blob()), download: name });
    a.click();
    api.meshes += 1;
    setSaveStatus(`downloaded ${name} (${r.headers.get('X-Sdfray-Mesh') || ''})`, 'ok');
  } catch (err) {
    setSaveStatus(`mesh failed: ${err}`, 'bad');
  }
}

function saveMessage() {
  return { type: 'save', values: sceneValues(), camera: clone(S.camera), view: S.values.view };
}

function save() {
  if (!S.payload) return;
  const msg = saveMessage();
  if (embedded || host) {          // no server: download the same file
    const doc = { schema: 'sdfray.view', version: 1, scene: S.payload.name, view: msg.view, camera: msg.camera, values: msg.values };
    const blob = new Blob([JSON.stringify(doc, null, 2) + '\n'], { type: 'application/json' });
    const a = el('a', { href: URL.createObjectURL(blob), download: `${S.payload.name.replace(/\.[^.]*$/, '')}.view.json` });
    a.click();
    setSaveStatus(`downloaded ${a.download}`, 'ok');
    return;
  }
  if (!ws || ws.readyState !== WebSocket.OPEN) { setSaveStatus('not connected: cannot save', 'bad'); return; }
  setSaveStatus('saving…');
  ws.send(JSON.stringify(msg));
}

// ---- time: play, pause, scrub and loop ---------------------------------------------------
// The payload's animation lists each animated setting path with the description of its
// animation (sdfray/scene/animation.py: keyframes, orbits, vectors of them), evaluated here
// with the same formulas; a Python function of t has none, and its values come from the
// server ({"type": "time"} -> {"type": "animated"}). The "time" control is the scrubber.
const EASES = {
  linear: (x) => x,
  smooth: (x) => x * x * (3 - 2 * x),
  ease_in: (x) => x * x,
  ease_out: (x) => x * (2 - x),
  step: (x) => (x >= 1 ? 1 : 0),
};
const T = { playing: false, loop: true, start: 0, from: 0, asked: null, waiting: false, next: null };

function evalAnim(a, t) {
  switch (a.kind) {
    case 'keyframes': {
      const d = a.times[a.times.length - 1];
      if (a.loop && d > 0) t = ((t % d) + d) % d;   // floored, as Python's %
      const vec = Array.isArray(a.values[0]);
      const at = (i) => (vec ? a.values[i] : [a.values[i]]);
      const acc = [...at(0)];
      for (let i = 0; i + 1 < a.times.length; i++) {
        const x = EASES[a.ease](clamp((t - a.times[i]) / (a.times[i + 1] - a.times[i]), 0, 1));
        const va = at(i), vb = at(i + 1);
        for (let k = 0; k < acc.length; k++) acc[k] += (vb[k] - va[k]) * x;
      }
      return vec ? acc : acc[0];
    }
    case 'orbit': {
      const ang = a.start + a.rate * t;
      return [a.center[0] + a.radius * Math.sin(ang), a.center[1] + a.height,
        a.center[2] + a.radius * Math.cos(ang)];
    }
    case 'vector': return a.items.map((x) => (typeof x === 'number' ? x : evalAnim(x, t)));
    default: throw new Error(`unknown animation ${a.kind}`);
  }
}

function putAnimated(path, v) {
  if (path.startsWith('camera.')) { S.camera[path.slice('camera.'.length)] = v; return; }
  if (!S.controls.has(path)) return;
  S.values[path] = v;
  syncControl(path, 'time');
}

function applyTime(t) {
  const A = S.payload && S.payload.animation;
  if (!A) return;
  for (const tr of A.tracks) if (tr.anim) putAnimated(tr.path, evalAnim(tr.anim, t));
  if (A.tracks.some((tr) => !tr.anim)) askValues(t);
}

function askValues(t) {   // one request in flight; the newest time waits for its answer
  if (host ? !api.onAsk : !ws || ws.readyState !== WebSocket.OPEN) return;   // host: the kernel
  if (T.waiting) { T.next = t; return; }
  T.waiting = true;
  T.asked = t;
  if (host) api.onAsk({ type: 'time', t }); else ws.send(JSON.stringify({ type: 'time', t }));
}

function onAnimated(m) {
  T.waiting = false;
  if (m.error) setStatus(m.error, 'bad');
  for (const [path, v] of Object.entries(m.values || {})) putAnimated(path, v);
  requestRender();
  if (T.next !== null) { const t = T.next; T.next = null; askValues(t); }
}

function timeLength() {
  const A = S.payload && S.payload.animation;
  return (A && A.duration) || S.controls.get('time')?.max || 10;
}

function tick(now) {
  if (!T.playing) return;
  let t = T.from + (now - T.start) / 1000;
  const d = timeLength();
  if (t >= d) {
    if (T.loop) t %= d;
    else { t = d; T.playing = false; syncTransport(); }
  }
  setValue('time', t, 'play');
  if (T.playing) requestAnimationFrame(tick);
}

function play(on) {
  T.playing = on;
  if (on) {
    T.from = S.values.time >= timeLength() ? 0 : S.values.time;
    T.start = performance.now();
    requestAnimationFrame(tick);
  }
  syncTransport();
}

function syncTransport() {
  const b = $('#time-play');
  if (b) b.textContent = T.playing ? 'pause' : 'play';
}

// before the panel is built: the scrubber spans the animation's length
function prepareTime(payload, controls) {
  const c = controls.get('time');
  const d = payload.animation && payload.animation.duration;
  if (c && d) { c.min = 0; c.max = d; }
}

// after: play/pause and loop in the Time section, open when the scene moves
function buildTransport() {
  const body = document.querySelector('.section-time');
  const A = S.payload.animation;
  if (!body || !A) return;
  const moving = A.tracks.length > 0;
  if (moving) body.closest('details').open = true;
  const playBtn = el('button', { id: 'time-play', type: 'button', text: 'play' });
  playBtn.addEventListener('click', () => play(!T.playing));
  const loop = el('input', { id: 'time-loop', type: 'checkbox' });
  loop.checked = T.loop;
  loop.addEventListener('change', () => { T.loop = loop.checked; });
  const streamed = A.tracks.filter((tr) => !tr.anim).map((tr) => tr.path);
  const note = streamed.length ? `${streamed.join(', ')}: Python functions of t${embedded ? ' (need sdfray view: they stay still here)' : ', from the server'}` : '';
  body.append(el('div', { class: 'row transport' }, playBtn,
    el('label', { text: ' loop ' }, loop),
    el('span', { class: 'group-title', text: moving ? `${A.tracks.length} animated` : 'nothing animated' })));
  if (note) body.append(el('div', { class: 'group-title', text: note }));
  syncTransport();
}

// ---- the server connection ----------------------------------------------------------------
function onMessage(m) {
  switch (m.type) {
    case 'scene': loadScene(m); break;
    case 'error': showOverlay('Scene error', m.message); break;
    case 'ok': if (S.error) hideOverlay(); break;
    case 'animated': onAnimated(m); break;
    case 'saved': api.saved += 1; setSaveStatus(`saved ${m.name}`, 'ok'); break;
    case 'save_failed': case 'rejected': setSaveStatus(m.message, 'bad'); break;
    default: break;
  }
}

let backoff = 250;
function connect() {
  const proto = location.protocol === 'https:' ? 'wss' : 'ws';
  ws = new WebSocket(`${proto}://${location.host}/ws`);
  ws.binaryType = 'arraybuffer';   // instance textures (onInstanceFrame)
  ws.addEventListener('open', () => { backoff = 250; setStatus('live', 'live'); });
  ws.addEventListener('message', (ev) => { try { if (ev.data instanceof ArrayBuffer) onInstanceFrame(ev.data); else onMessage(JSON.parse(ev.data)); } catch (err) { console.warn('sdfray: bad message', err); } });
  ws.addEventListener('close', () => {
    setStatus('disconnected · retrying', 'bad');
    setTimeout(connect, backoff);
    backoff = Math.min(backoff * 2, 5000);
  });
}

// ---- test and scripting hooks -------------------------------------------------------------
function toBase64(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

const api = {
  webgl2: !!gl,
  outlierPass: floatTargets,   // whether the outlier pass can run here (float targets)
  version: 0,
  saved: 0,
  meshes: 0,        // meshes downloaded (the "mesh" button, or api.downloadMesh)
  meshResolution: 256,   // the button's voxels across the shape (the server allows 8..512)
  error: null,
  get frames() { return F.finished; },
  get lastFrameMs() { return F.last ? F.last.ms : 0; },
  // the last finished frame {scale, width, height, pixels, ms}; idle: nothing more to draw
  get lastFrame() { return F.last && { ...F.last }; },
  get idle() { return !F.inFlight && !F.scheduled && !nextScale(); },
  get interacting() { return interacting(); },   // a drag, a slider held, a wheel turning
  onFrame: null,   // called with each finished frame's {scale, width, height, pixels, ms}
  get framesStarted() { return F.started; },
  get maxFramesInFlight() { return F.maxInFlight; },
  // the interactive frame time (tests set 0: every interactive frame at the smallest scale)
  get frameBudgetMs() { return F.budgetMs; },
  set frameBudgetMs(ms) { F.budgetMs = ms; },
  state: () => ({ values: clone(S.values), camera: clone(S.camera), scale: S.scale, view: S.values.view }),
  saveMessage,
  downloadMesh,
  setValue: (path, v) => setValue(path, v, 'api'),
  binaryFrames: 0,  // binary websocket frames received (instance textures)
  instanceUploads: 0,   // instance textures uploaded to the GPU
  get instancesPending() { return I.pending.size; },
  compiles: 0,      // shaders built (a scene whose shader is unchanged keeps its program)
  host,             // the notebook widget's options, else null
  receive: (m) => onMessage(m),   // a server message ({type: 'scene', ...}) from the host
  onChange: null,   // called on every change of the state (a drag, a slider, setValue, ...)
  onAsk: null,      // host: takes what the page would ask the server ({type: 'time', t})
  setCamera(cam) {  // any of position, target, up, fov
    S.camera = { ...S.camera, ...clone(cam) };
    requestRender();
    writeHashSoon();
  },
  // back to the scene file's values and camera (tests; the hash follows)
  reset() {
    S.values = clone(S.defaults);
    S.camera = clone(S.cameraDefault);
    syncAll();
    writeHash();
    requestRender();
  },
  uniforms: () => computeUniforms(...bufferSize(S.scale)),   // at the chosen scale
  // Draw now at the chosen scale, wait for it and read every pixel back (gl.readPixels), rows
  // flipped so row 0 is the top, as sdfray's images: {width, height, rgb: base64}.
  capture() {
    const [w, h] = drawNow();
    const rgba = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
    const rgb = new Uint8Array(w * h * 3);
    for (let y = 0; y < h; y++) {
      const src = (h - 1 - y) * w * 4;
      const dst = y * w * 3;
      for (let x = 0; x < w; x++) {
        rgb[dst + 3 * x] = rgba[src + 4 * x];
        rgb[dst + 3 * x + 1] = rgba[src + 4 * x + 1];
        rgb[dst + 3 * x + 2] = rgba[src + 4 * x + 2];
      }
    }
    return { width: w, height: h, rgb: toBase64(rgb) };
  },
};
window.sdfray = api;

// ---- start ------------------------------------------------------------------------------
readHashBasics();
new ResizeObserver(() => requestRender()).observe($('#stage'));
if (!gl && !serverRendered) {
  showOverlay('No WebGL2', 'This browser gave no WebGL2 context, which the viewer needs.');
  setStatus('no WebGL2', 'bad');
} else if (embedded) {
  setStatus('exported · no server', 'live');
  onMessage(JSON.parse(embedded.textContent));
} else if (host) {
  setStatus(host.status || 'notebook', 'live');
} else {
  connect();
}
