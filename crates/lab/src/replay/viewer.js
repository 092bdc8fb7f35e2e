"use strict";
/*
 * cordon replay viewer: plays back the run in <script id="replay-data">, written by
 * crates/lab/src/replay (see mod.rs and wire.rs there for the Rust side). Its JSON:
 *   boxes[k]  = {label, length_m, width_m}
 *   robots[k] = {name, shape: {kind: "disk", radius_m} | {kind: "rect", length_m, width_m},
 *                colour, role: "robot" | "puller" | "body"}
 *   rope_segments[k] = segments of rope k (rope k has one node more)
 *   tension_scale_n = top of the tension colour scale, N, or null (fitted to the run)
 *   frames = {encoding, count, time_us, boxes, robots, rope, tension: streams of delta-encoded
 *             integers (wire.rs), states: {labels, runs}}, which decodeFrames turns into
 *             frames[i] = {time_s, boxes: [[x_mm, y_mm, heading_mrad], ...], robots: [...],
 *                          states: [...], rope_mm: Int32Array [x0, y0, x1, y1, ...],
 *                          tension_dn: Int32Array [tenths of a newton per segment]}
 *   events[j] = {time_s, robot, what}, sorted by time
 * Positions are stored in mm, headings in mrad and tensions in 0.1 N to keep the file small;
 * everything below works in metres, radians and newtons.
 *
 * The world is x right, y up, angles counter-clockwise; the canvas is y down, so every world
 * point goes through view.toScreen, never straight to the canvas.
 *
 * For headless checks: #t=SECONDS seeks, ?play=1 (or #play=1) plays, ?speed=X sets the
 * speed, ?view=group fits the view to the boxes; after the first draw <body> has data-rendered="1" and data-time="<s shown>"; an
 * error sets data-error and shows a red banner.
 */
(function () {
  const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16, 32, 64];
  const WATCH_S = 60; // the default speed is the slowest that plays the run within this (s)
  // Tension colours, slack to the top of the scale: the plasma map without its palest end,
  // which would vanish on the light floor (the SVG snapshots use the same stops:
  // lab::figures::TENSION_STOPS).
  const TENSION_STOPS = [[13, 8, 135], [106, 0, 168], [177, 42, 144], [225, 100, 98], [246, 150, 40]];
  // Light tints for state bands on the timeline, given to states in order of appearance.
  const STATE_TINTS = ["#cfe3f3", "#d6ecd2", "#fbe0bf", "#e6d3ee", "#f6cfcf",
    "#d2efec", "#ece5bd", "#e2e2e2", "#f7d5e8", "#d9d9f3"];
  const WORLD_COLOUR = "#555555";
  const EVENT_RING_S = 1.0; // an event rings its robot on the floor for this long (simulated s)
  const RECENT_EVENTS = 14;
  const MIN_ROBOT_PX = 4; // pullers are points: draw them at least this big

  const body = document.body;

  // ---- errors ---------------------------------------------------------------------------
  // An error is shown in a banner and put on <body data-error>, so a headless check fails
  // loudly instead of screenshotting a half-drawn page.
  function showError(message) {
    body.dataset.error = String(message);
    const el = document.getElementById("error");
    el.textContent = "Replay error: " + message;
    el.hidden = false;
  }
  window.addEventListener("error", (e) => showError(e.message || e.error));

  // ---- small numeric helpers --------------------------------------------------------------
  const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));
  const lerp = (a, b, u) => a + (b - a) * u;

  /** The smallest "nice" number (1, 2 or 5 times a power of ten) that is >= x. */
  function niceCeil(x) {
    const p = Math.pow(10, Math.floor(Math.log10(x)));
    for (const m of [1, 2, 5, 10]) if (m * p >= x * (1 - 1e-9)) return m * p;
    return 10 * p;
  }

  /** A round number >= x for the end of a colour scale: finer than niceCeil, so that a run
   *  whose maximum is 55 N gets a 0-60 N scale rather than 0-100 N. */
  function scaleCeil(x) {
    const p = Math.pow(10, Math.floor(Math.log10(x)));
    for (const m of [1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10]) if (m * p >= x * (1 - 1e-9)) return m * p;
    return 10 * p;
  }

  /** Text of a length in metres with as many decimals as the step needs. */
  function metres(x, step) {
    const decimals = Math.max(0, Math.ceil(-Math.log10(step) - 1e-9));
    const s = Math.abs(x) < step / 2 ? "0" : x.toFixed(decimals);
    return s.replace("-", "\u2212");
  }

  /** Shortest signed angle from a to b, rad (headings may be wrapped by the recorder). */
  function angleDiff(a, b) {
    let d = (b - a) % (2 * Math.PI);
    if (d > Math.PI) d -= 2 * Math.PI;
    if (d < -Math.PI) d += 2 * Math.PI;
    return d;
  }

  function tensionColour(t, tMax) {
    const u = clamp(t / tMax, 0, 1) * (TENSION_STOPS.length - 1);
    const i = Math.min(TENSION_STOPS.length - 2, Math.floor(u));
    const a = TENSION_STOPS[i], b = TENSION_STOPS[i + 1], f = u - i;
    return `rgb(${Math.round(lerp(a[0], b[0], f))},${Math.round(lerp(a[1], b[1], f))},${Math.round(lerp(a[2], b[2], f))})`;
  }

  /** "1 box", "3 boxes". */
  function count(n, one, many = one + "s") {
    return `${n} ${n === 1 ? one : many}`;
  }

  /** Index of the last entry of sorted `arr` (by key) that is <= t, or -1. */
  function lastAtOrBefore(arr, t, key) {
    let lo = -1, hi = arr.length;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (key(arr[mid]) <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  // ---- decoding the frames (wire.rs) --------------------------------------------------------

  /** Value of each base-64 character (URL-safe alphabet), -1 for any other. */
  const B64 = new Int8Array(128).fill(-1);
  "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_".split("").forEach((c, i) => { B64[c.charCodeAt(0)] = i; });

  /** A stream of `frames` x `width` zigzag varint deltas as absolute values, frame-major. */
  function decodeColumns(s, frames, width, what) {
    const n = frames * width;
    const out = n <= 0 ? new Float64Array(0) : new Float64Array(n);
    let k = 0, z = 0, mul = 1;
    const len = s.length;
    for (let i = 0; i < len; i++) {
      const c = s.charCodeAt(i), d = c < 128 ? B64[c] : -1;
      if (d < 0) throw new Error(`frames.${what}: character ${i} is not base-64`);
      if (d < 32 && mul === 1) {
        // One character, the usual case: a delta of -16 to 15.
        if (k >= n) throw new Error(`frames.${what}: more than ${n} values`);
        const v = d & 1 ? -((d + 1) >> 1) : d >> 1;
        out[k] = k >= width ? out[k - width] + v : v;
        k++;
        continue;
      }
      z += (d & 31) * mul;
      if (d & 32) { mul *= 32; continue; }
      if (k >= n) throw new Error(`frames.${what}: more than ${n} values`);
      // zigzag: 0, 1, 2, 3, ... -> 0, -1, 1, -2, ... (arithmetic, not bitwise: beyond 32 bits)
      const v = z % 2 === 0 ? z / 2 : -(z + 1) / 2;
      out[k] = k >= width ? out[k - width] + v : v;
      k++; z = 0; mul = 1;
    }
    if (k !== n || mul !== 1) throw new Error(`frames.${what}: ${k} values, ${frames} frames need ${n}`);
    return out;
  }

  /** The frames of the JSON as one object per frame (see the header comment). */
  function decodeFrames(d) {
    const w = d.frames;
    if (!w || w.encoding !== "delta-zigzag-varint-b64") throw new Error(`unknown frame encoding ${w && w.encoding}`);
    const n = w.count, nb = d.boxes.length, nr = d.robots.length;
    const nodes = d.rope_segments.reduce((a, s) => a + s + 1, 0), segs = d.rope_segments.reduce((a, s) => a + s, 0);
    const time = decodeColumns(w.time_us, n, 1, "time_us");
    const boxes = decodeColumns(w.boxes, n, 3 * nb, "boxes");
    const robots = decodeColumns(w.robots, n, 3 * nr, "robots");
    const rope = Int32Array.from(decodeColumns(w.rope, n, 2 * nodes, "rope"));
    const tension = Int32Array.from(decodeColumns(w.tension, n, segs, "tension"));
    const states = [];
    for (let i = 0; i < n; i++) states.push(new Array(nr));
    w.states.runs.forEach((runs, k) => {
      runs.forEach(([start, label], j) => {
        const end = j + 1 < runs.length ? runs[j + 1][0] : n;
        for (let i = start; i < end; i++) states[i][k] = w.states.labels[label];
      });
    });
    const poses = (a, i, m) => {
      const out = [];
      for (let k = 0; k < m; k++) out.push([a[(i * m + k) * 3], a[(i * m + k) * 3 + 1], a[(i * m + k) * 3 + 2]]);
      return out;
    };
    const frames = [];
    for (let i = 0; i < n; i++) {
      frames.push({
        time_s: time[i] / 1e6,
        boxes: poses(boxes, i, nb),
        robots: poses(robots, i, nr),
        states: states[i],
        rope_mm: rope.subarray(i * 2 * nodes, (i + 1) * 2 * nodes),
        tension_dn: tension.subarray(i * segs, (i + 1) * segs),
      });
    }
    return frames;
  }

  // ---- the run, prepared once ----------------------------------------------------------------

  /** Bounding radius of a robot's outline, m. */
  function robotRadius(r) {
    return r.shape.kind === "disk" ? r.shape.radius_m : 0.5 * Math.hypot(r.shape.length_m, r.shape.width_m);
  }

  /** Corners of a rectangle l x w (m) at pose (x, y, h), world frame, counter-clockwise. */
  function rectCorners(x, y, h, l, w) {
    const c = Math.cos(h), s = Math.sin(h);
    return [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([a, b]) => {
      const u = a * l / 2, v = b * w / 2;
      return [x + c * u - s * v, y + s * u + c * v];
    });
  }

  /** Bounding box over the whole run, m, of everything (or, with `groupOnly`, of the boxes
   *  and the rope within 0.5 m of them): the two views the fit buttons restore. */
  function runBounds(d, groupOnly) {
    let xmin = Infinity, ymin = Infinity, xmax = -Infinity, ymax = -Infinity;
    for (const f of d.frames) {
      for (let k = 0; k < f.boxes.length; k++) {
        const p = f.boxes[k], s = d.boxes[k], x = p[0] / 1000, y = p[1] / 1000;
        const c = Math.abs(Math.cos(p[2] / 1000)), sn = Math.abs(Math.sin(p[2] / 1000));
        const hx = (c * s.length_m + sn * s.width_m) / 2, hy = (sn * s.length_m + c * s.width_m) / 2;
        if (x - hx < xmin) xmin = x - hx;
        if (x + hx > xmax) xmax = x + hx;
        if (y - hy < ymin) ymin = y - hy;
        if (y + hy > ymax) ymax = y + hy;
      }
      if (groupOnly) continue;
      for (let k = 0; k < f.robots.length; k++) {
        const p = f.robots[k], r = robotRadius(d.robots[k]), x = p[0] / 1000, y = p[1] / 1000;
        if (x - r < xmin) xmin = x - r;
        if (x + r > xmax) xmax = x + r;
        if (y - r < ymin) ymin = y - r;
        if (y + r > ymax) ymax = y + r;
      }
      const rope = f.rope_mm;
      for (let j = 0; j < rope.length; j += 2) {
        const x = rope[j] / 1000, y = rope[j + 1] / 1000;
        if (x < xmin) xmin = x;
        if (x > xmax) xmax = x;
        if (y < ymin) ymin = y;
        if (y > ymax) ymax = y;
      }
    }
    if (groupOnly) {
      // The group with room for the rope round it and the labels; no box: the whole view.
      if (!isFinite(xmin)) return runBounds(d, false);
      return { xmin: xmin - 0.5, ymin: ymin - 0.5, xmax: xmax + 0.5, ymax: ymax + 0.5 };
    }
    if (!isFinite(xmin)) return { xmin: -1, ymin: -1, xmax: 1, ymax: 1 }; // nothing to draw
    // A margin of 6 % (at least 0.15 m) so outlines and labels at the edge stay in view.
    const m = Math.max(0.15, 0.06 * Math.max(xmax - xmin, ymax - ymin));
    return { xmin: xmin - m, ymin: ymin - m, xmax: xmax + m, ymax: ymax + m };
  }

  /** Each robot's states as runs [{state, t0, t1}] (a run lasts until the next one starts). */
  function stateRuns(d) {
    const runs = d.robots.map(() => []);
    for (const f of d.frames) {
      f.states.forEach((s, k) => {
        const r = runs[k], last = r[r.length - 1];
        if (last) last.t1 = f.time_s;
        if (!last || last.state !== s) r.push({ state: s, t0: f.time_s, t1: f.time_s });
      });
    }
    return runs;
  }

  function prepare(d) {
    d.frames = decodeFrames(d);
    if (d.frames.length === 0) throw new Error("the replay has no frame");
    const times = d.frames.map((f) => f.time_s);
    let tMaxSeen = 0;
    for (const f of d.frames) for (const t of f.tension_dn) tMaxSeen = Math.max(tMaxSeen, t / 10);
    const ropes = [];
    let node = 0, seg = 0;
    for (const s of d.rope_segments) {
      ropes.push({ firstNode: node, firstSegment: seg, segments: s });
      node += s + 1;
      seg += s;
    }
    // Timeline rows: the robots, then "world", then any other name events use.
    const rows = d.robots.map((r) => ({ name: r.name, colour: r.colour }));
    const rowOf = new Map(rows.map((r, i) => [r.name, i]));
    for (const e of d.events) {
      if (!rowOf.has(e.robot)) {
        rowOf.set(e.robot, rows.length);
        rows.push({ name: e.robot, colour: WORLD_COLOUR });
      }
    }
    const runs = stateRuns(d);
    const tints = new Map();
    for (const r of runs) for (const run of r) {
      if (!tints.has(run.state)) tints.set(run.state, STATE_TINTS[tints.size % STATE_TINTS.length]);
    }
    const t0 = times[0], t1 = times[times.length - 1];
    const fixed = typeof d.tension_scale_n === "number" && d.tension_scale_n > 0;
    return {
      d, times, t0, t1, span: Math.max(t1 - t0, d.frame_dt_s),
      tMax: fixed ? d.tension_scale_n : scaleCeil(Math.max(1, tMaxSeen)), tFixed: fixed, tMaxSeen, ropes,
      bounds: runBounds(d, false), groupBounds: runBounds(d, true), rows, rowOf, runs, tints,
      eventColour: (e) => rows[rowOf.get(e.robot)].colour,
    };
  }

  // ---- sampling the run at a time --------------------------------------------------------

  /** Frame index i with times[i] <= t < times[i+1] and the fraction u of the way to i+1. */
  function locate(times, t) {
    const n = times.length;
    if (t <= times[0]) return { i: 0, u: 0 };
    if (t >= times[n - 1]) return { i: n - 1, u: 0 };
    const i = lastAtOrBefore(times, t, (x) => x);
    return { i, u: (t - times[i]) / (times[i + 1] - times[i]) };
  }

  /** The scene at time t in SI units, poses interpolated between frames so that slow
   *  playback stays smooth; states and tensions are those of the frame at or before t. */
  function sample(R, t) {
    const { i, u } = locate(R.times, t);
    const a = R.d.frames[i], b = R.d.frames[Math.min(i + 1, R.d.frames.length - 1)];
    const pose = (p, q) => [lerp(p[0], q[0], u) / 1000, lerp(p[1], q[1], u) / 1000,
      (p[2] + angleDiff(p[2] / 1000, q[2] / 1000) * 1000 * u) / 1000];
    const rope = new Float64Array(a.rope_mm.length);
    for (let j = 0; j < rope.length; j++) rope[j] = lerp(a.rope_mm[j], b.rope_mm[j], u) / 1000;
    return {
      index: i,
      boxes: a.boxes.map((p, k) => pose(p, b.boxes[k])),
      robots: a.robots.map((p, k) => pose(p, b.robots[k])),
      states: a.states,
      rope,
      tension: a.tension_dn.map((x) => x / 10),
    };
  }

  // ---- the floor -------------------------------------------------------------------------

  // Room at the edges for the tick labels (left, bottom) and the clock (top), px.
  const PAD = { left: 52, right: 14, top: 34, bottom: 26 };
  const MIN_SCALE = 1, MAX_SCALE = 20000; // px per m: the zoom's limits

  /** The camera {mx, my, s} (world point at the centre of the padded area, px per m) that
   *  fits `bounds` into w x h px. */
  function fitCamera(bounds, w, h) {
    const bw = bounds.xmax - bounds.xmin, bh = bounds.ymax - bounds.ymin;
    const s = clamp(Math.min((w - PAD.left - PAD.right) / bw, (h - PAD.top - PAD.bottom) / bh), MIN_SCALE, MAX_SCALE);
    return { mx: (bounds.xmin + bounds.xmax) / 2, my: (bounds.ymin + bounds.ymax) / 2, s };
  }

  /** World <-> canvas mapping of camera `cam` on a w x h px canvas, y up, equal scales. */
  function makeView(cam, w, h) {
    const { mx, my, s } = cam, pad = PAD;
    const cx = pad.left + (w - pad.left - pad.right) / 2, cy = pad.top + (h - pad.top - pad.bottom) / 2;
    return {
      s, w, h, pad,
      toScreen: (x, y) => [cx + (x - mx) * s, cy - (y - my) * s],
      toWorld: (px, py) => [mx + (px - cx) / s, my - (py - cy) / s],
    };
  }

  /** Grid lines: minor, metre-scale major, and the axes. */
  function drawGrid(ctx, v) {
    const [wx0, wy1] = v.toWorld(0, 0), [wx1, wy0] = v.toWorld(v.w, v.h);
    // Major lines at least 56 px apart: 1 m on a room-sized floor, coarser when zoomed out.
    const major = niceCeil(56 / v.s);
    const minor = major * v.s / 5 >= 9 ? major / 5 : major * v.s / 2 >= 9 ? major / 2 : major;
    const lines = (step, style, width) => {
      ctx.strokeStyle = style; ctx.lineWidth = width; ctx.beginPath();
      for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) {
        const px = Math.round(v.toScreen(x, 0)[0]) + 0.5;
        ctx.moveTo(px, 0); ctx.lineTo(px, v.h);
      }
      for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) {
        const py = Math.round(v.toScreen(0, y)[1]) + 0.5;
        ctx.moveTo(0, py); ctx.lineTo(v.w, py);
      }
      ctx.stroke();
    };
    lines(minor, "#e7e5dd", 1);
    lines(major, "#cdc9bb", 1);
    // The axes through the origin, when in view.
    const [ox, oy] = v.toScreen(0, 0);
    ctx.strokeStyle = "#9d988a"; ctx.lineWidth = 1.2; ctx.beginPath();
    ctx.moveTo(ox, 0); ctx.lineTo(ox, v.h); ctx.moveTo(0, oy); ctx.lineTo(v.w, oy); ctx.stroke();
  }

  /** Tick labels in metres and the axis names, drawn over everything else on the floor. */
  function drawAxisLabels(ctx, v) {
    const [wx0, wy1] = v.toWorld(0, 0), [wx1, wy0] = v.toWorld(v.w, v.h);
    const major = niceCeil(56 / v.s);
    ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
    ctx.fillStyle = "#6b675c";
    // Axis names with the unit, in the corners; a tick label that would touch one is left
    // out (a gap of 8 px at least), so "4" and "x (m)" never run into "4x (m)".
    const xTitle = "x (m) \u2192", yTitle = "\u2191 y (m)";
    const xTitleLeft = v.w - 6 - ctx.measureText(xTitle).width - 8;
    const yTitleBottom = v.pad.top - 2 + 12 + 8;
    ctx.textBaseline = "alphabetic"; ctx.textAlign = "center";
    for (let x = Math.ceil(wx0 / major) * major; x <= wx1; x += major) {
      const px = v.toScreen(x, 0)[0], label = metres(x, major), half = ctx.measureText(label).width / 2;
      if (px - half > v.pad.left - 4 && px + half < xTitleLeft) haloText(ctx, label, px, v.h - 8);
    }
    ctx.textAlign = "right"; ctx.textBaseline = "middle";
    for (let y = Math.ceil(wy0 / major) * major; y <= wy1; y += major) {
      const py = v.toScreen(0, y)[1];
      if (py - 6 > yTitleBottom && py < v.h - v.pad.bottom) haloText(ctx, metres(y, major), v.pad.left - 8, py);
    }
    ctx.textAlign = "right"; ctx.textBaseline = "alphabetic";
    haloText(ctx, xTitle, v.w - 6, v.h - 8);
    ctx.textAlign = "left"; ctx.textBaseline = "top";
    haloText(ctx, yTitle, 6, v.pad.top - 2);
  }

  /** Text with a halo of the floor colour, readable over grid lines and rope. */
  function haloText(ctx, text, x, y, halo = "rgba(244,243,238,0.92)") {
    ctx.save();
    ctx.lineWidth = 3; ctx.strokeStyle = halo; ctx.lineJoin = "round";
    ctx.strokeText(text, x, y);
    ctx.restore();
    ctx.fillText(text, x, y);
  }

  /** A scale bar of a nice length (60-150 px) at the bottom left, above the x labels. */
  function drawScaleBar(ctx, v) {
    let len = niceCeil(60 / v.s);
    if (len * v.s > 150) len /= 2;
    const px = len * v.s, x = v.pad.left + 12, y = v.h - v.pad.bottom - 16;
    ctx.fillStyle = "rgba(255,255,255,0.85)";
    ctx.fillRect(x - 6, y - 18, px + 12, 28);
    ctx.strokeStyle = "#222"; ctx.lineWidth = 2; ctx.beginPath();
    ctx.moveTo(x, y - 4); ctx.lineTo(x, y + 4); ctx.moveTo(x, y); ctx.lineTo(x + px, y);
    ctx.moveTo(x + px, y - 4); ctx.lineTo(x + px, y + 4); ctx.stroke();
    ctx.fillStyle = "#222"; ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
    ctx.textAlign = "center"; ctx.textBaseline = "alphabetic";
    ctx.fillText(metres(len, len) + " m", x + px / 2, y - 6);
  }

  function pathPolygon(ctx, v, pts) {
    ctx.beginPath();
    pts.forEach(([x, y], j) => {
      const [px, py] = v.toScreen(x, y);
      if (j === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    });
    ctx.closePath();
  }

  function drawBoxes(ctx, v, R, S) {
    S.boxes.forEach(([x, y, h], k) => {
      const shape = R.d.boxes[k];
      pathPolygon(ctx, v, rectCorners(x, y, h, shape.length_m, shape.width_m));
      ctx.fillStyle = "#e0cfa9"; ctx.fill();
      ctx.strokeStyle = "#8a6d3b"; ctx.lineWidth = 1.5; ctx.stroke();
      const [px, py] = v.toScreen(x, y);
      ctx.font = "12px system-ui, 'DejaVu Sans', sans-serif";
      const label = boxLabel(ctx, shape, h, v.s);
      if (!label) return;
      ctx.fillStyle = "#5b4420"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
      ctx.fillText(label, px, py);
    });
  }

  /** The label to write upright at a box's centre: the whole label if it fits inside the
   *  box as turned (with 2 px to spare), else its number, else nothing ("". A label never
   *  spills over the box's edges). */
  function boxLabel(ctx, shape, heading, scale) {
    const c = Math.abs(Math.cos(heading)), s = Math.abs(Math.sin(heading));
    const L = shape.length_m * scale - 4, W = shape.width_m * scale - 4, th = 12;
    const number = (shape.label.match(/\d+/g) || []).join("");
    for (const text of [shape.label, number]) {
      if (!text) continue;
      const tw = ctx.measureText(text).width;
      // An upright tw x th rectangle fits in the turned box when its projections on the
      // box's axes do.
      if (tw * c + th * s <= L && tw * s + th * c <= W) return text;
    }
    return "";
  }

  /** The rope as a polyline, each segment coloured by its tension, over a light halo. */
  function drawRope(ctx, v, R, S) {
    ctx.lineCap = "round"; ctx.lineJoin = "round";
    for (const rope of R.ropes) {
      const node = (j) => v.toScreen(S.rope[2 * (rope.firstNode + j)], S.rope[2 * (rope.firstNode + j) + 1]);
      ctx.beginPath();
      for (let j = 0; j <= rope.segments; j++) {
        const [px, py] = node(j);
        if (j === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
      }
      ctx.strokeStyle = "rgba(255,255,255,0.9)"; ctx.lineWidth = 6; ctx.stroke();
      ctx.lineWidth = 3.2;
      for (let j = 0; j < rope.segments; j++) {
        const [ax, ay] = node(j), [bx, by] = node(j + 1);
        ctx.strokeStyle = tensionColour(S.tension[rope.firstSegment + j], R.tMax);
        ctx.beginPath(); ctx.moveTo(ax, ay); ctx.lineTo(bx, by); ctx.stroke();
      }
    }
  }

  /** Each robot's outline with a heading marker (a white line and tip towards its front),
   *  and a fading ring while one of its events is recent. */
  function drawRobots(ctx, v, R, S, t) {
    S.robots.forEach(([x, y, h], k) => {
      const robot = R.d.robots[k];
      const [px, py] = v.toScreen(x, y);
      const rPx = Math.max(MIN_ROBOT_PX, robotRadius(robot) * v.s);
      const e = lastEventOf(R, robot.name, t);
      if (e && t - e.time_s < EVENT_RING_S) {
        const age = (t - e.time_s) / EVENT_RING_S;
        ctx.strokeStyle = robot.colour; ctx.globalAlpha = 1 - age; ctx.lineWidth = 3;
        ctx.beginPath(); ctx.arc(px, py, rPx + 4 + 14 * age, 0, 2 * Math.PI); ctx.stroke();
        ctx.globalAlpha = 1;
      }
      if (robot.shape.kind === "disk") {
        ctx.beginPath(); ctx.arc(px, py, Math.max(MIN_ROBOT_PX, robot.shape.radius_m * v.s), 0, 2 * Math.PI);
      } else {
        pathPolygon(ctx, v, rectCorners(x, y, h, robot.shape.length_m, robot.shape.width_m));
      }
      ctx.fillStyle = robot.colour; ctx.fill();
      ctx.strokeStyle = "#1d1d1d"; ctx.lineWidth = 1.2; ctx.stroke();
      // Heading: canvas y is down, so the screen direction of heading h is (cos h, -sin h).
      const front = robot.shape.kind === "disk" ? rPx : Math.max(MIN_ROBOT_PX, robot.shape.length_m * v.s / 2);
      const dx = Math.cos(h), dy = -Math.sin(h);
      ctx.strokeStyle = "#fff"; ctx.lineWidth = 2; ctx.beginPath();
      ctx.moveTo(px, py); ctx.lineTo(px + dx * front * 0.95, py + dy * front * 0.95); ctx.stroke();
      ctx.fillStyle = "#1d1d1d"; ctx.beginPath();
      const tip = front + 6;
      ctx.moveTo(px + dx * tip, py + dy * tip);
      ctx.lineTo(px + dx * front - dy * 4, py + dy * front + dx * 4);
      ctx.lineTo(px + dx * front + dy * 4, py + dy * front - dx * 4);
      ctx.closePath(); ctx.fill();
    });
  }

  function lastEventOf(R, name, t) {
    const list = R.eventsBy.get(name);
    if (!list) return null;
    const j = lastAtOrBefore(list, t, (e) => e.time_s);
    return j >= 0 ? list[j] : null;
  }

  /** Overlap area of two rectangles {x, y, w, h}, px². */
  function overlap(a, b) {
    const w = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
    const h = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
    return w > 0 && h > 0 ? w * h : 0;
  }

  /** Each robot's name and state in a tag beside it. Tags are placed greedily at the
   *  candidate spot that overlaps least with tags already placed, robots, the rope, boxes
   *  and the canvas edge (robots close together would otherwise write over each other, and
   *  a tag over the rope hides where it leaves the robot). */
  function drawRobotLabels(ctx, v, R, S) {
    const H = 32;
    const obstacles = []; // [rect, weight]
    S.boxes.forEach(([x, y, h], k) => {
      const c = rectCorners(x, y, h, R.d.boxes[k].length_m, R.d.boxes[k].width_m).map(([a, b]) => v.toScreen(a, b));
      const xs = c.map((p) => p[0]), ys = c.map((p) => p[1]);
      obstacles.push([{ x: Math.min(...xs), y: Math.min(...ys), w: Math.max(...xs) - Math.min(...xs), h: Math.max(...ys) - Math.min(...ys) }, 0.3]);
    });
    const discs = S.robots.map(([x, y], k) => {
      const [px, py] = v.toScreen(x, y);
      const r = Math.max(MIN_ROBOT_PX, robotRadius(R.d.robots[k]) * v.s) + 7; // + heading tip
      return { px, py, r };
    });
    for (const d of discs) obstacles.push([{ x: d.px - d.r, y: d.py - d.r, w: 2 * d.r, h: 2 * d.r }, 3]);
    // The rope as small squares along it, at least 4 px apart.
    let lastX = -1e9, lastY = -1e9;
    for (let j = 0; j < S.rope.length; j += 2) {
      const [rx, ry] = v.toScreen(S.rope[j], S.rope[j + 1]);
      if (Math.abs(rx - lastX) + Math.abs(ry - lastY) < 4) continue;
      lastX = rx; lastY = ry;
      obstacles.push([{ x: rx - 4, y: ry - 4, w: 8, h: 8 }, 6]);
    }
    const canvasRect = { x: 0, y: 0, w: v.w, h: v.h };
    S.robots.forEach((_, k) => {
      const robot = R.d.robots[k], state = S.states[k];
      ctx.font = "bold 12px system-ui, 'DejaVu Sans', sans-serif";
      let W = ctx.measureText(robot.name).width;
      ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
      W = Math.max(W, ctx.measureText(state).width) + 14;
      const { px, py, r } = discs[k];
      // A robot out of view (zoomed or panned away) gets no tag at the canvas edge.
      if (px + r < 0 || px - r > v.w || py + r < 0 || py - r > v.h) return;
      const candidates = [];
      for (const g of [r + 4, r + 22, r + 48]) {
        const q = 0.72 * g;
        candidates.push(
          [px + q, py - q - H], [px - q - W, py - q - H], [px + q, py + q], [px - q - W, py + q],
          [px + g, py - H / 2], [px - g - W, py - H / 2], [px - W / 2, py - g - H], [px - W / 2, py + g]);
      }
      let best = null, bestScore = Infinity;
      candidates.forEach(([x, y], c) => {
        const rect = { x, y, w: W, h: H };
        let score = c * 0.5 + (W * H - overlap(rect, canvasRect)) * 50; // stay on the canvas
        for (const [o, weight] of obstacles) score += overlap(rect, o) * weight;
        if (score < bestScore) { bestScore = score; best = rect; }
      });
      obstacles.push([best, 10]);
      drawTag(ctx, best, robot, state, px, py, r);
    });
  }

  function drawTag(ctx, rect, robot, state, px, py, r) {
    // A thin leader from the robot's rim towards the tag.
    const cx = clamp(px, rect.x, rect.x + rect.w), cy = clamp(py, rect.y, rect.y + rect.h);
    const dist = Math.hypot(cx - px, cy - py);
    if (dist > r - 4) {
      ctx.strokeStyle = robot.colour; ctx.lineWidth = 1; ctx.beginPath();
      ctx.moveTo(px + (cx - px) / dist * (r - 6), py + (cy - py) / dist * (r - 6)); ctx.lineTo(cx, cy); ctx.stroke();
    }
    ctx.fillStyle = "rgba(255,255,255,0.92)"; ctx.strokeStyle = robot.colour; ctx.lineWidth = 1.5;
    roundRect(ctx, rect.x, rect.y, rect.w, rect.h, 4); ctx.fill(); ctx.stroke();
    ctx.textAlign = "left"; ctx.textBaseline = "top"; ctx.fillStyle = "#111";
    ctx.font = "bold 12px system-ui, 'DejaVu Sans', sans-serif";
    ctx.fillText(robot.name, rect.x + 7, rect.y + 3);
    ctx.fillStyle = "#333"; ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
    ctx.fillText(state, rect.x + 7, rect.y + 17);
  }

  function roundRect(ctx, x, y, w, h, r) {
    ctx.beginPath();
    ctx.moveTo(x + r, y); ctx.arcTo(x + w, y, x + w, y + h, r); ctx.arcTo(x + w, y + h, x, y + h, r);
    ctx.arcTo(x, y + h, x, y, r); ctx.arcTo(x, y, x + w, y, r); ctx.closePath();
  }

  function drawClock(ctx, R, S, t) {
    ctx.font = "bold 14px system-ui, 'DejaVu Sans', sans-serif";
    ctx.textAlign = "left"; ctx.textBaseline = "top"; ctx.fillStyle = "#222";
    const text = `t = ${t.toFixed(2)} s`;
    haloText(ctx, text, 70, 8);
    const w = ctx.measureText(text).width;
    ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif"; ctx.fillStyle = "#666";
    const maxNow = S.tension.reduce((m, x) => Math.max(m, x), 0);
    const extra = `frame ${S.index + 1} / ${R.times.length}` + (R.ropes.length ? ` \u00b7 max tension now ${maxNow.toFixed(1)} N` : "");
    haloText(ctx, extra, 70 + w + 12, 11);
  }

  function drawFloor(ui, R, S, t) {
    const { ctx, view: v } = ui.floor;
    ctx.clearRect(0, 0, v.w, v.h);
    drawGrid(ctx, v);
    drawBoxes(ctx, v, R, S);
    drawRope(ctx, v, R, S);
    drawRobots(ctx, v, R, S, t);
    drawRobotLabels(ctx, v, R, S);
    drawAxisLabels(ctx, v);
    drawScaleBar(ctx, v);
    drawClock(ctx, R, S, t);
  }

  // ---- the timeline ---------------------------------------------------------------------
  // One row per robot (its state bands, its events as markers), then "world" and any other
  // event source. The bands and markers are drawn once into an offscreen canvas; each frame
  // copies it and adds the playhead.

  const TL = { gutter: 104, right: 12, top: 4, rowH: 22, axisH: 20 };

  function timelineLayout(R, w) {
    const rows = Math.max(1, R.rows.length);
    return { w, h: TL.top + rows * TL.rowH + TL.axisH, x: (t) => TL.gutter + (clamp(t, R.t0, R.t0 + R.span) - R.t0) / R.span * (w - TL.gutter - TL.right) };
  }

  function drawTimelineStatic(ctx, R, L) {
    ctx.clearRect(0, 0, L.w, L.h);
    ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
    R.rows.forEach((row, k) => {
      const y = TL.top + k * TL.rowH;
      if (k % 2 === 1) { ctx.fillStyle = "#f7f7f4"; ctx.fillRect(0, y, L.w, TL.rowH); }
      ctx.fillStyle = row.colour; ctx.beginPath(); ctx.arc(10, y + TL.rowH / 2, 5, 0, 2 * Math.PI); ctx.fill();
      ctx.fillStyle = "#222"; ctx.textAlign = "left"; ctx.textBaseline = "middle";
      ctx.fillText(fitText(ctx, row.name, TL.gutter - 26), 20, y + TL.rowH / 2);
      // State bands, labelled where there is room.
      for (const run of R.runs[k] || []) {
        const x0 = L.x(run.t0), x1 = Math.max(L.x(run.t1), x0 + 1);
        ctx.fillStyle = R.tints.get(run.state);
        ctx.fillRect(x0, y + 3, x1 - x0, TL.rowH - 6);
        const label = fitText(ctx, run.state, x1 - x0 - 6);
        if (label) { ctx.fillStyle = "#444"; ctx.fillText(label, x0 + 3, y + TL.rowH / 2); }
      }
    });
    // Events: a diamond in their row, in their robot's colour.
    for (const e of R.d.events) {
      const k = R.rowOf.get(e.robot), x = L.x(e.time_s), y = TL.top + k * TL.rowH + TL.rowH / 2;
      ctx.fillStyle = R.eventColour(e); ctx.strokeStyle = "#fff"; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(x, y - 6); ctx.lineTo(x + 5, y); ctx.lineTo(x, y + 6); ctx.lineTo(x - 5, y);
      ctx.closePath(); ctx.fill(); ctx.stroke();
    }
    // Time axis.
    const axisY = L.h - TL.axisH;
    ctx.strokeStyle = "#bbb"; ctx.beginPath(); ctx.moveTo(TL.gutter, axisY + 0.5); ctx.lineTo(L.w - TL.right, axisY + 0.5); ctx.stroke();
    const step = niceCeil(R.span / Math.max(1, (L.w - TL.gutter) / 70));
    ctx.fillStyle = "#666"; ctx.textAlign = "center"; ctx.textBaseline = "top";
    for (let t = Math.ceil(R.t0 / step) * step; t <= R.t0 + R.span + 1e-9; t += step) {
      const x = L.x(t);
      ctx.beginPath(); ctx.moveTo(x, axisY); ctx.lineTo(x, axisY + 4); ctx.stroke();
      ctx.fillText(`${+t.toFixed(6)} s`, x, axisY + 6);
    }
  }

  /** `text`, shortened with an ellipsis to fit `width` px, or "" when nothing fits. */
  function fitText(ctx, text, width) {
    if (ctx.measureText(text).width <= width) return text;
    for (let n = text.length - 1; n > 0; n--) {
      const s = text.slice(0, n) + "\u2026";
      if (ctx.measureText(s).width <= width) return s;
    }
    return "";
  }

  function drawTimeline(ui, R, t) {
    const { ctx, L, layer } = ui.timeline;
    ctx.clearRect(0, 0, L.w, L.h);
    ctx.drawImage(layer, 0, 0, L.w, L.h);
    const x = L.x(t);
    ctx.strokeStyle = "#d00"; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, L.h - TL.axisH + 2); ctx.stroke();
  }

  /** What is under the pointer: the events within 6 px in its row, else the state band. */
  function timelineHit(R, L, px, py) {
    const k = Math.floor((py - TL.top) / TL.rowH);
    if (k < 0 || k >= R.rows.length || px < TL.gutter - 6) return null;
    const name = R.rows[k].name;
    const near = R.d.events.filter((e) => e.robot === name && Math.abs(L.x(e.time_s) - px) <= 6);
    if (near.length) return { events: near };
    const tAt = R.t0 + (px - TL.gutter) / (L.w - TL.gutter - TL.right) * R.span;
    const run = (R.runs[k] || []).find((r) => tAt >= r.t0 && tAt <= r.t1);
    return { time: clamp(tAt, R.t0, R.t1), run, name };
  }

  // ---- the sidebar ----------------------------------------------------------------------

  function buildRobotTable(R) {
    const table = document.getElementById("robots");
    const cells = R.d.robots.map((robot) => {
      const tr = table.insertRow();
      const sw = document.createElement("span");
      sw.className = "swatch"; sw.style.background = robot.colour;
      tr.insertCell().appendChild(sw);
      tr.insertCell().textContent = robot.name;
      const st = tr.insertCell(); st.className = "state";
      const pill = document.createElement("span"); pill.className = "pill";
      st.appendChild(pill);
      return pill;
    });
    if (!R.d.robots.length) table.insertRow().insertCell().textContent = "no robot";
    return cells;
  }

  function drawLegend(R) {
    const c = document.getElementById("legend"), ctx = c.getContext("2d");
    const w = c.width, x0 = 8, x1 = w - 14, y = 6, h = 14;
    if (!R.ropes.length) { ctx.fillStyle = "#666"; ctx.font = "12px sans-serif"; ctx.fillText("no rope", x0, 20); return; }
    for (let x = x0; x < x1; x++) {
      ctx.fillStyle = tensionColour((x - x0) / (x1 - x0) * R.tMax, R.tMax);
      ctx.fillRect(x, y, 1, h);
    }
    ctx.strokeStyle = "#999"; ctx.strokeRect(x0 + 0.5, y + 0.5, x1 - x0, h);
    ctx.fillStyle = "#444"; ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
    ctx.textAlign = "center"; ctx.textBaseline = "top";
    const step = niceCeil(R.tMax / 5);
    for (let t = 0; t <= R.tMax + 1e-9; t += step) {
      const x = x0 + t / R.tMax * (x1 - x0);
      ctx.fillRect(x, y + h, 1, 3);
      ctx.fillText(`${+t.toFixed(3)}`, x, y + h + 4);
    }
    ctx.textAlign = "left";
    ctx.fillText(R.tFixed
      ? `N \u00b7 scale fixed for the scenario (0\u2013${+R.tMax.toFixed(1)} N)`
      : `N \u00b7 scale fitted to this run (0\u2013${+R.tMax.toFixed(1)} N)`, x0, y + h + 18);
    ctx.fillText(`largest tension in the run: ${R.tMaxSeen.toFixed(1)} N`, x0, y + h + 32);
  }

  function updateRecent(ui, R, t) {
    const n = lastAtOrBefore(R.d.events, t, (e) => e.time_s) + 1;
    if (n === ui.recentCount) return;
    ui.recentCount = n;
    const ol = document.getElementById("recent");
    ol.textContent = "";
    if (n === 0) {
      const li = document.createElement("li"); li.className = "none";
      li.textContent = R.d.events.length ? "none yet" : "no events in this run";
      ol.appendChild(li);
      return;
    }
    for (let j = n - 1; j >= Math.max(0, n - RECENT_EVENTS); j--) {
      const e = R.d.events[j];
      const li = document.createElement("li");
      if (t - e.time_s < EVENT_RING_S) li.className = "fresh";
      const tt = document.createElement("span"); tt.className = "t"; tt.textContent = `${e.time_s.toFixed(2)} s`;
      const who = document.createElement("span"); who.className = "who"; who.textContent = e.robot;
      who.style.color = R.eventColour(e);
      li.append(tt, who, document.createTextNode(e.what));
      li.title = "seek here";
      li.addEventListener("click", () => ui.seek(e.time_s));
      ol.appendChild(li);
    }
  }

  // ---- putting it together ------------------------------------------------------------------

  function main() {
    const started = performance.now();
    const d = JSON.parse(document.getElementById("replay-data").textContent);
    const parsed = performance.now();
    const R = prepare(d);
    // How long opening took, ms: parsing the JSON, then decoding and preparing the frames.
    body.dataset.parseMs = (parsed - started).toFixed(0);
    body.dataset.prepareMs = (performance.now() - parsed).toFixed(0);
    R.eventsBy = new Map();
    for (const e of d.events) {
      if (!R.eventsBy.has(e.robot)) R.eventsBy.set(e.robot, []);
      R.eventsBy.get(e.robot).push(e);
    }

    document.getElementById("title").textContent = d.title;
    const segs = d.rope_segments.reduce((a, b) => a + b, 0);
    // Robots, pullers and bare bodies are counted and headed by what they are.
    const roleCount = (role) => d.robots.filter((r) => (r.role || "robot") === role).length;
    const movers = [["robot", "robot"], ["puller", "puller"], ["body", "disk body", "disk bodies"]]
      .filter(([role]) => roleCount(role) > 0)
      .map(([role, one, many]) => count(roleCount(role), one, many));
    document.getElementById("subtitle").textContent =
      [`${(R.t1 - R.t0).toFixed(1)} s`, `${count(d.frames.length, "frame")} at ${+(1 / d.frame_dt_s).toFixed(2)}/s`,
        count(d.boxes.length, "box", "boxes"), ...(movers.length ? movers : ["no robot"]),
        `${count(d.rope_segments.length, "rope")} (${count(segs, "segment")})`, count(d.events.length, "event")].join(" \u00b7 ");
    const heads = [["robot", "Robots"], ["puller", "Pullers"], ["body", "Disk bodies"]]
      .filter(([role]) => roleCount(role) > 0).map(([, h]) => h);
    document.getElementById("robots-head").textContent = heads.length ? heads.join(" and ").replace(/ and (?=.* and )/g, ", ") : "Robots";

    // The default speed: the slowest from 1x up that plays the whole run within WATCH_S s.
    const defaultSpeed = SPEEDS.find((x) => x >= 1 && (R.t1 - R.t0) / x <= WATCH_S) || SPEEDS[SPEEDS.length - 1];
    // While playing, the time shown is anchor.t + (wall clock - anchor.wall) x speed: played
    // by the wall clock, however seldom the browser draws.
    const state = { t: R.t0, playing: false, speed: defaultSpeed, anchor: null, cam: null, fit: "all" };
    const ui = {
      floor: { canvas: document.getElementById("floor") },
      timeline: { canvas: document.getElementById("timeline"), layer: document.createElement("canvas") },
      play: document.getElementById("play"),
      scrub: document.getElementById("scrub"),
      clock: document.getElementById("clock"),
      speed: document.getElementById("speed"),
      tip: document.getElementById("tip"),
      stateCells: buildRobotTable(R),
      recentCount: -1,
    };
    ui.floor.ctx = ui.floor.canvas.getContext("2d");
    ui.timeline.ctx = ui.timeline.canvas.getContext("2d");
    drawLegend(R);

    for (const s of SPEEDS) ui.speed.add(new Option(`${s}\u00d7`, String(s), s === defaultSpeed, s === defaultSpeed));
    ui.scrub.min = String(R.t0);
    ui.scrub.max = String(R.t1);

    /** Sizes both canvases to their boxes (in device pixels, for crisp lines). */
    function layout() {
      const dpr = window.devicePixelRatio || 1;
      const tw = ui.timeline.canvas.parentElement.clientWidth;
      const L = timelineLayout(R, tw);
      ui.timeline.L = L;
      for (const c of [ui.timeline.canvas, ui.timeline.layer]) { c.width = Math.round(L.w * dpr); c.height = Math.round(L.h * dpr); }
      ui.timeline.canvas.style.height = `${L.h}px`;
      ui.timeline.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      const lctx = ui.timeline.layer.getContext("2d");
      lctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      drawTimelineStatic(lctx, R, L);
      const wrap = ui.floor.canvas.parentElement;
      const w = wrap.clientWidth, h = wrap.clientHeight;
      ui.floor.canvas.width = Math.round(w * dpr); ui.floor.canvas.height = Math.round(h * dpr);
      ui.floor.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ui.floor.size = [w, h];
      if (!state.cam || state.fit) state.cam = fitCamera(state.fit === "group" ? R.groupBounds : R.bounds, w, h);
      ui.floor.view = makeView(state.cam, w, h);
    }

    /** Fits the view to the group ("group") or to everything ("all"); a fit is kept on a
     *  resize until the view is zoomed or panned by hand. */
    function fit(which) {
      state.fit = which;
      state.cam = null;
      layout();
      draw();
    }

    /** Zooms by `factor` about the canvas point (px, py), which stays where it is. */
    function zoomAt(px, py, factor) {
      const v = ui.floor.view, [wx, wy] = v.toWorld(px, py);
      const s = clamp(state.cam.s * factor, MIN_SCALE, MAX_SCALE), k = state.cam.s / s;
      state.cam = { mx: wx + (state.cam.mx - wx) * k, my: wy + (state.cam.my - wy) * k, s };
      state.fit = null;
      ui.floor.view = makeView(state.cam, ...ui.floor.size);
      draw();
    }

    function draw() {
      const S = sample(R, state.t);
      drawFloor(ui, R, S, state.t);
      drawTimeline(ui, R, state.t);
      S.states.forEach((s, k) => {
        const cell = ui.stateCells[k];
        if (cell.textContent !== s) { cell.textContent = s; cell.style.background = R.tints.get(s); }
      });
      updateRecent(ui, R, state.t);
      ui.scrub.value = String(state.t);
      ui.clock.textContent = `${state.t.toFixed(2)} s / ${R.t1.toFixed(2)} s`;
      body.dataset.time = state.t.toFixed(3);
      body.dataset.playing = state.playing ? "1" : "0";
      body.dataset.rendered = "1";
    }

    function setPlaying(on) {
      state.playing = on;
      state.anchor = on ? { t: state.t, wall: performance.now() } : null;
      ui.play.innerHTML = on ? "&#10074;&#10074; Pause" : "&#9654; Play";
      if (on) schedule();
    }

    // Frames are drawn on animation frames; a timer stands in where the browser gives none
    // (a hidden tab, a headless run), so playing never stalls.
    const pending = { raf: 0, timer: 0 };
    function schedule() {
      cancelAnimationFrame(pending.raf);
      clearTimeout(pending.timer);
      pending.raf = requestAnimationFrame(tick);
      pending.timer = setTimeout(tick, 100);
    }

    function togglePlay() {
      if (!state.playing && state.t >= R.t1) state.t = R.t0; // play again from the start
      setPlaying(!state.playing);
      draw();
    }

    // Simulated time follows the wall clock x speed from where playing started.
    // The clock is performance.now() for both the timer and the animation frame (whose own
    // timestamp may run on another time line, as in a headless browser's virtual time).
    function tick() {
      if (!state.playing) return;
      const now = performance.now();
      state.t = state.anchor.t + Math.max(0, now - state.anchor.wall) / 1000 * state.speed;
      if (state.t >= R.t1) { state.t = R.t1; setPlaying(false); }
      draw();
      if (state.playing) schedule();
    }

    ui.seek = (t) => {
      state.t = clamp(t, R.t0, R.t1);
      if (state.playing) state.anchor = { t: state.t, wall: performance.now() };
      draw();
    };
    ui.play.addEventListener("click", togglePlay);
    ui.scrub.addEventListener("input", () => ui.seek(parseFloat(ui.scrub.value)));
    ui.speed.addEventListener("change", () => {
      state.speed = parseFloat(ui.speed.value);
      if (state.playing) state.anchor = { t: state.t, wall: performance.now() };
    });
    document.getElementById("fit-group").addEventListener("click", () => fit("group"));
    document.getElementById("fit-all").addEventListener("click", () => fit("all"));

    // The floor: the wheel zooms about the pointer, a drag pans, a double click fits the group.
    const floorPoint = (e) => {
      const r = ui.floor.canvas.getBoundingClientRect();
      return [e.clientX - r.left, e.clientY - r.top];
    };
    ui.floor.canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      const [px, py] = floorPoint(e);
      zoomAt(px, py, Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015)));
    }, { passive: false });
    let drag = null;
    ui.floor.canvas.addEventListener("pointerdown", (e) => {
      drag = { p: floorPoint(e), cam: state.cam };
      try { ui.floor.canvas.setPointerCapture(e.pointerId); } catch (_) { /* a synthetic pointer */ }
      ui.floor.canvas.classList.add("dragging");
    });
    ui.floor.canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const [px, py] = floorPoint(e);
      const s = drag.cam.s;
      state.cam = { mx: drag.cam.mx - (px - drag.p[0]) / s, my: drag.cam.my + (py - drag.p[1]) / s, s };
      state.fit = null;
      ui.floor.view = makeView(state.cam, ...ui.floor.size);
      draw();
    });
    const endDrag = () => { drag = null; ui.floor.canvas.classList.remove("dragging"); };
    ui.floor.canvas.addEventListener("pointerup", endDrag);
    ui.floor.canvas.addEventListener("pointercancel", endDrag);
    ui.floor.canvas.addEventListener("dblclick", () => fit("group"));

    // One frame forwards (the first frame after the time shown) or backwards (the last one
    // before it); the time shown may lie between frames after a seek or while playing.
    const stepFrame = (dir) => {
      const key = (x) => x;
      const j = dir > 0 ? lastAtOrBefore(R.times, state.t + 1e-9, key) + 1 : lastAtOrBefore(R.times, state.t - 1e-9, key);
      setPlaying(false);
      ui.seek(R.times[clamp(j, 0, R.times.length - 1)]);
    };
    window.addEventListener("keydown", (e) => {
      // Leave keys to the control that has the focus: a focused button already toggles on
      // space, and the slider and the speed list use the arrows themselves.
      const t = e.target;
      if (t instanceof HTMLSelectElement || t instanceof HTMLInputElement) return;
      if (e.key === " " && t instanceof HTMLButtonElement) return;
      if (e.key === " ") { e.preventDefault(); togglePlay(); }
      else if (e.key === "ArrowRight") { e.preventDefault(); stepFrame(1); }
      else if (e.key === "ArrowLeft") { e.preventDefault(); stepFrame(-1); }
      else if (e.key === "Home") ui.seek(R.t0);
      else if (e.key === "End") ui.seek(R.t1);
      else if (e.key === "g") fit("group");
      else if (e.key === "a") fit("all");
      else if (e.key === "+" || e.key === "=") zoomAt(ui.floor.size[0] / 2, ui.floor.size[1] / 2, 1.25);
      else if (e.key === "-") zoomAt(ui.floor.size[0] / 2, ui.floor.size[1] / 2, 0.8);
      else if (e.key === "]" || e.key === "[") {
        const j = clamp(SPEEDS.indexOf(state.speed) + (e.key === "]" ? 1 : -1), 0, SPEEDS.length - 1);
        ui.speed.value = String(SPEEDS[j]);
        ui.speed.dispatchEvent(new Event("change"));
      }
    });

    // Timeline: hover tells, click seeks (to the event under the pointer, or to that time).
    const tlPoint = (e) => {
      const r = ui.timeline.canvas.getBoundingClientRect();
      return [e.clientX - r.left, e.clientY - r.top];
    };
    ui.timeline.canvas.addEventListener("mousemove", (e) => {
      const [px, py] = tlPoint(e);
      const hit = timelineHit(R, ui.timeline.L, px, py);
      if (!hit) { ui.tip.hidden = true; return; }
      ui.tip.textContent = hit.events
        ? hit.events.slice(0, 6).map((ev) => `${ev.time_s.toFixed(2)} s  ${ev.robot}: ${ev.what}`).join("\n")
        : `${hit.time.toFixed(2)} s` + (hit.run ? `  ${hit.name}: ${hit.run.state} (${hit.run.t0.toFixed(2)}\u2013${hit.run.t1.toFixed(2)} s)` : "");
      ui.tip.hidden = false;
      // Keep the tip inside the timeline box, above the pointer.
      const tw = ui.tip.offsetWidth;
      ui.tip.style.left = `${clamp(px + 10, 0, ui.timeline.L.w - tw)}px`;
      ui.tip.style.top = `${Math.max(0, py - ui.tip.offsetHeight - 8)}px`;
    });
    ui.timeline.canvas.addEventListener("mouseleave", () => { ui.tip.hidden = true; });
    ui.timeline.canvas.addEventListener("click", (e) => {
      const [px, py] = tlPoint(e);
      const hit = timelineHit(R, ui.timeline.L, px, py);
      if (hit && hit.events) ui.seek(hit.events[0].time_s);
      else if (px >= TL.gutter) ui.seek(R.t0 + (px - TL.gutter) / (ui.timeline.L.w - TL.gutter - TL.right) * R.span);
    });

    // URL parameters, from the query or the hash: t (s), play=1, speed.
    const params = () => {
      const p = new URLSearchParams(location.search);
      for (const [k, v] of new URLSearchParams(location.hash.slice(1))) p.set(k, v);
      return p;
    };
    const applyParams = () => {
      const p = params();
      if (p.has("t") && isFinite(parseFloat(p.get("t")))) state.t = clamp(parseFloat(p.get("t")), R.t0, R.t1);
      if (p.has("speed") && SPEEDS.includes(parseFloat(p.get("speed")))) {
        state.speed = parseFloat(p.get("speed"));
        ui.speed.value = String(state.speed);
      }
      if (p.get("view") === "group" || p.get("view") === "all") { state.fit = p.get("view"); state.cam = null; }
    };
    applyParams();
    window.addEventListener("hashchange", () => { applyParams(); layout(); draw(); });
    window.addEventListener("resize", () => { layout(); draw(); });

    layout();
    draw();
    if (params().get("play") === "1") setPlaying(true);
  }

  try {
    main();
  } catch (e) {
    showError(e && e.stack ? e.stack : e);
  }
})();
