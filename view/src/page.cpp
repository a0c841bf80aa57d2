// The page of `swarm view` (page.hpp). Plain HTML, CSS and JavaScript on canvases; the data comes
// from /api/info and /api/frames (model.hpp: info_json, frame_json say what each field holds).
#include "swarm/view/page.hpp"

namespace swarm::view {

const std::string& page_html() {
  static const std::string html = R"PAGE(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>swarm view</title>
<style>
  body { margin: 0; font: 13px/1.35 system-ui, sans-serif; background: #f4f4f2; color: #222; }
  header { display: flex; gap: 18px; align-items: center; padding: 6px 12px; background: #263238; color: #eceff1; flex-wrap: wrap; }
  header b { font-size: 15px; }
  header .k { color: #90a4ae; margin-right: 3px; }
  #controls { display: flex; gap: 8px; align-items: center; padding: 6px 12px; background: #e0e0dc; flex-wrap: wrap; }
  #seek { flex: 1; min-width: 200px; }
  main { display: grid; grid-template-columns: minmax(300px, 3fr) minmax(260px, 2fr); gap: 8px; padding: 8px; }
  .panel { background: #fff; border: 1px solid #ccc; border-radius: 4px; padding: 4px; }
  .panel h3 { margin: 2px 4px 4px; font-size: 12px; font-weight: 600; color: #455a64; }
  canvas { display: block; width: 100%; }
  #side { display: flex; flex-direction: column; gap: 8px; }
  #events { height: 150px; overflow-y: auto; font: 12px/1.3 ui-monospace, monospace; }
  #events div.warn { color: #b71c1c; }
  #legend span { margin-right: 10px; white-space: nowrap; }
  .dot { display: inline-block; width: 9px; height: 9px; border-radius: 50%; margin-right: 3px; vertical-align: middle; }
  #problem { color: #b71c1c; padding: 0 12px; }
</style>
</head>
<body data-agents="0" data-frames="0" data-step="-1" data-errors="0">
<header>
  <b id="name">swarm view</b>
  <span><span class="k">step</span><span id="step">-</span></span>
  <span><span class="k">time</span><span id="time">-</span></span>
  <span><span class="k">agents</span><span id="nagents">-</span></span>
  <span><span class="k">groups</span><span id="ngroups">-</span></span>
  <span><span class="k">rate</span><span id="rate">-</span></span>
  <span id="state">connecting</span>
</header>
<div id="controls">
  <button id="play" title="play / pause (space)">pause</button>
  <input id="seek" type="range" min="0" max="0" value="0" title="seek">
  <label>speed <select id="speed">
    <option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option>
    <option value="2">2x</option><option value="5">5x</option><option value="10">10x</option><option value="50">50x</option>
  </select></label>
  <label title="show the newest step of a live run"><input id="follow" type="checkbox" checked> follow live</label>
  <span id="legend">
    <span><i class="dot" style="background:#1a59d9"></i>individual</span>
    <span><i class="dot" style="background:#e68c00"></i>requesting</span>
    <span><i class="dot" style="background:#0d8c26"></i>cooperative</span>
    <span><i class="dot" style="background:#666"></i>other</span>
    <span style="color:#d90d0d">&#9733; source</span>
    <span>&#10005; group estimate</span>
  </span>
</div>
<div id="problem"></div>
<main>
  <div class="panel"><h3 id="maptitle">field and agents</h3><canvas id="map" width="900" height="700"></canvas></div>
  <div id="side">
    <div class="panel"><h3>readings per agent</h3><canvas id="readings" width="600" height="220"></canvas></div>
    <div class="panel"><h3>groups: average SNR (dashed: switch-back threshold) and filtered value</h3><canvas id="snr" width="600" height="220"></canvas></div>
    <div class="panel"><h3>events</h3><div id="events"></div></div>
  </div>
</main>
<script>
"use strict";
const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const S = {
  info: null, frames: [], next: 0, finished: false, cur: 0, playing: params.get("autoplay") !== "0",
  speed: Number(params.get("speed") || 1), follow: true, pos: new Map(), readings: new Map(), groups: new Map(),
  marks: [], events: [], errors: 0, arrivals: [], heat: null, infoAsked: 0, stepsByIndex: [],
};
const body = document.body;
function fail(what) {
  S.errors++;
  body.dataset.errors = String(S.errors);
  $("problem").textContent = String(what);
}
window.addEventListener("error", (e) => fail(e.message));
window.addEventListener("unhandledrejection", (e) => fail(e.reason));

async function getJSON(url) {
  const r = await fetch(url, { cache: "no-store" });
  if (!r.ok) throw new Error(url + ": HTTP " + r.status);
  return r.json();
}

const palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
const colourOf = (i) => palette[((i % palette.length) + palette.length) % palette.length];
const modeColour = (m) => m === "cooperative" ? "#0d8c26" : m === "requesting" ? "#e68c00" :
  (m === "individual" || m === "gradient_free" || m === "tracking" || m === "level_surface" || m === "starting") ? "#1a59d9" : "#666";

// ---- data -----------------------------------------------------------------------------------
function addFrame(f) {
  S.frames.push(f);
  S.arrivals.push(performance.now());
  if (S.arrivals.length > 50) S.arrivals.shift();
  for (const [a, x, y, z, mode, g] of f.p) {
    if (!S.pos.has(a)) S.pos.set(a, []);
    S.pos.get(a).push([f.s, x, y, z, mode, g]);
  }
  for (const [a, v] of f.r) {
    if (v === null) continue;
    if (!S.readings.has(a)) S.readings.set(a, []);
    S.readings.get(a).push([f.s, v]);
  }
  for (const [g, cx, cy, cz, value, snr, thr] of f.e) {
    if (!S.groups.has(g)) S.groups.set(g, []);
    S.groups.get(g).push([f.s, cx, cy, value, snr, thr]);
  }
  for (const [kind, component, severity, detail] of f.ev) {
    S.events.push([f.s, kind, component, severity, detail]);
    if (kind.startsWith("fault") || severity >= 2 || kind === "agent_lost" || kind === "agent_timeout" || kind === "step_forced")
      S.marks.push([f.s, kind]);
  }
}

async function loadInfo() {
  S.info = await getJSON("/api/info");
  const i = S.info;
  $("name").textContent = "swarm view: " + i.name;
  $("maptitle").textContent = (i.field ? i.field + " field" : "agents") + (i.dims === 3 ? " (3D run: the x-y projection)" : "") +
    (i.strategy ? ", strategy " + i.strategy : "");
  if (i.problem) $("problem").textContent = i.problem;
  S.heat = i.grid ? heatImage(i.grid) : null;
}

async function pump() {
  for (;;) {
    try {
      if (!S.info.name || (!S.info.grid && !S.info.problem)) await loadInfo();  // a live run not recorded yet
      const j = await getJSON("/api/frames?from=" + S.next + "&max=2000");
      for (const f of j.frames) addFrame(f);
      S.next = j.next;
      S.finished = j.finished;
      body.dataset.frames = String(S.frames.length);
      $("seek").max = String(Math.max(0, S.frames.length - 1));
      if (j.frames.length >= 2000) continue;
      if (S.finished) return;
    } catch (e) {
      fail(e);
    }
    await new Promise((r) => setTimeout(r, 250));
  }
}

// The newest entry with step <= s of a series sorted by step.
function atOrBefore(series, s) {
  let lo = 0, hi = series.length - 1, best = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (series[mid][0] <= s) { best = mid; lo = mid + 1; } else hi = mid - 1;
  }
  return best;
}

// ---- drawing --------------------------------------------------------------------------------
function heatColour(t) {  // pale viridis-like ramp, t in [0, 1]
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const x = Math.min(0.9999, Math.max(0, t)) * (stops.length - 1), i = Math.floor(x), u = x - i;
  const c = stops[i].map((v, k) => v + (stops[i + 1][k] - v) * u);
  return c.map((v) => Math.round(0.5 * 255 + 0.5 * v));
}
function heatImage(g) {
  const c = document.createElement("canvas");
  c.width = g.nx;
  c.height = g.ny;
  const ctx = c.getContext("2d"), img = ctx.createImageData(g.nx, g.ny);
  const span = Math.log1p(Math.max(1e-12, g.hi - g.lo));
  for (let j = 0; j < g.ny; j++)
    for (let i = 0; i < g.nx; i++) {
      const v = g.values[j * g.nx + i];
      const o = ((g.ny - 1 - j) * g.nx + i) * 4;  // row 0 is y0: at the bottom
      const [r, gg, b] = v === null ? [255, 255, 255] : heatColour(Math.log1p(Math.max(0, v - g.lo)) / span);
      img.data[o] = r; img.data[o + 1] = gg; img.data[o + 2] = b; img.data[o + 3] = 255;
    }
  ctx.putImageData(img, 0, 0);
  return { canvas: c, bounds: g.bounds, grid: g };
}

function axesFor(canvas, b) {
  const W = canvas.width, H = canvas.height, m = 28;
  const sx = (W - 2 * m) / (b.x1 - b.x0), sy = (H - 2 * m) / (b.y1 - b.y0), s = Math.min(sx, sy);
  const ox = m + ((W - 2 * m) - s * (b.x1 - b.x0)) / 2, oy = m + ((H - 2 * m) - s * (b.y1 - b.y0)) / 2;
  return { X: (x) => ox + (x - b.x0) * s, Y: (y) => H - oy - (y - b.y0) * s, s, b };
}

function star(ctx, x, y, r) {
  ctx.beginPath();
  for (let k = 0; k < 10; k++) {
    const a = -Math.PI / 2 + k * Math.PI / 5, rr = k % 2 ? r * 0.45 : r;
    ctx.lineTo(x + rr * Math.cos(a), y + rr * Math.sin(a));
  }
  ctx.closePath();
}

// Iso-lines of the field grid by marching squares, on the log scale of the heat map.
function contours(ctx, ax, g) {
  const span = Math.log1p(Math.max(1e-12, g.hi - g.lo));
  const gx = (i) => g.bounds.x0 + (g.bounds.x1 - g.bounds.x0) * i / (g.nx - 1);
  const gy = (j) => g.bounds.y0 + (g.bounds.y1 - g.bounds.y0) * j / (g.ny - 1);
  const V = (i, j) => g.values[j * g.nx + i];
  ctx.strokeStyle = "rgba(40,40,40,0.35)";
  ctx.lineWidth = 0.8;
  for (let k = 1; k <= 10; k++) {
    const level = g.lo + Math.expm1(k / 11 * span);
    ctx.beginPath();
    for (let j = 0; j < g.ny - 1; j++)
      for (let i = 0; i < g.nx - 1; i++) {
        const c = [V(i, j), V(i + 1, j), V(i + 1, j + 1), V(i, j + 1)];
        if (c.some((v) => v === null)) continue;
        const p = [[gx(i), gy(j)], [gx(i + 1), gy(j)], [gx(i + 1), gy(j + 1)], [gx(i), gy(j + 1)]];
        const pts = [];
        for (let e = 0; e < 4; e++) {
          const a = c[e], b = c[(e + 1) % 4];
          if ((a < level) !== (b < level)) {
            const t = (level - a) / (b - a), pa = p[e], pb = p[(e + 1) % 4];
            pts.push([pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])]);
          }
        }
        for (let q = 0; q + 1 < pts.length; q += 2) {
          ctx.moveTo(ax.X(pts[q][0]), ax.Y(pts[q][1]));
          ctx.lineTo(ax.X(pts[q + 1][0]), ax.Y(pts[q + 1][1]));
        }
      }
    ctx.stroke();
  }
}

function drawMap(step) {
  const canvas = $("map"), ctx = canvas.getContext("2d"), i = S.info;
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const ax = axesFor(canvas, i.bounds);
  if (S.heat) {
    const hb = S.heat.bounds;
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(S.heat.canvas, ax.X(hb.x0), ax.Y(hb.y1), (hb.x1 - hb.x0) * ax.s, (hb.y1 - hb.y0) * ax.s);
    contours(ctx, ax, S.heat.grid);
  }
  ctx.strokeStyle = "#999";
  ctx.strokeRect(ax.X(i.bounds.x0), ax.Y(i.bounds.y1), (i.bounds.x1 - i.bounds.x0) * ax.s, (i.bounds.y1 - i.bounds.y0) * ax.s);
  for (const s of i.sources) {
    ctx.fillStyle = "#d90d0d";
    star(ctx, ax.X(s.x), ax.Y(s.y), 9);
    ctx.fill();
  }
  // Agents where they are at `step` (their newest pose up to it), with their trail.
  const now = [];
  let drawn = 0, outside = false;
  for (const [a, series] of S.pos) {
    const k = atOrBefore(series, step);
    if (k < 0) continue;
    const p = series[k];
    ctx.strokeStyle = colourOf(a);
    ctx.globalAlpha = 0.7;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    for (let q = Math.max(0, k - 40); q <= k; q++) ctx.lineTo(ax.X(series[q][1]), ax.Y(series[q][2]));
    ctx.stroke();
    ctx.globalAlpha = 1;
    now.push([a, p]);
    const b = i.bounds;
    if (p[1] < b.x0 || p[1] > b.x1 || p[2] < b.y0 || p[2] > b.y1) outside = true;
  }
  // Groups: the members of each group at this step joined around their centre, and the group's
  // estimate of the centre.
  const members = new Map();
  for (const [a, p] of now) if (p[5] !== 0 && p[0] === step) {
    if (!members.has(p[5])) members.set(p[5], []);
    members.get(p[5]).push(p);
  }
  ctx.setLineDash([5, 4]);
  ctx.strokeStyle = "#0d8c26";
  ctx.lineWidth = 1.5;
  for (const [, ps] of members) {
    if (ps.length < 2) continue;
    const mx = ps.reduce((s, p) => s + p[1], 0) / ps.length, my = ps.reduce((s, p) => s + p[2], 0) / ps.length;
    ps.sort((p, q) => Math.atan2(p[2] - my, p[1] - mx) - Math.atan2(q[2] - my, q[1] - mx));
    ctx.beginPath();
    for (const p of ps) ctx.lineTo(ax.X(p[1]), ax.Y(p[2]));
    ctx.closePath();
    ctx.stroke();
  }
  ctx.setLineDash([]);
  for (const [, es] of S.groups) {
    const k = atOrBefore(es, step);
    if (k < 0 || step - es[k][0] > 2) continue;
    const x = ax.X(es[k][1]), y = ax.Y(es[k][2]);
    ctx.strokeStyle = "#000";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x - 6, y - 6); ctx.lineTo(x + 6, y + 6); ctx.moveTo(x + 6, y - 6); ctx.lineTo(x - 6, y + 6);
    ctx.stroke();
  }
  const f = frameAt(step);
  if (f) for (const [, x, y] of f.tg) {
    ctx.fillStyle = "#bf1a8c";
    ctx.beginPath();
    ctx.moveTo(ax.X(x), ax.Y(y) - 8); ctx.lineTo(ax.X(x) + 8, ax.Y(y)); ctx.lineTo(ax.X(x), ax.Y(y) + 8); ctx.lineTo(ax.X(x) - 8, ax.Y(y));
    ctx.closePath();
    ctx.fill();
  }
  ctx.font = "11px sans-serif";
  for (const [a, p] of now) {
    ctx.fillStyle = modeColour(p[4]);
    ctx.strokeStyle = "#fff";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(ax.X(p[1]), ax.Y(p[2]), 6, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    ctx.fillStyle = "#111";
    ctx.fillText(String(a), ax.X(p[1]) + 7, ax.Y(p[2]) - 7);
    drawn++;
  }
  // Recent marks (faults, lost agents, forced steps) as text in the corner.
  ctx.fillStyle = "#b71c1c";
  let line = 0;
  for (const [s, kind] of S.marks) if (s <= step && step - s < 30 && line < 6) ctx.fillText("step " + s + ": " + kind, 34, 44 + 14 * line++);
  if (outside && S.finished === false && performance.now() - S.infoAsked > 2000) {  // the swarm left the sampled area
    S.infoAsked = performance.now();
    loadInfo().catch(fail);
  } else if (outside && S.infoAsked === 0) {
    S.infoAsked = performance.now();
    loadInfo().catch(fail);
  }
  return drawn;
}

function frameAt(step) {
  const k = atOrBefore(S.frames.map((f) => [f.s]), step);
  return k >= 0 && S.frames[k].s === step ? S.frames[k] : null;
}

// A plot of series over steps up to `step`, with vertical marks.
function plot(canvas, series, step, marks, opts) {
  const ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height, L = 48, R = 8, T = 8, B = 22;
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, W, H);
  let s0 = Infinity, s1 = -Infinity, v0 = Infinity, v1 = -Infinity;
  for (const { points, extra } of series) {
    for (const [s, v] of points) {
      if (v === null || !isFinite(v)) continue;
      s0 = Math.min(s0, s); s1 = Math.max(s1, s); v0 = Math.min(v0, v); v1 = Math.max(v1, v);
    }
    if (extra !== undefined && extra !== null) { v0 = Math.min(v0, extra); v1 = Math.max(v1, extra); }
  }
  if (!isFinite(s0)) {
    ctx.fillStyle = "#888";
    ctx.fillText(opts.empty, L, H / 2);
    return;
  }
  s0 = Math.min(s0, 0);
  s1 = Math.max(s1, step, s0 + 1);
  if (v1 - v0 < 1e-12) { v0 -= 1; v1 += 1; }
  const X = (s) => L + (s - s0) / (s1 - s0) * (W - L - R), Y = (v) => H - B - (v - v0) / (v1 - v0) * (H - T - B);
  ctx.strokeStyle = "#ccc";
  ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.fillStyle = "#555";
  ctx.font = "10px sans-serif";
  ctx.fillText(v1.toPrecision(3), 2, T + 8);
  ctx.fillText(v0.toPrecision(3), 2, H - B);
  ctx.fillText("step " + s0, L, H - 6);
  ctx.fillText(String(s1), W - R - 24, H - 6);
  ctx.strokeStyle = "rgba(183,28,28,0.5)";
  for (const [s] of marks) if (s <= step) { ctx.beginPath(); ctx.moveTo(X(s), T); ctx.lineTo(X(s), H - B); ctx.stroke(); }
  for (const { points, colour, dashed, extra } of series) {
    ctx.strokeStyle = colour;
    ctx.lineWidth = 1.3;
    ctx.setLineDash(dashed ? [4, 3] : []);
    ctx.beginPath();
    let open = false;
    for (const [s, v] of points) {
      if (s > step) break;
      if (v === null || !isFinite(v)) { open = false; continue; }
      if (open) ctx.lineTo(X(s), Y(v)); else ctx.moveTo(X(s), Y(v));
      open = true;
    }
    ctx.stroke();
    if (extra !== undefined && extra !== null) {
      ctx.setLineDash([6, 4]);
      ctx.beginPath(); ctx.moveTo(L, Y(extra)); ctx.lineTo(W - R, Y(extra)); ctx.stroke();
    }
    ctx.setLineDash([]);
  }
  ctx.strokeStyle = "#263238";
  ctx.beginPath(); ctx.moveTo(X(step), T); ctx.lineTo(X(step), H - B); ctx.stroke();
}

function drawPlots(step) {
  const rs = [];
  for (const [a, pts] of S.readings) rs.push({ points: pts, colour: colourOf(a) });
  plot($("readings"), rs, step, S.marks, { empty: "no readings yet" });
  const gs = [];
  let ci = 0;
  for (const [, es] of S.groups) {
    const colour = colourOf(ci++);
    const snr = es.map((e) => [e[0], e[4]]);
    let thr = null;
    for (const e of es) if (e[0] <= step && e[5] !== null) { thr = e[5]; break; }
    gs.push({ points: snr, colour, extra: thr });
  }
  plot($("snr"), gs, step, S.marks, { empty: "no group has formed yet" });
}

let shownEvents = 0;
function drawEvents(step) {
  const box = $("events");
  const upTo = S.events.filter((e) => e[0] <= step);
  if (upTo.length === shownEvents) return;
  box.textContent = "";
  for (const [s, kind, component, severity, detail] of upTo.slice(-200)) {
    const d = document.createElement("div");
    if (severity >= 2 || kind.startsWith("fault")) d.className = "warn";
    d.textContent = "step " + s + "  " + component + "  " + kind + (detail && detail !== "{}" ? "  " + detail : "");
    box.appendChild(d);
  }
  box.scrollTop = box.scrollHeight;
  shownEvents = upTo.length;
}

// ---- playback -------------------------------------------------------------------------------
let lastTick = performance.now(), acc = 0;
function tick() {
  if (!S.info) return;
  const n = S.frames.length;
  const now = performance.now(), dt = (now - lastTick) / 1000;
  lastTick = now;
  if (n > 0) {
    if (!S.finished && S.follow) S.cur = n - 1;
    else if (S.playing) {
      acc += dt * S.speed / Math.max(1e-3, S.info.dt || 0.1);  // 1x: the run's own step time
      const adv = Math.floor(acc);
      acc -= adv;
      S.cur = Math.min(n - 1, S.cur + adv);
    }
    S.cur = Math.max(0, Math.min(n - 1, S.cur));
  }
  const f = n > 0 ? S.frames[S.cur] : null;
  const step = f ? f.s : -1;
  const drawn = drawMap(step);
  drawPlots(step);
  drawEvents(step);
  $("seek").value = String(S.cur);
  $("step").textContent = f ? step + (S.info.max_steps ? " / " + S.info.max_steps : "") : "-";
  let t = null;
  for (let k = S.cur; k >= 0 && k > S.cur - 5 && t === null; k--) if (S.frames[k] && S.frames[k].c) t = S.frames[k].c[0];
  $("time").textContent = t === null ? "-" : t.toFixed(2) + " s";
  $("nagents").textContent = String(drawn);
  $("ngroups").textContent = f ? String(new Set(f.p.filter((p) => p[5] !== 0).map((p) => p[5])).size) : "-";
  const a = S.arrivals;
  $("rate").textContent = !S.finished && a.length > 1 && now - a[a.length - 1] < 2000
    ? ((a.length - 1) / ((a[a.length - 1] - a[0]) / 1000 || 1)).toFixed(1) + " steps/s"
    : S.speed + "x replay";
  $("state").textContent = S.finished ? (S.playing ? "replay" : "paused") : "live";
  $("play").textContent = S.playing ? "pause" : "play";
  body.dataset.agents = String(drawn);
  body.dataset.step = String(step);
  document.title = "swarm view: " + S.info.name + " step " + step + " (" + drawn + " agents)";
}

$("play").onclick = () => { S.playing = !S.playing; if (S.playing && S.cur >= S.frames.length - 1) S.cur = 0; };
$("seek").oninput = (e) => { S.cur = Number(e.target.value); S.follow = false; $("follow").checked = false; };
$("speed").value = String(S.speed);
$("speed").onchange = (e) => { S.speed = Number(e.target.value); };
$("follow").onchange = (e) => { S.follow = e.target.checked; };
document.addEventListener("keydown", (e) => { if (e.code === "Space") { e.preventDefault(); $("play").click(); } });
if (params.has("step")) { S.follow = false; S.playing = params.get("autoplay") === "1"; $("follow").checked = false; }

loadInfo().then(() => {
  pump();
  const start = Number(params.get("step") || 0);
  const begin = setInterval(() => {  // a step given in the address: go there once it has arrived
    const k = S.frames.findIndex((f) => f.s >= start);
    if (k >= 0) { S.cur = k; clearInterval(begin); }
  }, 50);
  setInterval(() => { try { tick(); } catch (e) { fail(e); } }, 100);
}).catch(fail);
</script>
</body>
</html>
)PAGE";
  return html;
}

}  // namespace swarm::view
