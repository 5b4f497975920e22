// seqsim view: the interactive page of a run (docs/viewer.md). Data arrive as script files
// (data/*.js) that call seqsimManifest() and seqsimChunk(), so the page works from file://.
"use strict";

// ---- data loading ------------------------------------------------------------------------
const chunks = new Map();   // name -> {meta, bytes}
const waiting = new Map();  // name -> {promise, resolve, reject}

function decodeBase64(text) {
  const raw = atob(text);
  const bytes = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; ++i) bytes[i] = raw.charCodeAt(i);
  return bytes;
}

window.seqsimChunk = function (name, meta, base64) {
  chunks.set(name, { meta, bytes: decodeBase64(base64) });
  const entry = waiting.get(name);
  if (entry) { waiting.delete(name); entry.resolve(chunks.get(name)); }
};

function loadChunk(name) {
  if (chunks.has(name)) return Promise.resolve(chunks.get(name));
  if (waiting.has(name)) return waiting.get(name).promise;
  let resolve, reject;
  const promise = new Promise((res, rej) => { resolve = res; reject = rej; });
  waiting.set(name, { promise, resolve, reject });
  const script = document.createElement("script");
  script.src = "data/" + name + ".js";
  script.onerror = () => { waiting.delete(name); reject(new Error("cannot load data/" + name + ".js")); };
  // A script that ran without registering its chunk (truncated, or not one of ours).
  script.onload = () => {
    if (waiting.has(name)) { waiting.delete(name); reject(new Error("data/" + name + ".js holds no data chunk")); }
  };
  document.head.appendChild(script);
  return promise;
}

function floats(chunk, offsetBytes, count) {
  return new Float32Array(chunk.bytes.buffer, chunk.bytes.byteOffset + offsetBytes, count);
}

/// An N x N matrix written as chunks of whole rows (first_row, rows in each chunk's meta).
async function loadMatrix(names, n) {
  const parts = await Promise.all(names.map(loadChunk));
  const matrix = new Float32Array(n * n);
  for (const part of parts) matrix.set(floats(part, 0, part.meta.rows * n), part.meta.first_row * n);
  return matrix;
}

function escapeHtml(text) {
  return String(text).replace(/[&<>"']/g, c => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c]));
}

// ---- state -------------------------------------------------------------------------------
const S = {
  manifest: null,
  n: 0,
  descriptor: 0,
  matrix: null,      // Float32Array n*n (dense runs)
  neighbors: null,   // {k, rows: Int32Array, distances: Float32Array} (neighbour runs)
  truth: null,       // Float32Array n*n or null
  selected: null,    // [i, j]
  view: { scale: 1, ox: 0, oy: 0 },
  image: null,       // offscreen canvas of the matrix
  rowAt: [],         // per clip: Map frame -> row
  frameCache: new Map(),
  playing: null,
  playPosition: 0,
};
window.seqsimView = { state: S, ready: false, errors: [] };

function setStatus(text) { document.getElementById("status").textContent = text; }
function fail(error) {
  console.error(error);
  window.seqsimView.errors.push(String(error));
  setStatus("error: " + error.message);
}

function frameLabel(row) {
  const f = S.manifest.frames[row];
  if (!f) return `${row} (no such frame)`;
  if (S.manifest.clips.length === 1 && f.frame === row) return `${row} (${f.name})`;
  const clip = S.manifest.clips.length > 1 ? S.manifest.clips[f.clip].split("/").pop() + ":" : "";
  return `${row} (${clip}${f.frame}, ${f.name})`;
}

function distance(i, j) {
  if (S.matrix) return S.matrix[i * S.n + j];
  if (S.neighbors) {
    const k = S.neighbors.k;
    for (const [a, b] of [[i, j], [j, i]])
      for (let c = 0; c < k; ++c) if (S.neighbors.rows[a * k + c] === b) return S.neighbors.distances[a * k + c];
  }
  return NaN;
}

function fmt(x) { return Number.isFinite(x) ? (Math.abs(x) >= 1e4 || (Math.abs(x) < 1e-3 && x !== 0) ? x.toExponential(3) : x.toPrecision(4)) : "n/a"; }

// ---- colour map (viridis, 10 stops) ------------------------------------------------------
const VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
  [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
function viridis(t) {
  t = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const k = Math.min(VIRIDIS.length - 2, Math.floor(t)), u = t - k;
  return VIRIDIS[k].map((c, m) => c + u * (VIRIDIS[k + 1][m] - c));
}

function quantiles(values, qs) {
  const sample = [];
  const step = Math.max(1, Math.floor(values.length / 200000));
  for (let i = 0; i < values.length; i += step) if (Number.isFinite(values[i]) && values[i] > 0) sample.push(values[i]);
  sample.sort((a, b) => a - b);
  return qs.map(q => sample.length ? sample[Math.min(sample.length - 1, Math.floor(q * sample.length))] : 1);
}

// ---- matrix heat map ---------------------------------------------------------------------
// The image has at most MAX_IMAGE pixels a side: beyond, each pixel shows the smallest
// distance of the cells it covers (the alike pairs stay visible when zoomed out).
const MAX_IMAGE = 2048;
function buildMatrixImage() {
  const n = S.n, m = Math.min(n, MAX_IMAGE), bin = x => Math.min(m - 1, Math.floor(x * m / n));
  const least = new Float32Array(m * m).fill(Infinity), seen = new Uint8Array(m * m);
  const offer = (i, j, d) => {
    const p = bin(i) * m + bin(j);
    seen[p] = 1;
    if (d < least[p]) least[p] = d;
  };
  let high;
  if (S.matrix) {
    high = quantiles(S.matrix, [0.98])[0];
    for (let i = 0; i < n; ++i)
      for (let j = 0; j < n; ++j) offer(i, j, S.matrix[i * n + j]);
  } else {
    const { k, rows, distances } = S.neighbors;
    high = quantiles(distances, [0.98])[0];
    for (let i = 0; i < n; ++i) {
      offer(i, i, 0);
      for (let c = 0; c < k; ++c) {
        const j = rows[i * k + c];
        if (j < 0) continue;
        offer(i, j, distances[i * k + c]); offer(j, i, distances[i * k + c]);
      }
    }
  }
  const image = document.createElement("canvas");
  image.width = m; image.height = m;
  const context = image.getContext("2d");
  const pixels = context.createImageData(m, m);
  for (let p = 0; p < m * m; ++p) {
    // Not listed (neighbour lists): light grey; NaN (not measurable): grey.
    const rgb = !seen[p] ? [235, 235, 235] : Number.isFinite(least[p]) ? viridis(least[p] / (high || 1)) : [150, 150, 150];
    pixels.data[4 * p] = rgb[0]; pixels.data[4 * p + 1] = rgb[1]; pixels.data[4 * p + 2] = rgb[2]; pixels.data[4 * p + 3] = 255;
  }
  context.putImageData(pixels, 0, 0);
  S.image = image;
}

function fitMatrix() {
  const canvas = document.getElementById("matrix");
  S.view = { scale: canvas.width / S.n, ox: 0, oy: 0 };
  drawMatrix();
}

function drawMatrix() {
  const canvas = document.getElementById("matrix");
  const context = canvas.getContext("2d");
  context.setTransform(1, 0, 0, 1, 0, 0);
  context.fillStyle = "#fafafa";
  context.fillRect(0, 0, canvas.width, canvas.height);
  if (!S.image) return;
  const { scale, ox, oy } = S.view;
  context.imageSmoothingEnabled = false;
  context.drawImage(S.image, ox, oy, S.n * scale, S.n * scale);
  const t = S.manifest.transitions;
  if (t) {
    context.strokeStyle = "#e53935";
    context.lineWidth = 1.5;
    for (const tr of t.list) {
      const x = ox + (tr.to + 0.5) * scale, y = oy + (tr.from + 0.5) * scale;
      context.beginPath();
      context.arc(x, y, Math.max(3, scale * 0.8), 0, 2 * Math.PI);
      context.stroke();
    }
  }
  if (S.selected) {
    const [i, j] = S.selected;
    context.strokeStyle = "#fff";
    context.lineWidth = 2;
    context.strokeRect(ox + j * scale - 1, oy + i * scale - 1, Math.max(scale, 1) + 2, Math.max(scale, 1) + 2);
  }
}

function cellAt(canvas, event) {
  const rect = canvas.getBoundingClientRect();
  const x = (event.clientX - rect.left) * canvas.width / rect.width, y = (event.clientY - rect.top) * canvas.height / rect.height;
  const j = Math.floor((x - S.view.ox) / S.view.scale), i = Math.floor((y - S.view.oy) / S.view.scale);
  return i >= 0 && j >= 0 && i < S.n && j < S.n ? [i, j] : null;
}

function pairText(i, j) {
  let text = `frames ${frameLabel(i)} and ${frameLabel(j)}: distance ${fmt(distance(i, j))}`;
  if (S.truth) {
    const g = S.truth[i * S.n + j], threshold = S.manifest.groundtruth.threshold;
    text += `; ground truth ${fmt(g)} (${fmt(g / threshold)} of the truly-similar threshold)`;
  }
  return text;
}

function setupMatrix() {
  const canvas = document.getElementById("matrix");
  let drag = null;
  canvas.addEventListener("mousemove", event => {
    if (drag) {
      S.view.ox = drag.ox + (event.clientX - drag.x); S.view.oy = drag.oy + (event.clientY - drag.y);
      drag.moved = drag.moved || Math.abs(event.clientX - drag.x) + Math.abs(event.clientY - drag.y) > 3;
      drawMatrix();
      return;
    }
    const cell = cellAt(canvas, event);
    document.getElementById("hover-info").textContent = cell ? pairText(cell[0], cell[1]) : "";
  });
  canvas.addEventListener("mousedown", event => { drag = { x: event.clientX, y: event.clientY, ox: S.view.ox, oy: S.view.oy, moved: false }; });
  window.addEventListener("mouseup", event => {
    if (drag && !drag.moved && event.target === canvas) {
      const cell = cellAt(canvas, event);
      if (cell) selectPair(cell[0], cell[1]);
    }
    drag = null;
  });
  canvas.addEventListener("wheel", event => {
    event.preventDefault();
    const rect = canvas.getBoundingClientRect();
    const x = (event.clientX - rect.left) * canvas.width / rect.width, y = (event.clientY - rect.top) * canvas.height / rect.height;
    const factor = Math.exp(-event.deltaY * 0.0015);
    const scale = Math.min(64, Math.max(canvas.width / S.n / 2, S.view.scale * factor));
    S.view.ox = x - (x - S.view.ox) * scale / S.view.scale;
    S.view.oy = y - (y - S.view.oy) * scale / S.view.scale;
    S.view.scale = scale;
    drawMatrix();
  }, { passive: false });
  document.getElementById("matrix-reset").addEventListener("click", fitMatrix);
}

// ---- frames in 3D ------------------------------------------------------------------------
async function frameGeometry(row) {
  if (S.frameCache.has(row)) return S.frameCache.get(row);
  const g = S.manifest.geometry;
  const chunk = await loadChunk(g.chunks[g.frame_chunk[row]]);
  const meta = chunk.meta.frames.find(f => f.row === row);
  const q = new Uint16Array(chunk.bytes.buffer, chunk.bytes.byteOffset + meta.positions, 3 * meta.vertices);
  const positions = new Float32Array(3 * meta.vertices);
  for (let v = 0; v < meta.vertices; ++v)
    for (let c = 0; c < 3; ++c) positions[3 * v + c] = meta.min[c] + q[3 * v + c] / 65535 * meta.size[c];
  let faces;
  if (meta.faces === null) {
    const shared = await loadChunk("faces");
    faces = new Uint32Array(shared.bytes.buffer, shared.bytes.byteOffset, 3 * shared.meta.faces);
  } else {
    faces = new Uint32Array(chunk.bytes.buffer, chunk.bytes.byteOffset + meta.faces, 3 * meta.face_count);
  }
  const frame = { positions, faces };
  if (S.frameCache.size > 256) S.frameCache.delete(S.frameCache.keys().next().value);
  S.frameCache.set(row, frame);
  return frame;
}

class MeshView {
  constructor(canvas, camera) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setClearColor(0xffffff, 1);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.6));
    // A head light: it follows the (shared) camera, which belongs to no scene.
    this.light = new THREE.DirectionalLight(0xffffff, 0.6);
    this.scene.add(this.light);
    this.camera = camera;
    this.material = new THREE.MeshPhongMaterial({ color: 0x8aa4c8, specular: 0x222222, shininess: 20, side: THREE.DoubleSide });
    this.mesh = null;
  }
  show(positions, faces) {
    let geometry = this.mesh && this.mesh.geometry;
    if (!geometry || geometry.faces !== faces || geometry.attributes.position.count * 3 !== positions.length) {
      if (this.mesh) { this.scene.remove(this.mesh); geometry.dispose(); }
      geometry = new THREE.BufferGeometry();
      geometry.setIndex(new THREE.BufferAttribute(faces, 1));
      geometry.faces = faces;
      geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(positions), 3));
      this.mesh = new THREE.Mesh(geometry, this.material);
      this.scene.add(this.mesh);
    } else {
      geometry.attributes.position.array.set(positions);
      geometry.attributes.position.needsUpdate = true;
    }
    geometry.computeVertexNormals();
    geometry.computeBoundingBox();
    geometry.computeBoundingSphere();
    // Each frame is shown about its own centre, so that frames far apart in the capture volume
    // (a walk, a run in a circle) are both in view of the one camera.
    geometry.boundingBox.getCenter(this.mesh.position).negate();
    this.render();
  }
  setFlat(flat) { this.material.flatShading = flat; this.material.needsUpdate = true; this.render(); }
  render() {
    this.light.position.copy(this.camera.position);
    this.renderer.render(this.scene, this.camera);
  }
}

function makeCamera(aspect) {
  const camera = new THREE.PerspectiveCamera(35, aspect, 0.01, 1000);
  const up = S.manifest.up || "y";
  camera.up.set(up === "x" ? 1 : 0, up === "y" ? 1 : 0, up === "z" ? 1 : 0);
  return camera;
}

function frameCamera(camera, controls, geometry) {
  // Meshes are drawn about their own centres (MeshView.show): look at the origin.
  const radius = geometry.boundingSphere.radius;
  const back = camera.up.y ? new THREE.Vector3(0, 0, 1) : new THREE.Vector3(0, -1, 0);
  for (const c of controls) c.target.set(0, 0, 0);
  camera.position.copy(back).multiplyScalar(radius * 3.2);
  camera.near = radius * 0.05; camera.far = radius * 20;
  camera.updateProjectionMatrix();
  for (const c of controls) c.update();
}

let pairViews = null, pairControls = null, pairFramed = false;
function setupPairViews() {
  const a = document.getElementById("mesh-a"), b = document.getElementById("mesh-b");
  const camera = makeCamera(a.width / a.height);
  const scene = [new MeshView(a, camera), new MeshView(b, camera)];
  // One camera, two controls: whichever canvas is dragged moves both views.
  const controls = [new THREE.OrbitControls(camera, a), new THREE.OrbitControls(camera, b)];
  controls.forEach((c, k) => c.addEventListener("change", () => {
    controls[1 - k].target.copy(c.target);
    scene.forEach(v => v.render());
  }));
  pairViews = scene; pairControls = controls;
  scene.forEach(v => v.render());
  document.getElementById("shading").addEventListener("change", e => scene.forEach(v => v.setFlat(e.target.value === "flat")));
}

async function selectPair(i, j) {
  S.selected = [i, j];
  drawMatrix();
  const info = document.getElementById("pair-info");
  info.textContent = pairText(i, j);
  info.dataset.i = i; info.dataset.j = j; info.dataset.distance = distance(i, j);
  document.querySelectorAll("#transitions tbody tr").forEach(tr =>
    tr.classList.toggle("selected", +tr.dataset.from === i && +tr.dataset.to === j));
  drawCurve();
  try {
    const [fa, fb] = await Promise.all([frameGeometry(i), frameGeometry(j)]);
    pairViews[0].show(fa.positions, fa.faces);
    pairViews[1].show(fb.positions, fb.faces);
    if (!pairFramed) { frameCamera(pairViews[0].camera, pairControls, pairViews[0].mesh.geometry); pairFramed = true; }
    pairViews.forEach(v => v.render());
    document.getElementById("caption-a").textContent = frameLabel(i);
    document.getElementById("caption-b").textContent = frameLabel(j);
    info.dataset.drawn = "1";
  } catch (error) { fail(error); }
}

// ---- similarity curve --------------------------------------------------------------------
function rowAtOffset(row, offset) {
  const f = S.manifest.frames[row];
  const r = S.rowAt[f.clip].get(f.frame + offset);
  return r === undefined ? -1 : r;
}

/// D_w(i, j) for every j, as the transition search computes it (docs/transitions.md).
function filteredRow(i, w) {
  const n = S.n, out = new Float64Array(n);
  for (let j = 0; j < n; ++j) {
    if (!Number.isFinite(S.matrix[i * n + j])) { out[j] = NaN; continue; }
    let sum = 0, weight = 0;
    for (let k = -w; k <= w; ++k) {
      const a = rowAtOffset(i, k), b = rowAtOffset(j, k);
      if (a < 0 || b < 0) continue;
      const d = S.matrix[a * n + b];
      if (!Number.isFinite(d)) continue;
      sum += (w + 1 - Math.abs(k)) * d; weight += w + 1 - Math.abs(k);
    }
    out[j] = sum / weight;
  }
  return out;
}

function allowed(i, j) {
  const t = S.manifest.transitions, a = S.manifest.frames[i], b = S.manifest.frames[j];
  if (i === j) return false;
  return a.clip !== b.clip || Math.abs(a.frame - b.frame) >= (t ? t.min_gap : 1);
}

let curveLayout = null;
function drawCurve() {
  const canvas = document.getElementById("curve"), context = canvas.getContext("2d");
  context.clearRect(0, 0, canvas.width, canvas.height);
  if (!S.selected) return;
  const i = S.selected[0], n = S.n, t = S.manifest.transitions;
  const raw = new Float64Array(n);
  for (let j = 0; j < n; ++j) raw[j] = distance(i, j);
  // The threshold and valleys are the transition search's: shown on its own descriptor's curve.
  const driver = t && t.descriptors.length === 1 && t.descriptors[0] === S.manifest.descriptors[S.descriptor].name;
  const filtered = S.matrix && t ? filteredRow(i, t.half_window) : null;
  let high = 0;
  for (const v of raw) if (Number.isFinite(v)) high = Math.max(high, v);
  if (!(high > 0)) high = 1;
  const left = 48, right = canvas.width - 8, top = 8, bottom = canvas.height - 22;
  const X = j => left + (right - left) * (n > 1 ? j / (n - 1) : 0.5), Y = v => bottom - (bottom - top) * v / high;
  curveLayout = { left, right, n };
  context.strokeStyle = "#999"; context.strokeRect(left, top, right - left, bottom - top);
  context.fillStyle = "#444"; context.font = "11px sans-serif";
  context.fillText(fmt(high), 2, top + 8); context.fillText("0", 30, bottom);
  context.fillText(`frame j of ${n} (row ${i} fixed)`, left + 4, canvas.height - 6);
  const line = (values, colour, width) => {
    context.strokeStyle = colour; context.lineWidth = width; context.beginPath();
    let open = false;
    values.forEach((v, j) => {
      if (!Number.isFinite(v)) { open = false; return; }
      if (open) context.lineTo(X(j), Y(v)); else context.moveTo(X(j), Y(v));
      open = true;
    });
    context.stroke();
  };
  if (S.matrix) line(raw, filtered ? "#b0bec5" : "#1e88e5", 1);
  else { context.fillStyle = "#1e88e5"; raw.forEach((v, j) => { if (Number.isFinite(v)) context.fillRect(X(j) - 2, Y(v) - 2, 4, 4); }); }
  let valleys = 0;
  if (filtered) line(filtered, "#1e88e5", 1.5);
  if (filtered && driver) {
    context.strokeStyle = "#e53935"; context.setLineDash([4, 3]); context.beginPath();
    context.moveTo(left, Y(t.threshold)); context.lineTo(right, Y(t.threshold)); context.stroke(); context.setLineDash([]);
    context.fillStyle = "#e53935";
    for (let j = 0; j < n; ++j) {
      const v = filtered[j];
      if (!(v < t.threshold) || !allowed(i, j)) continue;
      if ((j > 0 && filtered[j - 1] < v) || (j + 1 < n && filtered[j + 1] < v)) continue;
      context.beginPath(); context.moveTo(X(j), Y(v) + 2); context.lineTo(X(j) - 4, Y(v) + 9); context.lineTo(X(j) + 4, Y(v) + 9); context.fill();
      ++valleys;
    }
  }
  const j = S.selected[1];
  context.strokeStyle = "#43a047"; context.lineWidth = 1; context.beginPath(); context.moveTo(X(j), top); context.lineTo(X(j), bottom); context.stroke();
  document.getElementById("curve-info").textContent = filtered && driver
    ? `grey: distance, blue: time-filtered (${2 * t.half_window + 1} frames), red dashes: transition threshold ${fmt(t.threshold)}, ${valleys} valleys below it outside the playback band; green: frame ${j}`
    : filtered ? `grey: distance, blue: time-filtered (${2 * t.half_window + 1} frames); the transitions are searched with ${t.descriptors.join("+")}; green: frame ${j}`
    : (S.matrix ? "distance to every frame (no transitions in this run)" : "distances to the frame's nearest neighbours (a --neighbors run)");
}

function setupCurve() {
  document.getElementById("curve").addEventListener("click", event => {
    if (!S.selected || !curveLayout) return;
    const canvas = event.target, rect = canvas.getBoundingClientRect();
    const x = (event.clientX - rect.left) * canvas.width / rect.width;
    const j = Math.round((x - curveLayout.left) / (curveLayout.right - curveLayout.left) * (curveLayout.n - 1));
    if (j >= 0 && j < S.n) selectPair(S.selected[0], j);
  });
}

// ---- tables ------------------------------------------------------------------------------
function sortableTable(table, columns, rows, onClick, initial) {
  let key = initial.key, ascending = initial.ascending;
  const head = table.querySelector("thead"), body = table.querySelector("tbody");
  head.innerHTML = "<tr>" + columns.map(c => `<th data-key="${c.key}">${c.title}</th>`).join("") + "</tr>";
  const render = () => {
    const sorted = rows.slice().sort((a, b) => {
      const x = a[key], y = b[key];
      const order = typeof x === "string" ? x.localeCompare(y) : (x ?? -Infinity) - (y ?? -Infinity);
      return ascending ? order : -order;
    });
    body.innerHTML = "";
    for (const r of sorted) {
      const tr = document.createElement("tr");
      for (const [name, value] of Object.entries(r.data || {})) tr.dataset[name] = value;
      tr.innerHTML = columns.map(c => `<td>${c.show ? c.show(r) : escapeHtml(r[c.key])}</td>`).join("");
      if (onClick) tr.addEventListener("click", event => onClick(r, event));
      body.appendChild(tr);
    }
  };
  head.querySelectorAll("th").forEach(th => th.addEventListener("click", () => {
    ascending = th.dataset.key === key ? !ascending : true; key = th.dataset.key; render();
  }));
  render();
}

function setupTransitions() {
  const t = S.manifest.transitions, summary = document.getElementById("graph-summary");
  if (!t) { summary.textContent = "No transitions in this run (seqsim transitions RUN_DIR finds them)."; return; }
  const g = t.motion_graph || {};
  summary.textContent = `${t.list.length} transitions by ${t.descriptors.join("+")}, threshold ${fmt(t.threshold)} on the ` +
    `time-filtered distance (${2 * t.half_window + 1} frames), min gap ${t.min_gap} frames; motion graph ${g.nodes} nodes, ` +
    `${g.edges} edges, ${g.transitions} transitions (${g.nodes_removed} nodes pruned of ${g.nodes_before_pruning}).`;
  const rows = t.list.map(tr => ({ from: tr.from, to: tr.to, cost: tr.cost, graph: tr.in_graph ? "yes" : "no",
    truth: S.truth ? S.truth[tr.from * S.n + tr.to] / S.manifest.groundtruth.threshold : null, data: { from: tr.from, to: tr.to } }));
  const columns = [{ key: "from", title: "from", show: r => escapeHtml(frameLabel(r.from)) }, { key: "to", title: "to", show: r => escapeHtml(frameLabel(r.to)) },
    { key: "cost", title: "cost", show: r => fmt(r.cost) }, { key: "graph", title: "in graph" }];
  if (S.truth) columns.push({ key: "truth", title: "truth / threshold", show: r => fmt(r.truth) });
  sortableTable(document.getElementById("transitions"), columns, rows, r => selectPair(r.from, r.to), { key: "cost", ascending: true });
}

// ---- ROC ---------------------------------------------------------------------------------
const PALETTE = ["#1e88e5", "#e53935", "#43a047", "#fb8c00", "#8e24aa", "#00897b", "#6d4c41", "#3949ab", "#c0ca33", "#d81b60"];
let rocShown = new Set();
function drawRoc() {
  const canvas = document.getElementById("roc"), context = canvas.getContext("2d");
  context.clearRect(0, 0, canvas.width, canvas.height);
  const log = document.getElementById("roc-log").checked;
  const left = 40, right = canvas.width - 8, top = 8, bottom = canvas.height - 30;
  const X = f => left + (right - left) * (log ? (Math.log10(Math.max(f, 1e-4)) + 4) / 4 : f), Y = v => bottom - (bottom - top) * v;
  context.strokeStyle = "#999"; context.strokeRect(left, top, right - left, bottom - top);
  context.fillStyle = "#444"; context.font = "11px sans-serif";
  context.fillText(log ? "false positive rate (log, 1e-4 .. 1)" : "false positive rate", left + 4, canvas.height - 12);
  context.fillText("1", 28, top + 8); context.fillText("0", 28, bottom);
  let k = 0;
  S.manifest.descriptors.forEach((d, index) => {
    if (!rocShown.has(index) || !d.roc) return;
    context.strokeStyle = PALETTE[k++ % PALETTE.length]; d.colour = context.strokeStyle; context.lineWidth = 1.5;
    context.beginPath();
    d.roc.forEach(([f, v], m) => (m ? context.lineTo(X(f), Y(v)) : context.moveTo(X(f), Y(v))));
    context.stroke();
  });
  document.querySelectorAll("#scores tbody tr").forEach(tr => {
    const d = S.manifest.descriptors[+tr.dataset.index];
    const swatch = tr.querySelector(".swatch");
    if (swatch) swatch.style.background = rocShown.has(+tr.dataset.index) ? d.colour : "transparent";
  });
}

function setupRoc() {
  const descriptors = S.manifest.descriptors;
  if (!descriptors.some(d => d.roc)) {
    document.getElementById("roc").replaceWith(Object.assign(document.createElement("div"),
      { className: "info", textContent: "No evaluation yet: seqsim eval RUN_DIR scores the descriptors against ground truth." }));
    return;
  }
  const ranked = descriptors.map((d, index) => ({ index, ap: d.ap })).filter(d => d.ap != null).sort((a, b) => b.ap - a.ap);
  rocShown = new Set(ranked.slice(0, 5).map(d => d.index));
  const rows = descriptors.map((d, index) => ({ index, name: d.name, auc: d.auc, ap: d.ap, data: { index } }));
  const columns = [{ key: "name", title: "descriptor", show: r => `<input type="checkbox" ${rocShown.has(r.index) ? "checked" : ""}><span class="swatch"></span>${escapeHtml(r.name)}` },
    { key: "auc", title: "AUC", show: r => fmt(r.auc) }, { key: "ap", title: "AP", show: r => fmt(r.ap) }];
  sortableTable(document.getElementById("scores"), columns, rows, (r, event) => {
    if (event.target.tagName !== "INPUT") { selectDescriptor(r.index); return; }
    if (event.target.checked) rocShown.add(r.index); else rocShown.delete(r.index);
    drawRoc();
  }, { key: "ap", ascending: false });
  document.getElementById("roc-log").addEventListener("change", drawRoc);
  document.querySelector("#scores thead").addEventListener("click", () => setTimeout(drawRoc, 0));
  drawRoc();
}

// ---- playback ----------------------------------------------------------------------------
let playView = null, playControls = null, playFramed = false;
function playEntries() {
  const source = document.getElementById("play-source").value;
  if (source === "sequence") return S.manifest.frames.map((_, row) => ({ row, weight: 1 }));
  return S.manifest.playlists[+source].frames;
}

function transformed(positions, matrix) {
  if (!matrix) return positions;
  const out = new Float32Array(positions.length);
  for (let v = 0; v < positions.length; v += 3) {
    const x = positions[v], y = positions[v + 1], z = positions[v + 2];
    for (let r = 0; r < 3; ++r) out[v + r] = matrix[r][0] * x + matrix[r][1] * y + matrix[r][2] * z + matrix[r][3];
  }
  return out;
}

async function showPlayFrame(position) {
  const entries = playEntries();
  position = Math.max(0, Math.min(entries.length - 1, position));
  const entry = entries[position];
  const frame = await frameGeometry(entry.row);
  let positions = transformed(frame.positions, entry.matrix);
  if (entry.blend_from >= 0 && entry.weight < 1) {
    const other = await frameGeometry(entry.blend_from);
    if (other.positions.length === positions.length) {
      const from = transformed(other.positions, entry.blend_matrix);
      const mixed = new Float32Array(positions.length);
      for (let k = 0; k < mixed.length; ++k) mixed[k] = entry.weight * positions[k] + (1 - entry.weight) * from[k];
      positions = mixed;
    }
  }
  playView.show(positions, frame.faces);
  if (!playFramed) { frameCamera(playView.camera, [playControls], playView.mesh.geometry); playFramed = true; playView.render(); }
  S.playPosition = position;
  document.getElementById("play-slider").value = position;
  const label = document.getElementById("play-frame");
  label.textContent = `${position + 1} / ${entries.length}: ${frameLabel(entry.row)}` +
    (entry.weight < 1 && entry.blend_from >= 0 ? ` (cross-fade ${fmt(entry.weight)} from ${frameLabel(entry.blend_from)})` : "");
  label.dataset.position = position;
}

function setupPlayback() {
  const canvas = document.getElementById("mesh-play");
  playView = new MeshView(canvas, makeCamera(canvas.width / canvas.height));
  playControls = new THREE.OrbitControls(playView.camera, canvas);
  playControls.addEventListener("change", () => playView.render());
  const source = document.getElementById("play-source"), slider = document.getElementById("play-slider"), button = document.getElementById("play");
  source.innerHTML = `<option value="sequence">the sequence (${S.n} frames)</option>` +
    S.manifest.playlists.map((p, k) => `<option value="${k}">playlist ${escapeHtml(p.name)} (${p.frames.length} frames)</option>`).join("");
  const reset = () => { slider.max = playEntries().length - 1; showPlayFrame(0).catch(fail); };
  source.addEventListener("change", reset);
  slider.addEventListener("input", () => showPlayFrame(+slider.value).catch(fail));
  let busy = false;
  button.addEventListener("click", () => {
    if (S.playing) { clearInterval(S.playing); S.playing = null; button.textContent = "play"; return; }
    button.textContent = "pause";
    const fps = Math.max(1, Math.min(120, +document.getElementById("play-fps").value || 25));
    S.playing = setInterval(() => {
      if (busy) return;
      busy = true;
      const next = (S.playPosition + 1) % playEntries().length;
      showPlayFrame(next).catch(fail).finally(() => { busy = false; });
    }, 1000 / fps);
  });
  reset();
}

// ---- descriptors -------------------------------------------------------------------------
async function selectDescriptor(index) {
  S.descriptor = index;
  const d = S.manifest.descriptors[index];
  document.getElementById("descriptor").value = index;
  document.getElementById("descriptor-score").textContent = d.ap != null ? `AUC ${fmt(d.auc)}, AP ${fmt(d.ap)}` : "";
  setStatus("loading " + d.name + "…");
  if (d.matrix) {
    S.matrix = await loadMatrix(d.matrix, S.n);
  } else {
    const chunk = await loadChunk(d.neighbors), k = chunk.meta.k;
    S.neighbors = { k, rows: new Int32Array(chunk.bytes.buffer, chunk.bytes.byteOffset, S.n * k), distances: floats(chunk, 4 * S.n * k, S.n * k) };
  }
  buildMatrixImage();
  drawMatrix();
  if (S.selected) {
    const [i, j] = S.selected;
    const info = document.getElementById("pair-info");
    info.textContent = pairText(i, j); info.dataset.distance = distance(i, j);
    drawCurve();
  }
  document.body.dataset.descriptor = d.name;
  setStatus(`${S.n} frames, ${S.manifest.descriptors.length} descriptors` + (S.manifest.neighbor_lists ? ", neighbour lists" : ""));
}

window.seqsimManifest = async function (manifest) {
  try {
    S.manifest = manifest;
    S.n = manifest.frames.length;
    document.getElementById("run-name").textContent = manifest.run;
    S.rowAt = manifest.clips.map(() => new Map());
    manifest.frames.forEach((f, row) => S.rowAt[f.clip].set(f.frame, row));
    const picker = document.getElementById("descriptor");
    picker.innerHTML = manifest.descriptors.map((d, k) =>
      `<option value="${k}">${escapeHtml(d.name)}${d.ap != null ? ` (AP ${fmt(d.ap)})` : ""}</option>`).join("");
    picker.addEventListener("change", () => selectDescriptor(+picker.value).catch(fail));
    if (manifest.groundtruth) S.truth = await loadMatrix(manifest.groundtruth.chunks, S.n);
    setupMatrix(); setupPairViews(); setupCurve(); setupTransitions(); setupRoc(); setupPlayback();
    fitMatrix();
    const first = manifest.transitions && manifest.transitions.descriptors.length === 1
      ? manifest.descriptors.findIndex(d => d.name === manifest.transitions.descriptors[0]) : 0;
    await selectDescriptor(Math.max(0, first));
    window.seqsimView.ready = true;
  } catch (error) { fail(error); }
};

// For tests and scripts: where cell (i, j) is on the matrix canvas (CSS pixels from its
// top-left), and how many pixels of a canvas differ from the background.
window.seqsimView.cellPosition = function (i, j) {
  const canvas = document.getElementById("matrix"), rect = canvas.getBoundingClientRect();
  return [(S.view.ox + (j + 0.5) * S.view.scale) * rect.width / canvas.width,
          (S.view.oy + (i + 0.5) * S.view.scale) * rect.height / canvas.height];
};
window.seqsimView.drawnPixels = function (id) {
  const source = document.getElementById(id), copy = document.createElement("canvas");
  copy.width = source.width; copy.height = source.height;
  const context = copy.getContext("2d");
  context.drawImage(source, 0, 0);
  const data = context.getImageData(0, 0, copy.width, copy.height).data;
  let count = 0;
  for (let p = 0; p < data.length; p += 4) if (data[p] < 245 || data[p + 1] < 245 || data[p + 2] < 245) ++count;
  return count;
};
