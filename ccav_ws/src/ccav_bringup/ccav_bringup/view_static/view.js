// CCAV web view: draws the layers the server sends over /ws (view_scene.py); read-only.
"use strict";
const SVG = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);
const view = { scene: null, cells: null, routes: null, state: null, info: {}, frames: 0 };
const REASONS = ["initial", "infeasible", "faster", "covered", "less uncovered"];

function el(tag, attrs, parent) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (parent) parent.appendChild(node);
  return node;
}
function pathData(flat) {
  let d = "";
  for (let i = 0; i + 1 < flat.length; i += 2) d += (i ? "L" : "M") + flat[i] + " " + flat[i + 1];
  return d;
}
function cellColour(cellId) { return `hsl(${(cellId * 137.508) % 360}, 70%, 42%)`; }
function fmt(x, digits) { return x === undefined || x === null ? "–" : Number(x).toFixed(digits); }

function drawScene(scene) {
  view.scene = scene;
  $("name").textContent = scene.name ? `scenario ${scene.name}, γ = ${scene.gamma_mbps} Mbit/s` : "";
  if (!scene.bounds_m) return;
  const [x0, y0, x1, y1] = scene.bounds_m;
  const pad = 0.03 * Math.max(x1 - x0, y1 - y0, 1);
  $("map").setAttribute("viewBox", `${x0 - pad} ${-y1 - pad} ${x1 - x0 + 2 * pad} ${y1 - y0 + 2 * pad}`);
  $("flip").setAttribute("transform", "scale(1,-1)");
  $("roads").setAttribute("d", scene.roads.map(pathData).join(""));
  const size = 0.012 * Math.max(x1 - x0, y1 - y0);
  view.avRadius = size / 2;
  const group = $("bss");
  group.replaceChildren();
  for (const bs of scene.bss) {
    const [x, y] = [bs.x_m, bs.y_m];
    const tri = el("path", {
      class: "bs", "data-bs": bs.bs_id,
      d: `M${x} ${y + size}L${x + size} ${y - size * 0.7}L${x - size} ${y - size * 0.7}Z`,
    }, group);
    tri.addEventListener("mousemove", (e) => showTip(e, bsText(bs.bs_id)));
    tri.addEventListener("mouseleave", hideTip);
  }
  document.body.dataset.bss = scene.bss.length;
}

function loadOf(bsId) {
  return ((view.state && view.state.load) || []).find((l) => l.bs_id === bsId);
}
function bsText(bsId) {
  const l = loadOf(bsId);
  const cells = ((view.cells && view.cells.cells) || []).filter((c) => c.bs_id === bsId);
  const lines = [`BS ${bsId}`, `cells: ${cells.map((c) => c.cell_id).join(", ") || "none"}`];
  if (cells.length) lines.push(`γ = ${cells[0].gamma_mbps} Mbit/s`);
  if (l) {
    lines.push(`v* = ${fmt(l.v_star_mps, 2)} m/s`, `N = ${l.n_max}`,
      `load = ${l.served_avs} AVs served now (${l.active_avs} under its control)`,
      `channels B = ${fmt(l.channels, 2)}`);
  } else lines.push("no cell control yet");
  return lines.join("\n");
}

function drawCells(doc) {
  view.cells = doc;
  const group = $("cells");
  group.replaceChildren();
  for (const cell of doc.cells) {
    const path = el("path", {
      class: "cell", "data-cell": cell.cell_id, "data-bs": cell.bs_id,
      d: cell.runs.map(pathData).join(""), stroke: cellColour(cell.cell_id),
    }, group);
    path.addEventListener("mousemove", (e) => showTip(e,
      `cell ${cell.cell_id}, ${fmt(cell.covered_length_m / 1000, 2)} km covered\n` + bsText(cell.bs_id)));
    path.addEventListener("mouseleave", hideTip);
  }
  document.body.dataset.cells = doc.cells.length;
  drawLoad();
}

function drawRoutes(doc) {
  view.routes = doc;
  const group = $("routes");
  group.replaceChildren();
  for (const route of doc.routes) {
    route.revisions.forEach((r, i) => {
      const last = i === route.revisions.length - 1;
      const cls = last ? (r.revision > 0 ? "route rerouted" : "route") : "route old";
      const path = el("path", { class: cls, d: pathData(r.xy_m), "data-av": route.av_id }, group);
      path.addEventListener("mousemove", (e) => showTip(e,
        `${route.av_id || "goal"} trip ${route.trip_id}\nroute ${r.revision}` +
        (r.revision ? ` (re-route: ${REASONS[r.reason] || r.reason})` : " (first)") +
        `\n${route.reroutes} re-routes`));
      path.addEventListener("mouseleave", hideTip);
    });
  }
  document.body.dataset.routes = doc.routes.length;
  document.body.dataset.reroutes = doc.routes.reduce((n, r) => n + r.reroutes, 0);
}

function drawState(doc) {
  view.state = doc;
  view.frames += 1;
  const group = $("avs");
  const radius = view.avRadius || 5;
  const existing = new Map([...group.children].map((c) => [c.dataset.av, c]));
  let sum = 0;
  let inside = 0;
  for (const av of doc.avs) {
    let dot = existing.get(av.av_id);
    existing.delete(av.av_id);
    if (!dot) {
      dot = el("circle", { r: radius, "data-av": av.av_id }, group);
      dot.addEventListener("mouseleave", hideTip);
    }
    dot.setAttribute("cx", av.x_m);
    dot.setAttribute("cy", av.y_m);
    dot.setAttribute("class", av.in_cell ? "av in" : "av out");
    dot.onmousemove = (e) => showTip(e, `${av.av_id}\n${fmt(av.speed_mps, 1)} m/s\n` +
      (av.in_cell ? "inside a cell" : "outside every cell"));
    sum += av.x_m + av.y_m;
    inside += av.in_cell ? 1 : 0;
  }
  for (const stale of existing.values()) stale.remove();
  const body = document.body.dataset;
  body.avs = doc.avs.length;
  body.avsInCell = inside;
  body.avPositionSum = sum.toFixed(1);
  body.frames = view.frames;
  $("missing").textContent = doc.missing.length ? "Missing: " + doc.missing.join("; ") : "";
  body.missing = doc.missing.length;
  $("counts").textContent = `${doc.avs.length} AVs (${inside} inside a cell), ` +
    `${(view.cells && view.cells.cells.length) || 0} cells, ` +
    `${(view.scene && view.scene.bss && view.scene.bss.length) || 0} BSs`;
  if (view.info.mode === "live") $("clock").textContent = `t = ${fmt(doc.time_s, 1)} s since the view started`;
  const table = $("diagnostics");
  table.replaceChildren();
  // the report counters first, then every other non-zero one; zeros are only counted
  const entries = Object.entries(doc.diagnostics);
  const main = entries.filter(([k]) => k.startsWith("reports_"));
  const rest = entries.filter(([k, v]) => !k.startsWith("reports_") && v !== "0");
  if (!entries.length) table.innerHTML = "<tr><td>none received</td></tr>";
  for (const [key, value] of [...main, ...rest]) {
    const row = table.insertRow();
    row.insertCell().textContent = key;
    row.insertCell().textContent = value;
  }
  const zeros = entries.length - main.length - rest.length;
  if (zeros) {
    const cell = table.insertRow().insertCell();
    cell.colSpan = 2;
    cell.className = "note";
    cell.textContent = `${zeros} more counters at 0`;
  }
  drawLoad();
}

function drawLoad() {
  const svg = $("load");
  svg.replaceChildren();
  const load = (view.state && view.state.load) || [];
  const rowHeight = 14;
  svg.setAttribute("height", Math.max(rowHeight, load.length * rowHeight + 14));
  if (!load.length) { el("text", { x: 0, y: 12 }, svg).textContent = "no cell control received"; return; }
  const width = 300;
  const maxN = Math.max(1, ...load.map((l) => Math.max(l.n_max, l.served_avs)));
  load.forEach((l, i) => {
    const y = i * rowHeight;
    el("text", { x: 0, y: y + 10 }, svg).textContent = `BS ${l.bs_id}`;
    el("rect", { class: "bar-n", x: 42, y: y + 2, height: 9, width: (width - 110) * l.n_max / maxN }, svg);
    el("rect", {
      class: l.served_avs > l.n_max ? "bar-a over" : "bar-a", x: 42, y: y + 4, height: 5,
      width: (width - 110) * l.served_avs / maxN, "data-bs": l.bs_id,
    }, svg);
    el("text", { x: width - 62, y: y + 10 }, svg).textContent = `${l.served_avs} / ${l.n_max}`;
  });
  el("text", { x: 42, y: load.length * rowHeight + 11 }, svg).textContent =
    "grey: N (AVs the cell can control at v*), blue: AVs it serves now (red: over N)";
}

function showTip(event, text) {
  const tip = $("tooltip");
  tip.textContent = text;
  tip.style.left = event.clientX + 12 + "px";
  tip.style.top = event.clientY + 12 + "px";
  tip.hidden = false;
}
function hideTip() { $("tooltip").hidden = true; }

const handlers = {
  scene: drawScene, cells: drawCells, routes: drawRoutes, state: drawState,
  stats: (m) => { $("stats").textContent = `${m.viewers} viewer(s); frames dropped for this page: ${m.dropped_frames}`; },
  error: (m) => { $("stats").textContent = m.message; },
  seeked: (m) => { document.body.dataset.seekedAt = m.at_s; },
};

function ready() {
  const seeked = view.wantAt === null || document.body.dataset.seekedAt !== undefined;
  if (view.scene && view.cells && view.state && seeked) document.body.dataset.ready = "1";
}

function connect(initialAt) {
  const socket = new WebSocket(`ws://${location.host}/ws`);
  socket.onopen = () => {
    $("connection").textContent = "connected";
    $("connection").className = "good";
    if (initialAt !== null) socket.send(JSON.stringify({ at_s: initialAt }));
  };
  socket.onmessage = (event) => {
    const message = JSON.parse(event.data);
    const handle = handlers[message.layer];
    if (handle) handle(message);
    ready();
  };
  socket.onclose = () => {
    $("connection").textContent = "disconnected (retrying)";
    $("connection").className = "bad";
    setTimeout(() => connect(null), 1000);
  };
  view.socket = socket;
}

async function start() {
  view.info = await (await fetch("info.json")).json();
  const at = new URLSearchParams(location.search).get("at");
  if (view.info.mode === "recording") {
    $("source").textContent = `recording ${view.info.bag} (${fmt(view.info.duration_s, 1)} s)`;
    const slider = $("slider");
    slider.max = view.info.duration_s;
    slider.step = view.info.step_s;
    $("timebar").hidden = false;
    const show = () => { $("slidertime").textContent = `t = ${fmt(slider.value, 1)} s`; };
    slider.addEventListener("input", () => {
      show();
      view.socket.send(JSON.stringify({ at_s: Number(slider.value) }));
    });
    if (at !== null) slider.value = at;
    show();
  } else {
    $("source").textContent = "live";
  }
  view.wantAt = at === null ? null : Number(at);
  connect(view.wantAt);
}
start();
