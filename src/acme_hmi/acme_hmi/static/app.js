// ACME operator panel: one WebSocket to the panel server; state pushed >= 10 Hz, commands answered on it.
// No framework and nothing fetched from elsewhere: this file, app.css and index.html are the whole page.
'use strict';

const STALE_MS = 1000;            // no state message this long: the page shows stale data
const RECONNECT_MAX_MS = 2000;
const JOG_ALIVE_MS = 100;         // a held jog key says so this often (the server stops it after 0.5 s of silence)

const $ = (id) => document.getElementById(id);
const svgNS = 'http://www.w3.org/2000/svg';
// This tab's identity: random, in memory only. A duplicated or reloaded tab is a new client (no control, no
// role), which sessionStorage (copied into a duplicated tab) would not give. The access token is not here
// at all: it travels in the HttpOnly cookie the first load set.
const randomHex = (bytes) => Array.from(crypto.getRandomValues(new Uint8Array(bytes)),
  (b) => b.toString(16).padStart(2, '0')).join('');
const clientId = randomHex(16);
const clientName = 'panel-' + randomHex(2);

const panel = {
  stateCount: 0, socket: null, lastMessageAt: 0, attempts: 0, nextId: 1, pending: new Map(), state: null,
  holes: { holes: [], order: [], version: -1 }, preview: null, selectedProgram: null, pickedHole: null,
  jog: null, jogTimer: null, dialog: null, askedBy: null, shownNotice: null, releaseReply: null,
};

// --- connection -------------------------------------------------------------------------------------------
function connect() {
  const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
  const query = new URLSearchParams({ client: clientId, name: clientName });
  const socket = new WebSocket(`${scheme}://${location.host}/ws?${query}`);
  panel.socket = socket;
  let opened = false;
  socket.onopen = () => { opened = true; panel.attempts = 0; $('access-banner').hidden = true; };
  socket.onmessage = (event) => { panel.lastMessageAt = performance.now(); handle(JSON.parse(event.data)); };
  socket.onclose = () => {
    panel.socket = null;
    if (!opened) checkAccess();
    for (const { reject } of panel.pending.values()) reject('connection lost');
    panel.pending.clear();
    stopJog(false);
    const delay = Math.min(RECONNECT_MAX_MS, 200 * 2 ** panel.attempts++);
    setTimeout(connect, delay);
  };
}

function send(command, args = {}) {
  return new Promise((resolve, reject) => {
    if (!panel.socket || panel.socket.readyState !== WebSocket.OPEN) { reject('not connected'); return; }
    const id = panel.nextId++;
    panel.pending.set(id, { resolve, reject });
    panel.socket.send(JSON.stringify({ type: 'command', id, command, args }));
  });
}

function command(name, args) {
  return send(name, args).then((reply) => { toast(reply.message, !reply.ok); return reply; },
    (reason) => { toast(`${name}: ${reason}`, true); return { ok: false, message: reason }; });
}

// A socket refused before it opened: a restarted panel has a new token (the old cookie no longer opens it).
function checkAccess() {
  fetch('/api/reports', { cache: 'no-store' }).then((r) => {
    if (r.status === 403) r.text().then((text) => { setText('access-banner', `${text}. A restarted panel has a new ` +
      'token: open the address it printed.'); $('access-banner').hidden = false; });
  }).catch(() => {});
}

function handle(message) {
  if (message.type === 'state') renderState(message);
  else if (message.type === 'reply') {
    const waiting = panel.pending.get(message.id);
    panel.pending.delete(message.id);
    if (waiting) waiting.resolve(message);
  } else if (message.type === 'holes') { panel.holes = message; renderHoles(); }
  else if (message.type === 'preview') { panel.preview = message; renderPreview(); }
  else if (message.type === 'log') renderLog(message.entries);
}

// --- rendering --------------------------------------------------------------------------------------------
const fmt = (value, digits = 0) => (value === null || value === undefined || Number.isNaN(value)) ? '-'
  : Number(value).toFixed(digits);
const duration = (s) => s >= 60 ? `${Math.floor(s / 60)} min ${Math.round(s % 60)} s` : `${Math.round(s)} s`;

function setText(id, text) { const node = $(id); if (node.textContent !== text) node.textContent = text; }

function renderState(s) {
  panel.state = s;
  panel.stateCount++;
  const access = s.access;
  document.body.classList.toggle('readonly', !access.in_control);
  $('control').classList.toggle('in-control', access.in_control);
  setText('control', access.in_control ? 'In control'
    : access.waiting_for ? `Asked ${access.waiting_for} (${Math.ceil(access.request_left_s)} s)`
    : access.controller ? `Take control (${access.controller})` : 'Take control');
  setText('role', access.role);
  document.body.classList.toggle('engineer', access.role === 'engineer');
  $('login').disabled = !access.pin_set;
  $('pin').disabled = !access.pin_set;
  $('pin-state').hidden = access.pin_set;
  renderControlRequest(access);
  const handshake = s.handshake ? s.handshake.state : (s.sequencer ? 'IDLE' : 'NO SEQUENCER');
  setText('handshake', handshake);
  $('handshake').className = 'chip ' + ({ FAULT: 'bad', DONE: 'ok', RELEASED: 'ok', DRILLING: 'warn' }[handshake] || '');
  const job = s.job;
  setText('job-name', job.job_id ? `${job.program}${job.panel_id ? ' · panel ' + job.panel_id : ''}` : 'no job');
  setText('hole-progress', job.status === 'running' && job.total ? `hole ${Math.min(job.index + 1, job.total)} / ${job.total}`
    : `hole - / ${job.total || '-'}`);
  setText('phase', job.phase || '-');
  setText('time-left', job.status === 'running' ? `${duration(job.remaining_s)} left` : (job.result || job.status));
  const clamp = s.clamp;
  setText('clamp-force', clamp && !clamp.stale ? fmt(clamp.force_n) : 'stale');
  setText('clamp-threshold', clamp ? fmt(clamp.threshold_n) : '-');
  renderTrend(s.trend, clamp ? clamp.threshold_n : null);
  renderCups(s.vacuum);
  const tool = s.tool;
  setText('drill', tool ? (tool.drill_on ? 'ON' : 'off') : '-');
  setText('feed', tool ? `${fmt(tool.feed_mm, 1)} mm${tool.feed_at_end ? ' (end)' : ''}` : '-');
  setText('nose', tool ? (tool.nose_pressed ? 'pressed' : 'free') : '-');
  setText('zsync', tool ? `${tool.z_sync ? 'in sync' : 'OUT OF SYNC'} (${fmt(tool.z_sync_error_mm, 2)} mm)` : '-');
  const q = s.joints;
  const position = q ? `X ${fmt(q.x_mm, 1)} Y ${fmt(q.y_mm, 1)} Z ${fmt(q.z_mm, 1)} mm A ${fmt(q.a_deg, 1)} B ${fmt(q.b_deg, 1)}°`
    : 'no joint states';
  setText('tcp', position); setText('jog-position', `carriage ${position}${s.jogging ? ' · jogging ' + s.jogging : ''}`);
  const avc = s.avc;
  setText('avc', avc ? `${avc.engaged ? 'engaged' : 'off'} (${avc.controller}) · RMS ${fmt(avc.rms, 3)} m/s² · ` +
    `stroke ${fmt(avc.stroke_mm, 2)} mm · force ${fmt(avc.force_n, 1)} N${avc.supervisor ? ' · ' + avc.supervisor : ''}`
    : 'not running');
  setText('fault', s.fault || 'none');
  const banner = $('fault-banner');
  banner.hidden = !s.fault;
  if (s.fault) setText('fault-banner', `FAULT: ${s.fault}`);
  const missing = Object.entries(s.fresh).filter(([name, ok]) => !ok && ['joints', 'clamp', 'tool'].includes(name));
  setText('live', missing.length ? 'NO BRIDGE DATA' : 'LIVE');
  $('live').className = 'chip ' + (missing.length ? 'warn' : 'ok');
  renderRunButtons(s);
  renderPrograms(s.programs);
}

// The holder is asked before another client takes control; unanswered, control passes when the time is up.
function renderControlRequest(access) {
  if (access.notice && access.notice !== panel.shownNotice) toast(access.notice, true);
  panel.shownNotice = access.notice;
  if (access.asked_by && !panel.askedBy) {
    panel.askedBy = access.asked_by;
    ask(`${access.asked_by} asks for control. Hand it over?`, [['hand-over', 'Hand over'], ['keep', 'Keep control']])
      .then((choice) => { if (choice) command('answer_control', { hand_over: choice === 'hand-over' }); });
  }
  if (panel.askedBy && !access.asked_by) { panel.askedBy = null; closeDialog('request-over'); }
  if (access.asked_by) {
    setText('dialog-note', `Control passes to ${access.asked_by} in ${Math.ceil(access.request_left_s)} s unless you keep it.`);
  }
}

// A modal question; resolves with the chosen button's key (null when closed by something else).
function ask(text, buttons, withInput = null) {
  closeDialog(null);
  setText('dialog-text', text);
  setText('dialog-note', '');
  const box = $('dialog-buttons');
  box.textContent = '';
  const input = $('dialog-input');
  input.hidden = withInput === null;
  if (withInput !== null) input.value = withInput;
  return new Promise((resolve) => {
    panel.dialog = resolve;
    for (const [key, label] of buttons) {
      const button = document.createElement('button');
      button.className = 'cmd-any dialog-button';
      button.dataset.choice = key;
      button.textContent = label;
      button.addEventListener('click', () => closeDialog(key));
      box.appendChild(button);
    }
    $('dialog').hidden = false;
    if (withInput !== null) { input.focus(); input.select(); }
  });
}

function closeDialog(choice) {
  const resolve = panel.dialog;
  panel.dialog = null;
  $('dialog').hidden = true;
  if (resolve) resolve(choice);
}

// Start asks for the panel id (typed, or a scanner's keystrokes ending in Enter); a Start that meets an
// unfinished job of this program and panel is refused by the server, and the page offers Resume.
function startJob(resume) {
  ask(resume ? 'Resume the job of panel:' : 'Panel id (type or scan):',
    [['go', resume ? 'Resume' : 'Start'], ['cancel', 'Cancel']], $('panel-id').value).then((choice) => {
    const panelId = $('dialog-input').value.trim();
    if (choice !== 'go') return;
    $('panel-id').value = panelId;
    command('start', { panel_id: panelId, resume }).then((reply) => {
      if (reply.data && reply.data.unfinished_job) {
        ask(`${reply.message}`, [['resume', `Resume ${reply.data.unfinished_job}`], ['cancel', 'Cancel']])
          .then((again) => { if (again === 'resume') command('start', { panel_id: reply.data.panel_id, resume: true }); });
      }
    });
  });
}

// Release asks first; the sequencer refuses it (and says why) unless the cobot holds ACME.
function releaseVacuum() {
  ask('Vacuum off: ACME must be held by the cobot (gripper closed). Release?',
    [['release', 'Release vacuum'], ['cancel', 'Cancel']]).then((choice) => {
    if (choice === 'release') command('release', { confirmed: true }).then((reply) => { panel.releaseReply = reply; });
  });
}

function renderRunButtons(s) {
  const job = s.job, running = job.status === 'running';
  const handshake = s.handshake ? s.handshake.state : '';
  $('start').disabled = running || !(panel.preview && panel.preview.ok);
  $('resume').disabled = $('start').disabled;
  $('confirm').disabled = job.phase !== 'awaiting_placement';
  $('confirm').classList.toggle('attention', job.phase === 'awaiting_placement');
  $('cancel').disabled = !running;
  $('release').disabled = running || handshake !== 'DONE';
  $('home').disabled = running;
  const refused = panel.releaseReply && !panel.releaseReply.ok ? panel.releaseReply.message : '';
  const lines = [job.message, running ? `${job.phase} · hole ${job.hole_id || '-'}` : job.result, refused]
    .filter(Boolean);
  setText('run-message', lines.join(' — ') || 'Choose a program on the Job screen, then Start.');
}

function renderTrend(trend, threshold) {
  const svg = $('trend');
  const maxForce = Math.max(1000, threshold ? threshold * 1.4 : 0, ...trend.map((p) => p[1]));
  const x = (t) => 360 + t * 36, y = (f) => 105 - (Math.max(f, 0) / maxForce) * 100;
  let line = svg.querySelector('.force'), limit = svg.querySelector('.threshold');
  if (!line) {
    line = document.createElementNS(svgNS, 'polyline'); line.setAttribute('class', 'force'); svg.appendChild(line);
    limit = document.createElementNS(svgNS, 'line'); limit.setAttribute('class', 'threshold'); svg.appendChild(limit);
  }
  line.setAttribute('points', trend.map(([t, f]) => `${x(t).toFixed(1)},${y(f).toFixed(1)}`).join(' '));
  const ty = threshold ? y(threshold) : -10;
  limit.setAttribute('x1', 0); limit.setAttribute('x2', 360); limit.setAttribute('y1', ty); limit.setAttribute('y2', ty);
}

function renderCups(vacuum) {
  const box = $('cups');
  setText('vacuum-valve', vacuum ? `valve ${vacuum.valve_open ? 'open' : 'closed'} · attach at ${fmt(vacuum.threshold_kpa)} kPa` : '');
  if (!vacuum) { box.textContent = 'no data'; return; }
  if (box.children.length !== vacuum.cups.length) {
    box.textContent = '';
    for (const cup of vacuum.cups) {
      const row = document.createElement('div');
      row.className = 'cup';
      row.innerHTML = '<span></span><div class="bar"><div></div></div><span></span>';
      row.children[0].textContent = cup.name;
      box.appendChild(row);
    }
  }
  vacuum.cups.forEach((cup, i) => {
    const row = box.children[i];
    row.classList.toggle('attached', cup.attached);
    row.querySelector('.bar div').style.width = `${Math.min(100, Math.max(0, cup.kpa / 90 * 100))}%`;
    row.children[2].textContent = `${fmt(cup.kpa)} kPa`;
  });
}

let shownPrograms = '';
function renderPrograms(names) {
  const key = names.join('\n');
  if (key === shownPrograms) return;
  shownPrograms = key;
  const list = $('programs');
  list.textContent = '';
  for (const name of names) {
    const button = document.createElement('button');
    button.className = 'cmd program';
    button.dataset.name = name;
    button.textContent = name;
    button.classList.toggle('selected', name === panel.selectedProgram);
    button.addEventListener('click', () => selectProgram(name));
    list.appendChild(button);
  }
}

function selectProgram(name) {
  panel.selectedProgram = name;
  for (const button of $('programs').children) button.classList.toggle('selected', button.dataset.name === name);
  command('select_program', { name });
}

function renderPreview() {
  const p = panel.preview;
  panel.selectedProgram = p.name;
  for (const button of $('programs').children) button.classList.toggle('selected', button.dataset.name === p.name);
  setText('preview-summary', p.ok
    ? `${p.name}: ${p.holes.length} holes, drilling order shown; estimated ${duration(p.estimate_s)} ` +
      `(${fmt(p.per_hole_s, 1)} s per hole) plus homing and placement`
    : `${p.name}: cannot be drilled`);
  const errors = $('preview-errors');
  errors.textContent = '';
  for (const error of p.errors) {
    const item = document.createElement('li');
    item.className = 'error';
    item.dataset.line = error.line ?? '';
    item.dataset.field = error.field ?? '';
    item.textContent = `${error.line ? 'line ' + error.line : ''}${error.field ? ', field ' + error.field : ''}: ${error.message}`;
    errors.appendChild(item);
  }
  drawMap($('job-map'), p.holes, p.order, p.workspace_mm, (hole, i) => (p.ok ? 'hole' : 'hole error'), null);
}

function renderHoles() {
  const h = panel.holes;
  const workspace = panel.preview ? panel.preview.workspace_mm : null;
  drawMap($('holes-map'), h.holes, h.order, workspace,
    (hole) => `hole ${hole.outcome || 'pending'}${hole.current ? ' current' : ''}${hole.id === panel.pickedHole ? ' picked' : ''}`,
    (hole) => { panel.pickedHole = hole.id; renderHoleRecord(hole); renderHoles(); });
  const picked = h.holes.find((hole) => hole.id === panel.pickedHole);
  if (picked) renderHoleRecord(picked);
}

function renderHoleRecord(hole) {
  $('hole-record').textContent = `${hole.id} (line ${hole.line}): X ${fmt(hole.x_mm, 2)} Y ${fmt(hole.y_mm, 2)} ` +
    `Z ${fmt(hole.z_mm, 2)} mm, A ${fmt(hole.a_deg, 2)} B ${fmt(hole.b_deg, 2)}° — ${hole.outcome || 'pending'}` +
    `${hole.peak_clamp_force_n ? `, peak clamp ${fmt(hole.peak_clamp_force_n)} N` : ''}` +
    `${hole.drill_time_s ? `, drilled ${fmt(hole.drill_time_s, 1)} s` : ''}${hole.reason ? ` — ${hole.reason}` : ''}`;
}

// Hole map: TCP X to the right, Y up, in the workspace box; the drilling order as a path and numbers.
function drawMap(svg, holes, order, workspace, classOf, onPick) {
  svg.textContent = '';
  if (!holes.length) return;
  const xs = holes.map((h) => h.x_mm), ys = holes.map((h) => h.y_mm);
  const box = workspace || { x: [Math.min(...xs) - 10, Math.max(...xs) + 10], y: [Math.min(...ys) - 10, Math.max(...ys) + 10] };
  const [x0, x1] = [Math.min(box.x[0], ...xs), Math.max(box.x[1], ...xs)];
  const [y0, y1] = [Math.min(box.y[0], ...ys), Math.max(box.y[1], ...ys)];
  const scale = Math.min(380 / (x1 - x0), 240 / (y1 - y0));
  const px = (x) => 10 + (x - x0) * scale, py = (y) => 250 - (y - y0) * scale;
  const rect = document.createElementNS(svgNS, 'rect');
  rect.setAttribute('class', 'workspace');
  rect.setAttribute('x', px(box.x[0])); rect.setAttribute('y', py(box.y[1]));
  rect.setAttribute('width', (box.x[1] - box.x[0]) * scale); rect.setAttribute('height', (box.y[1] - box.y[0]) * scale);
  svg.appendChild(rect);
  if (order.length) {
    const path = document.createElementNS(svgNS, 'polyline');
    path.setAttribute('class', 'path');
    path.setAttribute('points', order.map((i) => `${px(holes[i].x_mm)},${py(holes[i].y_mm)}`).join(' '));
    svg.appendChild(path);
  }
  const step = new Map(order.map((index, n) => [index, n + 1]));
  const radius = Math.max(4, Math.min(9, 25 * scale / 2.6));
  holes.forEach((hole, i) => {
    const circle = document.createElementNS(svgNS, 'circle');
    circle.setAttribute('cx', px(hole.x_mm)); circle.setAttribute('cy', py(hole.y_mm)); circle.setAttribute('r', radius);
    circle.setAttribute('class', classOf(hole, i));
    circle.dataset.id = hole.id;
    if (onPick) circle.addEventListener('click', () => onPick(hole));
    const title = document.createElementNS(svgNS, 'title');
    title.textContent = hole.id;
    circle.appendChild(title);
    svg.appendChild(circle);
    if (step.has(i) && holes.length <= 60) {
      const label = document.createElementNS(svgNS, 'text');
      label.setAttribute('x', px(hole.x_mm)); label.setAttribute('y', py(hole.y_mm) - radius - 2);
      label.textContent = step.get(i);
      svg.appendChild(label);
    }
  });
}

function renderLog(entries) {
  const list = $('log');
  list.textContent = '';
  for (const entry of entries) {
    const item = document.createElement('li');
    item.className = entry.ok ? '' : 'refused';
    item.textContent = `${entry.utc.slice(11, 19)} ${entry.who} (${entry.role}) ${entry.command}: ${entry.message}`;
    list.appendChild(item);
  }
}

let toastTimer = null;
function toast(text, refused) {
  if (!text) return;
  const box = $('toast');
  box.textContent = text;
  box.className = refused ? 'refused' : '';
  box.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { box.hidden = true; }, refused ? 6000 : 3000);
}

function watchStaleness() {
  const stale = performance.now() - panel.lastMessageAt > STALE_MS;
  document.body.classList.toggle('stale', stale);
  $('stale-banner').hidden = !stale;
  if (stale) { setText('live', panel.socket ? 'STALE' : 'OFFLINE'); $('live').className = 'chip bad'; }
}

// --- history ----------------------------------------------------------------------------------------------
function loadHistory() {
  fetch('/api/reports', { cache: 'no-store' }).then((r) => r.json()).then((runs) => {
    const body = $('history').querySelector('tbody');
    body.textContent = '';
    for (const run of runs) {
      const row = body.insertRow();
      row.insertCell().textContent = `${run.stem} (${new Date(run.modified * 1000).toLocaleString()})`;
      const files = row.insertCell();
      for (const file of run.files) {
        const link = document.createElement('a');
        link.href = `/reports/${encodeURIComponent(file)}`;
        link.download = file;
        link.className = 'report';
        link.textContent = file.slice(run.stem.length + 1);
        files.appendChild(link);
      }
    }
  }).catch(() => toast('history: no answer', true));
}

// --- jog: hold to move ------------------------------------------------------------------------------------
function startJog(button) {
  if (panel.jog) return;
  panel.jog = button;
  button.classList.add('held');
  const speed = Number($('jog-speed').value) / 100;
  command('jog_start', { axis: button.dataset.axis, direction: Number(button.dataset.dir), speed_scale: speed });
  panel.jogTimer = setInterval(() => {
    if (panel.socket && panel.socket.readyState === WebSocket.OPEN) {
      panel.socket.send(JSON.stringify({ type: 'command', id: 0, command: 'jog_alive', args: {} }));
    }
  }, JOG_ALIVE_MS);
}

function stopJog(tell = true) {
  if (!panel.jog) return;
  panel.jog.classList.remove('held');
  panel.jog = null;
  clearInterval(panel.jogTimer);
  if (tell) command('jog_stop', {});
}

// --- wiring -----------------------------------------------------------------------------------------------
function showScreen(name) {
  for (const tab of document.querySelectorAll('.tab')) tab.classList.toggle('active', tab.dataset.screen === name);
  for (const screen of document.querySelectorAll('.screen')) screen.classList.toggle('active', screen.id === `screen-${name}`);
  if (name === 'history') loadHistory();
}

function upload(file) {
  const query = new URLSearchParams({ client: clientId, name: file.name });
  file.arrayBuffer().then((data) => fetch(`/api/upload?${query}`, { method: 'PUT', body: data }))
    .then((r) => r.json()).then((reply) => toast(reply.message, !reply.ok))
    .catch(() => toast('upload failed: no answer', true));
}

function wire() {
  for (const tab of document.querySelectorAll('.tab')) tab.addEventListener('click', () => showScreen(tab.dataset.screen));
  // Stop all on pointer-down: the first touch sends it, no waiting for the finger to lift.
  $('stop-all').addEventListener('pointerdown', (event) => { event.preventDefault(); command('stop_all'); });
  $('stop-all').addEventListener('keydown', (event) => { if (event.key === 'Enter' || event.key === ' ') command('stop_all'); });
  $('control').addEventListener('click', () => command('take_control'));
  $('start').addEventListener('click', () => startJob(false));
  $('resume').addEventListener('click', () => startJob(true));
  $('dialog-input').addEventListener('keydown', (event) => { if (event.key === 'Enter') closeDialog('go'); });
  $('confirm').addEventListener('click', () => command('confirm_placement'));
  $('cancel').addEventListener('click', () => command('cancel'));
  $('release').addEventListener('click', releaseVacuum);
  $('home').addEventListener('click', () => command('home'));
  $('login').addEventListener('click', () => { command('login', { pin: $('pin').value }); $('pin').value = ''; });
  $('logout').addEventListener('click', () => command('logout'));
  $('save-settings').addEventListener('click', () => command('settings',
    { clamp_force_n: Number($('opt-clamp').value), drill_time_s: Number($('opt-drill').value) }));
  $('refresh-history').addEventListener('click', loadHistory);
  $('upload').addEventListener('change', (event) => { if (event.target.files[0]) upload(event.target.files[0]); event.target.value = ''; });
  $('jog-speed').addEventListener('input', () => setText('jog-speed-value', `${$('jog-speed').value} %`));
  for (const button of document.querySelectorAll('.jog')) {
    button.addEventListener('pointerdown', (event) => { event.preventDefault(); button.setPointerCapture?.(event.pointerId); startJog(button); });
    for (const end of ['pointerup', 'pointercancel', 'lostpointercapture', 'pointerleave']) {
      button.addEventListener(end, () => stopJog());
    }
    button.addEventListener('contextmenu', (event) => event.preventDefault());
  }
  // Leaving the page stops a jog (the server's dead-man stops it anyway when the socket goes).
  window.addEventListener('blur', () => stopJog());
  window.addEventListener('pagehide', () => stopJog());
  document.addEventListener('visibilitychange', () => { if (document.hidden) stopJog(); });
  setInterval(watchStaleness, 200);
  connect();
}

document.addEventListener('DOMContentLoaded', wire);
