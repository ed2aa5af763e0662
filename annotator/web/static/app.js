// handforge annotate: the browser UI of the annotator (docs/annotator.md "Browser UI").
// Plain JS, no dependencies. All state that matters lives on the server and is saved at once.
'use strict';

const FINGER_COLORS = ['#ffffff', '#ff7f50', '#ffd700', '#7cfc00', '#00bfff', '#da70d6'];
const fingerOf = (j) => (j === 0 ? 0 : 1 + Math.floor((j - 1) / 4));
const parentOf = (j) => (j === 0 ? -1 : (j - 1) % 4 === 0 ? 0 : j - 1);
const STATUSES = ['new', 'clicked', 'fitted', 'flagged', 'accepted'];

const $ = (id) => document.getElementById(id);
const S = {
  dataset: null,        // /api/dataset
  frames: [],           // /api/frames .frames
  counts: {},
  filter: 'all',
  frame: null,          // /api/frames/ID of the open frame
  clicks: new Array(21).fill(null),  // per joint {u, v, visible} | null
  current: 0,           // current joint
  depth: null,          // Uint16Array W*H (mm)
  silhouette: null,     // Uint8Array W*H or null
  image: null,          // offscreen canvas of the coloured depth
  view: { scale: 1, ox: 0, oy: 0 },
  undo: [], redo: [],
  saving: Promise.resolve(),
  pendingSaves: 0,
  job: null,
  drag: null,
  showSkeleton: true, showSilhouette: true,
};
window.hf = S;  // for the browser tests and the curious

// ---------- server ----------
// Sent on every API request: the server answers only the page it served (annotator/web/request_guard.h).
const TOKEN = document.querySelector('meta[name="handforge-token"]').content;

async function api(method, path, body) {
  const opts = { method, headers: { 'X-Handforge-Token': TOKEN } };
  if (body !== undefined) { opts.body = JSON.stringify(body); opts.headers['Content-Type'] = 'application/json'; }
  const res = await fetch(path, opts);
  const type = res.headers.get('Content-Type') || '';
  const data = type.includes('json') ? await res.json() : await res.arrayBuffer();
  if (!res.ok) {
    const err = new Error((data && data.error) || `${method} ${path}: HTTP ${res.status}`);
    err.status = res.status;
    throw err;
  }
  return data;
}

function showMessage(text, kind) {
  const m = $('message');
  if (!text) { m.hidden = true; return; }
  m.textContent = text;
  m.className = kind || '';
  m.hidden = false;
  if (kind === 'info') setTimeout(() => { if (m.textContent === text) m.hidden = true; }, 2500);
}

// ---------- frame list ----------
async function loadFrames() {
  const l = await api('GET', '/api/frames');
  S.frames = l.frames;
  S.counts = l.counts;
  renderFrameList();
  renderProgress(l);
}

function renderProgress(l) {
  const acc = l.counts.accepted || 0;
  $('progress-text').textContent = `${acc} / ${l.total} accepted`;
  $('progress-bar').style.width = `${l.total ? (100 * acc) / l.total : 0}%`;
  for (const b of document.querySelectorAll('#filters button')) {
    const f = b.dataset.filter;
    b.querySelector('span').textContent = f === 'all' ? l.total : (l.counts[f] || 0);
    b.classList.toggle('active', f === S.filter);
  }
}

function filtered() { return S.frames.filter((f) => S.filter === 'all' || f.status === S.filter); }

function renderFrameList() {
  const ol = $('frame-list');
  ol.replaceChildren();
  for (const f of filtered()) {
    const li = document.createElement('li');
    li.dataset.id = f.id;
    if (S.frame && S.frame.id === f.id) li.classList.add('current');
    const name = document.createElement('span');
    name.textContent = f.id;
    const st = document.createElement('span');
    st.className = `status ${f.status}`;
    st.textContent = f.status;
    li.append(name, st);
    li.addEventListener('click', () => openFrame(f.id));
    ol.append(li);
  }
  const cur = ol.querySelector('li.current');
  if (cur) cur.scrollIntoView({ block: 'nearest' });
}

function setFilter(f) { S.filter = f; renderFrameList(); renderProgress({ counts: S.counts, total: S.frames.length }); }

function stepFrame(delta) {
  const list = filtered();
  if (!list.length) return;
  let i = S.frame ? list.findIndex((f) => f.id === S.frame.id) : -1;
  i = i < 0 ? 0 : Math.min(list.length - 1, Math.max(0, i + delta));
  openFrame(list[i].id);
}

function nextFlagged() {
  const ids = S.frames.map((f) => f.id);
  const start = S.frame ? ids.indexOf(S.frame.id) : -1;
  for (let k = 1; k <= ids.length; k++) {
    const f = S.frames[(start + k) % ids.length];
    if (f.status === 'flagged') return openFrame(f.id);
  }
  showMessage('no flagged frame', 'info');
}

// ---------- one frame ----------
function openFrame(id, keepView) { return serial(() => openFrameNow(id, keepView)); }
async function openFrameNow(id, keepView) {
  const [frame, depth] = await Promise.all([api('GET', `/api/frames/${id}`), api('GET', `/api/frames/${id}/depth`)]);
  const changed = !S.frame || S.frame.id !== id;
  S.depth = new Uint16Array(depth);
  if (changed) { S.undo = []; S.redo = []; }
  applyFrame(frame);
  await loadSilhouette();
  buildImage();
  if (changed && !keepView) fitView();
  S.current = firstUnclicked(0);
  renderAll();
  history.replaceState(null, '', `#${id}`);
}

function applyFrame(frame) {
  S.frame = frame;
  S.clicks = new Array(21).fill(null);
  for (const c of frame.clicks) {
    const j = S.dataset.joints.indexOf(c.joint);
    S.clicks[j] = { u: c.u, v: c.v, visible: c.visible };
  }
  const row = S.frames.find((f) => f.id === frame.id);
  if (row) { row.status = frame.status; row.version = frame.version; }
}

async function loadSilhouette() {
  S.silhouette = null;
  if (S.frame.silhouette) {
    try { S.silhouette = new Uint8Array(await api('GET', `/api/frames/${S.frame.id}/silhouette`)); } catch (e) { /* none yet */ }
  }
}

// Operations on the open frame run one after another (a reload started before an Accept must not
// land after it); every answer carries the frame's version, and an older one is never shown.
function serial(fn) {
  const run = S.saving.then(fn, fn);
  S.saving = run.catch(() => {});
  return run;
}

function reloadFrame() { return serial(reloadFrameNow); }
async function reloadFrameNow() {
  const frame = await api('GET', `/api/frames/${S.frame.id}`);
  if (frame.id === S.frame.id && frame.version < S.frame.version) return;
  applyFrame(frame);
  await loadSilhouette();
  buildImage();
  renderAll();
  await loadFrames();
}

function clicksPayload(clicks) {
  const out = [];
  clicks.forEach((c, j) => { if (c) out.push({ joint: S.dataset.joints[j], u: c.u, v: c.v, visible: c.visible }); });
  return out;
}

// Every change: recorded for undo, then saved (saves of one frame are sent one after another, each
// on the version the previous one returned).
function change(newClicks, recordUndo = true) {
  if (recordUndo) { S.undo.push(S.clicks.map((c) => c && { ...c })); S.redo = []; }
  S.clicks = newClicks;
  renderAll();
  save();
}

function save() {
  const id = S.frame.id;
  const clicks = clicksPayload(S.clicks);
  S.pendingSaves++;
  renderSaveState();
  return serial(async () => {
    try {
      const frame = await api('PUT', `/api/frames/${id}/clicks`, { version: S.frame.version, clicks });
      if (S.frame.id === id) { S.frame = frame; const row = S.frames.find((f) => f.id === id); if (row) { row.status = frame.status; row.version = frame.version; } }
      showMessage('');
    } catch (e) {
      showMessage(`Not saved: ${e.message}`);
      if (e.status === 409) await reloadFrameNow();
    } finally {
      S.pendingSaves--;
      renderSaveState();
      renderFrameList();
      renderProgress({ counts: countStatuses(), total: S.frames.length });
      renderTools();
    }
  });
}

function countStatuses() {
  const c = {};
  for (const s of STATUSES) c[s] = 0;
  for (const f of S.frames) c[f.status]++;
  S.counts = c;
  return c;
}

function renderSaveState() {
  $('save-state').textContent = S.pendingSaves ? 'saving…' : 'saved';
  $('save-state').dataset.state = S.pendingSaves ? 'saving' : 'saved';
}

function firstUnclicked(from) {
  for (let k = 0; k < 21; k++) { const j = (from + k) % 21; if (!S.clicks[j]) return j; }
  return from;
}

function placeClick(u, v, visible) {
  const W = S.dataset.camera.width, H = S.dataset.camera.height;
  if (u < -0.5 || v < -0.5 || u > W - 0.5 || v > H - 0.5) return;
  const next = S.clicks.slice();
  next[S.current] = { u: round1(u), v: round1(v), visible };
  const placed = S.current;
  change(next);
  S.current = firstUnclicked((placed + 1) % 21);  // the thesis tool's fixed order
  renderAll();
}
const round1 = (x) => Math.round(x * 10) / 10;

function clearJoint() {
  if (!S.clicks[S.current]) return;
  const next = S.clicks.slice();
  next[S.current] = null;
  change(next);
}

function undo() {
  if (!S.undo.length) return;
  S.redo.push(S.clicks.map((c) => c && { ...c }));
  change(S.undo.pop(), false);
}
function redo() {
  if (!S.redo.length) return;
  S.undo.push(S.clicks.map((c) => c && { ...c }));
  change(S.redo.pop(), false);
}

// ---------- fit, accept, track ----------
async function runJob(kind) {
  if (!S.frame) return;
  let job;
  try {
    job = await serial(() => api('POST', `/api/frames/${S.frame.id}/${kind}`, { version: S.frame.version }));
  } catch (e) { showMessage(e.message); if (e.status === 409) await reloadFrame(); return; }
  S.job = job;
  renderJob();
  const origin = S.frame.id;
  let seen = 0;
  while (job.state === 'queued' || job.state === 'running') {
    await new Promise((r) => setTimeout(r, 300));
    job = await api('GET', `/api/jobs/${job.id}`);
    S.job = job;
    renderJob();
    if (job.fitted.length > seen) {  // show progress as frames are fitted
      seen = job.fitted.length;
      await loadFrames();
      if (S.frame.id === origin || job.fitted.includes(S.frame.id)) await reloadFrame();
    }
  }
  await loadFrames();
  if (job.state === 'failed') { showMessage(job.message); await reloadFrame(); return; }
  if (kind === 'track') {
    const target = job.next_flagged || job.fitted[job.fitted.length - 1];
    showMessage(job.message, 'info');
    if (target && target !== S.frame.id) return openFrame(target, true);
  }
  await reloadFrame();
}

function renderJob() {
  const j = S.job;
  const el = $('job');
  if (!j) { el.textContent = ''; return; }
  const busy = j.state === 'queued' || j.state === 'running';
  el.textContent = busy ? `${j.kind} ${j.frame}: ${j.state}${j.fitted.length ? ` (${j.fitted.length} fitted)` : ''}…`
                        : `${j.kind} ${j.frame}: ${j.state}${j.message ? ' — ' + j.message : ''}`;
  el.dataset.state = j.state;
  for (const b of ['fit', 'track']) $(b).disabled = busy;
}

function toggleAccept() {
  if (!S.frame) return;
  return serial(async () => {
    try {
      const frame = await api('POST', `/api/frames/${S.frame.id}/accept`, { version: S.frame.version, accepted: !S.frame.accepted });
      applyFrame(frame);
      showMessage(frame.accepted ? `accepted ${frame.id}` : `un-accepted ${frame.id}`, 'info');
    } catch (e) { showMessage(e.message); if (e.status === 409) await reloadFrameNow(); }
    await loadFrames();
    renderAll();
  });
}

// ---------- drawing ----------
// Turbo-like colour map (Mikhailov 2019, polynomial approximation), t in [0, 1].
function turbo(t) {
  const r = 34.61 + t * (1172.33 - t * (10793.56 - t * (33300.12 - t * (38394.49 - t * 14825.05))));
  const g = 23.31 + t * (557.33 + t * (1225.33 - t * (3574.96 - t * (1073.77 + t * 707.56))));
  const b = 27.2 + t * (3211.1 - t * (15327.97 - t * (27814 - t * (22569.18 - t * 6838.66))));
  return [r, g, b].map((x) => Math.max(0, Math.min(255, x)));
}

function buildImage() {
  const W = S.dataset.camera.width, H = S.dataset.camera.height;
  const d = S.depth;
  // Colour range: from the nearest depth (its 0.2 % quantile, so a few flying pixels do not set it)
  // to 25 cm behind it: a hand and what is just behind it; farther surfaces are grey.
  const hist = new Uint32Array(65536);
  let valid = 0;
  for (let i = 0; i < d.length; i++) if (d[i] > 0) { hist[d[i]]++; valid++; }
  let lo = 0;
  for (let acc = 0; lo < 65535; lo++) { acc += hist[lo]; if (lo > 0 && acc > 0.002 * valid) break; }
  const hi = lo + 250;
  const c = S.image || document.createElement('canvas');
  c.width = W; c.height = H;
  const ctx = c.getContext('2d');
  const img = ctx.createImageData(W, H);
  const px = img.data;
  const lut = [];
  for (let k = 0; k < 256; k++) lut.push(turbo(1 - k / 255));
  for (let i = 0; i < d.length; i++) {
    let r = 0, g = 0, b = 0;
    if (d[i] > 0) {
      if (d[i] <= hi) { [r, g, b] = lut[Math.max(0, Math.round((255 * (d[i] - lo)) / (hi - lo)))]; }
      else { const gray = 60; r = g = b = gray; }
    }
    // The fitted model's rendered silhouette: a cyan veil (where it covers no depth of the hand, the fit is off).
    if (S.showSilhouette && S.silhouette && S.silhouette[i]) { r = 0.6 * r; g = 0.6 * g + 0.4 * 255; b = 0.6 * b + 0.4 * 255; }
    px[4 * i] = r; px[4 * i + 1] = g; px[4 * i + 2] = b; px[4 * i + 3] = 255;
  }
  ctx.putImageData(img, 0, 0);
  S.image = c;
  S.range = [lo, hi];
}

function resizeCanvas() {
  const cv = $('view');
  const r = cv.getBoundingClientRect();
  cv.width = Math.max(1, Math.round(r.width));
  cv.height = Math.max(1, Math.round(r.height));
}

function fitView() {
  resizeCanvas();
  const cv = $('view'), W = S.dataset.camera.width, H = S.dataset.camera.height;
  const scale = Math.min(cv.width / W, cv.height / H);
  S.view = { scale, ox: (cv.width - W * scale) / 2, oy: (cv.height - H * scale) / 2 };
}

// Image (u, v) (pixel centres at integers) <-> canvas pixels.
const toCanvas = (u, v) => [S.view.ox + (u + 0.5) * S.view.scale, S.view.oy + (v + 0.5) * S.view.scale];
const toImage = (x, y) => [(x - S.view.ox) / S.view.scale - 0.5, (y - S.view.oy) / S.view.scale - 0.5];
// For tests and scripts: page (client) coordinates of image pixel (u, v).
S.imageToClient = (u, v) => {
  const r = $('view').getBoundingClientRect();
  const [x, y] = toCanvas(u, v);
  return [r.left + x, r.top + y];
};

function drawView() {
  const cv = $('view');
  const ctx = cv.getContext('2d');
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#000';
  ctx.fillRect(0, 0, cv.width, cv.height);
  if (!S.image) return;
  ctx.imageSmoothingEnabled = false;
  const W = S.dataset.camera.width, H = S.dataset.camera.height;
  ctx.drawImage(S.image, S.view.ox, S.view.oy, W * S.view.scale, H * S.view.scale);
  const ann = S.frame && S.frame.annotation;
  if (ann && S.showSkeleton) {
    ctx.lineWidth = 2;
    for (let j = 1; j < 21; j++) {
      const p = ann.uvd[j], q = ann.uvd[parentOf(j)];
      const [x0, y0] = toCanvas(p[0], p[1]), [x1, y1] = toCanvas(q[0], q[1]);
      ctx.strokeStyle = FINGER_COLORS[fingerOf(j)];
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
    }
    for (let j = 0; j < 21; j++) {
      const [x, y] = toCanvas(ann.uvd[j][0], ann.uvd[j][1]);
      ctx.fillStyle = FINGER_COLORS[fingerOf(j)];
      ctx.fillRect(x - 2, y - 2, 4, 4);
    }
  }
  // Clicks: filled = visible, dashed ring = occluded; the current joint larger.
  S.clicks.forEach((c, j) => {
    if (!c) return;
    const [x, y] = toCanvas(c.u, c.v);
    const rad = j === S.current ? 7 : 5;
    ctx.lineWidth = 2;
    ctx.strokeStyle = '#000';
    ctx.fillStyle = FINGER_COLORS[fingerOf(j)];
    ctx.setLineDash(c.visible ? [] : [3, 2]);
    ctx.beginPath(); ctx.arc(x, y, rad, 0, 2 * Math.PI);
    if (c.visible) ctx.fill();
    ctx.strokeStyle = c.visible ? '#000' : FINGER_COLORS[fingerOf(j)];
    ctx.stroke();
    ctx.setLineDash([]);
  });
}

function renderPalette() {
  const ol = $('palette');
  if (!ol.children.length) {
    S.dataset.joints.forEach((name, j) => {
      const li = document.createElement('li');
      li.dataset.joint = j;
      li.style.color = FINGER_COLORS[fingerOf(j)];
      const sw = document.createElement('span'); sw.className = 'swatch';
      const label = document.createElement('span'); label.className = 'name'; label.textContent = `${j} ${name}`;
      const st = document.createElement('span'); st.className = 'state';
      li.append(sw, label, st);
      li.addEventListener('click', () => { S.current = j; renderAll(); });
      ol.append(li);
    });
  }
  for (const li of ol.children) {
    const j = Number(li.dataset.joint), c = S.clicks[j];
    li.classList.toggle('current', j === S.current);
    li.classList.remove('visible', 'occluded', 'none');
    li.classList.add(c ? (c.visible ? 'visible' : 'occluded') : 'none');
    li.querySelector('.state').textContent = c ? (c.visible ? 'visible' : 'occluded') : '—';
    li.querySelector('.name').style.color = j === S.current ? '#fff' : '';
  }
}

function renderTools() {
  const f = S.frame;
  $('frame-title').textContent = f ? `frame ${f.id}` : 'no frame';
  const st = $('frame-status');
  st.textContent = f ? f.status : '';
  st.className = `status ${f ? f.status : ''}`;
  $('accept').textContent = f && f.accepted ? 'Un-accept' : 'Accept';
  $('accept').disabled = !f || !f.annotation;
  $('undo').disabled = !S.undo.length;
  $('redo').disabled = !S.redo.length;
  const ann = f && f.annotation;
  const info = $('fit-info');
  if (!ann) { info.textContent = 'not fitted'; return; }
  const e = ann.energy;
  info.textContent = [
    `source   ${ann.source}`,
    `energy   ${e.total.toFixed(2)}`,
    `depth    ${e.depth.toFixed(2)} mm/px`,
    `clicks3d ${e.click3d.toFixed(2)} mm`,
    `clicks2d ${e.click2d.toFixed(2)} px`,
    `flags    ${ann.flags.length ? ann.flags.join(', ') : 'none'}`,
    ...(ann.warnings.length ? ['', ...ann.warnings] : []),
  ].join('\n');
}

function renderAll() { drawView(); renderPalette(); renderTools(); }

// ---------- input ----------
function nearestClick(x, y) {
  let best = -1, bd = 8;
  S.clicks.forEach((c, j) => {
    if (!c) return;
    const [cx, cy] = toCanvas(c.u, c.v);
    const d = Math.hypot(cx - x, cy - y);
    if (d < bd) { bd = d; best = j; }
  });
  return best;
}

function canvasXY(ev) { const r = $('view').getBoundingClientRect(); return [ev.clientX - r.left, ev.clientY - r.top]; }

function setupInput() {
  const cv = $('view');
  cv.addEventListener('contextmenu', (ev) => ev.preventDefault());
  cv.addEventListener('mousedown', (ev) => {
    if (!S.frame) return;
    cv.focus();
    const [x, y] = canvasXY(ev);
    const j = ev.button === 1 ? -1 : nearestClick(x, y);
    S.drag = { x, y, button: ev.button, joint: j, moved: false, view: { ...S.view }, before: S.clicks.map((c) => c && { ...c }) };
    ev.preventDefault();
  });
  window.addEventListener('mousemove', (ev) => {
    const [x, y] = canvasXY(ev);
    if (S.depth && S.dataset) {
      const [u, v] = toImage(x, y);
      const W = S.dataset.camera.width, H = S.dataset.camera.height, iu = Math.round(u), iv = Math.round(v);
      $('cursor').textContent = iu >= 0 && iv >= 0 && iu < W && iv < H ? `u ${u.toFixed(1)}  v ${v.toFixed(1)}  d ${S.depth[iv * W + iu]} mm` : '';
    }
    const d = S.drag;
    if (!d) return;
    if (Math.hypot(x - d.x, y - d.y) > 3) d.moved = true;
    if (!d.moved) return;
    if (d.joint >= 0) {
      const [u, v] = toImage(x, y);
      S.clicks[d.joint] = { ...S.clicks[d.joint], u: round1(u), v: round1(v) };
      drawView();
    } else {
      S.view.ox = d.view.ox + (x - d.x);
      S.view.oy = d.view.oy + (y - d.y);
      drawView();
    }
  });
  window.addEventListener('mouseup', (ev) => {
    const d = S.drag;
    if (!d) return;
    S.drag = null;
    const [x, y] = canvasXY(ev);
    if (d.moved && d.joint >= 0) {
      // A moved joint: one undoable change.
      S.undo.push(d.before); S.redo = [];
      S.current = d.joint;
      renderAll();
      save();
    } else if (!d.moved && (d.button === 0 || d.button === 2)) {
      const [u, v] = toImage(x, y);
      placeClick(u, v, d.button === 0);
    }
  });
  cv.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    zoomAt(...canvasXY(ev), ev.deltaY < 0 ? 1.2 : 1 / 1.2);
  }, { passive: false });
  window.addEventListener('resize', () => { resizeCanvas(); drawView(); });
  window.addEventListener('keydown', onKey);
  window.addEventListener('hashchange', () => {
    const id = decodeURIComponent(location.hash.slice(1));
    if (S.frame && id !== S.frame.id && S.frames.some((f) => f.id === id)) openFrame(id);
  });
  document.querySelectorAll('#filters button').forEach((b) => b.addEventListener('click', () => setFilter(b.dataset.filter)));
  $('undo').onclick = undo; $('redo').onclick = redo; $('clear-joint').onclick = clearJoint;
  $('fit').onclick = () => runJob('fit'); $('track').onclick = () => runJob('track'); $('accept').onclick = toggleAccept;
  $('prev-frame').onclick = () => stepFrame(-1); $('next-frame').onclick = () => stepFrame(1);
  $('help-button').onclick = () => { $('help').hidden = !$('help').hidden; };
  $('help').onclick = () => { $('help').hidden = true; };
  $('show-skeleton').onchange = (e) => { S.showSkeleton = e.target.checked; drawView(); };
  $('show-silhouette').onchange = (e) => { S.showSilhouette = e.target.checked; buildImage(); drawView(); };
}

function zoomAt(x, y, factor) {
  const s = Math.max(0.25, Math.min(64, S.view.scale * factor));
  const k = s / S.view.scale;
  S.view = { scale: s, ox: x - (x - S.view.ox) * k, oy: y - (y - S.view.oy) * k };
  drawView();
}

function onKey(ev) {
  if (ev.target.tagName === 'INPUT' && ev.target.type !== 'checkbox') return;
  const k = ev.key;
  const ctrl = ev.ctrlKey || ev.metaKey;
  if (ctrl && (k === 'z' || k === 'Z')) { ev.preventDefault(); return ev.shiftKey ? redo() : undo(); }
  if (ctrl && (k === 'y' || k === 'Y')) { ev.preventDefault(); return redo(); }
  if (ctrl || ev.altKey) return;
  const cv = $('view');
  switch (k) {
    case 'f': case 'F': runJob('fit'); break;
    case 'a': case 'A': toggleAccept(); break;
    case 't': case 'T': runJob('track'); break;
    case 'g': case 'G': nextFlagged(); break;
    case 'ArrowRight': stepFrame(1); break;
    case 'ArrowLeft': stepFrame(-1); break;
    case ']': S.current = (S.current + 1) % 21; renderAll(); break;
    case '[': S.current = (S.current + 20) % 21; renderAll(); break;
    case 'Delete': case 'Backspace': clearJoint(); break;
    case 's': case 'S': $('show-skeleton').click(); break;
    case 'o': case 'O': $('show-silhouette').click(); break;
    case '0': fitView(); drawView(); break;
    case '+': case '=': zoomAt(cv.width / 2, cv.height / 2, 1.25); break;
    case '-': zoomAt(cv.width / 2, cv.height / 2, 0.8); break;
    case '?': $('help').hidden = !$('help').hidden; break;
    case 'Escape':
      $('help').hidden = true;
      showMessage('');
      if (S.job && (S.job.state === 'queued' || S.job.state === 'running')) api('POST', `/api/jobs/${S.job.id}/cancel`, {}).catch(() => {});
      break;
    default: return;
  }
  ev.preventDefault();
}

// ---------- start ----------
async function main() {
  setupInput();
  try {
    S.dataset = await api('GET', '/api/dataset');
    $('dataset').textContent = `${S.dataset.data} — ${S.dataset.frames} frames, saving into ${S.dataset.saves}/`;
    renderPalette();
    await loadFrames();
    const want = decodeURIComponent(location.hash.slice(1));
    const first = S.frames.find((f) => f.id === want) || S.frames.find((f) => f.status !== 'accepted') || S.frames[0];
    if (first) await openFrame(first.id);
    document.body.dataset.ready = '1';
  } catch (e) {
    showMessage(`Cannot load: ${e.message}`);
  }
}
main();
