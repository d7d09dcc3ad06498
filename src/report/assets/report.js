// annevo report: the page's script (inlined into every report; docs/report.md).
// It draws the replays the page's data carries and nothing else: the charts
// and networks are SVG already. Nothing is fetched.
//
//   scene   the swarmsim replay: bodies with a pose track, drawn top-down on a
//           canvas; play / pause / speed / scrub; poses between two frames
//           are interpolated, a body exists from its first frame ("born") to
//           the frame it was removed ("died": eaten food disappears)
//   pole    the cart and poles of a winner, one frame per action (0.02 s)
//
// window.annevoReport tells a test (or a curious reader in the console) what
// was drawn: ready, errors, and per player the frame, the time, the number
// of frames drawn and where each robot was drawn (canvas pixels).
(function () {
  "use strict";
  const report = (window.annevoReport = { ready: false, errors: [], replay: null, pole: null });
  window.addEventListener("error", (e) => report.errors.push(String(e.message || e)));

  const data = JSON.parse(document.getElementById("annevo-data").textContent);

  // Largest i with values[i] <= v (0 if none).
  function floorIndex(values, v) {
    let lo = 0, hi = values.length - 1;
    if (hi < 0 || v <= values[0]) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (values[mid] <= v) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  function angleLerp(a, b, f) {
    let d = b - a;
    while (d > Math.PI) d -= 2 * Math.PI;
    while (d < -Math.PI) d += 2 * Math.PI;
    return a + d * f;
  }

  // A player: a clock over [0, duration] with play / pause / speed / scrub.
  function makePlayer(prefix, frameCount, timeOf, frameAt, draw) {
    const play = document.getElementById(prefix + "-play");
    const speed = document.getElementById(prefix + "-speed");
    const scrub = document.getElementById(prefix + "-scrub");
    const state = { time: timeOf(0), playing: false, drawn: 0, frame: 0, last: null };
    const end = timeOf(frameCount - 1);
    function render() {
      state.frame = frameAt(state.time);
      scrub.value = String(state.frame);
      draw(state.time, state.frame);
      state.drawn++;
    }
    function tick(now) {
      if (!state.playing) return;
      if (state.last !== null) state.time += ((now - state.last) / 1000) * Number(speed.value);
      state.last = now;
      if (state.time >= end) {
        state.time = end;
        setPlaying(false);
      }
      render();
      if (state.playing) requestAnimationFrame(tick);
    }
    function setPlaying(on) {
      if (on && state.time >= end) state.time = timeOf(0);
      state.playing = on;
      state.last = null;
      play.textContent = on ? "Pause" : "Play";
      if (on) requestAnimationFrame(tick);
    }
    play.addEventListener("click", () => setPlaying(!state.playing));
    scrub.addEventListener("input", () => {
      state.time = timeOf(Number(scrub.value));
      render();
    });
    render();
    return {
      get time() { return state.time; },
      get frame() { return state.frame; },
      get drawn() { return state.drawn; },
      get playing() { return state.playing; },
      frames: frameCount,
      play: () => setPlaying(true),
      pause: () => setPlaying(false),
      seek: (frame) => { state.time = timeOf(frame); render(); },
    };
  }

  // --- the swarmsim replay ---------------------------------------------------
  function setupScene(scene) {
    const canvas = document.getElementById("replay-canvas");
    const clock = document.getElementById("replay-time");
    const ctx = canvas.getContext("2d");
    const times = scene.times;
    const bodies = scene.bodies.map((b) => {
      const n = b.track.length / 4;
      const t = { frame: new Int32Array(n), x: new Float64Array(n), y: new Float64Array(n), yaw: new Float64Array(n) };
      for (let i = 0; i < n; i++) {
        t.frame[i] = b.track[4 * i]; t.x[i] = b.track[4 * i + 1]; t.y[i] = b.track[4 * i + 2]; t.yaw[i] = b.track[4 * i + 3];
      }
      return Object.assign({}, b, { t, top: b.z + b.size[2] / 2 });
    });
    const layer = { world: 0, object: 1, robot: 2 };
    bodies.sort((a, b) => layer[a.kind] - layer[b.kind] || a.top - b.top || a.id - b.id);
    const robots = bodies.filter((b) => b.kind === "robot");

    // World to canvas: the floor and its walls fill the canvas, y up.
    const margin = 0.06;
    const w = scene.floor[0] + 2 * margin, l = scene.floor[1] + 2 * margin;
    const scale = Math.min(canvas.width / w, canvas.height / l);
    const px = (x) => canvas.width / 2 + x * scale;
    const py = (y) => canvas.height / 2 - y * scale;

    function poseAt(b, frame, time) {
      const i = floorIndex(b.t.frame, frame);
      let x = b.t.x[i], y = b.t.y[i], yaw = b.t.yaw[i];
      if (i + 1 < b.t.frame.length && b.t.frame[i + 1] === frame + 1 && frame + 1 < times.length) {
        const span = times[frame + 1] - times[frame];
        const f = span > 0 ? Math.min(1, Math.max(0, (time - times[frame]) / span)) : 0;
        x += (b.t.x[i + 1] - x) * f;
        y += (b.t.y[i + 1] - y) * f;
        yaw = angleLerp(yaw, b.t.yaw[i + 1], f);
      }
      return { x, y, yaw };
    }
    const alive = (b, frame) => b.born <= frame && (b.died === null || frame < b.died);

    function shape(b, p, fill, stroke) {
      ctx.save();
      ctx.translate(px(p.x), py(p.y));
      ctx.rotate(-p.yaw);
      ctx.fillStyle = fill;
      ctx.strokeStyle = stroke;
      ctx.beginPath();
      if (b.shape === "box") ctx.rect((-b.size[0] / 2) * scale, (-b.size[1] / 2) * scale, b.size[0] * scale, b.size[1] * scale);
      else ctx.arc(0, 0, Math.max(1.5, b.size[0] * scale), 0, 2 * Math.PI);
      ctx.fill();
      if (stroke) ctx.stroke();
      ctx.restore();
    }

    const drawnAt = {};
    let objectsDrawn = [];
    function draw(time, frame) {
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      ctx.fillStyle = "#ffffff";
      ctx.fillRect(0, 0, canvas.width, canvas.height);
      objectsDrawn = [];
      for (const b of bodies) {
        if (!alive(b, frame) || b.kind === "robot") continue;
        shape(b, poseAt(b, frame, time), b.color, b.kind === "object" ? "#333333" : null);
        if (b.kind === "object") objectsDrawn.push(b.id);
      }
      for (const b of robots) {
        if (!alive(b, frame)) continue;
        // The last 300 frames of its path.
        ctx.strokeStyle = "rgba(40,60,90,0.35)";
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        const from = Math.max(b.born, frame - 300);
        for (let f = from; f <= frame; f++) {
          const q = poseAt(b, f, times[f]);
          if (f === from) ctx.moveTo(px(q.x), py(q.y)); else ctx.lineTo(px(q.x), py(q.y));
        }
        ctx.stroke();
        const p = poseAt(b, frame, time);
        ctx.lineWidth = 1.5;
        shape(b, p, b.color, "#1b1b1b");
        // Heading: a line from the centre to the front.
        const r = (b.shape === "box" ? b.size[0] / 2 : b.size[0]) * scale;
        ctx.strokeStyle = "#ffffff";
        ctx.lineWidth = 3;
        ctx.beginPath();
        ctx.moveTo(px(p.x), py(p.y));
        ctx.lineTo(px(p.x) + Math.cos(p.yaw) * r, py(p.y) - Math.sin(p.yaw) * r);
        ctx.stroke();
        ctx.fillStyle = "#111";
        ctx.font = "bold 13px 'DejaVu Sans', sans-serif";
        ctx.textAlign = "center";
        ctx.fillText(b.name, px(p.x), py(p.y) - r - 6);
        drawnAt[b.name] = { x: px(p.x), y: py(p.y), yaw: p.yaw };
      }
      clock.textContent = "t = " + time.toFixed(2) + " s / " + times[times.length - 1].toFixed(1) + " s, frame " +
        (frame + 1) + "/" + times.length + ", " + objectsDrawn.length + " objects";
    }
    const player = makePlayer("replay", times.length, (f) => times[Math.max(0, Math.min(times.length - 1, f))],
      (t) => floorIndex(times, t), draw);
    const removed = bodies.find((b) => b.kind === "object" && b.died !== null);
    report.replay = Object.assign(player, {
      robots: robots.map((b) => b.name),
      robotPixel: (name) => drawnAt[name],
      objectsDrawn: () => objectsDrawn.slice(),
      removedObject: () => (removed ? { id: removed.id, died: removed.died } : null),
    });
  }

  // --- the pole winner ----------------------------------------------------------
  function setupPole(pole) {
    const canvas = document.getElementById("pole-canvas");
    const clock = document.getElementById("pole-time");
    const ctx = canvas.getContext("2d");
    const frames = pole.frames;
    const scale = (canvas.width - 80) / (2 * pole.track);
    const ground = canvas.height - 50;
    const cx = (x) => canvas.width / 2 + x * scale;
    const drawnAt = {};
    function draw(time, frame) {
      const f = Math.min(frames.length - 1, frame);
      const [x, t1, t2] = frames[f];
      ctx.fillStyle = "#ffffff";
      ctx.fillRect(0, 0, canvas.width, canvas.height);
      // Track with its limits.
      ctx.strokeStyle = "#555";
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.moveTo(cx(-pole.track), ground + 12);
      ctx.lineTo(cx(pole.track), ground + 12);
      ctx.stroke();
      ctx.fillStyle = "#c0392b";
      for (const s of [-1, 1]) ctx.fillRect(cx(s * pole.track) - 2, ground - 10, 4, 26);
      // Cart.
      const cw = 0.5 * scale, ch = 0.22 * scale;
      ctx.fillStyle = "#2c5d8f";
      ctx.fillRect(cx(x) - cw / 2, ground - ch + 10, cw, ch);
      const pivot = { x: cx(x), y: ground - ch + 10 };
      const poles = [[t1, pole.lengths[0], "#d98c1f", 7]];
      if (pole.poles === 2) poles.push([t2, pole.lengths[1], "#2ca02c", 6]);
      for (const [theta, len, color, width] of poles) {
        ctx.strokeStyle = color;
        ctx.lineWidth = width;
        ctx.lineCap = "round";
        ctx.beginPath();
        ctx.moveTo(pivot.x, pivot.y);
        ctx.lineTo(pivot.x + Math.sin(theta) * len * scale, pivot.y - Math.cos(theta) * len * scale);
        ctx.stroke();
      }
      drawnAt.cart = { x: pivot.x, y: pivot.y };
      const deg = (r) => ((r * 180) / Math.PI).toFixed(2) + "°";
      clock.textContent = "t = " + time.toFixed(2) + " s, action " + f + "/" + (frames.length - 1) + ", x = " +
        x.toFixed(3) + " m, long pole " + deg(t1) + (pole.poles === 2 ? ", short pole " + deg(t2) : "");
    }
    const player = makePlayer("pole", frames.length, (f) => Math.max(0, Math.min(frames.length - 1, f)) * pole.dt,
      (t) => Math.min(frames.length - 1, Math.floor(t / pole.dt + 1e-9)), draw);
    report.pole = Object.assign(player, { cartPixel: () => drawnAt.cart });
  }

  if (data.scene) setupScene(data.scene);
  if (data.pole) setupPole(data.pole);
  report.charts = document.querySelectorAll("svg.chart").length;
  report.ready = true;
  document.documentElement.setAttribute("data-annevo-ready", "1");
})();
