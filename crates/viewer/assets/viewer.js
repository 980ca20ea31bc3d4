// The hymas viewer page: draws a field, robots, ball and overlays on a canvas, from live
// frames over a WebSocket, from a replay whose frames it fetches as it plays and scrubs, or
// from a whole shooting trial, with a timeline.
// window.hymasViewer exposes what was last drawn, for tests and curious users.
'use strict';

const $ = (id) => document.getElementById(id);
// The server's token, in this page only: what opens a file or starts work must carry it.
const TOKEN = document.querySelector('meta[name="hymas-token"]').content;
const canvas = $('field');
const ctx = canvas.getContext('2d');
const TEAM_COLOUR = { blue: '#1e63ff', yellow: '#f5d000' };
const ROBOT_SIZE = 0.075;

const V = (window.hymasViewer = {
  mode: 'idle',        // idle | live | replay
  header: null,        // SceneHeader of what is shown
  scene: null,         // replay mode: {header, walls, count, trial?, id?}
  source: null,        // replay mode: where frames come from (see wholeFrames, streamedFrames)
  index: 0,            // replay frame index
  framesReceived: 0,
  framesDrawn: 0,
  lastReceived: null,  // last live message of type frame
  matchesStarted: 0,   // live headers received
  firstReceived: null, // {seq, step} of the first frame of the current live match
  lastDrawn: null,     // {seq, step, time, ball, robots:[{team, number, x, y, theta, role}]}
  latencies: [],       // ms from simulation to drawn, live frames
  rafGaps: [],         // ms between animation frames
  status: null,
  errors: [],
  socket: null,
});

let pending = null;    // newest undrawn live frame message
let dirty = false;
let playing = false;
let playClock = 0;
// Event and note lines wait here and reach the page's lists in batches: flat out a frame
// can carry dozens, and one DOM change per line would cost more than drawing the field.
const lists = { events: { cap: 500, queue: [] }, notes: { cap: 200, queue: [] } };
let lastFlush = 0;

function showError(message) {
  V.errors.push(message);
  $('error').textContent = message;
}
function clearError() { $('error').textContent = ''; }

// ---- geometry ----
function view() {
  const h = V.header;
  const f = h ? h.header.field : { length: 2.2, width: 1.8, goal_depth: 0.15, wall_thickness: 0.025 };
  const spanX = f.length + 2 * (f.goal_depth + f.wall_thickness) + 0.1;
  const spanY = f.width + 2 * f.wall_thickness + 0.1;
  const s = Math.min(canvas.width / spanX, canvas.height / spanY);
  return { s, cx: canvas.width / 2, cy: canvas.height / 2, f };
}
function px(v, x, y) { return [v.cx + x * v.s, v.cy - y * v.s]; }

function drawField(v) {
  ctx.fillStyle = '#1b5e20';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const f = v.f;
  ctx.strokeStyle = 'rgba(255,255,255,0.8)';
  ctx.lineWidth = 1.5;
  const [x0, y0] = px(v, -f.length / 2, f.width / 2);
  ctx.strokeRect(x0, y0, f.length * v.s, f.width * v.s);
  ctx.beginPath();
  ctx.moveTo(...px(v, 0, f.width / 2)); ctx.lineTo(...px(v, 0, -f.width / 2)); ctx.stroke();
  if (f.center_circle_radius) {
    ctx.beginPath(); ctx.arc(v.cx, v.cy, f.center_circle_radius * v.s, 0, 2 * Math.PI); ctx.stroke();
  }
  for (const sign of [-1, 1]) {
    for (const area of [f.penalty_area, f.goal_area]) {
      if (!area) continue;
      const xa = sign < 0 ? -f.length / 2 : f.length / 2 - area.depth;
      const [ax, ay] = px(v, xa, area.width / 2);
      ctx.strokeRect(ax, ay, area.depth * v.s, area.width * v.s);
    }
  }
  ctx.fillStyle = '#eceff1';
  for (const wall of (V.header ? V.header.walls : [])) {
    if (wall.Box) {
      const b = wall.Box;
      const [bx, by] = px(v, b.center[0] - b.half_extents[0], b.center[1] + b.half_extents[1]);
      ctx.fillRect(bx, by, 2 * b.half_extents[0] * v.s, 2 * b.half_extents[1] * v.s);
    } else if (wall.Triangle) {
      const c = wall.Triangle.corners;
      ctx.beginPath(); ctx.moveTo(...px(v, ...c[0])); ctx.lineTo(...px(v, ...c[1])); ctx.lineTo(...px(v, ...c[2]));
      ctx.closePath(); ctx.fill();
    }
  }
}

function roleOf(frame, id) {
  const label = (frame.annotations.roles || []).find((r) => r.robot.team === id.team && r.robot.number === id.number);
  return label ? label.role : '';
}

function drawFrame(frame, seq) {
  const v = view();
  drawField(v);
  const trial = V.mode === 'replay' && V.scene && V.scene.trial;
  ctx.setLineDash([6, 4]);
  ctx.lineWidth = 1.5;
  for (const path of (frame.annotations.paths || [])) {
    if (path.points.length < 2) continue;
    ctx.strokeStyle = path.robot.team === 'blue' ? 'rgba(120,170,255,0.7)' : 'rgba(255,235,120,0.7)';
    ctx.beginPath(); ctx.moveTo(...px(v, ...path.points[0]));
    for (const p of path.points.slice(1)) ctx.lineTo(...px(v, ...p));
    ctx.stroke();
  }
  if (trial) {
    ctx.strokeStyle = '#ff5252';
    ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(...px(v, ...trial.predicted[0])); ctx.lineTo(...px(v, ...trial.predicted[1])); ctx.stroke();
    const [ox, oy] = px(v, ...trial.predicted[0]);
    ctx.setLineDash([]);
    ctx.fillStyle = '#ff5252'; ctx.font = '13px sans-serif';
    ctx.fillText('\u03b8s = ' + (trial.theta_s * 180 / Math.PI).toFixed(1) + '\u00b0', ox + 8, oy - 10);
  }
  ctx.setLineDash([]);
  const drawn = [];
  for (const r of frame.state.robots) {
    const [x, y] = px(v, r.pose.x, r.pose.y);
    const half = ROBOT_SIZE / 2 * v.s;
    ctx.save();
    ctx.translate(x, y); ctx.rotate(-r.pose.theta);
    ctx.fillStyle = r.condition && r.condition.powered === false ? '#777' : TEAM_COLOUR[r.id.team];
    ctx.fillRect(-half, -half, 2 * half, 2 * half);
    ctx.strokeStyle = '#111'; ctx.lineWidth = 1; ctx.strokeRect(-half, -half, 2 * half, 2 * half);
    ctx.strokeStyle = '#e53935'; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(half * 1.4, 0); ctx.stroke();
    ctx.restore();
    const role = roleOf(frame, r.id);
    ctx.fillStyle = '#fff'; ctx.font = 'bold 12px sans-serif'; ctx.textAlign = 'center';
    ctx.fillText(String(r.id.number), x, y - half - 4);
    if (role) { ctx.font = '10px sans-serif'; ctx.fillText(role, x, y + half + 12); }
    ctx.textAlign = 'start';
    drawn.push({ team: r.id.team, number: r.id.number, x: r.pose.x, y: r.pose.y, theta: r.pose.theta, role });
  }
  const b = frame.state.ball.position;
  const [bx, by] = px(v, b[0], b[1]);
  ctx.fillStyle = '#ff9800';
  ctx.beginPath(); ctx.arc(bx, by, Math.max(3, 0.0215 * v.s), 0, 2 * Math.PI); ctx.fill();
  ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.stroke();

  V.lastDrawn = { seq, step: frame.state.step, time: frame.state.time, ball: [b[0], b[1]], robots: drawn };
  V.framesDrawn += 1;
  canvas.dataset.step = String(frame.state.step);
  $('frame-counter').textContent = String(frame.state.step);
  $('sim-time').textContent = frame.state.time.toFixed(2);
  $('roles').innerHTML = '';
  for (const d of drawn) {
    if (!d.role) continue;
    const li = document.createElement('li'); li.textContent = `${d.team}:${d.number} ${d.role}`; $('roles').appendChild(li);
  }
}

function describeEvent(e) {
  switch (e.event) {
    case 'goal': return `goal in the ${e.side} goal, scored by ${e.scored_by}`;
    case 'ball_touched': return `ball touched by ${e.robot.team}:${e.robot.number}`;
    case 'ball_stuck': return `ball stuck at (${e.position[0].toFixed(2)}, ${e.position[1].toFixed(2)})`;
    case 'timeout': return 'time limit';
    default: return JSON.stringify(e);
  }
}
function queueLine(name, text, onclick) {
  const list = lists[name];
  list.queue.push({ text, onclick });
  if (list.queue.length > list.cap) list.queue.splice(0, list.queue.length - list.cap);
}
function addEvent(e, index) {
  const onclick = index === undefined ? null : () => seek(index);
  queueLine('events', `${e.time.toFixed(2)} s: ${describeEvent(e)}`, onclick);
}
function addNote(time, text) {
  queueLine('notes', `${time.toFixed(2)} s: ${text}`, null);
}
function queuedLines() { return lists.events.queue.length + lists.notes.queue.length; }
// Appends the queued lines in one change per list and keeps each list to its cap.
function flushLists(now) {
  lastFlush = now;
  for (const [name, list] of Object.entries(lists)) {
    if (!list.queue.length) continue;
    const ul = $(name);
    const fragment = document.createDocumentFragment();
    for (const line of list.queue) {
      const li = document.createElement('li');
      li.textContent = line.text;
      if (line.onclick) li.onclick = line.onclick;
      fragment.appendChild(li);
    }
    list.queue = [];
    ul.appendChild(fragment);
    for (let excess = ul.children.length - list.cap; excess > 0; excess--) ul.firstChild.remove();
  }
}
function clearLists() {
  lists.events.queue = []; lists.notes.queue = [];
  $('events').innerHTML = ''; $('notes').innerHTML = ''; $('roles').innerHTML = '';
}

// ---- animation ----
let lastRaf = null;
function animate(now) {
  if (lastRaf !== null) { V.rafGaps.push(now - lastRaf); if (V.rafGaps.length > 4000) V.rafGaps.shift(); }
  lastRaf = now;
  const queued = queuedLines();
  if (queued > 0 && (queued <= 8 || now - lastFlush >= 250)) flushLists(now);
  if (V.mode === 'live' && pending) {
    const msg = pending; pending = null;
    drawFrame(msg.frame, msg.seq);
    const latency = Date.now() - msg.made_ms;
    V.latencies.push(latency); if (V.latencies.length > 20000) V.latencies.shift();
    $('latency').textContent = `sim-to-screen ${latency.toFixed(0)} ms`;
  } else if (V.mode === 'replay' && V.source) {
    if (playing) {
      playClock += V.header.header.control_hz * (V.rafGaps.length ? V.rafGaps[V.rafGaps.length - 1] : 16.7) / 1000;
      const stepBy = Math.floor(playClock);
      if (stepBy > 0) {
        const next = Math.min(V.index + stepBy, V.source.count - 1);
        // Frames not fetched yet: wait for them rather than skip.
        if (V.source.get(next)) { playClock -= stepBy; seek(next); } else { V.source.want(next); playClock = stepBy; }
      }
      if (V.index >= V.source.count - 1) setPlaying(false);
    }
    if (dirty) {
      const frame = V.source.get(V.index);
      if (frame) { dirty = false; drawFrame(frame, V.index); }
    }
  }
  requestAnimationFrame(animate);
}
requestAnimationFrame(animate);

// ---- live ----
function connect() {
  return new Promise((resolve) => {
    if (V.socket && V.socket.readyState === WebSocket.OPEN) return resolve(V.socket);
    const socket = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
    V.socket = socket;
    socket.onopen = () => { $('live-status').textContent = 'connected'; resolve(socket); };
    socket.onclose = () => { $('live-status').textContent = 'disconnected'; V.socket = null; };
    socket.onerror = () => showError('the live connection failed');
    socket.onmessage = (event) => {
      let msg;
      try { msg = JSON.parse(event.data); } catch (e) { showError('unreadable message from the server'); return; }
      if (msg.type === 'header') {
        leaveReplay();
        V.mode = 'live'; V.header = msg; V.framesReceived = 0; V.latencies = [];
        V.matchesStarted += 1; V.firstReceived = null; pending = null;
        clearLists(); clearError();
        $('mode').textContent = 'live'; $('title').textContent = msg.header.title;
      } else if (msg.type === 'frame') {
        if (V.mode !== 'live') return;
        V.framesReceived += 1; V.lastReceived = msg; pending = msg;
        if (!V.firstReceived) V.firstReceived = { seq: msg.seq, step: msg.frame.state.step };
        for (const e of msg.frame.events || []) addEvent(e);
        for (const n of msg.frame.annotations.notes || []) addNote(msg.frame.state.time, n);
      } else if (msg.type === 'status') {
        V.status = msg;
        $('live-status').textContent = `${msg.running ? 'running' : 'paused'} at ${msg.speed === 0 ? 'flat out' : msg.speed + 'x'}`;
      } else if (msg.type === 'error') {
        showError(msg.message);
      }
    };
  });
}
async function sendCommand(command) {
  const socket = await connect();
  socket.send(JSON.stringify({ ...command, token: TOKEN }));
}
function liveSettings() {
  return {
    league: $('league').value,
    team_size: Number($('team-size').value),
    seed: Number($('seed').value),
    failures: $('failures').value,
    teams: $('teams').value,
  };
}
$('teams').onchange = () => {
  $('failures').placeholder = $('teams').value === 'chase'
    ? 'blue:1 off @2, yellow:0 weak-left 0.5 @3' : 'blue:2@30s, yellow:0@1m';
};
$('league').onchange = () => { $('team-size').value = $('league').value === 'small' ? 3 : 5; };
$('live-form').onsubmit = (e) => {
  e.preventDefault();
  sendCommand({ cmd: 'start', settings: liveSettings() }).then(() => sendCommand({ cmd: 'speed', value: Number($('speed').value) }));
};
$('pause').onclick = () => sendCommand({ cmd: 'pause' });
$('resume').onclick = () => sendCommand({ cmd: 'resume' });
$('step').onclick = () => sendCommand({ cmd: 'step' });
$('reset').onclick = () => sendCommand({ cmd: 'reset' });
$('speed').onchange = () => sendCommand({ cmd: 'speed', value: Number($('speed').value) });

// ---- replays and trials ----
// A trial comes whole; a replay's frames come from the server in chunks as the page plays
// and scrubs, the chunks near the current frame kept. Either way the page asks the source
// for frame i and draws it once it is there.
const CHUNK = 600;
const KEEP_CHUNKS = 8;
function wholeFrames(frames) {
  return { count: frames.length, get: (i) => frames[i] || null, want() {}, chunksHeld: () => 1 };
}
function streamedFrames(id, count) {
  const chunks = new Map();
  const loading = new Set();
  let notedUpTo = -1;
  const source = {
    count,
    get(i) { const c = chunks.get(Math.floor(i / CHUNK)); return (c && c[i % CHUNK]) || null; },
    want(i) { const k = Math.floor(i / CHUNK); load(k); if (i % CHUNK >= CHUNK / 2) load(k + 1); },
    chunksHeld: () => chunks.size,
  };
  async function load(k) {
    const want = Math.min(CHUNK, count - k * CHUNK);
    const have = chunks.get(k);
    if (k < 0 || want <= 0 || loading.has(k) || (have && have.length >= want)) return;
    loading.add(k);
    const frames = have || [];
    chunks.set(k, frames);
    try {
      // The server may send fewer than asked (large frames): ask again for the rest.
      while (frames.length < want) {
        const from = k * CHUNK + frames.length;
        const page = await getJson(`/api/replay/${id}/frames?from=${from}&count=${want - frames.length}`);
        if (V.source !== source || !page.frames.length) return;
        frames.push(...page.frames);
        dirty = true;
      }
      noteFrames(k * CHUNK, frames);
      forgetFarChunks(k);
    } catch (e) { showError(e.message); } finally { loading.delete(k); }
  }
  // Notes of the frames read so far, in order, each once.
  function noteFrames(first, frames) {
    frames.forEach((f, j) => {
      if (first + j <= notedUpTo) return;
      for (const n of f.annotations.notes || []) addNote(f.state.time, n);
    });
    notedUpTo = Math.max(notedUpTo, first + frames.length - 1);
  }
  function forgetFarChunks(keep) {
    const here = Math.floor(V.index / CHUNK);
    while (chunks.size > KEEP_CHUNKS) {
      let farthest = null;
      for (const k of chunks.keys()) {
        if (k !== keep && k !== here && !loading.has(k) && (farthest === null || Math.abs(k - here) > Math.abs(farthest - here))) farthest = k;
      }
      if (farthest === null) break;
      chunks.delete(farthest);
    }
  }
  return source;
}
V.frameAt = (i) => V.source && V.source.get(i);
function leaveReplay() {
  setPlaying(false);
  V.scene = null; V.source = null;
  $('timeline').disabled = true; $('replay-play').disabled = true;
  $('verdict').textContent = ''; $('verdict').className = ''; $('warning').textContent = '';
}
function setPlaying(on) { playing = on; playClock = 0; $('replay-play').textContent = on ? 'pause' : 'play'; }
function seek(index) {
  if (!V.source) return;
  const n = V.source.count;
  V.index = Math.max(0, Math.min(n - 1, Math.floor(index)));
  $('timeline').value = String(V.index);
  $('timeline-label').textContent = `${V.index + 1} / ${n}`;
  V.source.want(V.index);
  dirty = true;
}
V.seek = seek;
// Leaves whatever was shown for a replay of `count` frames from `source`.
function showReplay(scene, source) {
  if (V.socket && V.mode === 'live') V.socket.send(JSON.stringify({ cmd: 'pause', token: TOKEN }));
  leaveReplay();
  clearLists(); clearError();
  if (!source.count) { showError('the replay has no frames'); return false; }
  V.mode = 'replay'; V.scene = scene; V.source = source;
  V.header = { header: scene.header, walls: scene.walls };
  $('mode').textContent = scene.trial ? 'trial' : 'replay';
  $('title').textContent = scene.header.title;
  const t = $('timeline');
  t.min = '0'; t.max = String(source.count - 1); t.disabled = false; $('replay-play').disabled = false;
  return true;
}
function openReplay(opened) {
  const scene = { header: opened.header, walls: opened.walls, id: opened.id, count: opened.frame_count };
  const shown = showReplay(scene, streamedFrames(opened.id, opened.frame_count));
  if (opened.warning) $('warning').textContent = opened.warning;
  if (!shown) return;
  for (const e of opened.events) addEvent(e.event, e.frame);
  if (opened.events_left_out) queueLine('events', `... and ${opened.events_left_out} more events, not listed`, null);
  flushLists(performance.now());
  seek(0);
}
function openTrialScene(scene) {
  const source = wholeFrames(scene.frames);
  if (!showReplay({ header: scene.header, walls: scene.walls, trial: scene.trial, count: source.count }, source)) return;
  scene.frames.forEach((f, i) => {
    for (const e of f.events || []) addEvent(e, i);
    for (const n of f.annotations.notes || []) addNote(f.state.time, n);
  });
  flushLists(performance.now());
  const tr = scene.trial;
  const stored = `${tr.stored_success ? 'goal' : 'no goal'} (${tr.stored_reason})`;
  const rerun = `${tr.rerun_success ? 'goal' : 'no goal'} (${tr.rerun_reason})`;
  $('verdict').className = tr.reproduced ? 'ok' : 'bad';
  $('verdict').textContent = tr.reproduced
    ? `The re-run reached the stored outcome: ${stored}.`
    : `The re-run did NOT reach the stored outcome: stored ${stored}, re-run ${rerun}.`;
  seek(0);
}
async function fetchInto(request, open) {
  try {
    const response = await request;
    const body = await response.json().catch(() => ({ error: `the server answered ${response.status}` }));
    if (!response.ok || body.error) { showError(body.error || `the server answered ${response.status}`); return; }
    open(body);
  } catch (e) { showError(`request failed: ${e}`); }
}
const withToken = { 'X-Hymas-Token': TOKEN };
V.openReplayPath = (path) => fetchInto(fetch('/api/replay?path=' + encodeURIComponent(path), { headers: withToken }), openReplay);
V.openTrial = (experiment, index) => fetchInto(fetch(`/api/trial/${experiment}/${index}`), openTrialScene);
$('open-path').onclick = () => V.openReplayPath($('replay-path').value);
$('replay-file').onchange = () => {
  const file = $('replay-file').files[0];
  if (file) fetchInto(fetch('/api/replay', { method: 'POST', body: file, headers: withToken }), openReplay);
};
$('timeline').oninput = () => { setPlaying(false); seek(Number($('timeline').value)); };
$('replay-play').onclick = () => {
  if (!V.source) return;
  if (!playing && V.index >= V.source.count - 1) seek(0);
  setPlaying(!playing);
};
$('open-trial').onclick = () => V.openTrial($('trial-experiment').value, $('trial-index').value);

// ---- experiments ----
async function getJson(url) {
  const response = await fetch(url);
  const body = await response.json().catch(() => ({ error: `the server answered ${response.status}` }));
  if (!response.ok || (body && body.error)) throw new Error(body.error || `the server answered ${response.status}`);
  return body;
}
$('refresh-experiments').onclick = async () => {
  try {
    const rows = await getJson('/api/experiments');
    const tbody = $('experiments').querySelector('tbody');
    tbody.innerHTML = '';
    for (const r of rows) {
      const tr = document.createElement('tr');
      const pct = (x) => (100 * x).toFixed(1) + '%';
      for (const text of [r.id, r.kind, r.policy, r.seed, r.rate.trials, `${r.rate.successes} (${pct(r.rate.rate)})`, `${pct(r.rate.ci95_low)} - ${pct(r.rate.ci95_high)}`]) {
        const td = document.createElement('td'); td.textContent = String(text); tr.appendChild(td);
      }
      const td = document.createElement('td'); const button = document.createElement('button');
      button.textContent = 'trials'; button.onclick = () => listTrials(r.id); td.appendChild(button); tr.appendChild(td);
      tbody.appendChild(tr);
    }
    drawExperimentsChart(rows);
    clearError();
  } catch (e) { showError(e.message); }
};
// Success rate of every experiment with its 95% interval, the paper's 59.7% dashed.
function drawExperimentsChart(rows) {
  const canvas = $('experiments-chart');
  canvas.hidden = rows.length === 0;
  const g = canvas.getContext('2d');
  const [w, h, left, bottom] = [canvas.width, canvas.height, 30, 30];
  g.clearRect(0, 0, w, h);
  g.font = '10px sans-serif';
  g.fillStyle = '#333';
  const y = (rate) => h - bottom - rate * (h - bottom - 10);
  for (const tick of [0, 0.5, 1]) g.fillText(`${tick * 100}%`, 0, y(tick) + 3);
  const slot = (w - left) / Math.max(rows.length, 1);
  rows.forEach((r, k) => {
    const x = left + k * slot;
    g.fillStyle = '#4682b4';
    g.fillRect(x + slot * 0.15, y(r.rate.rate), slot * 0.7, y(0) - y(r.rate.rate));
    g.strokeStyle = '#000';
    g.beginPath();
    g.moveTo(x + slot / 2, y(r.rate.ci95_low));
    g.lineTo(x + slot / 2, y(r.rate.ci95_high));
    g.stroke();
    g.fillStyle = '#333';
    g.fillText(`${r.id} ${r.policy}`.slice(0, Math.max(3, Math.floor(slot / 6))), x + 2, h - bottom + 12);
  });
  g.setLineDash([4, 3]);
  g.strokeStyle = '#c00';
  g.beginPath();
  g.moveTo(left, y(0.597));
  g.lineTo(w, y(0.597));
  g.stroke();
  g.setLineDash([]);
  V.experimentBars = rows.length;
}

async function listTrials(id) {
  try {
    const rows = await getJson(`/api/experiments/${id}/trials`);
    const list = $('trial-list'); list.innerHTML = `<b>experiment ${id}</b>: `;
    for (const t of rows.slice(0, 300)) {
      const button = document.createElement('button');
      button.textContent = `${t.index}${t.success ? ' \u2713' : ''}`;
      button.title = `${t.reason}, theta_s ${(t.theta_s * 180 / Math.PI).toFixed(1)}\u00b0`;
      button.onclick = () => V.openTrial(id, t.index);
      list.appendChild(button);
    }
    if (rows.length > 300) list.appendChild(document.createTextNode(` ... ${rows.length - 300} more (open by index above)`));
  } catch (e) { showError(e.message); }
}

drawField(view());
