// The simulation view: each robot's path (from colc's drive model) drawn on a
// canvas and played back in time, the trace (metamethod calls, inputs, prints)
// listed as the playback reaches each event.
const PALETTE = ['#d9480f', '#1971c2', '#2b8a3e', '#862e9c'];

export class Simulation {
  constructor(canvas, trace) {
    this.canvas = canvas; this.trace = trace; this.frames = 0; this.t = 0; this.result = null; this.shown = 0;
  }

  play(result) {
    cancelAnimationFrame(this.handle);
    this.result = result; this.frames = 0; this.t = 0; this.shown = 0;
    this.trace.replaceChildren();
    this.events = result.runs.flatMap((run, i) => run.events.map((e) => ({ run: i, label: result.fleet ? run.label : run.config, t: e[0], text: `${e[1]} ${e[2]} ${e[3]}`.trim() })))
      .sort((a, b) => a.t - b.t);
    this.end = Math.max(1, ...result.runs.map((r) => r.duration_ms));
    const points = result.runs.flatMap((r) => r.path.map((p) => [p[1], p[2]]));
    const xs = points.map((p) => p[0]).concat([0]); const ys = points.map((p) => p[1]).concat([0]);
    this.box = { x0: Math.min(...xs) - 100, x1: Math.max(...xs) + 100, y0: Math.min(...ys) - 100, y1: Math.max(...ys) + 100 };
    // played at up to 4x so a 10 s run takes a few seconds
    this.speed = Math.max(1, this.end / 3000);
    this.started = performance.now();
    document.body.dataset.sim = 'playing';
    const step = (now) => {
      this.t = Math.min(this.end, (now - this.started) * this.speed);
      this.frames += 1;
      this.draw();
      this.list();
      this.canvas.dataset.frames = String(this.frames);
      this.canvas.dataset.t = String(Math.round(this.t));
      if (this.t < this.end) this.handle = requestAnimationFrame(step);
      else document.body.dataset.sim = 'done';
    };
    this.handle = requestAnimationFrame(step);
  }

  toCanvas([x, y]) {
    const { width, height } = this.canvas; const b = this.box;
    const scale = Math.min(width / (b.x1 - b.x0), height / (b.y1 - b.y0));
    return [(x - b.x0) * scale, height - (y - b.y0) * scale];
  }

  draw() {
    const ctx = this.canvas.getContext('2d');
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.font = '12px sans-serif';
    this.result.runs.forEach((run, i) => {
      const colour = PALETTE[i % PALETTE.length];
      const until = run.path.filter((p) => p[0] <= this.t);
      ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.beginPath();
      until.forEach((p, k) => { const [x, y] = this.toCanvas([p[1], p[2]]); if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
      ctx.stroke();
      const last = until[until.length - 1] || run.path[0];
      if (last) {
        const [x, y] = this.toCanvas([last[1], last[2]]);
        const heading = (last[3] * Math.PI) / 180;
        ctx.fillStyle = colour; ctx.beginPath();
        ctx.moveTo(x + 10 * Math.cos(heading), y - 10 * Math.sin(heading));
        ctx.lineTo(x + 6 * Math.cos(heading + 2.5), y - 6 * Math.sin(heading + 2.5));
        ctx.lineTo(x + 6 * Math.cos(heading - 2.5), y - 6 * Math.sin(heading - 2.5));
        ctx.fill();
        ctx.fillText(run.config, x + 12, y - 12 - 14 * i);
      }
    });
    ctx.fillStyle = '#333';
    ctx.fillText(`${(this.t / 1000).toFixed(2)} s`, 8, 16);
  }

  list() {
    while (this.shown < this.events.length && this.events[this.shown].t <= this.t) {
      const e = this.events[this.shown++];
      const item = document.createElement('li');
      item.textContent = `${e.t.toFixed(1)} ms ${e.label}: ${e.text}`;
      item.dataset.run = String(e.run);
      this.trace.append(item);
    }
    this.trace.dataset.count = String(this.shown);
    this.trace.scrollTop = this.trace.scrollHeight;
  }
}
