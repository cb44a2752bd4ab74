// sdfray notebook widget (an anywidget ES module; the kernel side is sdfray/notebook/widget.py).
// Each view loads the viewer's own page (index.html + style.css + viewer.js, inlined by the
// kernel into `_page`) into an iframe of its own: the same GLSL library, panel and orbit as
// `sdfray view`, with the viewer's page-wide style and one-page state kept to themselves. The
// viewer's `window.sdfray` API is the bridge: the model's scene, values and camera go in through
// receive / setValue / setCamera; its onChange hook brings slider moves and drags back.
// Renderer "server": the page draws no GL; each state is sent to the kernel ("render"), which
// answers with a JPEG (while dragging) or PNG frame shown over the canvas.

const PLACEHOLDER = '__SDFRAY_HOST__';
const PANEL_WIDTH = 316;          // style.css --panel-width
const PUSH_MS = 100;              // slider moves reach the kernel at most this often
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

function webgl2Available() {
  try {
    return !!document.createElement('canvas').getContext('webgl2');
  } catch (err) {
    return false;
  }
}

function bytesOf(base64) {
  const s = atob(base64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

function render({ model, el }) {
  const t0 = performance.now();
  const want = model.get('renderer');
  const renderer = want === 'server' || (want === 'auto' && !webgl2Available()) ? 'server' : 'webgl';
  const [w, h] = model.get('size');
  const panel = model.get('panel');
  const viewId = Math.random().toString(36).slice(2);
  const options = {
    renderer,
    status: renderer === 'server' ? 'notebook · frames from the kernel' : 'notebook · WebGL2 in this browser',
  };
  const html = model.get('_page').replace(PLACEHOLDER, JSON.stringify(options).replace(/</g, '\\u003c'));
  const url = URL.createObjectURL(new Blob([html], { type: 'text/html' }));
  const frame = document.createElement('iframe');
  frame.className = 'sdfray-widget';
  frame.title = 'sdfray viewer';
  // the panel needs 300 px to be usable; without it the frame is the picture's own size
  frame.style.cssText = `display: block; border: 0; max-width: 100%; width: ${w + (panel ? PANEL_WIDTH : 0)}px; height: ${panel ? Math.max(h, 300) : h}px;`;
  frame.src = `${url}#size=${w}x${h}${panel ? '' : '&panel=0'}`;
  el.replaceChildren(frame);

  // what tests and benchmarks read, on the iframe's window as `sdfrayWidget`
  const info = { renderer, viewId, startedAt: t0, firstFrameMs: null, sharpFrameMs: null, frames: 0, serverFrames: 0, lastServerMs: 0 };
  let api = null;
  let doc = null;
  let loadedVersion = null;
  let pushTimer = 0;
  const server = { busy: false, pending: false, img: null, last: null, watch: 0 };
  let disposed = false;

  function firstFrame(sharp) {   // (ms since render() began: what benchmarks/notebook.py reads)
    if (info.firstFrameMs === null) info.firstFrameMs = performance.now() - t0;
    if (sharp && info.sharpFrameMs === null) info.sharpFrameMs = performance.now() - t0;
  }

  // ---- model -> page ------------------------------------------------------------------------
  function applyModel() {
    if (!api) return;
    const payload = model.get('_payload');
    if (payload && payload.shader && payload.version !== loadedVersion) {
      loadedVersion = payload.version;
      api.receive({ ...payload, type: 'scene' });
    }
    if (!api.state().camera) return;
    const current = api.state().values;
    for (const [path, v] of Object.entries(model.get('_values') || {})) {
      if (path in current && !same(current[path], v)) api.setValue(path, v);
    }
    const cam = model.get('_camera');
    if (cam && cam.position && !same(cam, api.state().camera)) api.setCamera(cam);
  }
  let applyQueued = false;
  function queueApply() {   // several traits change in one message: apply them once
    if (applyQueued) return;
    applyQueued = true;
    queueMicrotask(() => { applyQueued = false; applyModel(); });
  }

  // ---- page -> model ------------------------------------------------------------------------
  function push() {
    if (!api || disposed) return;
    const s = api.state();
    let changed = false;
    if (!same(s.values, model.get('_values'))) { model.set('_values', s.values); changed = true; }
    if (s.camera && !same(s.camera, model.get('_camera'))) { model.set('_camera', s.camera); changed = true; }
    if (changed) model.save_changes();
  }
  function onChange() {
    clearTimeout(pushTimer);
    pushTimer = setTimeout(push, PUSH_MS);
    if (renderer === 'server') requestServerFrame();
  }

  // ---- server-rendered frames ---------------------------------------------------------------
  function requestServerFrame() {
    if (!api || !api.state().camera) return;
    if (server.busy) { server.pending = true; return; }
    server.busy = true;
    server.pending = false;
    const s = api.state();
    model.send({ type: 'render', view: viewId, values: s.values, camera: s.camera, final: !api.interacting });
  }
  // a preview frame was shown while dragging: once the drag ends, ask for the sharp one
  function watchForRest() {
    clearTimeout(server.watch);
    server.watch = setTimeout(() => {
      if (server.busy || server.pending) return;
      if (api.interacting) watchForRest(); else requestServerFrame();
    }, 60);
  }
  function showServerFrame(msg, buffers) {
    const bytes = buffers[0] instanceof DataView ? buffers[0].buffer.slice(buffers[0].byteOffset, buffers[0].byteOffset + buffers[0].byteLength) : buffers[0];
    const blob = new Blob([bytes], { type: `image/${msg.format}` });
    const src = URL.createObjectURL(blob);
    const img = server.img;
    img.onload = () => {
      if (server.last && server.last.src) URL.revokeObjectURL(server.last.src);
      server.last = { ...msg, src, blob };
      info.serverFrames += 1;
      info.frames += 1;
      info.lastServerMs = msg.ms;
      firstFrame(msg.final);
      doc.getElementById('fps').textContent = `kernel: ${msg.ms.toFixed(0)} ms · ${msg.width}×${msg.height} ${msg.format}`;
      server.busy = false;
      if (server.pending) requestServerFrame();
      else if (!msg.final) watchForRest();
    };
    img.onerror = () => {
      server.busy = false;
      doc.getElementById('fps').textContent = `kernel frame unreadable (${msg.format})`;
    };
    img.src = src;
  }
  // the sharp frame of the current state is on screen
  const serverSettled = () => server.last && server.last.final && !server.busy && !server.pending;

  // ---- screenshots for the kernel -------------------------------------------------------------
  // (the kernel waits for the answer, so it cannot render meanwhile: in server-rendered mode
  // without the sharp frame of the current state, the answer is the state, which it renders)
  async function capture(id) {
    try {
      await loaded;
      applyModel();
      if (renderer === 'server') {
        if (serverSettled()) {
          const bytes = await server.last.blob.arrayBuffer();
          model.send({ type: 'captured', id, format: server.last.format }, undefined, [bytes]);
        } else {
          const s = api.state();
          model.send({ type: 'captured', id, view: viewId, state: { values: s.values, camera: s.camera } });
        }
      } else {
        const c = api.capture();
        model.send({ type: 'captured', id, format: 'rgb', width: c.width, height: c.height }, undefined, [bytesOf(c.rgb).buffer]);
      }
    } catch (err) {
      model.send({ type: 'captured', id, error: String(err) });
    }
  }

  const onCapture = () => capture(model.get('_capture'));
  function onCustom(msg, buffers) {
    if (msg.type === 'frame' && msg.view === viewId) showServerFrame(msg, buffers);
    else if (msg.type === 'animated' && msg.view === viewId) api.receive(msg);
    else if (msg.type === 'frame_error' && msg.view === viewId) { server.busy = false; doc.getElementById('fps').textContent = msg.message; }
  }

  // ---- start --------------------------------------------------------------------------------
  let resolveLoaded;
  const loaded = new Promise((r) => { resolveLoaded = r; });
  // (an iframe moved in the DOM loads again: everything below runs again then)
  frame.addEventListener('load', () => {
    const win = frame.contentWindow;
    api = win.sdfray;
    doc = win.document;
    loadedVersion = null;
    win.sdfrayWidget = info;
    if (renderer === 'server') {
      server.img = doc.createElement('img');
      server.img.id = 'server-frame';
      server.img.alt = '';
      // over the canvas, letting the pointer through to it (orbit, pan, zoom stay the viewer's)
      server.img.style.cssText = 'position: absolute; inset: 0; width: 100%; height: 100%; object-fit: contain; pointer-events: none;';
      doc.getElementById('stage').prepend(server.img);
      server.busy = false;
      server.last = null;
    } else {
      api.onFrame = (f) => { info.frames += 1; firstFrame(f.scale === api.state().scale); };
    }
    api.onChange = onChange;
    api.onAsk = (m) => model.send({ ...m, view: viewId });   // Python functions of t
    applyModel();
    model.send({ type: 'ready', renderer });
    resolveLoaded();
  });

  model.on('change:_payload', queueApply);
  model.on('change:_values', queueApply);
  model.on('change:_camera', queueApply);
  model.on('msg:custom', onCustom);
  model.on('change:_capture', onCapture);
  return () => {
    disposed = true;
    clearTimeout(pushTimer);
    clearTimeout(server.watch);
    model.off('change:_payload', queueApply);
    model.off('change:_values', queueApply);
    model.off('change:_camera', queueApply);
    model.off('msg:custom', onCustom);
    model.off('change:_capture', onCapture);
    URL.revokeObjectURL(url);
  };
}

export default { render };
