// The browser replay of a sass-bt run. Reads the JSON payload in #replay-data; no network.
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("replay-data").textContent);
  const S = D.scene;
  const N = D.frames.robots;
  const TICKS = D.frames.ticks;
  const F = TICKS.length;
  const TRAIL = 12;

  function decode(text, Type) {
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  const POS = decode(D.frames.position, Float32Array); // F * N * 2
  const BAT = decode(D.frames.battery, Uint16Array); // percent * 100
  const STG = decode(D.frames.stage, Uint8Array);
  const TSK = decode(D.frames.task, Uint16Array);
  const STAGES = D.frames.stages;
  const DEAD = STAGES.indexOf("dead");
  const TASKS = {};
  for (const t of S.tasks) TASKS[t.id] = t;
  const TSTATE = D.tasks || {};

  // Colours: stages have fixed ones, task groups a palette that stays apart for 20+ groups.
  const STAGE_COLOURS = {
    idle: "#9aa0a6", "formation-queue": "#e67e22", formation: "#e67e22", selection: "#8e44ad",
    routing: "#2980b9", task: "#27ae60", recharge: "#f1c40f", basic: "#f1c40f", dead: "#222222",
  };
  const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
    "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173",
    "#3182bd", "#e6550d", "#31a354", "#756bb1", "#636363", "#6baed6", "#fd8d3c", "#74c476",
    "#9e9ac8"];
  function stageColour(i) {
    const name = STAGES[i];
    return STAGE_COLOURS[name] || PALETTE[(i * 7) % PALETTE.length];
  }
  function taskColour(t) { return t === 0 ? "#9aa0a6" : PALETTE[(t - 1) % PALETTE.length]; }
  function batteryColour(b) {
    const v = Math.max(0, Math.min(1, b / 100));
    const r = Math.round(220 * (1 - v) + 30 * v), g = Math.round(50 * (1 - v) + 160 * v);
    return `rgb(${r},${g},60)`;
  }

  // Events per tick: conflicts by kind (for the chart) and per robot (for the markers).
  const EV = D.events;
  const conflictAt = new Map(); // tick -> Set(robot) of conflicts
  const waitAt = new Map(); // tick -> Set(robot) of routing waits
  if (EV) {
    for (const [tick, kind, robot] of EV.marks) {
      const m = EV.kinds[kind].startsWith("wait") ? waitAt : conflictAt;
      if (!m.has(tick)) m.set(tick, new Set());
      m.get(tick).add(robot);
    }
  }

  const el = (id) => document.getElementById(id);
  const world = el("world"), ctx = world.getContext("2d");
  const slider = el("slider"), label = el("ticklabel");
  let frame = 0, playing = false, selected = null, colourBy = "stage", scale = 1;
  slider.max = String(F - 1);

  function layout() {
    const avail = world.parentElement.clientWidth;
    const maxH = window.innerHeight - 130;
    scale = Math.min(avail / S.width, Math.max(200, maxH) / S.height);
    const dpr = window.devicePixelRatio || 1;
    world.style.width = `${S.width * scale}px`;
    world.style.height = `${S.height * scale}px`;
    world.width = Math.round(S.width * scale * dpr);
    world.height = Math.round(S.height * scale * dpr);
    ctx.setTransform(dpr * scale, 0, 0, dpr * scale, 0, 0);
  }

  function px(f, k) { const o = (f * N + k) * 2; return [POS[o], POS[o + 1]]; }
  function moved(f, k) {
    if (f === 0) return true;
    const a = px(f, k), b = px(f - 1, k);
    return a[0] !== b[0] || a[1] !== b[1];
  }
  function taskState(id, tick) {
    const s = TSTATE[id];
    if (!s || s.released_at == null || tick < s.released_at) return "pending";
    if (s.completed_at != null && tick >= s.completed_at) return "done";
    if (s.formed_at != null && tick >= s.formed_at) return "performing";
    return "active";
  }
  function eventsNear(map, tick, k) {
    // A decimated frame stands for the ticks since the previous frame.
    const from = frame > 0 ? TICKS[frame - 1] + 1 : tick;
    for (let t = from; t <= tick; t++) { const s = map.get(t); if (s && s.has(k + 1)) return true; }
    return false;
  }
  function robotAt(f, k) {
    const tick = TICKS[f], [x, y] = px(f, k), i = f * N + k;
    const stage = STAGES[STG[i]], task = TSK[i], alive = STG[i] !== DEAD;
    const still = !moved(f, k);
    const waiting = eventsNear(waitAt, tick, k);
    const forming = task !== 0 && taskState(task, tick) !== "performing" && stage !== "idle";
    return {
      id: k + 1, x: x, y: y, stage: stage, task: task, battery: BAT[i] / 100, alive: alive,
      held: alive && (waiting || (still && forming)), conflict: eventsNear(conflictAt, tick, k),
    };
  }

  function draw() {
    const tick = TICKS[frame];
    ctx.clearRect(0, 0, S.width, S.height);
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, S.width, S.height);
    const lw = 1 / scale;
    for (const c of S.chargers || []) {
      ctx.fillStyle = "#fdf3c0"; ctx.strokeStyle = "#c9a400"; ctx.lineWidth = 1.5 * lw;
      ctx.beginPath(); ctx.arc(c.center[0], c.center[1], c.radius, 0, 2 * Math.PI);
      ctx.fill(); ctx.stroke();
    }
    for (const t of S.tasks) {
      const st = taskState(t.id, tick);
      ctx.beginPath(); ctx.arc(t.center[0], t.center[1], t.radius, 0, 2 * Math.PI);
      ctx.setLineDash(st === "pending" ? [6 * lw, 6 * lw] : []);
      ctx.lineWidth = 2 * lw;
      const fill = { pending: null, active: "#fff1e0", performing: "#e3effa", done: "#e2f5e7" }[st];
      const line = { pending: "#aaa", active: "#e67e22", performing: "#2980b9", done: "#27ae60" }[st];
      if (fill) { ctx.fillStyle = fill; ctx.fill(); }
      ctx.strokeStyle = line; ctx.stroke(); ctx.setLineDash([]);
      ctx.fillStyle = "#333"; ctx.font = `bold ${14 * lw}px sans-serif`;
      ctx.textAlign = "center"; ctx.textBaseline = "middle";
      ctx.fillText(`T${t.id} ${st}`, t.center[0], t.center[1]);
    }
    const robots = [];
    for (let k = 0; k < N; k++) robots.push(robotAt(frame, k));
    // Trails.
    ctx.lineWidth = 1.5 * lw;
    for (let k = 0; k < N; k++) {
      const f0 = Math.max(0, frame - TRAIL);
      if (f0 === frame) continue;
      ctx.strokeStyle = colourOf(robots[k]); ctx.globalAlpha = 0.45;
      ctx.beginPath();
      let p = px(f0, k); ctx.moveTo(p[0], p[1]);
      for (let f = f0 + 1; f <= frame; f++) { p = px(f, k); ctx.lineTo(p[0], p[1]); }
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    for (const r of robots) {
      const rad = Math.max(S.robots.radius[r.id - 1], 3 / scale);
      if (r.conflict) {
        ctx.fillStyle = "rgba(255,200,0,0.55)";
        ctx.beginPath(); ctx.arc(r.x, r.y, rad * 2.2, 0, 2 * Math.PI); ctx.fill();
      }
      ctx.beginPath(); ctx.arc(r.x, r.y, rad, 0, 2 * Math.PI);
      ctx.fillStyle = colourOf(r); ctx.fill();
      if (!r.alive) {
        ctx.strokeStyle = "#fff"; ctx.lineWidth = 2 * lw; ctx.beginPath();
        ctx.moveTo(r.x - rad * .6, r.y - rad * .6); ctx.lineTo(r.x + rad * .6, r.y + rad * .6);
        ctx.moveTo(r.x + rad * .6, r.y - rad * .6); ctx.lineTo(r.x - rad * .6, r.y + rad * .6);
        ctx.stroke();
      }
      if (r.held) {
        ctx.strokeStyle = "#c0392b"; ctx.lineWidth = 2.5 * lw;
        ctx.beginPath(); ctx.arc(r.x, r.y, rad + 3 * lw, 0, 2 * Math.PI); ctx.stroke();
      }
      if (selected === r.id) {
        ctx.strokeStyle = "#000"; ctx.lineWidth = 2.5 * lw;
        ctx.beginPath(); ctx.arc(r.x, r.y, rad + 7 * lw, 0, 2 * Math.PI); ctx.stroke();
      }
      if (N <= 60) {
        ctx.fillStyle = "#fff"; ctx.font = `${Math.max(7, rad) * 1.0}px sans-serif`;
        ctx.textAlign = "center"; ctx.textBaseline = "middle";
        ctx.fillText(String(r.id), r.x, r.y);
      }
    }
    return robots;
  }
  function colourOf(r) {
    if (colourBy === "task") return taskColour(r.task);
    if (colourBy === "battery") return batteryColour(r.battery);
    return STAGE_COLOURS[r.stage] || stageColour(STAGES.indexOf(r.stage));
  }

  // ------------------------------------------------------------------ charts
  function chart(canvas, series, colours, { stacked }) {
    // Pre-draw the static series once; the cursor is drawn over a copy per frame.
    const w = canvas.clientWidth || 340, h = canvas.clientHeight || 120;
    const dpr = window.devicePixelRatio || 1;
    canvas.width = w * dpr; canvas.height = h * dpr;
    const c = canvas.getContext("2d"); c.setTransform(dpr, 0, 0, dpr, 0, 0);
    const ticks = series.ticks, n = ticks.length;
    const pad = { l: 34, r: 4, t: 4, b: 16 };
    const t0 = ticks.length ? ticks[0] : 0, t1 = ticks.length ? ticks[n - 1] : 1;
    let top = 0;
    for (let i = 0; i < n; i++) {
      let s = 0;
      for (const v of series.values) s = stacked ? s + v[i] : Math.max(s, v[i]);
      top = Math.max(top, s);
    }
    top = top > 0 ? top * 1.05 : 1;
    const X = (t) => pad.l + (w - pad.l - pad.r) * (t1 > t0 ? (t - t0) / (t1 - t0) : 0);
    const Y = (v) => h - pad.b - (h - pad.t - pad.b) * (v / top);
    c.clearRect(0, 0, w, h);
    const base = new Float64Array(n);
    series.values.forEach((v, j) => {
      c.fillStyle = colours[j]; c.strokeStyle = colours[j];
      if (stacked) {
        c.beginPath(); c.moveTo(X(ticks[0]), Y(base[0]));
        for (let i = 0; i < n; i++) c.lineTo(X(ticks[i]), Y(base[i] + v[i]));
        for (let i = n - 1; i >= 0; i--) c.lineTo(X(ticks[i]), Y(base[i]));
        c.closePath(); c.globalAlpha = 0.8; c.fill(); c.globalAlpha = 1;
        for (let i = 0; i < n; i++) base[i] += v[i];
      } else {
        for (let i = 0; i < n; i++) {
          if (v[i] > 0) c.fillRect(X(ticks[i]) - 1, Y(base[i] + v[i]), 2, Y(base[i]) - Y(base[i] + v[i]));
          base[i] += v[i];
        }
      }
    });
    c.strokeStyle = "#888"; c.lineWidth = 1; c.beginPath();
    c.moveTo(pad.l, pad.t); c.lineTo(pad.l, h - pad.b); c.lineTo(w - pad.r, h - pad.b); c.stroke();
    c.fillStyle = "#444"; c.font = "10px sans-serif"; c.textAlign = "right"; c.textBaseline = "middle";
    c.fillText(top.toPrecision(2), pad.l - 3, pad.t + 4); c.fillText("0", pad.l - 3, h - pad.b);
    c.textAlign = "center"; c.textBaseline = "top";
    c.fillText(`tick ${t0}`, pad.l + 18, h - pad.b + 2); c.fillText(`${t1}`, w - pad.r - 12, h - pad.b + 2);
    const img = c.getImageData(0, 0, canvas.width, canvas.height);
    canvas.onclick = (e) => {
      const r = canvas.getBoundingClientRect();
      const t = t0 + (t1 - t0) * (e.clientX - r.left - pad.l) / (w - pad.l - pad.r);
      seekTick(Math.round(t));
    };
    return (tick) => {
      c.putImageData(img, 0, 0);
      c.strokeStyle = "#000"; c.lineWidth = 1.5; c.beginPath();
      c.moveTo(X(tick), pad.t); c.lineTo(X(tick), h - pad.b); c.stroke();
    };
  }

  const ENERGY_COLOURS = ["#2980b9", "#e67e22", "#c0392b", "#27ae60", "#8e44ad", "#7f8c8d", "#16a085"];
  const KIND_COLOURS = ["#8e44ad", "#e67e22", "#2980b9", "#c0392b", "#16a085", "#7f8c8d"];
  let energyCursor = null, conflictCursor = null;
  function legendHTML(names, colours) {
    return names.map((n, j) => `<span><i class="sw" style="background:${colours[j]}"></i>${n}</span>`).join("");
  }
  function setupCharts() {
    if (D.energy) {
      const E = D.energy;
      el("energy-legend").innerHTML = legendHTML(E.labels, ENERGY_COLOURS);
      energyCursor = chart(el("energy-chart"), { ticks: E.ticks, values: E.spent }, ENERGY_COLOURS, { stacked: true });
    } else {
      el("energy-legend").innerHTML = '<span class="hint">this run has no timeline: re-run with <code>sass run --out</code></span>';
    }
    if (D.conflicts) {
      const C = D.conflicts;
      el("conflict-legend").innerHTML = legendHTML(C.labels, KIND_COLOURS);
      conflictCursor = chart(el("conflict-chart"), { ticks: C.ticks, values: C.counts }, KIND_COLOURS, { stacked: false });
    } else {
      el("conflict-legend").innerHTML = '<span class="hint">no events recorded</span>';
    }
  }
  function cumulativeUpTo(ticks, values, tick) {
    // Index of the last tick <= tick (ticks ascending), then the running sums.
    let lo = 0, hi = ticks.length - 1, at = -1;
    while (lo <= hi) { const m = (lo + hi) >> 1; if (ticks[m] <= tick) { at = m; lo = m + 1; } else hi = m - 1; }
    return values.map((v) => { let s = 0; for (let i = 0; i <= at; i++) s += v[i]; return s; });
  }
  function valuesTable(id, labels, sums, digits) {
    el(id).innerHTML = labels.map((n, j) => `<tr><td>${n}</td><td class="num">${sums[j].toFixed(digits)}</td></tr>`).join("")
      + `<tr><td><b>total</b></td><td class="num"><b>${sums.reduce((a, b) => a + b, 0).toFixed(digits)}</b></td></tr>`;
  }

  // ------------------------------------------------------------------ trees
  const TREES = D.trees;
  const treeCache = {};
  function treeOf(rid) {
    if (!TREES || !TREES.robots[String(rid)]) return null;
    if (treeCache[rid]) return treeCache[rid];
    const e = TREES.robots[String(rid)];
    const index = new Map(e.paths.map((p, i) => [p, i]));
    const depth = e.paths.map((p) => {
      let d = 0, q = p;
      for (;;) {
        const cut = q.lastIndexOf("/");
        if (cut < 0) break;
        q = q.slice(0, cut);
        if (index.has(q)) d++;
      }
      return d;
    });
    treeCache[rid] = { paths: e.paths, changes: e.changes, depth: depth };
    return treeCache[rid];
  }
  function statusesAt(tree, tick) {
    const st = new Array(tree.paths.length).fill(0);
    for (const [t, i, s] of tree.changes) { if (t > tick) break; st[i] = s; }
    return st;
  }
  function showRobot(r, tick) {
    const box = el("robot");
    if (!r) { box.innerHTML = '<span class="hint">click a robot to see its tree, battery and stage</span>'; el("tree").innerHTML = ""; return; }
    const tstate = r.task ? ` (${taskState(r.task, tick)})` : "";
    box.innerHTML = `<table class="vals">
      <tr><td>robot</td><td class="num"><b>${r.id}</b></td></tr>
      <tr><td>battery</td><td class="num">${r.battery.toFixed(2)} %</td></tr>
      <tr><td>stage</td><td class="num">${r.stage}</td></tr>
      <tr><td>task</td><td class="num">${r.task ? "T" + r.task + tstate : "none"}</td></tr>
      <tr><td>position</td><td class="num">${r.x.toFixed(1)}, ${r.y.toFixed(1)}</td></tr>
      <tr><td>held still</td><td class="num">${r.held ? "yes" : "no"}</td></tr></table>`;
    const tree = treeOf(r.id);
    const out = el("tree");
    if (!tree) { out.innerHTML = '<span class="hint">no tree recording for this robot</span>'; return; }
    const st = statusesAt(tree, tick), names = TREES.statuses;
    const rows = [`<div class="hint">tree of robot ${r.id} at tick ${tick}</div>`];
    tree.paths.forEach((p, i) => {
      const name = p.slice(p.lastIndexOf("/") + 1);
      const s = names[st[i]];
      rows.push(`<div class="node st-${s}" data-path="${p}" data-status="${s}" style="margin-left:${tree.depth[i] * 12}px">${name}<span class="st">${s}</span></div>`);
    });
    out.innerHTML = rows.join("");
    out.dataset.robot = String(r.id); out.dataset.tick = String(tick);
  }

  // ------------------------------------------------------------------ state and controls
  let lastRobots = [];
  function render() {
    const tick = TICKS[frame];
    lastRobots = draw();
    slider.value = String(frame);
    const secs = (tick * S.dt).toFixed(1);
    label.textContent = `tick ${tick} / ${TICKS[F - 1]}  (${secs} s)` + (D.frames.stride > 1 ? `  every ${D.frames.stride} ticks` : "");
    if (energyCursor) energyCursor(tick);
    if (conflictCursor) conflictCursor(tick);
    if (D.energy) valuesTable("energy-values", D.energy.labels, cumulativeUpTo(D.energy.ticks, D.energy.spent, tick), 2);
    if (D.conflicts) valuesTable("conflict-values", D.conflicts.labels, cumulativeUpTo(D.conflicts.ticks, D.conflicts.counts, tick), 0);
    const held = lastRobots.filter((r) => r.held).length;
    el("counts").textContent = `${lastRobots.filter((r) => r.alive).length} alive, ${held} held still`;
    showRobot(selected ? lastRobots[selected - 1] : null, tick);
    world.dataset.tick = String(tick);
    world.dataset.frame = String(frame);
    window.replayState.tick = tick;
    window.replayState.frame = frame;
    window.replayState.selected = selected;
  }
  function setFrame(f) { frame = Math.max(0, Math.min(F - 1, f)); render(); }
  function seekTick(t) {
    let best = 0;
    for (let f = 0; f < F; f++) if (TICKS[f] <= t) best = f;
    setFrame(best);
  }
  let lastTime = null, carry = 0;
  function loop(now) {
    if (!playing) { lastTime = null; return; }
    if (lastTime !== null) {
      const tps = Number(el("speed").value);
      carry += ((now - lastTime) / 1000) * tps / D.frames.stride;
      const step = Math.floor(carry);
      if (step > 0) {
        carry -= step;
        if (frame + step >= F - 1) { setFrame(F - 1); setPlaying(false); return; }
        setFrame(frame + step);
      }
    }
    lastTime = now;
    requestAnimationFrame(loop);
  }
  function setPlaying(on) {
    playing = on;
    el("play").textContent = on ? "||" : "▶";
    el("play").title = on ? "pause (space)" : "play (space)";
    if (on) { if (frame >= F - 1) setFrame(0); requestAnimationFrame(loop); }
  }
  function select(id) { selected = id; render(); }
  function hit(clientX, clientY) {
    const r = world.getBoundingClientRect();
    const x = (clientX - r.left) / scale, y = (clientY - r.top) / scale;
    let best = null, bestD = Infinity;
    for (const rb of lastRobots) {
      const d = Math.hypot(rb.x - x, rb.y - y);
      const reach = Math.max(S.robots.radius[rb.id - 1], 3 / scale) + 6 / scale;
      if (d < reach && d < bestD) { best = rb.id; bestD = d; }
    }
    return best;
  }
  world.addEventListener("click", (e) => select(hit(e.clientX, e.clientY)));
  slider.addEventListener("input", () => setFrame(Number(slider.value)));
  el("play").addEventListener("click", () => setPlaying(!playing));
  el("back").addEventListener("click", () => { setPlaying(false); setFrame(frame - 1); });
  el("fwd").addEventListener("click", () => { setPlaying(false); setFrame(frame + 1); });
  el("first").addEventListener("click", () => { setPlaying(false); setFrame(0); });
  el("last").addEventListener("click", () => { setPlaying(false); setFrame(F - 1); });
  el("colour").addEventListener("change", (e) => { colourBy = e.target.value; legend(); render(); });
  document.addEventListener("keydown", (e) => {
    if (e.target && e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === "ArrowLeft") { setPlaying(false); setFrame(frame - 1); }
    else if (e.key === "ArrowRight") { setPlaying(false); setFrame(frame + 1); }
  });
  window.addEventListener("resize", () => { layout(); setupCharts(); render(); });

  function legend() {
    let items;
    if (colourBy === "task") {
      items = [`<span><i class="sw" style="background:${taskColour(0)}"></i>no task</span>`]
        .concat(S.tasks.map((t) => `<span><i class="sw" style="background:${taskColour(t.id)}"></i>T${t.id}</span>`));
    } else if (colourBy === "battery") {
      items = [0, 25, 50, 75, 100].map((b) => `<span><i class="sw" style="background:${batteryColour(b)}"></i>${b} %</span>`);
    } else {
      items = STAGES.map((s, i) => `<span><i class="sw" style="background:${stageColour(i)}"></i>${s}</span>`);
    }
    items.push('<span><i class="sw ring" style="border-color:#c0392b"></i>held still</span>');
    items.push('<span><i class="sw" style="background:rgba(255,200,0,.7)"></i>conflict</span>');
    el("legend").innerHTML = items.join("");
  }

  // What tests and scripts read: the state at the shown tick, and a few commands.
  window.replayState = {
    tick: 0, frame: 0, selected: null, frames: F, robotCount: N, ticks: TICKS,
    get robots() { return lastRobots.map((r) => Object.assign({}, r)); },
  };
  window.replay = {
    seekTick: seekTick, setFrame: setFrame, select: select,
    play: () => setPlaying(true), pause: () => setPlaying(false),
    toClient: (x, y) => { const r = world.getBoundingClientRect(); return [r.left + x * scale, r.top + y * scale]; },
  };
  layout(); setupCharts(); legend(); render();
  document.body.dataset.ready = "1";
})();
