"""The HTML, CSS and JavaScript of the viewer page (kept in a Python module so that it ships in every install).

The page reads its data from the ``<script id="plan-data">`` element (see
:mod:`drina.viz.viewer` for the fields), computes the module squares with the
same forward kinematics as :func:`drina.kinematics.module_corners`, draws the
map, the poses asked for and the full traces once into an off-screen canvas,
and then, per frame, copies that background and draws the robot at the
current step and the traces so far.  ``window.drinaViewer`` exposes the state
for scripts and tests.
"""

PAGE = r"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="drina __VERSION__">
<title>__TITLE__</title>
<style>
  :root { --fg: #1d1d1f; --muted: #666; --line: #d0d0d0; --accent: #0072B2; }
  * { box-sizing: border-box; }
  body { margin: 0; font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: var(--fg);
         background: #fafafa; }
  main { max-width: 1280px; margin: 0 auto; padding: 12px 16px 24px; }
  h1 { font-size: 18px; margin: 4px 0 2px; }
  #subtitle { color: var(--muted); margin-bottom: 8px; }
  #warning { color: #a04000; margin-bottom: 8px; }
  #stage { background: #fff; border: 1px solid var(--line); border-radius: 6px; }
  canvas { display: block; width: 100%; }
  #controls { display: flex; gap: 10px; align-items: center; margin: 10px 0 6px; flex-wrap: wrap; }
  #controls button { font: inherit; padding: 4px 12px; min-width: 84px; border: 1px solid #999; border-radius: 4px;
                     background: #fff; cursor: pointer; }
  #controls button:hover { background: #eef4fa; }
  #slider { flex: 1 1 300px; min-width: 200px; accent-color: var(--accent); }
  #readout { font: 13px/1.5 ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace; background: #fff;
             border: 1px solid var(--line); border-radius: 6px; padding: 8px 12px; margin: 6px 0; white-space: pre;
             overflow-x: auto; }
  #legend { display: flex; gap: 14px; flex-wrap: wrap; color: var(--muted); font-size: 13px; }
  #legend span.sw { display: inline-block; width: 12px; height: 12px; vertical-align: -1px; margin-right: 4px;
                    border: 1px solid #333; }
  #help { color: var(--muted); font-size: 12px; margin-top: 6px; }
</style>
</head>
<body>
<main>
  <h1 id="title"></h1>
  <div id="subtitle"></div>
  <div id="warning" hidden></div>
  <div id="stage"><canvas id="view" aria-label="the map and the robot"></canvas></div>
  <div id="controls">
    <button id="play" type="button" title="play / pause (space)">&#9654; Play</button>
    <button id="back" type="button" title="one step back (left arrow)">&#9664; Step</button>
    <button id="fwd" type="button" title="one step forward (right arrow)">Step &#9654;</button>
    <input id="slider" type="range" min="0" max="0" value="0" step="1" aria-label="step">
    <label>Speed <select id="speed" title="steps per second"></select></label>
    <label><input id="trail" type="checkbox" checked> traces so far</label>
  </div>
  <div id="readout" aria-live="polite"></div>
  <div id="legend"></div>
  <div id="help">Space: play / pause. Left / right arrows: one step. Home / End: first / last step.
    Drag the slider to go to any step.</div>
</main>
<script id="plan-data" type="application/json">__DATA__</script>
<script>
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("plan-data").textContent);
  const n = D.robot.modules, L = D.robot.side, kinds = D.robot.kinds, links = D.robot.links;
  const T = D.states.count;

  function floats(b64) {
    if (!b64) return new Float32Array(0);
    const bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Float32Array(bytes.buffer);
  }
  const S = floats(D.states.xyq);            // T x (2 + n): x, y, q1..qn (degrees)
  const travel = floats(D.states.travel);    // T: module travel so far (cm)
  const paperG = floats(D.states.paper_g);   // T: paper g so far
  const W = n + 2;

  // -- kinematics: the same as drina.kinematics.module_corners ---------------------------------
  const DEG = Math.PI / 180, SQ2 = Math.SQRT2, QUARTER = Math.PI / 4;
  function squaresOf(x, y, q, out) {        // out: Float64Array(n * 8), corners ccw for each module
    let t = q[0] * DEG;
    let px = x - L / 2 * (Math.cos(t) + Math.cos(t + Math.PI / 2));
    let py = y - L / 2 * (Math.sin(t) + Math.sin(t + Math.PI / 2));
    for (let m = 0; m < n; m++) {
      if (m > 0) t += q[m] * DEG;
      let c1x, c1y, c2x, c2y, c3x, c3y;
      if (kinds[m] === "diagonal") {
        c1x = px + L * Math.cos(t - QUARTER); c1y = py + L * Math.sin(t - QUARTER);
        c2x = px + L * SQ2 * Math.cos(t);     c2y = py + L * SQ2 * Math.sin(t);
        c3x = px + L * Math.cos(t + QUARTER); c3y = py + L * Math.sin(t + QUARTER);
      } else {
        c1x = px + L * Math.cos(t);           c1y = py + L * Math.sin(t);
        c3x = px + L * Math.cos(t + Math.PI / 2); c3y = py + L * Math.sin(t + Math.PI / 2);
        c2x = c1x + c3x - px;                 c2y = c1y + c3y - py;
      }
      const o = m * 8;
      out[o] = px; out[o + 1] = py; out[o + 2] = c1x; out[o + 3] = c1y;
      out[o + 4] = c2x; out[o + 5] = c2y; out[o + 6] = c3x; out[o + 7] = c3y;
      if (m < n - 1) { px += links[m] * Math.cos(t); py += links[m] * Math.sin(t); }
    }
    return out;
  }
  const qbuf = new Float64Array(n);
  function cornersAt(i, out) {
    const b = i * W;
    for (let m = 0; m < n; m++) qbuf[m] = S[b + 2 + m];
    return squaresOf(S[b], S[b + 1], qbuf, out || new Float64Array(n * 8));
  }
  // module centres of every state (for the traces), computed once
  const centres = new Float32Array(T * n * 2);
  (function () {
    const c = new Float64Array(n * 8);
    for (let i = 0; i < T; i++) {
      cornersAt(i, c);
      for (let m = 0; m < n; m++) {
        const o = m * 8;
        centres[(i * n + m) * 2] = (c[o] + c[o + 2] + c[o + 4] + c[o + 6]) / 4;
        centres[(i * n + m) * 2 + 1] = (c[o + 1] + c[o + 3] + c[o + 5] + c[o + 7]) / 4;
      }
    }
  })();
  // traces are drawn through at most ~4000 points per module (all waypoints kept)
  const traceIdx = (function () {
    const every = Math.max(1, Math.ceil(T / 4000)), out = [];
    const keep = new Set(D.waypoints);
    for (let i = 0; i < T; i++) if (i % every === 0 || keep.has(i) || i === T - 1) out.push(i);
    return Int32Array.from(out);
  })();

  // -- page ------------------------------------------------------------------------------------
  const $ = (id) => document.getElementById(id);
  const canvas = $("view"), ctx = canvas.getContext("2d");
  const slider = $("slider"), playBtn = $("play"), speedSel = $("speed"), readout = $("readout"), trail = $("trail");
  $("title").textContent = D.title;
  $("subtitle").textContent = D.subtitle;
  if (D.warning) { $("warning").hidden = false; $("warning").textContent = D.warning; }
  slider.max = String(Math.max(T - 1, 0));
  // a trajectory (drina view --trajectory) has each state's time in seconds and plays against the clock
  const TIMES = Array.isArray(D.times) && D.times.length === T ? D.times : null;
  // a drina simulate run: obstacles unknown until sensed, moving ones, the moments it replanned
  const RUN = D.run || null;
  const MOVES = RUN ? RUN.moving.map((m) => floats(m.offsets)) : [];
  const SPEEDS = TIMES ? [0.25, 0.5, 1, 2, 5, 10] : [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000];
  let speed = TIMES ? 1 : (SPEEDS.find((s) => s >= Math.max(T / 20, 5)) || SPEEDS[SPEEDS.length - 1]);
  if (TIMES) { speedSel.title = "multiple of real time"; slider.setAttribute("aria-label", "time"); }
  for (const s of SPEEDS) {
    const o = document.createElement("option");
    o.value = String(s); o.textContent = TIMES ? s + "x real time" : s + " steps/s"; if (s === speed) o.selected = true;
    speedSel.appendChild(o);
  }
  (function legend() {
    const lg = $("legend"), add = (colour, text, border) => {
      const e = document.createElement("span");
      e.innerHTML = '<span class="sw"></span>';
      e.firstChild.style.background = colour;
      if (border) e.firstChild.style.borderStyle = border;
      e.appendChild(document.createTextNode(text)); lg.appendChild(e);
    };
    for (let m = 0; m < n; m++) add(D.colours[m % D.colours.length], "module " + (m + 1));
    if (D.map) { add(D.style.obstacle, "obstacle"); add(D.style.inflation, "inflation (" + D.map.inflation + " cm)"); }
    if (RUN && RUN.unknown.length) add("rgba(74,74,74,0.25)", "unknown until sensed (faded)");
    if (RUN && RUN.moving.length) add(D.style.moving, "moving obstacle");
    if (RUN && RUN.replans.length) add(D.style.replan, "replanned here");
    add("transparent", "start / goal pose", "dashed");
  })();

  // -- drawing ---------------------------------------------------------------------------------
  const bg = document.createElement("canvas"), bctx = bg.getContext("2d");
  let view = null;   // world -> pixel transform
  const PAD = { l: 46, r: 12, t: 10, b: 34 };
  function layout() {
    const dpr = window.devicePixelRatio || 1;
    const [x0, x1, y0, y1] = D.bounds;
    const cssW = Math.max(320, canvas.parentElement.clientWidth || 800);
    const maxH = Math.max(240, window.innerHeight * 0.68);
    let s = (cssW - PAD.l - PAD.r) / (x1 - x0);
    if ((y1 - y0) * s + PAD.t + PAD.b > maxH) s = (maxH - PAD.t - PAD.b) / (y1 - y0);
    const cssH = Math.round((y1 - y0) * s + PAD.t + PAD.b);
    canvas.style.height = cssH + "px";
    canvas.width = Math.round(cssW * dpr); canvas.height = Math.round(cssH * dpr);
    bg.width = canvas.width; bg.height = canvas.height;
    const ox = PAD.l + ((cssW - PAD.l - PAD.r) - (x1 - x0) * s) / 2;
    view = { dpr, s: s * dpr, ox: ox * dpr, oy: (cssH - PAD.b) * dpr, x0, y0, cssW, cssH };
    renderBackground();
  }
  const X = (x) => view.ox + (x - view.x0) * view.s;
  const Y = (y) => view.oy - (y - view.y0) * view.s;
  function ringsPath(c, rings) {
    c.beginPath();
    for (const r of rings) {
      for (let k = 0; k < r.length; k++) { const px = X(r[k][0]), py = Y(r[k][1]); if (k) c.lineTo(px, py); else c.moveTo(px, py); }
      c.closePath();
    }
  }
  function squaresPath(c, sq) {
    c.beginPath();
    for (let m = 0; m < n; m++) {
      const o = m * 8;
      c.moveTo(X(sq[o]), Y(sq[o + 1]));
      for (let k = 1; k < 4; k++) c.lineTo(X(sq[o + 2 * k]), Y(sq[o + 2 * k + 1]));
      c.closePath();
    }
  }
  function niceStep(span, px) {
    const raw = span / Math.max(2, px / 70), p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }
  function renderBackground() {
    const c = bctx, dpr = view.dpr, [x0, x1, y0, y1] = D.bounds;
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.fillStyle = D.map ? "#f4f4f4" : "#ffffff"; c.fillRect(0, 0, bg.width, bg.height);
    // axes, ticks and labels (cm)
    c.font = (11 * dpr) + "px system-ui, sans-serif"; c.fillStyle = "#444"; c.strokeStyle = "rgba(0,0,0,0.08)";
    c.lineWidth = dpr;
    const st = niceStep(x1 - x0, (x1 - x0) * view.s / dpr), sy = niceStep(y1 - y0, (y1 - y0) * view.s / dpr);
    c.textAlign = "center"; c.textBaseline = "top";
    for (let v = Math.ceil(x0 / st) * st; v <= x1 + 1e-9; v += st) {
      c.beginPath(); c.moveTo(X(v), Y(y0)); c.lineTo(X(v), Y(y1)); c.stroke();
      c.fillText(String(+v.toFixed(6)), X(v), Y(y0) + 4 * dpr);
    }
    c.textAlign = "right"; c.textBaseline = "middle";
    for (let v = Math.ceil(y0 / sy) * sy; v <= y1 + 1e-9; v += sy) {
      c.beginPath(); c.moveTo(X(x0), Y(v)); c.lineTo(X(x1), Y(v)); c.stroke();
      c.fillText(String(+v.toFixed(6)), X(x0) - 4 * dpr, Y(v));
    }
    c.textAlign = "center"; c.textBaseline = "bottom";
    c.fillText("x (cm)", (X(x0) + X(x1)) / 2, bg.height - 1 * dpr);
    c.save(); c.translate(Math.max(11 * dpr, X(x0) - 34 * dpr), (Y(y0) + Y(y1)) / 2);
    c.rotate(-Math.PI / 2); c.textBaseline = "middle";
    c.fillText("y (cm)", 0, 0); c.restore();
    if (D.map) {
      const M = D.map;
      c.fillStyle = "#ffffff"; c.fillRect(X(0), Y(M.height), M.width * view.s, M.height * view.s);
      for (const poly of M.inflated) { ringsPath(c, poly); c.fillStyle = D.style.inflation; c.fill("evenodd"); }
      for (const poly of M.obstacles) { ringsPath(c, poly); c.fillStyle = D.style.obstacle; c.fill("evenodd"); }
      c.strokeStyle = D.style.obstacle; c.lineWidth = 2.5 * dpr;
      c.strokeRect(X(0), Y(M.height), M.width * view.s, M.height * view.s);
    }
    // the full traces, faint
    if (T > 1) {
      c.lineWidth = 1.2 * dpr; c.globalAlpha = 0.28; c.lineJoin = "round";
      for (let m = 0; m < n; m++) {
        c.strokeStyle = D.colours[m % D.colours.length]; c.beginPath();
        for (let k = 0; k < traceIdx.length; k++) {
          const i = traceIdx[k], px = X(centres[(i * n + m) * 2]), py = Y(centres[(i * n + m) * 2 + 1]);
          if (k) c.lineTo(px, py); else c.moveTo(px, py);
        }
        c.stroke();
      }
      c.globalAlpha = 1;
    }
    // the poses asked for: dashed outlines (their labels are drawn in each frame, over the traces)
    c.setLineDash([4 * dpr, 3 * dpr]); c.strokeStyle = "#222"; c.lineWidth = 1.1 * dpr;
    for (const p of D.poses) { squaresPath(c, p.corners); c.stroke(); }
    c.setLineDash([]);
    if (RUN && T > 0) {  // where it replanned: red crosses at module 1's centre
      c.strokeStyle = D.style.replan; c.lineWidth = 1.8 * dpr;
      for (const i of RUN.replans) {
        if (i >= T) continue;
        const px = X(centres[i * n * 2]), py = Y(centres[i * n * 2 + 1]), r = 4 * dpr;
        c.beginPath(); c.moveTo(px - r, py - r); c.lineTo(px + r, py + r); c.moveTo(px - r, py + r); c.lineTo(px + r, py - r);
        c.stroke();
      }
    }
  }
  function drawRun(c) {
    const dpr = view.dpr;
    for (const u of RUN.unknown) {
      const known = u.sensed >= 0 && u.sensed <= step;
      c.globalAlpha = known ? 1 : 0.25; c.fillStyle = D.style.obstacle;
      for (const poly of u.rings) { ringsPath(c, poly); c.fill("evenodd"); }
      if (!known) { c.globalAlpha = 0.6; c.strokeStyle = D.style.obstacle; c.lineWidth = dpr; c.setLineDash([3 * dpr, 3 * dpr]);
        for (const poly of u.rings) { ringsPath(c, poly); c.stroke(); } c.setLineDash([]); }
    }
    RUN.moving.forEach((m, k) => {
      const off = MOVES[k], i = Math.min(step, off.length / 2 - 1);
      if (i < 0 || !m.ring.length) return;
      const dx = off[2 * i], dy = off[2 * i + 1];
      c.beginPath();
      m.ring.forEach((p, j) => { const px = X(p[0] + dx), py = Y(p[1] + dy); if (j) c.lineTo(px, py); else c.moveTo(px, py); });
      c.closePath();
      c.globalAlpha = m.sensed >= 0 && m.sensed <= step ? 0.9 : 0.4; c.fillStyle = D.style.moving; c.fill();
      c.globalAlpha = 1; c.strokeStyle = "#111"; c.lineWidth = dpr; c.stroke();
    });
    c.globalAlpha = 1;
  }
  function lastEvent() {
    let text = "";
    for (const e of RUN.events) { if (e.state > step) break; text = e.message; }
    return text;
  }
  function drawLabels(c) {
    const dpr = view.dpr;
    c.font = "bold " + (11 * dpr) + "px system-ui, sans-serif"; c.textAlign = "center"; c.textBaseline = "bottom";
    for (const p of D.poses) {
      let top = -Infinity, sx = 0;
      for (let k = 0; k < p.corners.length; k += 2) { top = Math.max(top, p.corners[k + 1]); sx += p.corners[k]; }
      c.fillStyle = "rgba(255,255,255,0.8)";
      const label = p.label, w = c.measureText(label).width, lx = X(sx / (p.corners.length / 2)), ly = Y(top) - 3 * dpr;
      c.fillRect(lx - w / 2 - 2 * dpr, ly - 13 * dpr, w + 4 * dpr, 13 * dpr);
      c.fillStyle = "#111"; c.fillText(label, lx, ly);
    }
  }

  let step = 0, frames = 0, pending = false;
  const sq = new Float64Array(n * 8);
  function draw() {
    pending = false;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(bg, 0, 0);
    if (T > 0) {
      const dpr = view.dpr;
      if (RUN) drawRun(ctx);
      if (trail.checked && step > 0) {
        ctx.lineWidth = 1.8 * dpr; ctx.lineJoin = "round"; ctx.lineCap = "round";
        for (let m = 0; m < n; m++) {
          ctx.strokeStyle = D.colours[m % D.colours.length]; ctx.beginPath();
          let first = true;
          for (let k = 0; k < traceIdx.length && traceIdx[k] < step; k++) {
            const i = traceIdx[k], px = X(centres[(i * n + m) * 2]), py = Y(centres[(i * n + m) * 2 + 1]);
            if (first) { ctx.moveTo(px, py); first = false; } else ctx.lineTo(px, py);
          }
          ctx.lineTo(X(centres[(step * n + m) * 2]), Y(centres[(step * n + m) * 2 + 1]));
          ctx.stroke();
        }
      }
      drawLabels(ctx);
      cornersAt(step, sq);
      for (let m = 0; m < n; m++) {
        const o = m * 8;
        ctx.beginPath(); ctx.moveTo(X(sq[o]), Y(sq[o + 1]));
        for (let k = 1; k < 4; k++) ctx.lineTo(X(sq[o + 2 * k]), Y(sq[o + 2 * k + 1]));
        ctx.closePath();
        ctx.globalAlpha = 0.85; ctx.fillStyle = D.colours[m % D.colours.length]; ctx.fill();
        ctx.globalAlpha = 1; ctx.strokeStyle = "#111"; ctx.lineWidth = 1.2 * dpr; ctx.stroke();
      }
      // module numbers
      ctx.font = "bold " + (10 * dpr) + "px system-ui, sans-serif"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
      for (let m = 0; m < n; m++) {
        const o = m * 8;
        const cx = (sq[o] + sq[o + 2] + sq[o + 4] + sq[o + 6]) / 4, cy = (sq[o + 1] + sq[o + 3] + sq[o + 5] + sq[o + 7]) / 4;
        if (L * view.s > 14 * dpr) { ctx.fillStyle = "#fff"; ctx.fillText(String(m + 1), X(cx), Y(cy)); }
      }
    }
    if (T === 0) drawLabels(ctx);
    frames++;
    updateReadout();
  }
  function request() { if (!pending) { pending = true; requestAnimationFrame(draw); } }
  function segmentOf(i) {
    for (const s of D.segments) if (i < s.last || (i === s.last && s === D.segments[D.segments.length - 1])) return s.goal;
    return 0;
  }
  function fmt(v, d) { const t = (+v).toFixed(d); return t === "-0.00" || t === "-0.0" ? t.slice(1) : t; }
  function updateReadout() {
    if (T === 0) {
      readout.textContent = D.status.replace("_", " ") + ": the plan has no states" + (D.message ? " (" + D.message + ")" : "");
      return;
    }
    const b = step * W, q = [];
    for (let m = 0; m < n; m++) q.push(fmt(S[b + 2 + m], 1));
    const goals = D.segments.length, width = String(T - 1).length;
    let line1 = "step " + String(step).padStart(width) + " / " + (T - 1);
    if (TIMES) line1 = "t = " + fmt(TIMES[step], 2).padStart(fmt(TIMES[T - 1], 2).length) + " s / " +
      fmt(TIMES[T - 1], 2) + " s   (sample " + String(step).padStart(width) + " / " + (T - 1) + ")";
    if (goals > 1) line1 += "    heading for goal " + (segmentOf(step) + 1) + " of " + goals;
    if (D.waypoints.includes(step)) line1 += step === 0 ? "    (start)" : "    (goal reached)";
    readout.textContent = line1 + "\n" +
      "position  x = " + fmt(S[b], 2) + " cm   y = " + fmt(S[b + 1], 2) + " cm\n" +
      "angles    q = [" + q.join(", ") + "] deg\n" +
      "cost so far   module travel " + fmt(travel[step], 1) + " cm   paper g " + fmt(paperG[step], 1) +
      (RUN ? "\nreplans so far " + RUN.replans.filter((i) => i <= step).length + "   " + lastEvent() : "");
  }
  function setStep(i) {
    step = Math.max(0, Math.min(T - 1, Math.round(i))) || 0;
    slider.value = String(step);
    request();
  }

  // -- playback --------------------------------------------------------------------------------
  let playing = false, last = 0, acc = 0, clock = 0;
  function tick(now) {
    if (!playing) return;
    if (TIMES) {  // the motion's own clock: show the last state whose time has come
      clock += (now - last) / 1000 * speed; last = now;
      let i = step;
      while (i < T - 1 && TIMES[i + 1] <= clock) i++;
      if (i >= T - 1) { setStep(T - 1); pause(); return; }
      if (i !== step) setStep(i);
      requestAnimationFrame(tick);
      return;
    }
    acc += (now - last) / 1000 * speed; last = now;
    if (acc >= 1) {
      const k = Math.floor(acc); acc -= k;
      if (step + k >= T - 1) { setStep(T - 1); pause(); return; }
      setStep(step + k);
    }
    requestAnimationFrame(tick);
  }
  function play() {
    if (T < 2 || playing) return;
    if (step >= T - 1) setStep(0);
    playing = true; acc = 0; clock = TIMES ? TIMES[step] : 0; last = performance.now();
    playBtn.innerHTML = "&#10073;&#10073; Pause";
    requestAnimationFrame(tick);
  }
  function pause() { playing = false; playBtn.innerHTML = "&#9654; Play"; }
  playBtn.addEventListener("click", () => (playing ? pause() : play()));
  $("back").addEventListener("click", () => { pause(); setStep(step - 1); });
  $("fwd").addEventListener("click", () => { pause(); setStep(step + 1); });
  slider.addEventListener("input", () => { step = +slider.value; request(); });
  speedSel.addEventListener("change", () => { speed = +speedSel.value; });
  trail.addEventListener("change", request);
  document.addEventListener("keydown", (e) => {
    const tg = e.target;
    if (tg && (tg.tagName === "SELECT" || (tg.tagName === "INPUT" && tg.type !== "range" && tg.type !== "checkbox"))) return;
    if (e.key === " ") { e.preventDefault(); playing ? pause() : play(); }
    else if (e.key === "ArrowRight" && e.target !== slider) { pause(); setStep(step + 1); }
    else if (e.key === "ArrowLeft" && e.target !== slider) { pause(); setStep(step - 1); }
    else if (e.key === "Home") { setStep(0); } else if (e.key === "End") { setStep(T - 1); }
  });
  window.addEventListener("resize", () => { layout(); request(); });

  layout();
  draw();
  window.drinaViewer = {
    get step() { return step; }, get frames() { return frames; }, get playing() { return playing; },
    get speed() { return speed; }, states: T, modules: n, times: TIMES, setStep, play, pause,
    cornersAt: (i) => Array.from(cornersAt(i)), ready: true,
    toCanvas: (x, y) => [X(x), Y(y)],   // world (cm) -> canvas pixels
  };
})();
</script>
</body>
</html>
"""
