// eggraph explorer: a timeline of events per room, a floor plan of objects, an ask box, live
// updates. Plain JavaScript over the /v1 API; no framework, no build step, no network beyond
// this server. Every text from the memory is set with textContent, never parsed as markup.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const ROW_MIN = 34;    // px per room row on the timeline (rows grow to fill the panel)
const ROW_MAX = 90;
const AXIS = 26;       // px of the time axis
const GUTTER = 118;    // px of room labels
const PAGE = 1000;     // events per request (the API's most)
const MAX_PAGES = 5;   // more events than PAGE * MAX_PAGES in a window are drawn as a spread sample
const CHIPS = 12;      // evidence chips shown per kind before "+N more"

const state = {
  summary: null,
  tz: "UTC",
  rooms: [],           // [{id, name, extent, color}]
  roomIndex: new Map(),
  events: [],          // events of the visible window
  eventTotal: 0,
  sampled: false,      // state.events is a spread sample of eventTotal
  view: [0, 1],        // visible window [t0, t1] in ns (as Numbers: ~256 ns precision is plenty)
  span: [0, 1],
  planTime: null,      // null: latest
  objects: [],         // objects at planTime
  selectedObject: null,
  trajectory: null,
  evidence: { events: new Set(), seen: new Set(), objects: new Set(), rooms: new Set() },
  selectedEvent: null,
  evidenceEvents: [],
  token: sessionStorage.getItem("egg-token") || "",
  fresh: new Set(),
};

const $ = (id) => document.getElementById(id);

// -- API ----------------------------------------------------------------------------------

async function api(path, params) {
  const url = new URL(path, window.location.origin);
  for (const [key, value] of Object.entries(params || {})) {
    if (value !== null && value !== undefined && value !== "") url.searchParams.set(key, value);
  }
  const headers = state.token ? { Authorization: "Bearer " + state.token } : {};
  const response = await fetch(url, { headers });
  if (response.status === 401) {
    await askToken();
    return api(path, params);
  }
  const body = await response.json().catch(() => ({}));
  if (!response.ok) {
    const detail = typeof body.detail === "string" ? body.detail
      : body.detail && body.detail.message ? body.detail.message : JSON.stringify(body.detail);
    throw new Error(`${response.status}: ${detail}`);
  }
  return body;
}

function askToken() {
  return new Promise((resolve) => {
    const dialog = $("token-dialog");
    dialog.addEventListener("close", () => {
      state.token = $("token-input").value.trim();
      sessionStorage.setItem("egg-token", state.token);
      resolve();
    }, { once: true });
    dialog.showModal();
  });
}

const ns = (value) => String(Math.round(value));

// -- time ---------------------------------------------------------------------------------

let wallFormat = null;
let clockFormat = null;

function setZone(tz) {
  state.tz = tz;
  const base = { timeZone: tz, hourCycle: "h23" };
  wallFormat = new Intl.DateTimeFormat("en-CA", {
    ...base, year: "numeric", month: "2-digit", day: "2-digit",
    hour: "2-digit", minute: "2-digit", second: "2-digit",
  });
  clockFormat = new Intl.DateTimeFormat("en-GB", { ...base, hour: "2-digit", minute: "2-digit" });
}

function wall(t) {
  return wallFormat.format(new Date(t / 1e6)).replace(",", "");
}

function tickLabel(t, step) {
  const date = new Date(t / 1e6);
  if (step >= 365 * 86400e9) return wall(t).slice(0, 4);
  if (step >= 86400e9) return wall(t).slice(0, 10);
  if (step < 60e9) return wallFormat.format(date).slice(-8);
  return clockFormat.format(date);
}

function duration(seconds) {
  if (seconds < 60) return `${Math.round(seconds)} s`;
  if (seconds < 3600) return `${Math.floor(seconds / 60)} min ${Math.round(seconds % 60)} s`;
  return `${Math.floor(seconds / 3600)} h ${Math.round((seconds % 3600) / 60)} min`;
}

// -- colours ------------------------------------------------------------------------------

const PALETTE = ["#60a5fa", "#34d399", "#f472b6", "#a78bfa", "#fb923c", "#22d3ee", "#facc15",
  "#f87171", "#4ade80", "#c084fc", "#38bdf8", "#fbbf24"];

function roomColor(roomId) {
  const room = state.roomIndex.get(roomId);
  return room ? room.color : "#64748b";
}

function el(tag, attrs, parent) {
  const node = document.createElementNS(SVG, tag);
  for (const [key, value] of Object.entries(attrs || {})) node.setAttribute(key, value);
  if (parent) parent.appendChild(node);
  return node;
}

function html(tag, text, cls) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = text;
  if (cls) node.className = cls;
  return node;
}

// -- summary ------------------------------------------------------------------------------

async function loadSummary() {
  const summary = await api("/v1/summary");
  state.summary = summary;
  setZone(summary.timezone);
  state.rooms = summary.rooms.map((room, i) => ({ ...room, color: PALETTE[i % PALETTE.length] }));
  state.roomIndex = new Map(state.rooms.map((room) => [room.id, room]));
  state.span = summary.start !== null ? [summary.start, summary.end] : [Date.now() * 1e6 - 3600e9, Date.now() * 1e6];
  renderFacts();
}

function renderFacts() {
  const s = state.summary;
  const facts = $("facts");
  facts.replaceChildren();
  const add = (label, value, cls) => {
    const chip = html("span", null, "fact" + (cls ? " " + cls : ""));
    chip.append(html("b", value), " " + label);
    facts.append(chip);
  };
  add("events", s.events.toLocaleString());
  add("objects", s.objects.toLocaleString());
  add("rooms", String(s.rooms.length));
  if (s.start_text) add("", `${s.start_text} → ${s.end_text}`);
  add("", s.timezone);
  if (s.read_only) add("(graph file)", "read-only", "warn");
  const robots = Object.keys(s.robots || {});
  if (robots.length > 1) add("robots", String(robots.length));
}

// -- timeline -----------------------------------------------------------------------------

let eventsRequest = 0;

async function loadEvents() {
  const ticket = ++eventsRequest;
  const [t0, t1] = state.view;
  const window = { start: ns(t0), end: ns(t1), limit: PAGE };
  let got = await api("/v1/events", { ...window, offset: 0 });
  if (ticket !== eventsRequest) return;
  const events = got.events;
  state.sampled = false;
  if (got.total > PAGE * MAX_PAGES) {
    // too many to draw one by one: a sample spread over the whole window shows where they are
    got = await api("/v1/events", { ...window, spread: "true" });
    if (ticket !== eventsRequest) return;
    events.splice(0, events.length, ...got.events);
    state.sampled = true;
  } else {
    while (got.next_offset !== null) {
      got = await api("/v1/events", { ...window, offset: got.next_offset });
      if (ticket !== eventsRequest) return;
      events.push(...got.events);
    }
  }
  state.events = events;
  state.eventTotal = got.total;
  drawTimeline();
}

function timeScale(width) {
  const [t0, t1] = state.view;
  const span = Math.max(1, t1 - t0);
  const px = width - GUTTER - 12;
  return {
    x: (t) => GUTTER + ((t - t0) / span) * px,
    t: (x) => t0 + ((x - GUTTER) / px) * span,
    px,
  };
}

const YEAR = 365.25 * 86400;
const STEPS = [1, 5, 15, 30, 60, 300, 900, 1800, 3600, 3 * 3600, 6 * 3600, 12 * 3600, 86400,
  2 * 86400, 7 * 86400, 30 * 86400, 91 * 86400, YEAR, 2 * YEAR, 5 * YEAR, 10 * YEAR, 25 * YEAR,
  50 * YEAR, 100 * YEAR].map((s) => s * 1e9);

function drawTimeline() {
  const svg = $("tl-svg");
  const width = $("timeline").clientWidth || 800;
  const rows = Math.max(1, state.rooms.length);
  const avail = ($("timeline").clientHeight || 300) - AXIS - 10;
  const ROW = Math.max(ROW_MIN, Math.min(ROW_MAX, Math.floor(avail / rows)));
  const height = AXIS + rows * ROW + 8;
  svg.setAttribute("viewBox", `0 0 ${width} ${height}`);
  svg.setAttribute("height", height);
  svg.replaceChildren();
  svg.classList.toggle("dim", state.evidence.events.size + state.evidence.seen.size > 0);
  const scale = timeScale(width);
  const [t0, t1] = state.view;

  const step = STEPS.find((s) => (t1 - t0) / s <= Math.max(2, scale.px / 95)) || STEPS[STEPS.length - 1];
  const axis = el("g", { class: "tl-axis" }, svg);
  const offset = zoneOffset(t0);
  for (let t = Math.ceil((t0 + offset) / step) * step - offset; t <= t1; t += step) {
    const x = scale.x(t);
    el("line", { x1: x, x2: x, y1: AXIS - 6, y2: height, class: "tl-grid" }, svg);
    const label = el("text", { x: x + 3, y: AXIS - 10 }, axis);
    label.textContent = tickLabel(t, step);
  }
  el("line", { x1: GUTTER, x2: width, y1: AXIS - 4, y2: AXIS - 4 }, axis);

  state.rooms.forEach((room, i) => {
    const y = AXIS + i * ROW;
    el("rect", { x: 0, y, width, height: ROW, class: "tl-row-bg" + (i % 2 ? " odd" : "") }, svg);
    const label = el("text", { x: 12, y: y + ROW / 2 + 4, class: "tl-label" }, svg);
    label.textContent = room.name;
    el("rect", { x: 4, y: y + ROW / 2 - 5, width: 4, height: 10, rx: 2, fill: room.color }, svg);
  });
  const rowOf = new Map(state.rooms.map((room, i) => [room.id, i]));

  const group = el("g", {}, svg);
  // the evidence is drawn even where the window's events are a sample that left it out
  const drawn = new Set(state.events.map((e) => e.id));
  const extra = state.evidenceEvents.filter((e) => !drawn.has(e.id) && e.end >= t0 && e.start <= t1);
  for (const event of [...state.events, ...extra]) {
    const row = rowOf.has(event.room_id) ? rowOf.get(event.room_id) : rows - 1;
    const x0 = Math.max(GUTTER, scale.x(event.start));
    const x1 = Math.min(width - 4, scale.x(event.end));
    const classes = ["tl-event"];
    if (state.evidence.events.has(event.id)) classes.push("evidence");
    else if (state.evidence.seen.has(event.id)) classes.push("seen-in");
    if (state.selectedEvent === event.id) classes.push("selected");
    if (state.fresh.has(event.id)) classes.push("fresh");
    const rect = el("rect", {
      x: x0, y: AXIS + row * ROW + 7, width: Math.max(4, x1 - x0), height: ROW - 14, rx: 4,
      fill: roomColor(event.room_id), class: classes.join(" "), "data-id": event.id,
    }, group);
    rect.addEventListener("mouseenter", (e) => showEventTip(event, e));
    rect.addEventListener("mousemove", moveTip);
    rect.addEventListener("mouseleave", hideTip);
    rect.addEventListener("click", (e) => { e.stopPropagation(); selectEvent(event); });
  }
  if (!state.events.length) {
    const text = el("text", { x: GUTTER + 12, y: AXIS + 22, class: "tl-empty" }, svg);
    text.textContent = "no events in this window";
  }
  const cursorT = state.planTime !== null ? state.planTime : state.span[1];
  if (cursorT >= t0 && cursorT <= t1) {
    const x = scale.x(cursorT);
    el("line", { x1: x, x2: x, y1: AXIS - 4, y2: height, class: "tl-cursor" }, svg);
  }
  const shown = state.events.length;
  $("tl-count").textContent = state.sampled
    ? `${shown.toLocaleString()} of ${state.eventTotal.toLocaleString()} events (a spread sample; zoom in)`
    : `${shown.toLocaleString()} events`;
}

function zoneOffset(t) {
  // the scene zone's offset (ns) at t, so day and hour ticks fall on local midnights and hours
  const local = new Date(new Date(t / 1e6).toLocaleString("en-US", { timeZone: state.tz }));
  const utc = new Date(new Date(t / 1e6).toLocaleString("en-US", { timeZone: "UTC" }));
  return (local - utc) * 1e6;
}

function setView(t0, t1) {
  const min = 10e9;
  if (t1 - t0 < min) { const mid = (t0 + t1) / 2; t0 = mid - min / 2; t1 = mid + min / 2; }
  state.view = [t0, t1];
  drawTimeline();
  scheduleEvents();
}

let eventsTimer = null;
function scheduleEvents() {
  clearTimeout(eventsTimer);
  eventsTimer = setTimeout(() => { loadEvents().catch(showError); if (state.selectedObject) loadTrajectory(); }, 120);
}

function fit() {
  const [a, b] = state.span;
  const pad = Math.max(60e9, (b - a) * 0.03);
  setView(a - pad, b + pad);
}

function zoom(factor, atX) {
  const width = $("timeline").clientWidth;
  const scale = timeScale(width);
  const [t0, t1] = state.view;
  const pivot = atX !== undefined ? scale.t(atX) : (t0 + t1) / 2;
  setView(pivot - (pivot - t0) * factor, pivot + (t1 - pivot) * factor);
}

function wireTimeline() {
  const box = $("timeline");
  box.addEventListener("wheel", (e) => {
    e.preventDefault();
    const rect = box.getBoundingClientRect();
    zoom(e.deltaY > 0 ? 1.25 : 0.8, e.clientX - rect.left);
  }, { passive: false });
  let drag = null;
  box.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, view: state.view.slice(), moved: false };
    box.setPointerCapture(e.pointerId);
  });
  box.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x;
    if (Math.abs(dx) > 3) { drag.moved = true; box.classList.add("dragging"); }
    if (!drag.moved) return;
    const per = (drag.view[1] - drag.view[0]) / timeScale(box.clientWidth).px;
    state.view = [drag.view[0] - dx * per, drag.view[1] - dx * per];
    drawTimeline();
  });
  box.addEventListener("pointerup", (e) => {
    box.classList.remove("dragging");
    if (drag && drag.moved) scheduleEvents();
    else if (drag) {
      const rect = box.getBoundingClientRect();
      const x = e.clientX - rect.left;
      if (x > GUTTER && !(e.target && e.target.classList && e.target.classList.contains("tl-event"))) {
        setPlanTime(timeScale(box.clientWidth).t(x));
      }
    }
    drag = null;
  });
  $("tl-in").addEventListener("click", () => zoom(0.6));
  $("tl-out").addEventListener("click", () => zoom(1.6));
  $("tl-fit").addEventListener("click", fit);
  new ResizeObserver(() => drawTimeline()).observe(box);
}

// -- tooltip and details ------------------------------------------------------------------

function showEventTip(event, e) {
  const tip = $("tooltip");
  tip.replaceChildren();
  tip.append(html("div", event.summary || "(no summary)", "t-sum"));
  const seconds = (event.end - event.start) / 1e9;
  tip.append(html("div", `${event.start_text} → ${event.end_text.slice(11)} · ${duration(seconds)}`, "t-meta"));
  tip.append(html("div", `event ${event.id} in ${event.room || "no room"}` + (event.robot ? ` · ${event.robot}` : ""), "t-meta"));
  if (event.objects.length) {
    const list = html("ul");
    for (const obj of event.objects) {
      const item = html("li", obj.name);
      if (obj.role) item.append(html("span", ` — ${obj.role}`, "role"));
      list.append(item);
    }
    tip.append(list);
  }
  tip.classList.remove("hidden");
  moveTip(e);
}

function moveTip(e) {
  const tip = $("tooltip");
  const x = Math.min(window.innerWidth - tip.offsetWidth - 12, e.clientX + 14);
  const y = Math.min(window.innerHeight - tip.offsetHeight - 12, e.clientY + 14);
  tip.style.left = `${x}px`;
  tip.style.top = `${y}px`;
}

function hideTip() { $("tooltip").classList.add("hidden"); }

function selectEvent(event) {
  state.selectedEvent = event.id;
  drawTimeline();
  $("detail-title").textContent = `Event ${event.id}`;
  const box = $("detail");
  box.replaceChildren(html("h3", event.summary || "(no summary)"));
  const dl = html("dl");
  const row = (k, v) => { dl.append(html("dt", k), html("dd", v)); };
  row("when", `${event.start_text} → ${event.end_text}`);
  row("lasted", duration((event.end - event.start) / 1e9));
  row("room", event.room || "—");
  if (event.robot) row("robot", event.robot);
  box.append(dl);
  if (event.objects.length) {
    const list = html("ul");
    for (const obj of event.objects) {
      const item = html("li", `${obj.name}${obj.role ? " — " + obj.role : ""}`);
      item.style.cursor = "pointer";
      item.addEventListener("click", () => selectObject(obj.name));
      list.append(item);
    }
    box.append(html("div", "objects", "muted"), list);
  }
  setPlanTime(event.end);
}

// -- floor plan ---------------------------------------------------------------------------

async function loadObjects() {
  const at = state.planTime !== null ? ns(state.planTime) : null;
  const got = await api("/v1/objects", { at, limit: 10000 });
  state.objects = got.objects;
  drawPlan();
  renderObjectList();
}

const ROOM_MIN = 3.0;  // m: a room seen only at one spot is drawn this wide around it

function roomBox(room) {
  if (!room.extent) return null;
  let [a, b, c, d] = room.extent;
  if (c - a < ROOM_MIN) { const m = (a + c) / 2; a = m - ROOM_MIN / 2; c = m + ROOM_MIN / 2; }
  if (d - b < ROOM_MIN) { const m = (b + d) / 2; b = m - ROOM_MIN / 2; d = m + ROOM_MIN / 2; }
  return [a, b, c, d];
}

function planBox() {
  const xs = [];
  const ys = [];
  for (const room of state.rooms) {
    const box = roomBox(room);
    if (box) { xs.push(box[0], box[2]); ys.push(box[1], box[3]); }
  }
  for (const obj of state.objects) if (obj.position) { xs.push(obj.position[0]); ys.push(obj.position[1]); }
  if (state.trajectory) for (const p of state.trajectory) { xs.push(p.position[0]); ys.push(p.position[1]); }
  if (!xs.length) return null;
  const pad = 1.0;
  return [Math.min(...xs) - pad, Math.min(...ys) - pad, Math.max(...xs) + pad, Math.max(...ys) + pad + 0.6];
}

function drawPlan() {
  const svg = $("plan-svg");
  svg.replaceChildren();
  const box = planBox();
  if (!box) {
    svg.setAttribute("viewBox", "0 0 10 6");
    const text = el("text", { x: 0.5, y: 3, class: "plan-empty" }, svg);
    text.textContent = "nothing placed yet";
    return;
  }
  const [x0, y0, x1, y1] = box;
  // map frame: x forward, y left (REP-103); drawn with x to the right and y up
  svg.setAttribute("viewBox", `${x0} ${-y1} ${x1 - x0} ${y1 - y0}`);
  const size = Math.max(x1 - x0, y1 - y0);
  const r = Math.max(0.09, size * 0.011);
  for (const room of state.rooms) {
    const box = roomBox(room);
    if (!box) continue;
    const [a, b, c, d] = box;
    const m = 0.35;
    const highlighted = state.evidence.rooms.has(room.id);
    el("rect", {
      x: a - m, y: -(d + m), width: c - a + 2 * m, height: d - b + 2 * m, rx: 0.25,
      fill: room.color, "fill-opacity": highlighted ? 0.2 : 0.09,
      stroke: highlighted ? "#f5a524" : room.color, "stroke-opacity": 0.7, class: "room-rect",
    }, svg);
    const label = el("text", { x: a - m + 0.05, y: -(d + m) - 0.15, class: "room-name" }, svg);
    label.textContent = room.name;
  }
  if (state.trajectory && state.trajectory.length) {
    const points = state.trajectory.map((p) => `${p.position[0]},${-p.position[1]}`).join(" ");
    el("polyline", { points, class: "traj" }, svg);
    state.trajectory.forEach((p, i) => {
      const dot = el("circle", { cx: p.position[0], cy: -p.position[1], r: r * (i === state.trajectory.length - 1 ? 0.9 : 0.5), class: "traj-pt" }, svg);
      const title = el("title", {}, dot);
      title.textContent = p.time;
    });
  }
  const labels = el("g", {}, svg);
  const font = Math.max(0.24, size * 0.03);
  const placed = [];
  const ordered = [...state.objects].sort((a, b) => labelRank(b) - labelRank(a));
  for (const obj of ordered) {
    if (!obj.position) continue;
    const [x, y] = obj.position;
    const evidence = state.evidence.objects.has(obj.id);
    const selected = state.selectedObject === obj.name;
    const dot = el("circle", {
      cx: x, cy: -y, r: evidence || selected ? r * 1.5 : r,
      fill: roomColor(obj.room_id), class: "obj" + (evidence ? " evidence" : ""), "data-id": obj.id,
    }, svg);
    dot.addEventListener("click", () => selectObject(obj.name).catch(showError));
    dot.addEventListener("mouseenter", (e) => showObjectTip(obj, e));
    dot.addEventListener("mousemove", moveTip);
    dot.addEventListener("mouseleave", hideTip);
    if (evidence) el("circle", { cx: x, cy: -y, r: r * 2.6, class: "obj-ring" }, svg);
    // a label only where it overlaps none placed before it (evidence and selection go first)
    const box = [x + r * 1.8, -y - font * 0.8, x + r * 1.8 + obj.name.length * font * 0.56, -y + font * 0.3];
    if (placed.some((b) => box[0] < b[2] && b[0] < box[2] && box[1] < b[3] && b[1] < box[3])) continue;
    placed.push(box);
    const label = el("text", {
      x: box[0], y: -y + r * 0.6, class: "obj-label" + (evidence ? " evidence" : ""), "font-size": font,
    }, labels);
    label.textContent = obj.name;
  }
  svg.appendChild(labels);
  $("plan-time").textContent = state.planTime !== null ? `at ${wall(state.planTime)}` : "where each object was last seen";
}

function labelRank(obj) {
  return (state.evidence.objects.has(obj.id) ? 2 : 0) + (state.selectedObject === obj.name ? 1 : 0);
}

function showObjectTip(obj, e) {
  const tip = $("tooltip");
  tip.replaceChildren(html("div", obj.name, "t-sum"));
  tip.append(html("div", obj.object_class, "t-meta"));
  const room = state.roomIndex.get(obj.room_id);
  tip.append(html("div", `${room ? room.name : "no room"} · (${obj.position.map((v) => v.toFixed(2)).join(", ")}) m`, "t-meta"));
  if (obj.position_t) tip.append(html("div", `seen ${wall(obj.position_t)}`, "t-meta"));
  tip.classList.remove("hidden");
  moveTip(e);
}

function setPlanTime(t) {
  state.planTime = t;
  const [a, b] = state.span;
  $("plan-slider").value = String(Math.round(((t - a) / Math.max(1, b - a)) * 1000));
  drawTimeline();
  loadObjects().catch(showError);
}

function wirePlan() {
  $("plan-slider").addEventListener("input", (e) => {
    const [a, b] = state.span;
    const value = Number(e.target.value);
    if (value >= 1000) { state.planTime = null; drawTimeline(); loadObjects().catch(showError); return; }
    setPlanTime(a + ((b - a) * value) / 1000);
  });
  $("plan-latest").addEventListener("click", () => {
    state.planTime = null;
    $("plan-slider").value = "1000";
    drawTimeline();
    loadObjects().catch(showError);
  });
  new ResizeObserver(() => drawPlan()).observe($("plan"));
}

async function selectObject(name) {
  state.selectedObject = name;
  const obj = await api(`/v1/objects/${encodeURIComponent(name)}`);
  $("detail-title").textContent = obj.name;
  const box = $("detail");
  box.replaceChildren(html("h3", obj.caption || obj.object_class));
  const dl = html("dl");
  const row = (k, v) => { dl.append(html("dt", k), html("dd", v)); };
  row("class", obj.object_class);
  row("room", obj.room || "—");
  if (obj.position) row("last at", `(${obj.position.map((v) => v.toFixed(2)).join(", ")}) m`);
  if (obj.positions.length) row("last seen", obj.positions[obj.positions.length - 1].time);
  row("events", String(obj.events.length));
  row("positions", String(obj.positions.length));
  if (obj.states.length) row("state", obj.states[obj.states.length - 1].state);
  for (const [key, value] of Object.entries(obj.attributes || {})) row(key, JSON.stringify(value));
  box.append(dl);
  box.append(html("p", "The trajectory on the plan covers the timeline's window.", "muted"));
  await loadTrajectory(obj);
  renderObjectList();
}

async function loadTrajectory(obj) {
  const found = obj || await api(`/v1/objects/${encodeURIComponent(state.selectedObject)}`);
  const [t0, t1] = state.view;
  state.trajectory = found.positions.filter((p) => p.t >= t0 && p.t <= t1);
  drawPlan();
}

function renderObjectList() {
  const filter = $("object-filter").value.trim().toLowerCase();
  const list = $("object-list");
  list.replaceChildren();
  const shown = state.objects
    .filter((o) => !filter || o.name.toLowerCase().includes(filter) || o.object_class.toLowerCase().includes(filter))
    .sort((a, b) => (state.evidence.objects.has(b.id) - state.evidence.objects.has(a.id)) || a.name.localeCompare(b.name))
    .slice(0, 300);
  for (const obj of shown) {
    const item = html("li");
    if (state.evidence.objects.has(obj.id)) item.classList.add("evidence");
    if (state.selectedObject === obj.name) item.classList.add("selected");
    item.append(html("span", obj.name), html("span", obj.object_class, "cls"));
    item.addEventListener("click", () => selectObject(obj.name).catch(showError));
    list.append(item);
  }
}

// -- ask ----------------------------------------------------------------------------------

async function ask(question) {
  const button = $("ask-button");
  button.disabled = true;
  try {
    const answer = await api("/v1/ask", { q: question });
    showAnswer(answer);
  } catch (err) {
    showError(err);
  } finally {
    button.disabled = false;
  }
}

function formatValue(answer) {
  const v = answer.value;
  if (v === null || v === undefined) return "unknown";
  if (answer.modality === "binary") return v ? "yes" : "no";
  if (answer.modality === "duration") return duration(v);
  if (answer.modality === "position") return `(${v.map((c) => c.toFixed(2)).join(", ")}) m`;
  if (Array.isArray(v)) return v.length ? v.join(answer.modality === "time_interval" ? " → " : ", ") : "none";
  return String(v);
}

function showAnswer(answer) {
  const card = $("answer");
  card.classList.remove("hidden");
  card.classList.toggle("unknown", answer.confidence === 0);
  $("answer-modality").textContent = answer.modality.replace("_", " ");
  $("answer-value").textContent = formatValue(answer);
  $("answer-confidence").textContent = `confidence ${answer.confidence.toFixed(2)}`;
  $("answer-meter").style.width = `${Math.round(answer.confidence * 100)}%`;
  $("answer-took").textContent = `${answer.reasoner} · ${answer.elapsed_ms.toFixed(1)} ms`;
  $("answer-explanation").textContent = answer.explanation;
  $("answer-program").textContent = answer.program || "(this reasoner runs no question program)";
  const trace = $("answer-trace");
  trace.replaceChildren(...(answer.trace || []).map((line) => html("li", line)));

  const kinds = answer.evidence_by_kind;
  state.evidenceEvents = answer.evidence_events;
  state.evidence = {
    events: new Set(kinds.events), seen: new Set(kinds.seen_in),
    objects: new Set(kinds.objects), rooms: new Set(kinds.rooms),
  };
  const chips = $("answer-evidence");
  chips.replaceChildren();
  const all = [...kinds.events.map((id) => [id, false]), ...kinds.seen_in.map((id) => [id, true])];
  for (const [id, seen] of all.slice(0, CHIPS)) {
    const chip = html("button", seen ? `seen in event ${id}` : `event ${id}`, seen ? "seen" : "");
    chip.type = "button";
    chip.addEventListener("click", () => focusEvent(id));
    chips.append(chip);
  }
  if (all.length > CHIPS) chips.append(html("span", `+${(all.length - CHIPS).toLocaleString()} more events`, "muted"));
  for (const id of kinds.objects.slice(0, CHIPS)) {
    const obj = state.objects.find((o) => o.id === id);
    const chip = html("button", obj ? obj.name : `object ${id}`);
    chip.type = "button";
    chip.addEventListener("click", () => obj && selectObject(obj.name));
    chips.append(chip);
  }
  revealEvidence(answer.evidence_span, answer.now).catch(showError);
}

async function revealEvidence(span, now) {
  // widen the window to the evidence events so every highlighted one is on screen
  if (span && (span[0] < state.view[0] || span[1] > state.view[1])) {
    const lo = Math.min(span[0], state.view[0]);
    const hi = Math.max(span[1], state.view[1]);
    const pad = (hi - lo) * 0.05;
    state.view = [lo - pad, hi + pad];
  }
  state.planTime = now;
  await Promise.all([loadEvents(), loadObjects()]);
}

function focusEvent(id) {
  const event = state.events.find((e) => e.id === id) || state.evidenceEvents.find((e) => e.id === id);
  if (!event) return;
  const span = Math.max(600e9, (event.end - event.start) * 6);
  const mid = (event.start + event.end) / 2;
  setView(mid - span / 2, mid + span / 2);
  selectEvent(event);
}

function suggest() {
  const box = $("suggestions");
  const names = state.objects.map((o) => o.name.replace(/_\d+$/, "").replace(/_/g, " "));
  const mugs = names.find((n) => n.includes("mug")) || names[0];
  const questions = [];
  if (mugs) questions.push(`Where is the ${mugs}?`);
  if (state.rooms.length) questions.push(`What happened in the ${state.rooms[0].name.replace(/_/g, " ")}?`);
  if (mugs) questions.push(`When was the ${mugs} last used?`);
  questions.push("What did the person do last?");
  box.replaceChildren();
  for (const q of questions) {
    const button = html("button", q);
    button.type = "button";
    button.addEventListener("click", () => { $("ask-input").value = q; ask(q); });
    box.append(button);
  }
}

// -- live stream --------------------------------------------------------------------------

async function stream() {
  const live = $("live");
  for (;;) {
    try {
      const headers = state.token ? { Authorization: "Bearer " + state.token } : {};
      const response = await fetch("/v1/stream", { headers });
      if (!response.ok || !response.body) throw new Error(`stream ${response.status}`);
      live.classList.add("on");
      $("live-text").textContent = "live";
      const reader = response.body.pipeThrough(new TextDecoderStream()).getReader();
      let buffer = "";
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        buffer += value;
        let cut;
        while ((cut = buffer.indexOf("\n\n")) >= 0) {
          handleFrame(buffer.slice(0, cut));
          buffer = buffer.slice(cut + 2);
        }
      }
    } catch (err) {
      // fall through to reconnect
    }
    live.classList.remove("on");
    $("live-text").textContent = "reconnecting…";
    await new Promise((resolve) => setTimeout(resolve, 3000));
  }
}

function handleFrame(frame) {
  let kind = "message";
  let data = "";
  for (const line of frame.split("\n")) {
    if (line.startsWith("event:")) kind = line.slice(6).trim();
    else if (line.startsWith("data:")) data += line.slice(5).trim();
  }
  if (kind === "reset") { refresh().catch(showError); return; }
  if (kind !== "event" || !data) return;
  const event = JSON.parse(data);
  state.summary.events += 1;
  const atLiveEdge = state.view[1] >= state.span[1];
  state.span = [Math.min(state.span[0], event.start), Math.max(state.span[1], event.end)];
  if (atLiveEdge && event.end > state.view[1]) {
    const width = state.view[1] - state.view[0];
    state.view = [Math.max(state.view[0], event.end - width * 0.95), event.end + width * 0.05];
  }
  state.fresh.add(event.id);
  setTimeout(() => state.fresh.delete(event.id), 2500);
  if (!state.roomIndex.has(event.room_id) && event.room_id !== null) {
    loadSummary().then(() => { drawTimeline(); drawPlan(); }).catch(showError);
  }
  if (event.end >= state.view[0] && event.start <= state.view[1]) {
    state.events.push(event);
    state.eventTotal += 1;
  }
  renderFacts();
  drawTimeline();
  if (state.planTime === null) loadObjects().catch(showError);
}

// -- start --------------------------------------------------------------------------------

function showError(err) {
  const card = $("answer");
  card.classList.remove("hidden");
  card.classList.add("unknown");
  $("answer-modality").textContent = "error";
  $("answer-value").textContent = String(err.message || err);
  $("answer-explanation").textContent = "";
}

async function refresh() {
  await loadSummary();
  fit();
  await Promise.all([loadEvents(), loadObjects()]);
  suggest();
}

async function start() {
  setZone("UTC");
  wireTimeline();
  wirePlan();
  $("ask-form").addEventListener("submit", (e) => {
    e.preventDefault();
    const q = $("ask-input").value.trim();
    if (q) ask(q);
  });
  $("object-filter").addEventListener("input", renderObjectList);
  await refresh();
  document.body.dataset.ready = "true";
  stream();
}

start().catch(showError);
