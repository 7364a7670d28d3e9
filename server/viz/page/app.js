// fuzzynav-viz's built-in page: a Foxglove WebSocket protocol client (foxglove.websocket.v1)
// of the two JSON channels /fuzzynav/robots and /<robot>/planner. Plain JS, no build step,
// nothing fetched from elsewhere.
"use strict";

const ROBOTS_TOPIC = "/fuzzynav/robots";
const TIMING_WINDOW_S = 60;
const decoder = new TextDecoder();

const state = {
  ws: null,
  backoffMs: 500,
  channels: new Map(), // channel id -> {id, topic, ...}
  subscriptions: new Map(), // subscription id -> topic
  nextSubscription: 1,
  robots: [], // the latest /fuzzynav/robots list
  selected: null, // robot id
  planner: null, // the selected robot's latest PlannerView
  timing: [], // [{t (s, stamp), lateness, compute}] of the selected robot
  dirty: true,
  frames: 0,
};

const $ = (id) => document.getElementById(id);

// --- connection ---------------------------------------------------------------------------

function socketUrl() {
  // The page's own ?token=... is what the server wants on the upgrade too.
  const token = new URLSearchParams(location.search).get("token");
  return "ws://" + location.host + "/" + (token ? "?token=" + encodeURIComponent(token) : "");
}

function setConnected(up) {
  const el = $("connection");
  el.textContent = up ? "connected" : "disconnected";
  el.className = up ? "up" : "down";
}

function connect() {
  let ws;
  try {
    ws = new WebSocket(socketUrl(), ["foxglove.websocket.v1"]);
  } catch (e) {
    scheduleReconnect();
    return;
  }
  ws.binaryType = "arraybuffer";
  state.ws = ws;
  ws.onopen = () => {
    state.backoffMs = 500;
    setConnected(true);
  };
  ws.onclose = () => {
    if (state.ws !== ws) return;
    state.ws = null;
    state.channels.clear();
    state.subscriptions.clear();
    setConnected(false);
    scheduleReconnect();
  };
  ws.onerror = () => {}; // onclose follows
  ws.onmessage = (event) => {
    if (typeof event.data === "string") {
      onText(event.data);
    } else {
      onBinary(event.data);
    }
  };
}

function scheduleReconnect() {
  const delay = state.backoffMs;
  state.backoffMs = Math.min(state.backoffMs * 2, 10000);
  setTimeout(connect, delay);
}

function send(obj) {
  if (state.ws && state.ws.readyState === WebSocket.OPEN) state.ws.send(JSON.stringify(obj));
}

// --- protocol -----------------------------------------------------------------------------

function onText(text) {
  let msg;
  try {
    msg = JSON.parse(text);
  } catch (e) {
    return;
  }
  switch (msg.op) {
    case "serverInfo":
      $("server").textContent = msg.name || "";
      break;
    case "advertise":
      for (const ch of msg.channels || []) state.channels.set(ch.id, ch);
      updateSubscriptions();
      break;
    case "unadvertise":
      for (const id of msg.channelIds || []) {
        const ch = state.channels.get(id);
        state.channels.delete(id);
        if (ch) {
          for (const [sub, topic] of state.subscriptions) {
            if (topic === ch.topic) state.subscriptions.delete(sub);
          }
        }
      }
      updateSubscriptions();
      break;
    case "status":
      if (msg.level >= 2) console.warn("fuzzynav-viz server:", msg.message);
      break;
    default:
      break;
  }
}

function onBinary(buffer) {
  const view = new DataView(buffer);
  if (view.byteLength < 13 || view.getUint8(0) !== 0x01) return; // Message Data only
  const subscription = view.getUint32(1, true);
  const topic = state.subscriptions.get(subscription);
  if (topic === undefined) return;
  let msg;
  try {
    msg = JSON.parse(decoder.decode(new Uint8Array(buffer, 13)));
  } catch (e) {
    return;
  }
  if (topic === ROBOTS_TOPIC) {
    onRobots(msg);
  } else if (topic === plannerTopic(state.selected)) {
    onPlanner(msg);
  }
}

function plannerTopic(id) {
  return id ? "/" + id + "/planner" : null;
}

function topicChannel(topic) {
  for (const ch of state.channels.values()) {
    if (ch.topic === topic && ch.encoding === "json") return ch;
  }
  return null;
}

// Subscribed: the robot list and the selected robot's planner view; nothing else.
function updateSubscriptions() {
  const wanted = new Set([ROBOTS_TOPIC]);
  if (state.selected) wanted.add(plannerTopic(state.selected));
  const drop = [];
  for (const [sub, topic] of state.subscriptions) {
    if (!wanted.has(topic)) drop.push(sub);
  }
  if (drop.length) {
    for (const sub of drop) state.subscriptions.delete(sub);
    send({ op: "unsubscribe", subscriptionIds: drop });
  }
  const have = new Set(state.subscriptions.values());
  const add = [];
  for (const topic of wanted) {
    const ch = topicChannel(topic);
    if (!ch || have.has(topic)) continue;
    const id = state.nextSubscription++;
    state.subscriptions.set(id, topic);
    add.push({ id, channelId: ch.id });
  }
  if (add.length) send({ op: "subscribe", subscriptions: add });
}

// --- data ---------------------------------------------------------------------------------

function onRobots(msg) {
  state.robots = Array.isArray(msg.robots) ? msg.robots : [];
  if (!state.selected && state.robots.length) select(state.robots[0].id);
  renderTable();
  state.dirty = true;
}

function onPlanner(msg) {
  state.planner = msg;
  const t = Number(msg.stamp_ns) / 1e9;
  if (Number.isFinite(t)) {
    const last = state.timing.length ? state.timing[state.timing.length - 1].t : -Infinity;
    if (t < last) state.timing = []; // the clock went back (a restart)
    state.timing.push({ t, lateness: Number(msg.lateness_us), compute: Number(msg.compute_us) });
    while (state.timing.length && state.timing[0].t < t - TIMING_WINDOW_S) state.timing.shift();
  }
  renderDetails();
  state.dirty = true;
}

function select(id) {
  if (id === state.selected) return;
  state.selected = id;
  state.planner = null;
  state.timing = [];
  $("selected").textContent = id || "";
  updateSubscriptions();
  renderTable();
  renderDetails();
  state.dirty = true;
}

// --- table and details --------------------------------------------------------------------

function fmt(v, digits) {
  if (v === null || v === undefined || v === "") return "–";
  if (typeof v === "number") return digits === undefined ? String(v) : v.toFixed(digits);
  return String(v);
}

function pill(text, cls) {
  const span = document.createElement("span");
  span.className = cls + " s-" + String(text).toLowerCase().replace(/[^a-z0-9]+/g, "-");
  span.textContent = text;
  return span;
}

function cell(tr, value, cls) {
  const td = document.createElement("td");
  if (cls) td.className = cls;
  if (value instanceof Node) td.appendChild(value);
  else td.textContent = value;
  tr.appendChild(td);
  return td;
}

function renderTable() {
  const body = document.querySelector("#robots tbody");
  const rows = document.createDocumentFragment();
  for (const r of state.robots) {
    const tr = document.createElement("tr");
    tr.dataset.robot = r.id;
    if (r.id === state.selected) tr.className = "selected";
    cell(tr, r.id);
    cell(tr, pill(fmt(r.state), "state"));
    cell(tr, pill(fmt(r.planner_status), "pill"));
    cell(tr, fmt(r.planner_mode));
    cell(tr, r.goal_active ? fmt(r.goal_distance_m, 2) : "–", "num");
    cell(tr, fmt(r.cycles), "num");
    cell(tr, fmt(r.commands), "num");
    cell(tr, fmt(r.overruns), "num");
    cell(tr, fmt(r.invalid_samples), "num");
    cell(tr, fmt(r.stale_events), "num");
    cell(tr, fmt(r.deadline_missed), "num");
    cell(tr, fmt(r.compute_p99_us, 1), "num");
    cell(tr, fmt(r.lateness_p99_us, 1), "num");
    cell(tr, fmt(r.age_s, 1), "num");
    const err = cell(tr, r.last_error || "", "error");
    err.title = r.last_error || "";
    tr.addEventListener("click", () => select(r.id));
    rows.appendChild(tr);
  }
  body.replaceChildren(rows);
  $("no-robots").hidden = state.robots.length > 0;
}

function renderDetails() {
  const p = state.planner;
  const dl = $("details");
  const items = [];
  if (p) {
    items.push(["State", p.state], ["Planner", p.planner_status], ["Mode", p.planner_mode]);
    if (p.pose) items.push(["Pose", `${fmt(p.pose.x, 2)}, ${fmt(p.pose.y, 2)}  θ ${fmt(p.pose.theta, 2)}`]);
    if (p.goal) items.push(["Goal", `${fmt(p.goal.x, 2)}, ${fmt(p.goal.y, 2)}  ±${fmt(p.goal.tolerance, 2)} m${p.goal.active ? "" : " (inactive)"}`]);
    items.push(["Goal distance", fmt(p.goal_distance_m, 2) + " m"]);
    if (p.command) items.push(["Command", `v ${fmt(p.command.linear, 2)} m/s  ω ${fmt(p.command.angular, 2)} rad/s  steer ${fmt(p.command.steering, 2)}`]);
    items.push(["Danger", `goal ${fmt(p.goal_danger, 2)}  max ${fmt(p.max_danger, 2)}`]);
    items.push(["Goal attention", fmt(p.goal_attention, 2)]);
    items.push(["Compute", fmt(p.compute_us, 1) + " µs"], ["Lateness", fmt(p.lateness_us, 1) + " µs"]);
    items.push(["Sequence", fmt(p.seq)]);
  } else {
    items.push(["", state.selected ? "waiting for " + plannerTopic(state.selected) + " …" : "no robot selected"]);
  }
  const frag = document.createDocumentFragment();
  for (const [k, v] of items) {
    const dt = document.createElement("dt");
    dt.textContent = k;
    const dd = document.createElement("dd");
    dd.textContent = v === undefined || v === null ? "–" : String(v);
    frag.append(dt, dd);
  }
  dl.replaceChildren(frag);
}

// --- drawing ------------------------------------------------------------------------------

// Sizes the canvas' backing store to its CSS box (sharp on HiDPI); returns the 2D context in
// CSS pixels.
function prepare(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * ratio));
  const h = Math.max(1, Math.round(canvas.clientHeight * ratio));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, canvas.clientWidth, canvas.clientHeight);
  return { ctx, w: canvas.clientWidth, h: canvas.clientHeight };
}

function dangerColor(d) {
  const x = Math.min(1, Math.max(0, Number(d) || 0));
  return `hsl(${Math.round((1 - x) * 120)}, 85%, ${42 + 6 * (1 - Math.abs(x - 0.5) * 2)}%)`;
}

function finite(...v) {
  return v.every((x) => typeof x === "number" && Number.isFinite(x));
}

// The world box to show: robot, goal, subgoal, path and the rays' end points (the memory may
// reach further and is clipped), with a margin; never smaller than 4 m.
function worldBox(p) {
  const xs = [];
  const ys = [];
  const add = (x, y) => {
    if (finite(x, y)) {
      xs.push(x);
      ys.push(y);
    }
  };
  if (p.pose) add(p.pose.x, p.pose.y);
  if (p.goal) add(p.goal.x, p.goal.y);
  if (p.subgoal) add(p.subgoal.x, p.subgoal.y);
  for (const q of p.path || []) add(q[0], q[1]);
  for (const r of p.rays || []) add(r.x, r.y);
  if (!xs.length) return null;
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  const margin = 1.5;
  x0 -= margin; x1 += margin; y0 -= margin; y1 += margin;
  const minSpan = 4;
  if (x1 - x0 < minSpan) { const c = (x0 + x1) / 2; x0 = c - minSpan / 2; x1 = c + minSpan / 2; }
  if (y1 - y0 < minSpan) { const c = (y0 + y1) / 2; y0 = c - minSpan / 2; y1 = c + minSpan / 2; }
  return { x0, x1, y0, y1 };
}

function niceStep(span, target) {
  const raw = span / target;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

function drawWorld() {
  const { ctx, w, h } = prepare($("world"));
  const p = state.planner;
  ctx.font = "12px system-ui, sans-serif";
  if (!p) {
    ctx.fillStyle = "#6b7785";
    ctx.fillText(state.selected ? "waiting for " + plannerTopic(state.selected) : "no robot", 14, 24);
    return;
  }
  const box = worldBox(p);
  if (!box) return;
  const pad = 18;
  const scale = Math.min((w - 2 * pad) / (box.x1 - box.x0), (h - 2 * pad) / (box.y1 - box.y0));
  const cx = (box.x0 + box.x1) / 2, cy = (box.y0 + box.y1) / 2;
  const X = (x) => w / 2 + (x - cx) * scale;
  const Y = (y) => h / 2 - (y - cy) * scale; // y up

  // Grid, 1-2-5 metres.
  const step = niceStep(Math.max(w, h) / scale, 10);
  ctx.strokeStyle = "#eceef1";
  ctx.lineWidth = 1;
  ctx.beginPath();
  const wx0 = cx - w / 2 / scale, wx1 = cx + w / 2 / scale;
  const wy0 = cy - h / 2 / scale, wy1 = cy + h / 2 / scale;
  for (let gx = Math.ceil(wx0 / step) * step; gx <= wx1; gx += step) { ctx.moveTo(X(gx), 0); ctx.lineTo(X(gx), h); }
  for (let gy = Math.ceil(wy0 / step) * step; gy <= wy1; gy += step) { ctx.moveTo(0, Y(gy)); ctx.lineTo(w, Y(gy)); }
  ctx.stroke();

  // Memory cells.
  const mem = p.memory;
  if (mem && Array.isArray(mem.cells)) {
    const r = Math.max(Number(mem.resolution_m) || 0.1, 0.01);
    const s = Math.max(1, r * scale);
    ctx.fillStyle = "rgba(110, 120, 132, 0.55)";
    for (const c of mem.cells) {
      if (finite(c[0], c[1])) ctx.fillRect(X(c[0] - r / 2), Y(c[1] + r / 2), s, s);
    }
  }

  // Path.
  if (Array.isArray(p.path) && p.path.length > 1) {
    ctx.strokeStyle = "rgba(37, 99, 235, 0.8)";
    ctx.lineWidth = 2;
    ctx.lineJoin = "round";
    ctx.beginPath();
    let first = true;
    for (const q of p.path) {
      if (!finite(q[0], q[1])) continue;
      if (first) ctx.moveTo(X(q[0]), Y(q[1]));
      else ctx.lineTo(X(q[0]), Y(q[1]));
      first = false;
    }
    ctx.stroke();
  }

  // Rays, coloured by dangerousness; invalid ones dashed and grey.
  for (const ray of p.rays || []) {
    if (!finite(ray.ox, ray.oy, ray.x, ray.y)) continue;
    ctx.beginPath();
    ctx.moveTo(X(ray.ox), Y(ray.oy));
    ctx.lineTo(X(ray.x), Y(ray.y));
    if (ray.valid === false) {
      ctx.setLineDash([4, 4]);
      ctx.strokeStyle = "#c3c9d0";
      ctx.lineWidth = 1;
    } else {
      ctx.setLineDash([]);
      ctx.strokeStyle = dangerColor(ray.danger);
      ctx.lineWidth = 2;
    }
    ctx.stroke();
    ctx.setLineDash([]);
    if (ray.valid !== false) {
      ctx.fillStyle = dangerColor(ray.danger);
      ctx.beginPath();
      ctx.arc(X(ray.x), Y(ray.y), 2.5, 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  // Goal with its tolerance circle.
  if (p.goal && finite(p.goal.x, p.goal.y)) {
    const gx = X(p.goal.x), gy = Y(p.goal.y);
    ctx.strokeStyle = p.goal.active === false ? "#a3a9b1" : "#7c3aed";
    ctx.fillStyle = ctx.strokeStyle;
    ctx.lineWidth = 1.5;
    ctx.setLineDash([5, 4]);
    ctx.beginPath();
    ctx.arc(gx, gy, Math.max(4, (Number(p.goal.tolerance) || 0) * scale), 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.beginPath();
    ctx.arc(gx, gy, 4, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillText("goal", gx + 8, gy - 8);
  }

  // Subgoal.
  if (p.subgoal && finite(p.subgoal.x, p.subgoal.y)) {
    const sx = X(p.subgoal.x), sy = Y(p.subgoal.y);
    ctx.fillStyle = "#db2777";
    ctx.beginPath();
    ctx.moveTo(sx, sy - 6); ctx.lineTo(sx + 6, sy); ctx.lineTo(sx, sy + 6); ctx.lineTo(sx - 6, sy);
    ctx.closePath();
    ctx.fill();
  }

  // Robot, heading, and the command as the arc it would drive over the next 3 s.
  if (p.pose && finite(p.pose.x, p.pose.y)) {
    const th = Number(p.pose.theta) || 0;
    const rx = X(p.pose.x), ry = Y(p.pose.y);
    const radius = Math.max(7, 0.25 * scale);
    ctx.fillStyle = "#1f2933";
    ctx.beginPath();
    ctx.arc(rx, ry, radius, 0, 2 * Math.PI);
    ctx.fill();
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(rx, ry);
    ctx.lineTo(rx + radius * Math.cos(-th), ry + radius * Math.sin(-th));
    ctx.stroke();
    if (p.command && finite(p.command.linear, p.command.angular)) {
      let x = p.pose.x, y = p.pose.y, a = th;
      const dt = 0.05;
      ctx.strokeStyle = "#0f766e";
      ctx.lineWidth = 3;
      ctx.lineCap = "round";
      ctx.beginPath();
      ctx.moveTo(X(x), Y(y));
      for (let t = 0; t < 3; t += dt) {
        x += p.command.linear * Math.cos(a) * dt;
        y += p.command.linear * Math.sin(a) * dt;
        a += p.command.angular * dt;
        ctx.lineTo(X(x), Y(y));
      }
      ctx.stroke();
      // Arrowhead at the end, along the final heading.
      const ex = X(x), ey = Y(y), dir = -a; // canvas y is down
      if (Math.abs(p.command.linear) > 1e-3) {
        const back = p.command.linear >= 0 ? 1 : -1;
        ctx.fillStyle = "#0f766e";
        ctx.beginPath();
        ctx.moveTo(ex + back * 8 * Math.cos(dir), ey + back * 8 * Math.sin(dir));
        ctx.lineTo(ex + back * 8 * Math.cos(dir + 2.5), ey + back * 8 * Math.sin(dir + 2.5));
        ctx.lineTo(ex + back * 8 * Math.cos(dir - 2.5), ey + back * 8 * Math.sin(dir - 2.5));
        ctx.closePath();
        ctx.fill();
      }
    }
    ctx.fillStyle = "#1f2933";
    ctx.fillText(state.selected || "", rx + radius + 6, ry + radius + 12);
  }

  // Scale bar.
  const bar = step * scale;
  ctx.strokeStyle = "#1f2933";
  ctx.fillStyle = "#1f2933";
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(14, h - 14); ctx.lineTo(14 + bar, h - 14);
  ctx.moveTo(14, h - 18); ctx.lineTo(14, h - 10);
  ctx.moveTo(14 + bar, h - 18); ctx.lineTo(14 + bar, h - 10);
  ctx.stroke();
  ctx.fillText(`${step} m`, 20 + bar, h - 10);
}

function drawTiming() {
  const { ctx, w, h } = prepare($("timing"));
  ctx.font = "11px system-ui, sans-serif";
  const left = 52, right = 12, top = 24, bottom = 28;
  const pw = w - left - right, ph = h - top - bottom;
  const series = state.timing;
  const now = series.length ? series[series.length - 1].t : 0;
  let ymax = 1;
  for (const s of series) ymax = Math.max(ymax, s.lateness || 0, s.compute || 0);
  const ystep = niceStep(ymax * 1.1, 4);
  ymax = Math.ceil((ymax * 1.1) / ystep) * ystep;
  const X = (t) => left + pw * (1 - (now - t) / TIMING_WINDOW_S);
  const Y = (v) => top + ph * (1 - v / ymax);

  // Axes, grid, labels.
  ctx.strokeStyle = "#eceef1";
  ctx.fillStyle = "#6b7785";
  ctx.lineWidth = 1;
  ctx.textAlign = "right";
  ctx.textBaseline = "middle";
  for (let v = 0; v <= ymax + 1e-9; v += ystep) {
    ctx.beginPath(); ctx.moveTo(left, Y(v)); ctx.lineTo(left + pw, Y(v)); ctx.stroke();
    ctx.fillText(String(Math.round(v * 10) / 10), left - 6, Y(v));
  }
  ctx.textAlign = "center";
  ctx.textBaseline = "top";
  for (let s = 0; s <= TIMING_WINDOW_S; s += 10) {
    const x = left + pw * (1 - s / TIMING_WINDOW_S);
    ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + ph); ctx.stroke();
    ctx.fillText(s === 0 ? "now" : `−${s} s`, x, top + ph + 6);
  }
  ctx.save();
  ctx.translate(12, top + ph / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle";
  ctx.fillText("µs", 0, 0);
  ctx.restore();
  ctx.strokeStyle = "#c3c9d0";
  ctx.strokeRect(left, top, pw, ph);

  const lines = [
    ["lateness", "lateness_us", "#dc2626"],
    ["compute", "compute_us", "#2563eb"],
  ];
  for (const [key, , color] of lines) {
    ctx.strokeStyle = color;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    let first = true;
    for (const s of series) {
      const v = s[key];
      if (!Number.isFinite(v)) continue;
      if (first) ctx.moveTo(X(s.t), Y(v));
      else ctx.lineTo(X(s.t), Y(v));
      first = false;
    }
    ctx.stroke();
  }
  // Legend.
  ctx.textAlign = "left";
  ctx.textBaseline = "middle";
  let lx = left;
  for (const [, label, color] of lines) {
    ctx.fillStyle = color;
    ctx.fillRect(lx, 8, 14, 3);
    ctx.fillStyle = "#1f2933";
    ctx.fillText(label, lx + 19, 10);
    lx += 19 + ctx.measureText(label).width + 18;
  }
  if (!series.length) {
    ctx.fillStyle = "#6b7785";
    ctx.textAlign = "center";
    ctx.fillText("no samples yet", left + pw / 2, top + ph / 2);
  }
}

function frame() {
  if (state.dirty) {
    state.dirty = false;
    drawWorld();
    drawTiming();
    state.frames += 1;
    document.body.dataset.frames = String(state.frames);
  }
  requestAnimationFrame(frame);
}

window.addEventListener("resize", () => { state.dirty = true; });
renderTable();
renderDetails();
setConnected(false);
connect();
requestAnimationFrame(frame);
