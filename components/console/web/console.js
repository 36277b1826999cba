// The beatsync console's page: a Foxglove WebSocket client (subprotocol foxglove.websocket.v1)
// of the console that served it. It subscribes to the channels it draws and redraws at 40 Hz.
// window.beatsync holds what the page shows, for tests and for the curious.
"use strict";

// ?redraw_hz=N redraws N times a second (and takes the fast streams at N), for a browser on a
// host the page should spare (the page test); 25 by default.
const REDRAW_HZ = Math.min(60, Math.max(1, Number(new URLSearchParams(location.search).get("redraw_hz")) || 25));
const WINDOW_S = 5.0;        // the scrolling plots' span
const FIGURES_HZ = 5;        // the figures as text (cardiac state, POI, error) redrawn at most this often
const REDRAW_MS = 1000 / REDRAW_HZ;
// The channels the page draws, each at most at this rate (0: every message). The browser pays
// for every WebSocket message, drawn or not: what it draws at most once a redraw (the frame, the
// latest values) comes at the redraw rate; the ECG's blocks and the events all come.
const WANTED = {
  "us/frame": REDRAW_HZ, "us/poi": REDRAW_HZ, "ecg/samples": 0, "ecg/wave": 0, "heart/state": 0, "safety/mode": 0,
  "security/event": 0, "robot/state": REDRAW_HZ, "sim/truth": REDRAW_HZ, "motion/predicted": REDRAW_HZ,
  "surgeon/command": Math.min(10, REDRAW_HZ), "console/nodes": 2,
};

const state = {
  connected: false, mode: null, modeReason: "", modeTrigger: "", modes: [],
  heart: null, frame: null, poi: null, truth: null, robot: null, surgeon: null, predicted: null,
  ecg: [], waves: [], poiMeasured: [], poiPredicted: [], poiTrue: [], tool: [], errors: [],
  nodes: null, timeNs: 0, messages: 0, redraws: 0, updates: 0, dirty: false, statusMessages: [],
  replay: null, handleMsTotal: 0, redrawMsTotal: 0,
};
window.beatsync = state;

const decoder = new TextDecoder();
const channels = new Map();       // channel id -> channel
const subscriptions = new Map();  // subscription id -> topic

function connect() {
  const ws = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => { state.connected = true; setConnection("connected"); };
  ws.onclose = () => {
    state.connected = false; setConnection("disconnected: reconnecting");
    channels.clear(); subscriptions.clear();
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    const started = performance.now();
    if (typeof ev.data === "string") onText(ws, JSON.parse(ev.data));
    else onBinary(new DataView(ev.data));
    state.handleMsTotal += performance.now() - started;
  };
}

function setConnection(text) { document.getElementById("connection").textContent = text; }

function onText(ws, msg) {
  if (msg.op === "serverInfo") {
    state.server = msg;
    if (msg.metadata && msg.metadata.mode === "replay") startReplayBar();
  } else if (msg.op === "advertise") {
    const subs = [];
    for (const c of msg.channels) {
      channels.set(c.id, c);
      if (c.topic in WANTED) {
        const id = subscriptions.size + 1;
        subscriptions.set(id, c.topic);
        // maxRateHz: beatsync's extension to subscribe (a Foxglove server without it sends all).
        subs.push(WANTED[c.topic] ? { id, channelId: c.id, maxRateHz: WANTED[c.topic] } : { id, channelId: c.id });
      }
    }
    if (subs.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
  } else if (msg.op === "status") {
    state.statusMessages.push(msg);
    console.warn("console:", msg.message);
  }
}

function onBinary(view) {
  const op = view.getUint8(0);
  if (op === 2) {  // Time (replay)
    const t = Number(view.getBigUint64(1, true));
    if (state.timeNs && (t < state.timeNs - 1e8 || t > state.timeNs + 2e9)) clearHistory();
    state.timeNs = t;
    return;
  }
  if (op !== 1) return;
  const sub = view.getUint32(1, true);
  const topic = subscriptions.get(sub);
  if (!topic) return;
  const payload = JSON.parse(decoder.decode(new Uint8Array(view.buffer, view.byteOffset + 13)));
  state.messages++;
  state.dirty = true;
  onSample(topic, payload);
}

function clearHistory() {
  for (const k of ["ecg", "waves", "poiMeasured", "poiPredicted", "poiTrue", "tool", "errors"]) state[k] = [];
}

const S = (ns) => ns / 1e9;

function push(list, t, v) {
  list.push([t, v]);
  const cutoff = t - WINDOW_S - 1;
  while (list.length && list[0][0] < cutoff) list.shift();
}

function latestTime() {
  let t = 0;
  for (const k of ["poiMeasured", "poiTrue", "tool", "errors"]) {
    const l = state[k];
    if (l.length) t = Math.max(t, l[l.length - 1][0]);
  }
  if (state.ecg.length) t = Math.max(t, state.ecg[state.ecg.length - 1].end);
  return t;
}

function onSample(topic, s) {
  switch (topic) {
    case "safety/mode":
      state.mode = s.mode; state.modeReason = s.reason; state.modeTrigger = s.trigger;
      state.modes.push({ mode: s.mode, reason: s.reason, t: S(s.stamp_acquired_ns) });
      break;
    case "heart/state": state.heart = s; break;
    case "us/frame": drawFrame(s); break;
    case "us/poi":
      state.poi = s;
      if (s.valid) push(state.poiMeasured, S(s.stamp_acquired_ns), s.poi_position_m * 1e3);
      break;
    case "sim/truth":
      state.truth = s; push(state.poiTrue, S(s.stamp_acquired_ns), s.poi_m * 1e3);
      break;
    case "motion/predicted":
      state.predicted = s;
      if (s.valid && s.poi_m && s.poi_m.length) push(state.poiPredicted, S(s.t0_ns), s.poi_m[0] * 1e3);
      break;
    case "surgeon/command": state.surgeon = s; break;
    case "robot/state": {
      state.robot = s;
      const t = S(s.stamp_acquired_ns);
      push(state.tool, t, s.position_m * 1e3);
      const poi = state.truth ? state.truth.poi_m : (state.poi && state.poi.valid ? state.poi.poi_position_m : null);
      if (poi !== null && state.surgeon) push(state.errors, t, ((s.position_m - poi) - state.surgeon.offset_m) * 1e3);
      break;
    }
    case "ecg/samples": {
      const t0 = S(s.stamp_acquired_ns);
      const n = s.samples_mv ? s.samples_mv.length : 0;
      state.ecg.push({ t0, fs: s.sample_rate_hz, v: s.samples_mv || [], end: t0 + n / s.sample_rate_hz });
      while (state.ecg.length && state.ecg[0].end < t0 - WINDOW_S - 1) state.ecg.shift();
      break;
    }
    case "ecg/wave":
      state.waves.push({ kind: s.kind, t: S(s.wave_time_ns) });
      while (state.waves.length > 200) state.waves.shift();
      break;
    case "security/event": state.lastSecurityEvent = s; break;
    case "console/nodes": state.nodes = s; drawNodes(s); break;
  }
}

// A frame is decoded when it arrives and drawn at the next redraw, with what the tracker found
// on it (the latest us/poi): one composite per redraw, however the frames and redraws interleave.
function drawFrame(f) {
  state.frame = f;
  const img = new Image();
  img.onload = () => { state.frameImage = img; state.frameDrawn = false; state.dirty = true; };
  img.src = "data:image/jpeg;base64," + f.data;
}

function paintFrame() {
  const img = state.frameImage, f = state.frame;
  if (!img || state.frameDrawn || !f) return;
  state.frameDrawn = true;
  const c = document.getElementById("frame");
  if (c.width !== img.width || c.height !== img.height) { c.width = img.width; c.height = img.height; }
  const g = c.getContext("2d");
  g.drawImage(img, 0, 0);
  const p = state.poi;
  if (p && p.valid) {
    const k = f.scale;
    const tip = [p.tip_px_x * k, p.tip_px_y * k], poi = [p.poi_px_x * k, p.poi_px_y * k];
    let dx = poi[0] - tip[0], dy = poi[1] - tip[1];
    const len = Math.hypot(dx, dy);
    if (len < 1e-6) { dx = 0; dy = 1; } else { dx /= len; dy /= len; }
    // The tool: its shaft back from the tip, away from the tissue.
    g.strokeStyle = "#e2e8f0"; g.lineWidth = 3;
    g.beginPath(); g.moveTo(tip[0], tip[1]); g.lineTo(tip[0] - dx * 1000, tip[1] - dy * 1000); g.stroke();
    // The tissue surface: across the tool's axis, through the POI.
    g.strokeStyle = "#f687b3"; g.lineWidth = 2;
    g.beginPath(); g.moveTo(poi[0] + dy * 1000, poi[1] - dx * 1000); g.lineTo(poi[0] - dy * 1000, poi[1] + dx * 1000); g.stroke();
    g.fillStyle = "#faf089";
    g.beginPath(); g.arc(poi[0], poi[1], 4, 0, 2 * Math.PI); g.fill();
  }
  state.framesDrawn = (state.framesDrawn || 0) + 1;
  setText("frame-info", `${f.width}x${f.height}` + (p && !p.valid ? ` invalid: ${p.reason}` : ""));
}

function drawNodes(s) {
  const body = document.querySelector("#nodes tbody");
  const rows = [];
  for (const n of s.nodes) {
    const topics = n.topics.map((t) => `${t.topic} ${t.rate_hz.toFixed(0)} Hz, ` +
      `${t.latency_ms_p50 === null ? "-" : t.latency_ms_p50.toFixed(2)} / ${t.latency_ms_max === null ? "-" : t.latency_ms_max.toFixed(2)} ms, ` +
      `${t.deadline_misses} missed${t.stale ? " (silent)" : ""}`).join("<br>");
    rows.push(`<tr class="${n.alive ? "" : "dead"}"><td>${esc(n.node)}</td><td>${esc(n.status)}</td>` +
      `<td>${n.alive ? "yes" : (n.health_age_s === null ? "no health" : `no (${n.health_age_s.toFixed(1)} s)`)}</td>` +
      `<td>${n.cpu_percent.toFixed(1)}</td><td>${(n.rss_kb / 1024).toFixed(0)}</td><td>${topics}</td></tr>`);
  }
  body.innerHTML = rows.join("");
}

function esc(t) { return String(t).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]); }

// Sets an element's text only when it changes: an unchanged page needs no layout.
function setText(id, text) {
  const e = document.getElementById(id);
  if (e.textContent !== text) e.textContent = text;
}

function fmt(v, unit) { return v === null || v === undefined || Number.isNaN(v) ? "-" : `${v.toFixed(2)} ${unit}`; }

// A scrolling plot of series [[t, v], ...] over the last WINDOW_S before `now`.
function plot(canvas, now, series, opts = {}) {
  const g = canvas.getContext("2d");
  const w = canvas.width, h = canvas.height;
  g.clearRect(0, 0, w, h);
  let lo = Infinity, hi = -Infinity;
  for (const s of series) for (const [t, v] of s.data) if (t >= now - WINDOW_S && v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (opts.zero) { lo = Math.min(lo, 0); hi = Math.max(hi, 0); }
  if (!Number.isFinite(lo)) { lo = -1; hi = 1; }
  if (hi - lo < 1e-6) { hi += 0.5; lo -= 0.5; }
  const pad = (hi - lo) * 0.1; lo -= pad; hi += pad;
  const x = (t) => ((t - (now - WINDOW_S)) / WINDOW_S) * w;
  const y = (v) => h - ((v - lo) / (hi - lo)) * h;
  // The grid (a line a second, and zero) as one path.
  g.strokeStyle = "#333"; g.lineWidth = 1; g.beginPath();
  for (let s = Math.ceil(now - WINDOW_S); s <= now; s++) { g.moveTo(x(s), 0); g.lineTo(x(s), h); }
  if (opts.zero) { g.moveTo(0, y(0)); g.lineTo(w, y(0)); }
  g.stroke();
  // Each series as one path of at most two points (its lowest and highest) per pixel column, so
  // a redraw costs the plot's width, not its samples (the ECG at 360 Hz has 1,800 in the
  // window). Width 1: Skia strokes a one-pixel line on its fast path and a wider one as a filled
  // outline, which costs several times the CPU without a GPU.
  for (const s of series) {
    g.strokeStyle = s.color; g.lineWidth = 1; g.beginPath();
    let first = true, column = -1, lo = 0, hi = 0, last = 0;
    const flush = () => {
      if (column < 0) return;
      if (first) { g.moveTo(column, y(lo)); first = false; } else g.lineTo(column, y(lo));
      if (hi !== lo) g.lineTo(column, y(hi));
      if (last !== hi) g.lineTo(column, y(last));
    };
    for (const [t, v] of s.data) {
      if (t < now - WINDOW_S - 0.1 || v === null) { flush(); column = -1; first = true; continue; }
      const px = Math.round(x(t));
      if (px !== column) { flush(); column = px; lo = hi = v; }
      else { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      last = v;
    }
    flush();
    g.stroke();
  }
  g.fillStyle = "#888"; g.font = "11px sans-serif";
  g.fillText(hi.toFixed(1), 2, 11); g.fillText(lo.toFixed(1), 2, h - 3);
  return { x, y };
}

function drawEcg(now) {
  const data = [];
  for (const chunk of state.ecg)
    for (let i = 0; i < chunk.v.length; i++) data.push([chunk.t0 + i / chunk.fs, chunk.v[i]]);
  const c = document.getElementById("ecg");
  const { x } = plot(c, now, [{ data, color: "#68d391" }]);
  const g = c.getContext("2d");
  const colors = { P: "#63b3ed", QRS: "#fc8181", T: "#f6ad55" };
  for (const w of state.waves) {
    if (w.t < now - WINDOW_S) continue;
    g.strokeStyle = colors[w.kind] || "#fff"; g.fillStyle = g.strokeStyle;
    g.beginPath(); g.moveTo(x(w.t), 14); g.lineTo(x(w.t), c.height); g.stroke();
    g.fillText(w.kind, x(w.t) + 2, 12);
  }
}

// The banner and the cardiac state: they change rarely, and when they do the page shows it at once.
function updateBanner() {
  const banner = document.getElementById("banner");
  const mode = state.mode || "NONE";
  if (banner.dataset.mode !== mode) {
    banner.className = `mode-${mode}`;
    banner.dataset.mode = mode;
  }
  setText("banner-mode", state.mode || "NO SAFETY MODE YET");
  setText("banner-reason", state.mode ? `${state.modeReason}${state.modeTrigger ? ` (${state.modeTrigger})` : ""}` : "");
  if (state.heart) {
    setText("cardiac-state", state.heart.state);
    setText("cardiac-detail",
      `${state.heart.heart_rate_bpm ? state.heart.heart_rate_bpm.toFixed(0) : "-"} bpm, RR ${fmt(state.heart.rr_s, "s")}` +
      (state.heart.reason ? ` · ${state.heart.reason}` : ""));
  }
}

function updateFigures() {
  const last = (l) => (l.length ? l[l.length - 1][1] : null);
  setText("poi-measured", fmt(last(state.poiMeasured), "mm"));
  setText("poi-predicted", fmt(last(state.poiPredicted), "mm"));
  setText("poi-true", fmt(last(state.poiTrue), "mm"));
  setText("tool-position", fmt(last(state.tool), "mm"));
  setText("tracking-error", fmt(last(state.errors), "mm"));
}

function redraw() {
  state.redraws++;
  if (!state.dirty) return;
  const started = performance.now();
  state.dirty = false;
  state.updates++;
  updateBanner();
  // The figures as text at FIGURES_HZ: a number that changes 25 times a second cannot be read,
  // and each change of text costs the browser a style, layout and paint of its panel.
  const figures = performance.now() - (state.figuresAt || 0) >= 1000 / FIGURES_HZ;
  if (figures) { state.figuresAt = performance.now(); updateFigures(); }
  paintFrame();
  const now = latestTime();
  if (now > 0) {
    drawEcg(now);
    plot(document.getElementById("poi"), now, [
      { data: state.poiTrue, color: "#68d391" }, { data: state.poiMeasured, color: "#63b3ed" },
      { data: state.poiPredicted, color: "#f6ad55" }, { data: state.tool, color: "#e2e8f0" }]);
    plot(document.getElementById("error"), now, [{ data: state.errors, color: "#fc8181" }], { zero: true });
  }
  if (state.replay) updateReplayBar();
  state.redrawMs = performance.now() - started;
  state.redrawMsTotal += state.redrawMs;
  state.redrawMsMax = Math.max(state.redrawMsMax || 0, state.redrawMs);
}

// Replay: the slider and buttons drive the console's player (/api/replay).
function startReplayBar() {
  if (state.replay) return;
  state.replay = { start_ns: 0, end_ns: 1, position_ns: 0, playing: true, dragging: false };
  document.getElementById("replay").hidden = false;
  const slider = document.getElementById("replay-slider");
  slider.addEventListener("input", () => { state.replay.dragging = true; });
  slider.addEventListener("change", () => {
    const r = state.replay;
    const t = r.start_ns + (slider.value / 1000) * (r.end_ns - r.start_ns);
    state.replay.dragging = false;
    clearHistory();
    replayApi(`seek_ns=${Math.round(t)}`);
  });
  document.getElementById("replay-play").addEventListener("click", () => replayApi(state.replay.playing ? "pause" : "play"));
  document.getElementById("replay-speed").addEventListener("change", (e) => replayApi(`speed=${e.target.value}`));
  replayApi("");
  setInterval(() => replayApi(""), 500);
}

async function replayApi(query) {
  try {
    const r = await fetch(`/api/replay?${query}`);
    const j = await r.json();
    if (j.error) { console.warn(j.error); return; }
    Object.assign(state.replay, j);
    state.dirty = true;
  } catch (e) { console.warn("replay:", e); }
}

function updateReplayBar() {
  const r = state.replay;
  const pos = state.timeNs || r.position_ns;
  if (!r.dragging) document.getElementById("replay-slider").value = Math.round(1000 * (pos - r.start_ns) / Math.max(1, r.end_ns - r.start_ns));
  document.getElementById("replay-time").textContent =
    `${((pos - r.start_ns) / 1e9).toFixed(1)} / ${((r.end_ns - r.start_ns) / 1e9).toFixed(1)} s`;
  document.getElementById("replay-play").textContent = r.playing ? "pause" : "play";
}

let lastRates = { t: performance.now(), updates: 0, messages: 0 };
setInterval(() => {
  const now = performance.now(), dt = (now - lastRates.t) / 1000;
  state.updateHz = (state.updates - lastRates.updates) / dt;
  state.messageHz = (state.messages - lastRates.messages) / dt;
  lastRates = { t: now, updates: state.updates, messages: state.messages };
  const c = state.nodes && state.nodes.console;
  document.getElementById("rates").textContent = `${state.updateHz.toFixed(0)} redraws/s, ${state.messageHz.toFixed(0)} messages/s` +
    (c && c.data_dropped !== undefined ? `, console: ${c.clients} clients, ${c.data_dropped} data messages dropped` : "");
}, 1000);

setInterval(redraw, REDRAW_MS);
connect();
