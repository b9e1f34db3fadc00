// The ib2c live monitor page: the activity graph with ι, a, r bars on every behaviour box,
// edges coloured by the activity they carry, the robot in its world, a behaviour's panel, the
// controls and a timeline over the frames received (see ib2c/runtime/monitor_server.py).
"use strict";

const META = ["iota", "activity", "target_rating"];
const state = {
  net: null, frames: [], view: -1, follow: true, status: null, selected: null,
  boxes: {}, edges: [], socket: null, drawing: false,
};
window.ib2c = state;  // for the browser tests and the curious

function el(id) { return document.getElementById(id); }

function svgElement(name, attributes) {
  const node = document.createElementNS("http://www.w3.org/2000/svg", name);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
  return node;
}

function safeId(name) { return name.replace(/[^A-Za-z0-9_-]/g, "_"); }

function format(value) {
  return value === null || value === undefined ? "–" : Number(value).toFixed(3);
}

// --- the graph -------------------------------------------------------------------------

function decorateGraph() {
  const container = el("graph");
  container.innerHTML = state.net.svg || "<p>(Graphviz's dot is missing: no graph)</p>";
  const index = {};
  state.net.behaviours.forEach((b, k) => { index[b.name] = k; });
  for (const node of container.querySelectorAll("g.node")) {
    const title = node.querySelector("title");
    const name = title ? title.textContent : "";
    if (!(name in index)) continue;
    const shape = node.querySelector("polygon, ellipse, path");
    if (!shape) continue;
    const box = shape.getBBox();
    // Finroc's iB2C (Classic) idiom: ι, a and r as three bars on the box, here just under it
    const height = 3;
    const width = box.width;
    const left = box.x;
    const bars = {};
    META.forEach((meta, row) => {
      const y = box.y + box.height + 1 + row * (height + 0.5);
      node.appendChild(svgElement("rect", {x: left, y, width, height, class: "bar-back"}));
      const bar = svgElement("rect", {x: left, y, width: 0, height, class: `bar-${meta}`,
                                      id: `bar-${safeId(name)}-${meta}`, "data-value": ""});
      node.appendChild(bar);
      bars[meta] = {bar, width};
    });
    node.id = `node-${safeId(name)}`;
    node.style.cursor = "pointer";
    node.addEventListener("click", () => select(name));
    state.boxes[name] = {node, bars, index: index[name]};
  }
  for (const edge of container.querySelectorAll("g.edge")) {
    const title = edge.querySelector("title");
    if (!title) continue;
    const source = title.textContent.split("->")[0];
    if (source in index) {
      edge.id = `edge-${safeId(title.textContent)}`;
      state.edges.push({edge, index: index[source]});
    }
  }
}

function strengthColour(value) {
  // grey when nothing flows, deep orange at full activity
  const v = Math.max(0, Math.min(1, value || 0));
  const mix = (a, b) => Math.round(a + (b - a) * v);
  return `rgb(${mix(190, 230)}, ${mix(190, 81)}, ${mix(190, 0)})`;
}

function drawGraph(frame) {
  for (const [, box] of Object.entries(state.boxes)) {
    const values = frame ? frame.meta[box.index] : [null, null, null];
    META.forEach((meta, k) => {
      const {bar, width} = box.bars[meta];
      const value = values[k];
      bar.setAttribute("width", value === null ? 0 : Math.max(0, Math.min(1, value)) * width);
      bar.setAttribute("data-value", value === null ? "" : String(value));
    });
  }
  for (const {edge, index} of state.edges) {
    const value = frame ? frame.meta[index][1] : 0;
    const colour = strengthColour(value);
    edge.setAttribute("data-strength", String(value));
    for (const part of edge.querySelectorAll("path")) part.setAttribute("stroke", colour);
    for (const part of edge.querySelectorAll("polygon")) {
      part.setAttribute("stroke", colour);
      part.setAttribute("fill", colour);
    }
  }
}

// --- the world -------------------------------------------------------------------------

function worldBounds() {
  const world = state.net.world;
  const xs = [], ys = [];
  for (const polygon of world.polygons) for (const [x, y] of polygon) { xs.push(x); ys.push(y); }
  for (const [x, y, r] of world.circles) { xs.push(x - r, x + r); ys.push(y - r, y + r); }
  for (const [x, y] of world.goals) { xs.push(x); ys.push(y); }
  for (const frame of state.frames) { xs.push(frame.pose[0]); ys.push(frame.pose[1]); }
  if (!xs.length) { xs.push(-1, 1); ys.push(-1, 1); }
  return [Math.min(...xs) - 0.5, Math.min(...ys) - 0.5, Math.max(...xs) + 0.5,
          Math.max(...ys) + 0.5];
}

function drawWorld(frame) {
  const canvas = el("world");
  const context = canvas.getContext("2d");
  context.clearRect(0, 0, canvas.width, canvas.height);
  if (!state.bounds || state.frames.length % 50 === 1) state.bounds = worldBounds();
  const [x0, y0, x1, y1] = state.bounds;
  const scale = Math.min(canvas.width / (x1 - x0), canvas.height / (y1 - y0));
  const px = (x) => (x - x0) * scale;
  const py = (y) => canvas.height - (y - y0) * scale;
  const world = state.net.world;
  context.fillStyle = "#777";
  for (const polygon of world.polygons) {
    context.beginPath();
    polygon.forEach(([x, y], k) => (k ? context.lineTo(px(x), py(y)) : context.moveTo(px(x), py(y))));
    context.closePath();
    context.fill();
  }
  for (const [x, y, r] of world.circles) {
    context.beginPath();
    context.arc(px(x), py(y), r * scale, 0, 2 * Math.PI);
    context.fill();
  }
  world.goals.forEach(([x, y], k) => {
    context.strokeStyle = "#2a2";
    context.beginPath();
    context.arc(px(x), py(y), Math.max(2, world.tolerance * scale), 0, 2 * Math.PI);
    context.stroke();
    context.fillStyle = "#2a2";
    context.fillText(String(k + 1), px(x) + 3, py(y) - 3);
  });
  const last = state.view;
  if (last < 0) return;
  context.strokeStyle = "#1e6fd9";
  context.beginPath();
  for (let k = 0; k <= last; k++) {
    const [x, y] = state.frames[k].pose;
    k ? context.lineTo(px(x), py(y)) : context.moveTo(px(x), py(y));
  }
  context.stroke();
  const [x, y, heading] = frame.pose;
  const scanned = frame.scan || latestScan(last);
  if (scanned) {
    context.strokeStyle = "rgba(214, 39, 40, 0.35)";
    const count = scanned.ranges.length;
    const step = Math.max(1, Math.floor(count / 60));
    for (let k = 0; k < count; k += step) {
      const range = scanned.ranges[k];
      if (range === null) continue;
      const angle = heading + scanned.first + (scanned.last - scanned.first) * k / (count - 1);
      context.beginPath();
      context.moveTo(px(x), py(y));
      context.lineTo(px(x + range * Math.cos(angle)), py(y + range * Math.sin(angle)));
      context.stroke();
    }
  }
  const radius = state.net.robot.radius * scale;
  context.fillStyle = "rgba(30, 111, 217, 0.5)";
  context.beginPath();
  context.arc(px(x), py(y), radius, 0, 2 * Math.PI);
  context.fill();
  context.strokeStyle = "#000";
  context.beginPath();
  context.moveTo(px(x), py(y));
  context.lineTo(px(x) + radius * Math.cos(heading), py(y) - radius * Math.sin(heading));
  context.stroke();
}

function latestScan(upto) {
  for (let k = upto; k >= 0 && k > upto - 10; k--) if (state.frames[k].scan) return state.frames[k].scan;
  return null;
}

// --- a behaviour's panel ----------------------------------------------------------------

function paramControl(key) {
  const param = state.net.params.find((p) => p.key === key);
  const row = document.createElement("div");
  row.className = "param";
  const unit = param.unit ? ` [${param.unit}]` : "";
  const current = state.status && state.status.params[key] !== undefined
    ? state.status.params[key] : param.value;
  if (!param.range) {
    row.textContent = `${key} = ${current}${unit} (fixed: no declared range) — ${param.where}`;
    return row;
  }
  const [low, high] = param.range;
  const label = document.createElement("label");
  label.textContent = `${key}${unit} `;
  const slider = svgFreeInput("range", low, high, current);
  slider.id = `param-${safeId(key)}`;
  const shown = document.createElement("span");
  shown.className = "param-value";
  shown.id = `param-value-${safeId(key)}`;
  shown.textContent = String(current);
  slider.addEventListener("change", () => {
    send({command: "param", key, value: Number(slider.value)});
  });
  slider.addEventListener("input", () => { shown.textContent = slider.value; });
  label.append(slider, " ", shown, ` [${low}, ${high}] — ${param.where}`);
  row.appendChild(label);
  return row;
}

function svgFreeInput(type, low, high, value) {
  const input = document.createElement("input");
  input.type = type;
  input.min = String(low);
  input.max = String(high);
  input.step = String((high - low) / 200);
  input.value = String(value);
  return input;
}

function select(name) {
  if (state.selected) state.boxes[state.selected].node.classList.remove("selected");
  state.selected = name;
  state.boxes[name].node.classList.add("selected");
  const behaviour = state.net.behaviours[state.boxes[name].index];
  el("panel").hidden = false;
  el("panel-name").textContent = name;
  el("panel-where").textContent = behaviour.where + (behaviour.doc ? ` — ${behaviour.doc}` : "");
  el("panel-derived").textContent = behaviour.derived.length
    ? `derived activities: ${behaviour.derived.join(", ")}` : "";
  const params = el("panel-params");
  params.innerHTML = "";
  for (const key of behaviour.params) params.appendChild(paramControl(key));
  showStatus();
  drawPanel(currentFrame());
}

function drawPanel(frame) {
  if (!state.selected) return;
  const k = state.boxes[state.selected].index;
  const behaviour = state.net.behaviours[k];
  const values = frame ? frame.meta[k] : [null, null, null];
  let text = `ι ${format(values[0])}   a ${format(values[1])}   r ${format(values[2])}`;
  if (frame && frame.derived && behaviour.derived.length) {
    text += "   " + behaviour.derived.map((d, j) => `${d} ${format(frame.derived[k][j])}`).join("   ");
  }
  el("panel-values").textContent = text;
  const canvas = el("panel-plot");
  const context = canvas.getContext("2d");
  context.clearRect(0, 0, canvas.width, canvas.height);
  const end = state.view + 1;
  const start = Math.max(0, end - 250);
  const colours = ["#1e6fd9", "#2ca02c", "#d62728"];
  META.forEach((_, m) => {
    context.strokeStyle = colours[m];
    context.beginPath();
    for (let j = start; j < end; j++) {
      const value = state.frames[j].meta[k][m];
      const x = (j - start) / Math.max(1, end - start - 1) * canvas.width;
      const y = canvas.height - 4 - (value === null ? 0 : value) * (canvas.height - 8);
      j === start ? context.moveTo(x, y) : context.lineTo(x, y);
    }
    context.stroke();
  });
}

// --- controls, status, timeline ---------------------------------------------------------

function send(command) {
  if (state.socket && state.socket.readyState === WebSocket.OPEN) {
    state.socket.send(JSON.stringify(command));
  }
}

function showStatus() {
  const status = state.status;
  if (!status) return;
  el("state").textContent = status.finished ? `run over after cycle ${status.cycle}` : status.paused
    ? `paused at cycle ${status.cycle}` + (status.stopped_at ? ` (breakpoint: ${status.stopped_at} became active)` : "")
    : "running";
  el("state").dataset.paused = String(status.paused);
  el("controls").hidden = !status.pausable;
  for (const [name, box] of Object.entries(state.boxes)) {
    box.node.classList.toggle("forced-disabled", status.modes[name] === "disabled");
  }
  if (state.selected) {
    el("panel-mode").value = status.modes[state.selected];
    el("panel-breakpoint").checked = status.breakpoints.includes(state.selected);
  }
  for (const [key, value] of Object.entries(status.params)) {
    const shown = el(`param-value-${safeId(key)}`);
    if (shown) shown.textContent = String(value);
  }
}

function currentFrame() { return state.view >= 0 ? state.frames[state.view] : null; }

function draw() {
  state.drawing = false;
  const frame = currentFrame();
  drawGraph(frame);
  if (frame) drawWorld(frame);
  drawPanel(frame);
  const timeline = el("timeline");
  timeline.max = String(Math.max(0, state.frames.length - 1));
  if (state.follow) timeline.value = String(state.view);
  el("clock").textContent = frame ? `cycle ${frame.cycle}, t = ${frame.time.toFixed(2)} s` : "cycle –";
  el("clock").dataset.cycle = frame ? String(frame.cycle) : "";
}

function redraw() {
  if (!state.drawing) {
    state.drawing = true;
    requestAnimationFrame(draw);
  }
}

function receive(frames) {
  const last = state.frames.length ? state.frames[state.frames.length - 1].cycle : -1;
  for (const frame of frames) if (frame.cycle > last || !state.frames.length) state.frames.push(frame);
  if (state.follow) state.view = state.frames.length - 1;
  redraw();
}

function connect() {
  const socket = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/live`);
  state.socket = socket;
  socket.onopen = () => { el("connection").textContent = "live"; el("connection").className = "online"; };
  socket.onclose = () => { el("connection").textContent = "disconnected"; el("connection").className = "offline"; };
  socket.onmessage = (event) => {
    const message = JSON.parse(event.data);
    if (message.type === "history") receive(message.frames);
    else if (message.type === "frame") receive([message]);
    else if (message.type === "status") { state.status = message; showStatus(); }
    else if (message.type === "refused") el("message").textContent = message.reason;
  };
}

async function start() {
  state.net = await (await fetch("network")).json();
  el("title").textContent = `ib2c monitor — ${state.net.network}`;
  document.body.classList.toggle("replay", state.net.mode === "replay");
  decorateGraph();
  const general = el("network-params");
  const own = new Set(state.net.behaviours.flatMap((b) => b.params));
  const rest = state.net.params.filter((p) => !own.has(p.key));
  if (rest.length) {
    const heading = document.createElement("h2");
    heading.textContent = "params";
    general.appendChild(heading);
    for (const param of rest) general.appendChild(paramControl(param.key));
  }
  el("pause").onclick = () => send({command: "pause"});
  el("step").onclick = () => send({command: "step"});
  el("resume").onclick = () => send({command: "resume"});
  el("panel-mode").onchange = () => send({command: "stimulation", behaviour: state.selected,
                                          mode: el("panel-mode").value});
  el("panel-breakpoint").onchange = () => send({command: "breakpoint", behaviour: state.selected,
                                                on: el("panel-breakpoint").checked});
  el("follow").onchange = () => {
    state.follow = el("follow").checked;
    if (state.follow) { state.view = state.frames.length - 1; redraw(); }
  };
  el("timeline").oninput = () => {
    state.follow = false;
    el("follow").checked = false;
    state.view = Number(el("timeline").value);
    redraw();
  };
  connect();
  document.body.dataset.ready = "true";
}

start();
