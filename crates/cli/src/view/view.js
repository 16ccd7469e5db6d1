// linkwork view: a self-contained 3D view of a robot (canvas 2D, painter's algorithm, no
// libraries). The data D is written by `linkwork view`: shapes as triangles in their link's
// frame, and per time sample every link's pose (3×4, row-major) and the joint values.
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("linkwork-data").textContent);
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const slider = document.getElementById("time");
  const play = document.getElementById("play");
  const readout = document.getElementById("readout");
  const framesBox = document.getElementById("frames");
  const hash = new URLSearchParams(location.hash.slice(1));
  const showRobot = !hash.has("norobot");
  framesBox.checked = hash.has("frames") || D.frames_default;
  const n = D.times.length;
  slider.max = String(n - 1);

  // The orbit camera: about `target`, azimuth and elevation (rad), distance (m).
  const cam = { az: D.camera.azimuth, el: D.camera.elevation, dist: D.camera.distance, target: D.camera.target.slice() };
  let k = 0;
  if (hash.has("t")) {
    const t = parseFloat(hash.get("t"));
    k = nearestSample(t);
  }
  slider.value = String(k);

  function nearestSample(t) {
    let best = 0;
    for (let i = 0; i < n; i++) if (Math.abs(D.times[i] - t) < Math.abs(D.times[best] - t)) best = i;
    return best;
  }

  function apply(p, x, y, z) {
    return [
      p[0] * x + p[1] * y + p[2] * z + p[3],
      p[4] * x + p[5] * y + p[6] * z + p[7],
      p[8] * x + p[9] * y + p[10] * z + p[11],
    ];
  }

  function basis() {
    const ca = Math.cos(cam.az), sa = Math.sin(cam.az), ce = Math.cos(cam.el), se = Math.sin(cam.el);
    const back = [ce * ca, ce * sa, se]; // from the target towards the eye
    const eye = [cam.target[0] + cam.dist * back[0], cam.target[1] + cam.dist * back[1], cam.target[2] + cam.dist * back[2]];
    const right = [-sa, ca, 0];
    const up = [-se * ca, -se * sa, ce];
    return { eye, back, right, up };
  }

  function project(b, p, w, h) {
    const d = [p[0] - b.eye[0], p[1] - b.eye[1], p[2] - b.eye[2]];
    const z = -(d[0] * b.back[0] + d[1] * b.back[1] + d[2] * b.back[2]);
    if (z < 1e-3) return null;
    const f = 1.2 * Math.min(w, h);
    const x = d[0] * b.right[0] + d[1] * b.right[1] + d[2] * b.right[2];
    const y = d[0] * b.up[0] + d[1] * b.up[1] + d[2] * b.up[2];
    return [w / 2 + (f * x) / z, h / 2 - (f * y) / z, z];
  }

  function draw() {
    const w = canvas.width, h = canvas.height;
    ctx.fillStyle = "#f4f6f8";
    ctx.fillRect(0, 0, w, h);
    const b = basis();
    // The ground grid at z = 0.
    ctx.strokeStyle = "#dde2e7";
    ctx.lineWidth = 1;
    const g = D.grid;
    for (let i = -g.cells; i <= g.cells; i++) {
      const s = i * g.step;
      for (const [a, c] of [[[s, -g.cells * g.step, 0], [s, g.cells * g.step, 0]], [[-g.cells * g.step, s, 0], [g.cells * g.step, s, 0]]]) {
        const pa = project(b, [a[0] + g.center[0], a[1] + g.center[1], 0], w, h);
        const pc = project(b, [c[0] + g.center[0], c[1] + g.center[1], 0], w, h);
        if (pa && pc) { ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pc[0], pc[1]); ctx.stroke(); }
      }
    }
    // Every triangle of every shape, in the world, farthest first.
    const tris = [];
    const light = [0.3, -0.5, 0.81];
    const poses = D.poses[k];
    const shapes = showRobot ? D.shapes : D.shapes.filter((s) => s.object);
    for (const s of shapes) {
      const track = s.object ? D.objects[s.object - 1] : null;
      const p = track ? (track.length === 1 ? track[0] : track[k]) : poses[s.link];
      if (!p) continue;
      const t = s.tris;
      for (let i = 0; i + 8 < t.length; i += 9) {
        const a = apply(p, t[i], t[i + 1], t[i + 2]);
        const c = apply(p, t[i + 3], t[i + 4], t[i + 5]);
        const e = apply(p, t[i + 6], t[i + 7], t[i + 8]);
        const pa = project(b, a, w, h), pc = project(b, c, w, h), pe = project(b, e, w, h);
        if (!pa || !pc || !pe) continue;
        const u = [c[0] - a[0], c[1] - a[1], c[2] - a[2]], v = [e[0] - a[0], e[1] - a[1], e[2] - a[2]];
        let nx = u[1] * v[2] - u[2] * v[1], ny = u[2] * v[0] - u[0] * v[2], nz = u[0] * v[1] - u[1] * v[0];
        const nl = Math.hypot(nx, ny, nz) || 1;
        nx /= nl; ny /= nl; nz /= nl;
        // Two-sided: the normal that faces the eye.
        const toEye = [b.eye[0] - a[0], b.eye[1] - a[1], b.eye[2] - a[2]];
        if (nx * toEye[0] + ny * toEye[1] + nz * toEye[2] < 0) { nx = -nx; ny = -ny; nz = -nz; }
        const lambert = Math.max(0, nx * light[0] + ny * light[1] + nz * light[2]);
        const shade = 0.45 + 0.55 * lambert;
        tris.push([(pa[2] + pc[2] + pe[2]) / 3, pa, pc, pe, s.color, shade]);
      }
    }
    tris.sort((x, y) => y[0] - x[0]);
    for (const [, pa, pc, pe, col, shade] of tris) {
      const fill = "rgb(" + Math.round(col[0] * 255 * shade) + "," + Math.round(col[1] * 255 * shade) + "," + Math.round(col[2] * 255 * shade) + ")";
      ctx.fillStyle = fill;
      ctx.strokeStyle = fill;
      ctx.beginPath();
      ctx.moveTo(pa[0], pa[1]);
      ctx.lineTo(pc[0], pc[1]);
      ctx.lineTo(pe[0], pe[1]);
      ctx.closePath();
      ctx.fill();
      ctx.stroke();
    }
    if (framesBox.checked && showRobot) {
      const len = D.axis_length;
      for (const p of poses) {
        const o = project(b, apply(p, 0, 0, 0), w, h);
        if (!o) continue;
        [["#d62728", [len, 0, 0]], ["#2ca02c", [0, len, 0]], ["#1f77b4", [0, 0, len]]].forEach(([c, a]) => {
          const q = project(b, apply(p, a[0], a[1], a[2]), w, h);
          if (!q) return;
          ctx.strokeStyle = c; ctx.lineWidth = 2;
          ctx.beginPath(); ctx.moveTo(o[0], o[1]); ctx.lineTo(q[0], q[1]); ctx.stroke();
        });
      }
      ctx.lineWidth = 1;
    }
    let text = "t = " + D.times[k].toFixed(3) + " s";
    const q = D.q[k];
    for (let j = 0; j < D.joints.length; j++) text += "\n" + D.joints[j] + " = " + q[j].toFixed(4) + " " + D.units[j];
    readout.textContent = text;
  }

  let playing = false, last = null;
  function step(now) {
    if (!playing) return;
    if (last !== null) {
      const t = D.times[k] + (now - last) / 1000;
      if (t >= D.times[n - 1]) { k = n - 1; playing = false; play.textContent = "▶ play"; }
      else k = nearestSample(t);
      slider.value = String(k);
      draw();
    }
    last = now;
    requestAnimationFrame(step);
  }
  play.addEventListener("click", () => {
    playing = !playing;
    play.textContent = playing ? "❚❚ pause" : "▶ play";
    if (playing) { if (k >= n - 1) k = 0; last = null; requestAnimationFrame(step); }
  });
  slider.addEventListener("input", () => { k = parseInt(slider.value, 10); draw(); });
  framesBox.addEventListener("change", draw);
  let drag = null;
  canvas.addEventListener("mousedown", (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 }; });
  window.addEventListener("mouseup", () => { drag = null; });
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  window.addEventListener("mousemove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const b = basis(), s = cam.dist / 600;
      for (let i = 0; i < 3; i++) cam.target[i] += (-dx * b.right[i] + dy * b.up[i]) * s;
    } else {
      cam.az -= dx * 0.01;
      cam.el = Math.max(-1.5, Math.min(1.5, cam.el + dy * 0.01));
    }
    draw();
  });
  canvas.addEventListener("wheel", (e) => { e.preventDefault(); cam.dist *= Math.exp(e.deltaY * 0.001); draw(); }, { passive: false });
  function resize() {
    canvas.width = Math.max(200, canvas.clientWidth);
    canvas.height = Math.max(200, canvas.clientHeight);
    draw();
  }
  window.addEventListener("resize", resize);
  resize();
  document.body.setAttribute("data-drawn", "1");
})();
