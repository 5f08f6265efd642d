'use strict';
// The page of `voxstore serve`: frames over the WebSocket /api/ws (docs/serve_api.md), the rest
// through the JSON API. Every change of the view sends the newest request; the server drops the
// frames it supersedes. While the mouse drags, frames are rendered at half size, then at full size.

const $ = (id) => document.getElementById(id);
const view = {
  stores: [], store: null, t: 0, phi: 60, theta: 30, distance: 1, center: [0, 0, 0],
  mode: 'iso', iso: 128, tf: 'custom', points: [], box: null, size: 512, k: 22,
  histogram: null, dragging: false, seq: 0, shown: 0, frameTimes: [],
};
let socket = null, sendScheduled = false, settleTimer = 0, playTimer = 0;
const kMaxOpacity = 0.25;  // per voxel, at the top of the editor

async function api(path, options) {
  const response = await fetch(path, options);
  if (!response.ok) {
    let message = response.statusText;
    try { message = (await response.json()).error; } catch (e) { /* not JSON */ }
    throw new Error(message);
  }
  return response;
}

function showError(message) { $('stats').innerHTML = '<span class="error"></span>'; $('stats').firstChild.textContent = message; }

function camera(size) {
  const d = view.store.dims;
  const radius = 0.5 * Math.hypot(d[0] - 1, d[1] - 1, d[2] - 1);
  const distance = view.distance * radius / Math.sin(15 * Math.PI / 180);
  const p = view.phi * Math.PI / 180, t = view.theta * Math.PI / 180;
  const dir = [Math.sin(p) * Math.cos(t), Math.sin(p) * Math.sin(t), Math.cos(p)];
  return {
    eye: view.center.map((c, i) => c + distance * dir[i]), center: view.center,
    up: Math.abs(dir[2]) > 0.999 ? [0, 1, 0] : [0, 0, 1], fovy_deg: 30, width: size, height: size,
  };
}

function transferFunction() {
  if (view.tf === 'custom-2d') {
    const b = view.box;
    return { type: '2d', widgets: [{ kind: 'box', value: [...b.v].sort((x, y) => x - y),
      gradient: [...b.g].sort((x, y) => x - y), color: b.color, opacity: b.opacity }] };
  }
  if (view.tf !== 'custom') return view.tf;
  const points = [...view.points].sort((a, b) => a.v - b.v);
  return { type: '1d', points: points.map((p) => [p.v, ...p.color, p.a * kMaxOpacity]) };
}

function renderRequest(size, format) {
  const r = { store: view.store.name, timestep: view.t, camera: camera(size), mode: view.mode, k: view.k, format };
  if (view.mode === 'iso') r.iso = view.iso; else r.tf = transferFunction();
  return r;
}

// Coalesces changes into one request per animation frame.
function requestFrame() {
  if (sendScheduled || !view.store) return;
  sendScheduled = true;
  requestAnimationFrame(() => {
    sendScheduled = false;
    if (!socket || socket.readyState !== WebSocket.OPEN) return;
    const size = view.dragging ? Math.max(128, view.size >> 1) : view.size;
    const message = renderRequest(size, 'auto');
    message.seq = ++view.seq;
    socket.send(JSON.stringify(message));
  });
  updateLinks();
}

function connect() {
  socket = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/api/ws');
  socket.binaryType = 'arraybuffer';
  socket.onopen = requestFrame;
  socket.onclose = () => { showError('disconnected; retrying…'); setTimeout(connect, 1000); };
  socket.onmessage = async (event) => {
    if (typeof event.data === 'string') { showError(JSON.parse(event.data).error); return; }
    const bytes = new DataView(event.data);
    const n = bytes.getUint32(0, true);
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(event.data, 4, n)));
    if (header.seq < view.shown) return;
    view.shown = header.seq;
    const image = await createImageBitmap(new Blob([new Uint8Array(event.data, 4 + n)], { type: header.content_type }));
    const canvas = $('frame');
    canvas.getContext('2d').drawImage(image, 0, 0, canvas.width, canvas.height);
    canvas.dataset.frames = String(Number(canvas.dataset.frames || 0) + 1);
    showStats(header.stats);
  };
}

function showStats(s) {
  const now = performance.now();
  view.frameTimes = view.frameTimes.filter((t) => now - t < 1000).concat(now);
  const ms = (x) => (1000 * (x || 0)).toFixed(1);
  $('stats').textContent =
    `${s.mode} ${s.width}x${s.height}  k=${s.k}  blocks ${s.block_size}^3  ${view.frameTimes.length} fps\n` +
    `phase I ${ms(s.seconds.phase1)} ms  phase II ${ms(s.seconds.phase2)} ms  total ${ms(s.seconds.total)} ms\n` +
    `queue ${ms(s.seconds.queue)} ms  encode ${ms(s.seconds.encode)} ms  (${s.format})\n` +
    `rays ${s.rays}  cache ${s.cache.hits} hits / ${s.cache.misses} misses`;
}

function stepPath() { return `/api/stores/${encodeURIComponent(view.store.name)}/steps/${view.t}`; }

function updateLinks() {
  if (!view.store) return;
  $('mesh').href = `${stepPath()}/query?iso=${view.iso}`;
  $('mesh').download = `${view.store.name}_t${view.t}_iso${view.iso}.ply`;
}

async function saveImage(format) {
  try {
    const r = await api(`${stepPath()}/render`, { method: 'POST', body: JSON.stringify(renderRequest(view.size, format)) });
    const link = document.createElement('a');
    link.href = URL.createObjectURL(await r.blob());
    link.download = `${view.store.name}_t${view.t}.${format}`;
    link.click();
  } catch (e) { showError(e.message); }
}

// The histogram (log counts), the isovalue or the transfer function's points over it.
function drawHistogram() {
  const canvas = $('histogram'), g = canvas.getContext('2d'), h = view.histogram;
  g.clearRect(0, 0, canvas.width, canvas.height);
  if (!h) return;
  const peak = Math.log1p(Math.max(...h.counts));
  g.fillStyle = '#567';
  h.counts.forEach((c, i) => {
    const height = canvas.height * Math.log1p(c) / peak;
    g.fillRect(i * canvas.width / h.counts.length, canvas.height - height, Math.max(1, canvas.width / h.counts.length), height);
  });
  if (view.mode === 'iso') {
    g.strokeStyle = '#fc4';
    const x = toX(view.iso);
    g.beginPath(); g.moveTo(x, 0); g.lineTo(x, canvas.height); g.stroke();
  } else if (view.tf === 'custom-2d') {
    const b = view.box, x = b.v.map(toX), y = b.g.map(toGradientY);
    g.strokeStyle = '#fff';
    g.fillStyle = `rgba(${b.color.map((c) => 255 * c).join(',')},0.35)`;
    g.fillRect(Math.min(...x), Math.min(...y), Math.abs(x[1] - x[0]), Math.abs(y[1] - y[0]));
    g.strokeRect(Math.min(...x), Math.min(...y), Math.abs(x[1] - x[0]), Math.abs(y[1] - y[0]));
  } else if (view.tf === 'custom') {
    const points = [...view.points].sort((a, b) => a.v - b.v);
    g.strokeStyle = '#fff';
    g.beginPath();
    points.forEach((p, i) => (i ? g.lineTo : g.moveTo).call(g, toX(p.v), toY(p.a)));
    g.stroke();
    for (const p of points) {
      g.fillStyle = `rgb(${p.color.map((c) => 255 * c).join(',')})`;
      g.fillRect(toX(p.v) - 4, toY(p.a) - 4, 8, 8);
    }
  }
}
const range = () => [view.histogram.min, view.histogram.max];
function toX(v) { const [lo, hi] = range(); return (v - lo) / Math.max(1e-12, hi - lo) * $('histogram').width; }
function toY(a) { return (1 - a) * ($('histogram').height - 8) + 4; }
function fromX(x) { const [lo, hi] = range(); return lo + Math.min(1, Math.max(0, x / $('histogram').width)) * (hi - lo); }
// The 2D box's y axis: gradient magnitude from 0 (bottom) to half the value range (top).
const gradientMax = () => Math.max(1e-12, (range()[1] - range()[0]) / 2);
function toGradientY(gm) { return (1 - gm / gradientMax()) * $('histogram').height; }
function fromGradientY(y) { return Math.min(1, Math.max(0, 1 - y / $('histogram').height)) * gradientMax(); }
function fromY(y) { return Math.min(1, Math.max(0, 1 - (y - 4) / ($('histogram').height - 8))); }

// A ramp from blue through orange to white over the step's range.
function defaultPoints() {
  const [lo, hi] = range(), at = (f) => lo + f * (hi - lo);
  return [
    { v: at(0.2), a: 0, color: [0.2, 0.3, 0.9] }, { v: at(0.45), a: 0.15, color: [0.9, 0.5, 0.2] },
    { v: at(0.7), a: 0.6, color: [1, 0.85, 0.6] }, { v: at(1), a: 0.9, color: [1, 1, 1] },
  ];
}

// The custom function's colour and opacity at v (piecewise linear, as the renderer's 1D functions).
function evaluate(v) {
  const p = [...view.points].sort((a, b) => a.v - b.v);
  if (v <= p[0].v) return [...p[0].color, p[0].a];
  for (let i = 1; i < p.length; ++i) {
    if (v <= p[i].v) {
      const f = (v - p[i - 1].v) / Math.max(1e-12, p[i].v - p[i - 1].v);
      const mix = (a, b) => a + f * (b - a);
      return [...p[i].color.map((c, k) => mix(p[i - 1].color[k], c)), mix(p[i - 1].a, p[i].a)];
    }
  }
  const last = p[p.length - 1];
  return [...last.color, last.a];
}

function setupHistogramEditing() {
  const canvas = $('histogram');
  let dragged = null;
  const at = (e) => { const r = canvas.getBoundingClientRect(); return [e.clientX - r.left, e.clientY - r.top]; };
  const near = (x, y) => view.points.find((p) => Math.hypot(toX(p.v) - x, toY(p.a) - y) < 8);
  canvas.addEventListener('mousedown', (e) => {
    const [x, y] = at(e);
    if (view.mode === 'iso') { setIso(fromX(x)); dragged = 'iso'; return; }
    if (view.tf === 'custom-2d') { view.box.v = [fromX(x), fromX(x)]; view.box.g = [fromGradientY(y), fromGradientY(y)]; dragged = 'box'; return; }
    if (view.tf === 'custom') dragged = near(x, y) || null;
  });
  window.addEventListener('mousemove', (e) => {
    if (!dragged) return;
    const [x, y] = at(e);
    if (dragged === 'iso') { setIso(fromX(x)); return; }
    if (dragged === 'box') { view.box.v[1] = fromX(x); view.box.g[1] = fromGradientY(y); changed(); return; }
    dragged.v = fromX(x); dragged.a = fromY(y);
    changed();
  });
  window.addEventListener('mouseup', () => { dragged = null; });
  canvas.addEventListener('dblclick', (e) => {
    if (view.mode !== 'dvr' || view.tf !== 'custom') return;
    const [x, y] = at(e), hit = near(x, y);
    if (hit && view.points.length > 2) view.points.splice(view.points.indexOf(hit), 1);
    else if (!hit) { const c = evaluate(fromX(x)); view.points.push({ v: fromX(x), a: fromY(y), color: c.slice(0, 3) }); }
    changed();
  });
}

function changed() { drawHistogram(); drawSlice(); requestFrame(); }

function setIso(v) {
  view.iso = Number(v.toPrecision(6));
  $('iso').value = view.iso;
  $('iso-value').textContent = view.iso;
  changed();
}

async function loadStep() {
  try {
    view.histogram = await (await api(`${stepPath()}/histogram`)).json();
  } catch (e) { view.histogram = null; showError(e.message); }
  if (view.histogram) {
    $('iso').min = view.histogram.min; $('iso').max = view.histogram.max;
    if (!view.points.length) view.points = defaultPoints();
    if (!view.box) {
      const [lo, hi] = range();
      view.box = { v: [lo + 0.4 * (hi - lo), lo + 0.8 * (hi - lo)], g: [0, gradientMax()], color: [1, 0.6, 0.2], opacity: 0.05 };
    }
  }
  await loadSlice();
  changed();
}

let sliceImage = null;
async function loadSlice() {
  const axis = $('slice-axis').value;
  $('slice').hidden = !axis;
  if (!axis) return;
  const d = view.store.dims, a = 'xyz'.indexOf(axis);
  if (Number($('slice-index').max) !== d[a] - 1) {  // a new axis: start in the middle
    $('slice-index').max = d[a] - 1;
    $('slice-index').value = (d[a] - 1) >> 1;
  }
  try {
    const r = await api(`${stepPath()}/slice?axis=${axis}&index=${$('slice-index').value}`);
    sliceImage = await createImageBitmap(await r.blob());
  } catch (e) { showError(e.message); sliceImage = null; }
}

// The grey slice, coloured by the custom transfer function (over black) or left grey for presets.
function drawSlice() {
  const canvas = $('slice');
  if (canvas.hidden || !sliceImage || !view.histogram) return;
  canvas.width = sliceImage.width; canvas.height = sliceImage.height;
  const g = canvas.getContext('2d');
  g.drawImage(sliceImage, 0, 0);
  canvas.style.width = '256px';
  if (view.mode !== 'dvr' || view.tf !== 'custom') return;
  const pixels = g.getImageData(0, 0, canvas.width, canvas.height), [lo, hi] = range();
  for (let i = 0; i < pixels.data.length; i += 4) {
    const c = evaluate(lo + pixels.data[i] / 255 * (hi - lo)), alpha = Math.min(1, 0.25 + c[3]);
    for (let k = 0; k < 3; ++k) pixels.data[i + k] = 255 * c[k] * alpha;
  }
  g.putImageData(pixels, 0, 0);
}

function setupMouse() {
  const canvas = $('frame');
  let last = null, pan = false;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('mousedown', (e) => {
    last = [e.clientX, e.clientY]; pan = e.shiftKey || e.button === 2; view.dragging = true;
  });
  window.addEventListener('mousemove', (e) => {
    if (!last) return;
    const dx = e.clientX - last[0], dy = e.clientY - last[1];
    last = [e.clientX, e.clientY];
    if (pan) {
      const cam = camera(view.size), f = cam.center.map((c, i) => c - cam.eye[i]);
      const len = Math.hypot(...f), fn = f.map((x) => x / len);
      const r = [fn[1] * cam.up[2] - fn[2] * cam.up[1], fn[2] * cam.up[0] - fn[0] * cam.up[2], fn[0] * cam.up[1] - fn[1] * cam.up[0]];
      const rl = Math.hypot(...r), rn = r.map((x) => x / rl);
      const u = [rn[1] * fn[2] - rn[2] * fn[1], rn[2] * fn[0] - rn[0] * fn[2], rn[0] * fn[1] - rn[1] * fn[0]];
      const scale = 2 * len * Math.tan(15 * Math.PI / 180) / canvas.clientHeight;
      view.center = view.center.map((c, i) => c - scale * (dx * rn[i] - dy * u[i]));
    } else {
      view.theta -= dx * 0.5;
      view.phi = Math.min(179, Math.max(1, view.phi - dy * 0.5));
    }
    requestFrame();
  });
  window.addEventListener('mouseup', () => {
    if (!last) return;
    last = null; view.dragging = false;
    requestFrame();  // full resolution once the camera stops
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    view.distance = Math.min(10, Math.max(0.05, view.distance * Math.pow(1.1, Math.sign(e.deltaY))));
    view.dragging = true;
    requestFrame();
    clearTimeout(settleTimer);
    settleTimer = setTimeout(() => { view.dragging = false; requestFrame(); }, 200);
  }, { passive: false });
}

function selectStore(name) {
  view.store = view.stores.find((s) => s.name === name);
  const d = view.store.dims;
  view.center = d.map((n) => (n - 1) / 2);
  view.points = [];
  view.box = null;
  $('timestep').max = view.store.timesteps.length - 1;
  $('timestep').value = 0;
  view.t = view.store.timesteps[0];
  $('timestep-value').textContent = view.t;
  loadStep();
}

function setupControls(presets) {
  $('tf').add(new Option('custom 1D (edit above)', 'custom'));
  $('tf').add(new Option('custom 2D box (drag: value × gradient)', 'custom-2d'));
  for (const name of presets) $('tf').add(new Option(name, name));
  const showBox = () => { $('box-row').hidden = view.mode !== 'dvr' || view.tf !== 'custom-2d'; };
  $('box-color').oninput = (e) => {
    const hex = e.target.value;
    view.box.color = [1, 3, 5].map((i) => parseInt(hex.substr(i, 2), 16) / 255);
    changed();
  };
  $('box-opacity').oninput = (e) => { view.box.opacity = Number(e.target.value); changed(); };
  $('store').onchange = (e) => selectStore(e.target.value);
  $('timestep').oninput = (e) => {
    view.t = view.store.timesteps[Number(e.target.value)];
    $('timestep-value').textContent = view.t;
    loadStep();
  };
  $('play').onclick = () => {
    if (playTimer) { clearInterval(playTimer); playTimer = 0; $('play').textContent = 'play'; return; }
    $('play').textContent = 'stop';
    playTimer = setInterval(() => {
      const slider = $('timestep');
      slider.value = (Number(slider.value) + 1) % (Number(slider.max) + 1);
      slider.oninput({ target: slider });
    }, 700);
  };
  $('iso').oninput = (e) => setIso(Number(e.target.value));
  for (const radio of document.querySelectorAll('input[name=mode]')) {
    radio.onchange = (e) => {
      view.mode = e.target.value;
      $('k').value = view.k = view.mode === 'iso' ? 22 : 55;
      $('iso-row').hidden = view.mode !== 'iso';
      $('tf-row').hidden = view.mode !== 'dvr';
      showBox();
      changed();
    };
  }
  $('tf-row').hidden = true;
  showBox();
  $('tf').onchange = (e) => { view.tf = e.target.value; showBox(); changed(); };
  $('size').onchange = (e) => {
    view.size = Number(e.target.value);
    $('frame').width = $('frame').height = view.size;
    requestFrame();
  };
  $('k').onchange = (e) => { view.k = Math.max(0, Math.min(1024, Math.round(Number(e.target.value)) || 0)); requestFrame(); };
  $('slice-axis').onchange = async () => { await loadSlice(); drawSlice(); };
  $('slice-index').oninput = async () => { await loadSlice(); drawSlice(); };
  $('save-png').onclick = (e) => { e.preventDefault(); saveImage('png'); };
  $('save-exr').onclick = (e) => { e.preventDefault(); saveImage('exr'); };
}

async function main() {
  try {
    const info = await (await api('/api/stores')).json();
    view.stores = info.stores;
    for (const s of info.stores) $('store').add(new Option(`${s.name} (${s.dims.join('×')} ${s.type})`, s.name));
    setupControls(info.presets);
    setupMouse();
    setupHistogramEditing();
    selectStore(info.stores[0].name);
    await loadStep();
    setIso((view.histogram ? (view.histogram.min + view.histogram.max) / 2 : 128));
    connect();
  } catch (e) { showError(e.message); }
}

main();
