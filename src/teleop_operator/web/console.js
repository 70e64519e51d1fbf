// The operator console page: one WebSocket to the operator_console node. Camera frames come
// as binary messages (a 17-byte header, then the compressed image as the camera sent it),
// everything else as JSON. Input goes back as small JSON messages the node validates.
const $ = (id) => document.getElementById(id);
const token = new URLSearchParams(location.search).get('token') || '';
const FOOTPRINT = [0.99, 0.67];          // the Husky's, m (config/robot.yaml)
const STRIP_SECONDS = 60;
const DRIVE_KEYS = {
  w: [1, 0], arrowup: [1, 0], s: [-1, 0], arrowdown: [-1, 0],
  a: [0, 1], arrowleft: [0, 1], d: [0, -1], arrowright: [0, -1],
};

// What the tests and the benchmark read: counters and timings, nothing the page relies on.
const stats = { frames: 0, shown: [], sent: 0, states: 0, lastState: null };
window.consoleStats = stats;

let ws = null;
let role = 'viewer';
let hello = { camera_stale: 1.0 };
let state = null;
let map = null;                  // {img, width, height, resolution, origin}
const view = { cx: 0, cy: 0, scale: 40, fitted: false };
const history = [];              // [t, error, ema, decision]

// ---------------------------------------------------------------- connection
function connect() {
  ws = new WebSocket(`ws://${location.host}/ws?token=${encodeURIComponent(token)}`);
  ws.binaryType = 'arraybuffer';
  ws.onopen = () => setBadge('link', 'connected', true);
  ws.onclose = () => { setBadge('link', 'disconnected', false); setTimeout(connect, 1000); };
  ws.onmessage = (event) => {
    if (event.data instanceof ArrayBuffer) onFrame(event.data);
    else onJson(JSON.parse(event.data));
  };
}

function send(message) {
  if (ws && ws.readyState === WebSocket.OPEN) {
    ws.send(JSON.stringify(message));
    stats.sent += 1;
  }
}

function setBadge(id, text, ok) {
  const el = $(id);
  el.textContent = text;
  el.className = 'badge ' + (ok ? 'ok' : 'bad');
}

function onJson(msg) {
  if (msg.type === 'hello') {
    hello = msg;
    role = msg.role;
    setBadge('role', role === 'driver' ? 'driving' : 'viewing (another page drives)',
      role === 'driver');
    // The first hello sets the slider; a later one (this page now drives) keeps the
    // person's choice.
    if (!speedSet) {
      $('speed').value = msg.start_linear / msg.max_linear;
      speedSet = true;
    }
    showSpeed();
  } else if (msg.type === 'map') {
    const img = new Image();
    img.onload = () => { map = { ...msg, img }; if (!view.fitted) fitView(); };
    img.src = 'data:image/png;base64,' + msg.png;
  } else if (msg.type === 'state') {
    state = msg;
    stats.states += 1;
    stats.lastState = msg;
    history.push([msg.t, msg.error, msg.ema, msg.decision]);
    while (history.length && history[0][0] < msg.t - STRIP_SECONDS) history.shift();
    if (history.length && history[history.length - 1][0] < history[0][0]) history.length = 0;
    showState();
  }
}

// ---------------------------------------------------------------- camera
let decoding = false;
let pendingFrame = null;
let lastFrame = null;            // {stamp, age, arrival}

function onFrame(buffer) {
  if (buffer.byteLength <= 17) return;
  if (decoding) { pendingFrame = buffer; return; }
  decoding = true;
  const head = new DataView(buffer, 0, 17);
  const stamp = head.getFloat64(0, true);
  const age = head.getFloat64(8, true) - stamp;
  const type = head.getUint8(16) === 1 ? 'image/png' : 'image/jpeg';
  const arrival = performance.now();
  createImageBitmap(new Blob([buffer.slice(17)], { type })).then((bitmap) => {
    const canvas = $('camera');
    if (canvas.width !== bitmap.width) { canvas.width = bitmap.width; canvas.height = bitmap.height; }
    canvas.getContext('2d').drawImage(bitmap, 0, 0);
    bitmap.close();
    lastFrame = { stamp, age, arrival };
    stats.frames += 1;
    requestAnimationFrame(() => {
      stats.shown.push([stamp, performance.timeOrigin + performance.now()]);
      if (stats.shown.length > 500) stats.shown.shift();
    });
  }).catch(() => {}).finally(() => {
    decoding = false;
    if (pendingFrame) { const next = pendingFrame; pendingFrame = null; onFrame(next); }
  });
}

function showCameraAge() {
  if (!lastFrame) return;
  const since = (performance.now() - lastFrame.arrival) / 1000;
  $('frame-age').textContent = `frame age ${(lastFrame.age + since).toFixed(2)} s`;
  const stale = since > hello.camera_stale;
  $('stale').hidden = !stale;
  if (stale) $('stale').textContent = `camera stale: no frame for ${since.toFixed(1)} s`;
}

// ---------------------------------------------------------------- state panels
function showTask(text) {
  const task = $('task');
  task.hidden = !text;
  if (!text || task.textContent === `Task: ${text}`) return;
  task.textContent = `Task: ${text}`;
  task.classList.remove('new');
  void task.offsetWidth;   // restarts the flash
  task.classList.add('new');
}

const LOA_NAMES = { 0: 'stop', 1: 'teleoperation', 2: 'autonomy' };

function showState() {
  $('loa').textContent = state.loa === null ? '-' : LOA_NAMES[state.loa];
  for (const level of [0, 1, 2]) $(`loa-${level}`).classList.toggle('active', state.loa === level);
  $('clock').textContent = state.t.toFixed(1);
  $('collisions').textContent = state.collisions === null ? '-' : state.collisions;
  showTask(state.task);
  const bars = $('bars');
  const names = state.goals.map((_, i) => state.names[i] || `goal ${i + 1}`);
  if (bars.children.length !== names.length) {
    bars.replaceChildren(...names.map((name) => {
      const row = document.createElement('div');
      row.className = 'bar';
      row.innerHTML = '<span class="name"></span><span class="track"><span class="fill">' +
        '</span></span><span class="value"></span>';
      row.querySelector('.name').textContent = name;
      return row;
    }));
  }
  names.forEach((name, i) => {
    const row = bars.children[i];
    const b = state.belief[i] ?? 0;
    row.classList.toggle('inferred', i === state.goal);
    row.querySelector('.name').textContent = name;
    row.querySelector('.fill').style.width = `${(100 * b).toFixed(1)}%`;
    row.querySelector('.value').textContent = b.toFixed(2);
  });
}

// ---------------------------------------------------------------- map
const mapCanvas = $('map');

function fitView() {
  const rect = mapCanvas.getBoundingClientRect();
  const w = map.width * map.resolution, h = map.height * map.resolution;
  view.cx = map.origin[0] + w / 2;
  view.cy = map.origin[1] + h / 2;
  view.scale = Math.min(rect.width / w, rect.height / h) * 0.95;
  view.fitted = true;
}

function toScreen(x, y) {
  return [mapCanvas.width / 2 + (x - view.cx) * view.scale,
    mapCanvas.height / 2 - (y - view.cy) * view.scale];
}

function toWorld(px, py) {
  return [view.cx + (px - mapCanvas.width / 2) / view.scale,
    view.cy - (py - mapCanvas.height / 2) / view.scale];
}

// Where a world point is drawn, in page (client) coordinates: what a click there hits.
window.consoleView = {
  clientOf(x, y) {
    const rect = mapCanvas.getBoundingClientRect();
    const [sx, sy] = toScreen(x, y);
    return [rect.left + sx * rect.width / mapCanvas.width,
      rect.top + sy * rect.height / mapCanvas.height];
  },
  ready: () => map !== null && state !== null && state.goals.length > 0,
};

function beliefColour(b) {
  const t = Math.max(0, Math.min(1, b));
  return `rgb(${Math.round(70 + 185 * t)},${Math.round(140 - 40 * t)},${Math.round(230 - 190 * t)})`;
}

function drawMap() {
  const rect = mapCanvas.getBoundingClientRect();
  if (mapCanvas.width !== Math.round(rect.width) || mapCanvas.height !== Math.round(rect.height)) {
    mapCanvas.width = Math.round(rect.width);
    mapCanvas.height = Math.round(rect.height);
  }
  const g = mapCanvas.getContext('2d');
  g.fillStyle = '#111';
  g.fillRect(0, 0, mapCanvas.width, mapCanvas.height);
  if (map) {
    const [x0, y0] = toScreen(map.origin[0], map.origin[1] + map.height * map.resolution);
    g.imageSmoothingEnabled = false;
    g.drawImage(map.img, x0, y0, map.width * map.resolution * view.scale,
      map.height * map.resolution * view.scale);
  }
  if (!state) return;
  if (state.path.length > 1) {
    g.strokeStyle = '#6fd18a';
    g.lineWidth = 2;
    g.beginPath();
    state.path.forEach(([x, y], i) => { const [sx, sy] = toScreen(x, y); i ? g.lineTo(sx, sy) : g.moveTo(sx, sy); });
    g.stroke();
  }
  if (state.pose && state.scan) {
    const [x, y, yaw] = state.pose;
    const lx = x + state.scan.mount * Math.cos(yaw), ly = y + state.scan.mount * Math.sin(yaw);
    g.fillStyle = '#ff4d4d';
    state.scan.r.forEach((r, i) => {
      if (r === null) return;
      const a = yaw + state.scan.a0 + i * state.scan.da;
      const [sx, sy] = toScreen(lx + r * Math.cos(a), ly + r * Math.sin(a));
      g.fillRect(sx - 1.5, sy - 1.5, 3, 3);
    });
  }
  state.goals.forEach(([x, y], i) => {
    const b = state.belief[i] ?? 0;
    const [sx, sy] = toScreen(x, y);
    const radius = 6 + 16 * b;
    g.fillStyle = beliefColour(b);
    g.beginPath(); g.arc(sx, sy, radius, 0, 2 * Math.PI); g.fill();
    if (i === state.goal) {
      g.strokeStyle = '#ffd34d'; g.lineWidth = 3;
      g.beginPath(); g.arc(sx, sy, radius + 5, 0, 2 * Math.PI); g.stroke();
    }
    g.font = 'bold 13px "DejaVu Sans", sans-serif';
    g.lineWidth = 3;
    g.strokeStyle = '#fff';
    g.strokeText(state.names[i] || `goal ${i + 1}`, sx + radius + 4, sy - 4);
    g.fillStyle = '#123';
    g.fillText(state.names[i] || `goal ${i + 1}`, sx + radius + 4, sy - 4);
  });
  if (state.clicked) {
    const [sx, sy] = toScreen(...state.clicked);
    g.strokeStyle = '#d02090'; g.lineWidth = 3;
    g.beginPath(); g.moveTo(sx - 8, sy - 8); g.lineTo(sx + 8, sy + 8);
    g.moveTo(sx + 8, sy - 8); g.lineTo(sx - 8, sy + 8); g.stroke();
  }
  if (state.pose) {
    const [x, y, yaw] = state.pose;
    g.save();
    const [sx, sy] = toScreen(x, y);
    g.translate(sx, sy);
    g.rotate(-yaw);
    const [l, w] = FOOTPRINT.map((v) => v * view.scale);
    g.fillStyle = 'rgba(255, 200, 40, 0.85)';
    g.fillRect(-l / 2, -w / 2, l, w);
    g.strokeStyle = '#000'; g.lineWidth = 2;
    g.beginPath(); g.moveTo(0, 0); g.lineTo(l / 2 + 6, 0); g.stroke();
    g.restore();
  }
}

let drag = null;
mapCanvas.addEventListener('mousedown', (e) => { drag = { x: e.clientX, y: e.clientY, moved: false }; });
window.addEventListener('mousemove', (e) => {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  if (!drag.moved && Math.hypot(dx, dy) < 4) return;
  drag.moved = true;
  const k = mapCanvas.width / mapCanvas.getBoundingClientRect().width;
  view.cx -= dx * k / view.scale;
  view.cy += dy * k / view.scale;
  drag.x = e.clientX; drag.y = e.clientY;
});
window.addEventListener('mouseup', (e) => {
  if (drag && !drag.moved && e.target === mapCanvas) clickAt(e);
  drag = null;
});
mapCanvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  const [px, py] = canvasPoint(e);
  const [wx, wy] = toWorld(px, py);
  view.scale *= Math.exp(-e.deltaY * 0.0015);
  view.scale = Math.max(2, Math.min(400, view.scale));
  const [nx, ny] = toWorld(px, py);
  view.cx += wx - nx; view.cy += wy - ny;
}, { passive: false });

function canvasPoint(e) {
  const rect = mapCanvas.getBoundingClientRect();
  return [(e.clientX - rect.left) * mapCanvas.width / rect.width,
    (e.clientY - rect.top) * mapCanvas.height / rect.height];
}

// A click on a goal's disc means that goal: the click carries the goal's own position.
function clickAt(e) {
  const [px, py] = canvasPoint(e);
  let [x, y] = toWorld(px, py);
  if (state) {
    state.goals.forEach(([gx, gy], i) => {
      const [sx, sy] = toScreen(gx, gy);
      if (Math.hypot(sx - px, sy - py) <= 8 + 16 * (state.belief[i] ?? 0)) [x, y] = [gx, gy];
    });
  }
  send({ type: 'click', x, y });
}

// ---------------------------------------------------------------- MI strip
function drawStrip() {
  const c = $('strip');
  const width = Math.round(c.getBoundingClientRect().width);
  if (c.width !== width) c.width = width;
  const g = c.getContext('2d');
  g.fillStyle = '#111'; g.fillRect(0, 0, c.width, c.height);
  if (history.length < 2) return;
  const t1 = history[history.length - 1][0];
  const values = history.flatMap((h) => h.slice(1)).filter((v) => v !== null);
  const lo = Math.min(0, ...values), hi = Math.max(1e-6, ...values);
  const sx = (t) => c.width * (1 - (t1 - t) / STRIP_SECONDS);
  const sy = (v) => c.height - 6 - (c.height - 12) * (v - lo) / (hi - lo);
  ['#e36d6d', '#ffd34d', '#6fd18a'].forEach((colour, k) => {
    g.strokeStyle = colour; g.lineWidth = 1.5; g.beginPath();
    let started = false;
    for (const h of history) {
      if (h[k + 1] === null) { started = false; continue; }
      started ? g.lineTo(sx(h[0]), sy(h[k + 1])) : g.moveTo(sx(h[0]), sy(h[k + 1]));
      started = true;
    }
    g.stroke();
  });
  g.fillStyle = '#888'; g.font = '11px sans-serif';
  g.fillText(hi.toFixed(2), 4, 12); g.fillText(lo.toFixed(2), 4, c.height - 4);
}

// ---------------------------------------------------------------- driving
const held = new Set();
let command = [0, 0];
let padActive = false;

let speedSet = false;
function speed() { return Number($('speed').value); }

function setCommand(next) {
  const changed = next[0] !== command[0] || next[1] !== command[1];
  const wasMoving = command[0] !== 0 || command[1] !== 0;
  command = next;
  const moving = next[0] !== 0 || next[1] !== 0;
  if (moving && changed) send({ type: 'drive', linear: next[0], angular: next[1] });
  if (!moving && wasMoving) send({ type: 'stop' });
  $('command').textContent = moving ? `${next[0].toFixed(2)}, ${next[1].toFixed(2)}` : 'idle';
}

function keyCommand() {
  let linear = 0, angular = 0;
  for (const key of held) { linear += DRIVE_KEYS[key][0]; angular += DRIVE_KEYS[key][1]; }
  const clamp = (v) => Math.max(-1, Math.min(1, v)) * speed();
  return [clamp(linear), clamp(angular)];
}

function release() {
  held.clear();
  setCommand([0, 0]);
}

window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
  const key = e.key.toLowerCase();
  if (key in DRIVE_KEYS) {
    e.preventDefault();
    if (!held.has(key)) { held.add(key); setCommand(keyCommand()); }
  } else if (key === ' ') {
    e.preventDefault();
    release();
  } else if (!e.repeat && key in { t: 1, g: 1, x: 1 }) {
    send({ type: 'loa', loa: { t: 1, g: 2, x: 0 }[key] });
  }
});
window.addEventListener('keyup', (e) => {
  const key = e.key.toLowerCase();
  if (held.delete(key)) setCommand(keyCommand());
});
window.addEventListener('blur', release);
window.addEventListener('pagehide', release);
document.addEventListener('visibilitychange', () => { if (document.hidden) release(); });

// The gamepad (Gamepad API): left stick, forward is up; button 0 stops.
function pollGamepad() {
  const pads = navigator.getGamepads ? [...navigator.getGamepads()].filter(Boolean) : [];
  if (!pads.length) { if (padActive) { padActive = false; setCommand([0, 0]); } return; }
  const pad = pads[0];
  const dead = (v) => (Math.abs(v) < 0.15 ? 0 : v);
  const next = [-dead(pad.axes[1] || 0) * speed(), -dead(pad.axes[0] || 0) * speed()];
  if (pad.buttons[0] && pad.buttons[0].pressed) { padActive = false; release(); return; }
  if (next[0] !== 0 || next[1] !== 0) { padActive = true; setCommand(next); }
  else if (padActive) { padActive = false; setCommand(keyCommand()); }
}

// Held input is repeated at 20 Hz: it is also the heartbeat the node's deadman waits for.
setInterval(() => {
  if (command[0] !== 0 || command[1] !== 0) send({ type: 'drive', linear: command[0], angular: command[1] });
}, 50);

for (const level of [0, 1, 2]) {
  $(`loa-${level}`).addEventListener('click', () => send({ type: 'loa', loa: level }));
}
function showSpeed() {
  $('speed-text').textContent = `${(speed() * (hello.max_linear || 0)).toFixed(2)} m/s`;
}
$('speed').addEventListener('input', () => {
  showSpeed();
  if (held.size) setCommand(keyCommand());
});

function frame() {
  pollGamepad();
  drawMap();
  drawStrip();
  showCameraAge();
  requestAnimationFrame(frame);
}

connect();
requestAnimationFrame(frame);
