// The simulator's stage: the scenario's floor (its arena's walls and boxes, a grid
// in mm), every robot's body with its heading at the playback's time, the path it
// drove, marks where it was bumped, touched something or sent and received a
// message (an arrow from the sender), and the trace listed up to that time. Play,
// pause, step (to the next event), scrub and speed move the time; the event at
// the time is handed to `onEvent` (the page shows its call in the text and on its
// block). Everything drawn comes from colc's simulator (commonlang/studio/simulation.py).
const PALETTE = ['#d9480f', '#1971c2', '#2b8a3e', '#862e9c', '#c2255c', '#5c940d'];
const MARKS = { bump: '#e03131', contact: '#f08c00', send: '#1864ab', receive: '#1864ab' };
const MESSAGE_SHOWN_MS = 800;       // how long a message's arrow stays on the floor

function poseAt(path, t) {
  if (!path.length) return null;
  let lo = 0; let hi = path.length - 1;
  if (t <= path[0][0]) return path[0];
  if (t >= path[hi][0]) return path[hi];
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (path[mid][0] <= t) lo = mid; else hi = mid; }
  const [a, b] = [path[lo], path[hi]];
  const f = b[0] > a[0] ? (t - a[0]) / (b[0] - a[0]) : 0;
  let dh = b[3] - a[3];
  if (dh > 180) dh -= 360; else if (dh < -180) dh += 360;
  return [t, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f, a[3] + dh * f];
}

export class Simulation {
  constructor(elements, onEvent) {
    Object.assign(this, elements);      // canvas, trace, play, step, scrub, time, speed, skipped
    this.onEvent = onEvent || (() => {});
    this.result = null; this.t = 0; this.frames = 0; this.playing = false; this.shown = 0; this.current = -1;
    this.play.onclick = () => (this.playing ? this.pause() : this.resume());
    this.step.onclick = () => this.stepOn();
    this.scrub.oninput = () => { this.pause(); this.seek(Number(this.scrub.value)); };
    this.trace.onclick = (event) => {
      const item = event.target.closest('li');
      if (item) { this.pause(); this.seek(Number(item.dataset.t)); }
    };
    new ResizeObserver(() => this.fit()).observe(this.canvas.parentElement);
    this.fit();
  }

  fit() {
    const box = this.canvas.parentElement.getBoundingClientRect();
    const ratio = window.devicePixelRatio || 1;
    if (box.width < 10 || box.height < 10) return;
    this.canvas.width = Math.round(box.width * ratio);
    this.canvas.height = Math.round(box.height * ratio);
    this.ratio = ratio;
    if (this.result) this.draw(); else this.hint();
  }

  // before the first run: what to do
  hint() {
    const ctx = this.canvas.getContext('2d'); const r = this.ratio || 1;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.fillStyle = '#868e96'; ctx.font = `${15 * r}px sans-serif`; ctx.textAlign = 'center';
    ctx.fillText('Choose a scenario and press ▶ Simulate:', this.canvas.width / 2, this.canvas.height / 2 - 10 * r);
    ctx.fillText('the robots drive here.', this.canvas.width / 2, this.canvas.height / 2 + 12 * r);
  }

  load(result) {
    this.pause();
    this.result = result;
    this.runs = result.runs.map((run, i) => ({ ...run, colour: PALETTE[i % PALETTE.length],
      name: result.fleet ? run.label : run.config }));
    this.events = this.runs.flatMap((run, i) => run.events.map((e) => ({ run: i, label: run.name, t: e[0],
      source: e[1], name: e[2], text: `${e[1]} ${e[2]} ${e[3]}`.trim() }))).sort((a, b) => a.t - b.t);
    this.end = Math.max(1, ...this.runs.map((r) => r.duration_ms));
    // who is not simulated, and what the run says of its scenario (an arena a single
    // run does not simulate, say; the script's own warnings are in the text pane)
    this.skipped.replaceChildren(...(result.skipped || []).map((s) => {
      const item = document.createElement('li');
      item.textContent = `${s.config} (${s.kind}) is not simulated: ${s.reason}`;
      item.dataset.config = s.config;
      return item;
    }), ...(result.warnings || []).filter((w) => w.file).map((w) => {
      const item = document.createElement('li');
      item.className = 'warning';
      item.textContent = `warning: ${w.message}`;
      return item;
    }));
    this.bounds();
    this.scrub.max = String(Math.round(this.end));
    for (const control of [this.play, this.step, this.scrub]) control.disabled = false;
    this.frames = 0;
    // a new run's trace from its start (the last run's lines are not its own)
    this.shown = 0; this.current = -2; this.trace.replaceChildren();
    this.seek(0);
    this.resume();
  }

  // the floor shown: the arena, every path and body, with a margin
  bounds() {
    const xs = [0]; const ys = [0];
    const arena = this.result.arena;
    for (const [x1, y1, x2, y2] of arena ? [...arena.walls, ...arena.boxes] : []) { xs.push(x1, x2); ys.push(y1, y2); }
    for (const run of this.runs) {
      for (const p of run.path) { xs.push(p[1] - run.radius_mm, p[1] + run.radius_mm); ys.push(p[2] - run.radius_mm, p[2] + run.radius_mm); }
    }
    const margin = 60;
    this.box = { x0: Math.min(...xs) - margin, x1: Math.max(...xs) + margin, y0: Math.min(...ys) - margin, y1: Math.max(...ys) + margin };
  }

  resume() {
    if (!this.result) return;
    if (this.t >= this.end) this.seek(0);
    this.playing = true;
    this.play.textContent = '■ Pause';
    document.body.dataset.sim = 'playing';
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const speed = Number(this.speed.value) || 1;
      this.seek(Math.min(this.end, this.t + (now - last) * speed));
      last = now;
      if (this.t < this.end) this.handle = requestAnimationFrame(tick);
      else { this.pause(); document.body.dataset.sim = 'done'; }
    };
    this.handle = requestAnimationFrame(tick);
  }

  pause() {
    this.playing = false;
    cancelAnimationFrame(this.handle);
    this.play.textContent = '▶ Play';
    if (this.result && document.body.dataset.sim === 'playing') document.body.dataset.sim = 'paused';
  }

  stepOn() {
    this.pause();
    const next = this.events.find((e) => e.t > this.t + 1e-6);
    this.seek(next ? next.t : this.end);
  }

  seek(t) {
    this.t = Math.max(0, Math.min(this.end, t));
    this.frames += 1;
    this.scrub.value = String(Math.round(this.t));
    this.time.textContent = `${(this.t / 1000).toFixed(2)} s`;
    this.list();
    this.draw();
    this.canvas.dataset.frames = String(this.frames);
    this.canvas.dataset.t = String(Math.round(this.t));
  }

  // ----- the trace list up to the time, its current line --------------------------------

  list() {
    if (this.shown > 0 && this.events[this.shown - 1].t > this.t) {       // scrubbed back
      this.trace.replaceChildren(); this.shown = 0; this.current = -2;
    }
    const items = [];
    while (this.shown < this.events.length && this.events[this.shown].t <= this.t) {
      const e = this.events[this.shown++];
      const item = document.createElement('li');
      item.textContent = `${e.t.toFixed(1)} ms ${e.label}: ${e.text}`;
      item.dataset.run = String(e.run); item.dataset.t = String(e.t); item.dataset.index = String(this.shown - 1);
      items.push(item);
    }
    if (items.length) this.trace.append(...items);
    this.trace.dataset.count = String(this.shown);
    const current = this.shown - 1;
    if (current !== this.current) {
      this.trace.querySelector('li.current')?.classList.remove('current');
      const item = this.trace.children[current];
      if (item) { item.classList.add('current'); item.scrollIntoView({ block: 'nearest' }); }
      this.current = current;
      this.onEvent(current >= 0 ? this.events[current] : null);
    }
  }

  // ----- drawing ----------------------------------------------------------------------

  scale() {
    const { width, height } = this.canvas; const b = this.box;
    return Math.min(width / (b.x1 - b.x0), height / (b.y1 - b.y0));
  }

  toCanvas(x, y) {
    const s = this.scale(); const b = this.box;
    const { width, height } = this.canvas;
    const ox = (width - (b.x1 - b.x0) * s) / 2; const oy = (height - (b.y1 - b.y0) * s) / 2;
    return [ox + (x - b.x0) * s, height - oy - (y - b.y0) * s];
  }

  draw() {
    if (!this.result) return;
    const ctx = this.canvas.getContext('2d');
    const r = this.ratio || 1;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    const drawn = { walls: 0, boxes: 0, marks: 0, messages: 0, bodies: [] };
    this.grid(ctx, r);
    const arena = this.result.arena;
    if (arena) {
      ctx.strokeStyle = '#343a40'; ctx.lineWidth = 4 * r; ctx.lineCap = 'round';
      for (const [x1, y1, x2, y2] of arena.walls) {
        ctx.beginPath(); ctx.moveTo(...this.toCanvas(x1, y1)); ctx.lineTo(...this.toCanvas(x2, y2)); ctx.stroke(); drawn.walls += 1;
      }
      for (const [x1, y1, x2, y2] of arena.boxes) {
        const [ax, ay] = this.toCanvas(x1, y2); const [bx, by] = this.toCanvas(x2, y1);
        ctx.fillStyle = '#b08968'; ctx.fillRect(ax, ay, bx - ax, by - ay);
        ctx.strokeStyle = '#7f5539'; ctx.lineWidth = 2 * r; ctx.strokeRect(ax, ay, bx - ax, by - ay); drawn.boxes += 1;
      }
    }
    const s = this.scale();
    const poses = this.runs.map((run) => poseAt(run.path, this.t));
    this.runs.forEach((run, i) => {
      const start = run.path[0];
      if (start) {                 // the start pose, dashed
        const [x, y] = this.toCanvas(start[1], start[2]);
        ctx.setLineDash([4 * r, 4 * r]); ctx.strokeStyle = run.colour; ctx.lineWidth = 1 * r;
        ctx.beginPath(); ctx.arc(x, y, Math.max(5 * r, run.radius_mm * s), 0, 2 * Math.PI); ctx.stroke(); ctx.setLineDash([]);
      }
      ctx.strokeStyle = run.colour; ctx.lineWidth = 2 * r; ctx.globalAlpha = 0.6; ctx.beginPath();
      let first = true;
      for (const p of run.path) {
        if (p[0] > this.t) break;
        const [x, y] = this.toCanvas(p[1], p[2]);
        if (first) { ctx.moveTo(x, y); first = false; } else ctx.lineTo(x, y);
      }
      if (poses[i]) ctx.lineTo(...this.toCanvas(poses[i][1], poses[i][2]));
      ctx.stroke(); ctx.globalAlpha = 1;
      for (const [t, mx, my, kind] of run.marks || []) {
        if (t > this.t || kind === 'receive') continue;
        this.mark(ctx, ...this.toCanvas(mx, my), kind, r); drawn.marks += 1;
      }
    });
    drawn.messages = this.messages(ctx, poses, r);
    const labels = [];
    this.runs.forEach((run, i) => {
      const pose = poses[i];
      if (!pose) return;
      const [x, y] = this.toCanvas(pose[1], pose[2]);
      const radius = Math.max(7 * r, run.radius_mm * s);
      const heading = (pose[3] * Math.PI) / 180;
      ctx.fillStyle = run.colour; ctx.globalAlpha = 0.85;
      ctx.beginPath(); ctx.arc(x, y, radius, 0, 2 * Math.PI); ctx.fill(); ctx.globalAlpha = 1;
      ctx.strokeStyle = '#fff'; ctx.lineWidth = 3 * r;
      ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + radius * Math.cos(heading), y - radius * Math.sin(heading)); ctx.stroke();
      drawn.bodies.push({ name: run.name, x: x / r, y: y / r, x_mm: pose[1], y_mm: pose[2], heading: pose[3] });
      labels.push({ text: run.name, x, y: y - radius - 6 * r, colour: run.colour });
    });
    this.labels(ctx, labels, r);
    ctx.fillStyle = '#333'; ctx.font = `${13 * r}px sans-serif`; ctx.textAlign = 'left';
    ctx.fillText(`${(this.t / 1000).toFixed(2)} s`, 8 * r, 18 * r);
    this.drawn = drawn;
    this.canvas.dataset.walls = String(drawn.walls);
    this.canvas.dataset.boxes = String(drawn.boxes);
    this.canvas.dataset.marks = String(drawn.marks);
    this.canvas.dataset.messages = String(drawn.messages);
  }

  grid(ctx, r) {
    const b = this.box;
    const step = (b.x1 - b.x0) > 3000 ? 500 : 100;
    ctx.strokeStyle = '#ecebe0'; ctx.lineWidth = 1 * r;
    for (let x = Math.ceil(b.x0 / step) * step; x <= b.x1; x += step) {
      ctx.beginPath(); ctx.moveTo(...this.toCanvas(x, b.y0)); ctx.lineTo(...this.toCanvas(x, b.y1)); ctx.stroke();
    }
    for (let y = Math.ceil(b.y0 / step) * step; y <= b.y1; y += step) {
      ctx.beginPath(); ctx.moveTo(...this.toCanvas(b.x0, y)); ctx.lineTo(...this.toCanvas(b.x1, y)); ctx.stroke();
    }
    ctx.fillStyle = '#999'; ctx.font = `${11 * r}px sans-serif`; ctx.textAlign = 'right';
    ctx.fillText(`grid ${step} mm`, this.canvas.width - 6 * r, this.canvas.height - 6 * r);
  }

  mark(ctx, x, y, kind, r) {
    ctx.strokeStyle = MARKS[kind] || '#000'; ctx.fillStyle = MARKS[kind] || '#000'; ctx.lineWidth = 2.5 * r;
    const d = 7 * r;
    if (kind === 'bump' || kind === 'contact') {      // a star of lines where it was hit
      for (let k = 0; k < 4; k += 1) {
        const a = (k * Math.PI) / 4;
        ctx.beginPath(); ctx.moveTo(x - d * Math.cos(a), y - d * Math.sin(a)); ctx.lineTo(x + d * Math.cos(a), y + d * Math.sin(a)); ctx.stroke();
      }
    } else {                                          // a message sent: an envelope
      ctx.strokeRect(x - d, y - d * 0.7, 2 * d, 1.4 * d);
      ctx.beginPath(); ctx.moveTo(x - d, y - d * 0.7); ctx.lineTo(x, y); ctx.lineTo(x + d, y - d * 0.7); ctx.stroke();
    }
  }

  // a message received in the last moments: an arrow from its sender, its text on it
  messages(ctx, poses, r) {
    let shown = 0;
    this.runs.forEach((run, i) => {
      for (const [t, , , kind, text] of run.marks || []) {
        if (kind !== 'receive' || t > this.t || t < this.t - MESSAGE_SHOWN_MS) continue;
        const from = text.lastIndexOf(' from ');
        const sender = from >= 0 ? this.runs.findIndex((other) => other.label === text.slice(from + 6)) : -1;
        if (sender < 0 || !poses[sender] || !poses[i]) continue;
        const [ax, ay] = this.toCanvas(poses[sender][1], poses[sender][2]);
        const [bx, by] = this.toCanvas(poses[i][1], poses[i][2]);
        ctx.strokeStyle = MARKS.receive; ctx.lineWidth = 2 * r; ctx.setLineDash([6 * r, 4 * r]);
        ctx.beginPath(); ctx.moveTo(ax, ay); ctx.lineTo(bx, by); ctx.stroke(); ctx.setLineDash([]);
        const a = Math.atan2(by - ay, bx - ax);
        ctx.beginPath(); ctx.moveTo(bx, by);
        ctx.lineTo(bx - 12 * r * Math.cos(a - 0.4), by - 12 * r * Math.sin(a - 0.4));
        ctx.lineTo(bx - 12 * r * Math.cos(a + 0.4), by - 12 * r * Math.sin(a + 0.4)); ctx.closePath();
        ctx.fillStyle = MARKS.receive; ctx.fill();
        const payload = (from >= 0 ? text.slice(0, from) : text).split(' ').slice(1).join(' ');
        ctx.font = `${12 * r}px sans-serif`; ctx.textAlign = 'center';
        ctx.fillText(payload, (ax + bx) / 2, (ay + by) / 2 - 6 * r);
        shown += 1;
      }
    });
    return shown;
  }

  // names above the bodies, on a white ground, moved up where two would overlap
  labels(ctx, labels, r) {
    ctx.font = `bold ${12 * r}px sans-serif`; ctx.textAlign = 'center';
    const placed = [];
    for (const label of labels) {
      const w = ctx.measureText(label.text).width + 8 * r; const h = 16 * r;
      let y = label.y;
      while (placed.some((p) => Math.abs(p.x - label.x) < (p.w + w) / 2 && Math.abs(p.y - y) < h)) y -= h;
      const x = Math.min(Math.max(label.x, w / 2), this.canvas.width - w / 2);
      y = Math.max(y, h);
      placed.push({ x, y, w });
      ctx.fillStyle = 'rgba(255,255,255,0.85)'; ctx.fillRect(x - w / 2, y - h + 3 * r, w, h);
      ctx.fillStyle = label.colour; ctx.fillText(label.text, x, y);
    }
  }
}
