// The Gantt chart of /schedule: one row per worker, each task's planned start–end as a bar and
// its predicted end (OE-DTW, docs/live-view.md) as a marker with the overrun or the gain drawn
// beside the bar; the replay time as a vertical line. Canvas 2D; clicking seeks.

const ROW = 26, LEFT = 86, TOP = 8, AXIS_H = 22, PAD_R = 14;

export class Gantt {
  constructor(container, { onSeek } = {}) {
    this.container = container;
    this.canvas = document.createElement('canvas');
    container.appendChild(this.canvas);
    this.tasks = [];
    this.time = NaN;
    this.duration = NaN;
    this.stats = { workers: 0, bars: 0, estimates: 0 };  // what the last draw() drew (test hook)
    this.canvas.addEventListener('click', (e) => {
      if (!onSeek || !this.scale) return;
      const r = this.canvas.getBoundingClientRect();
      const t = this.scale.inv(e.clientX - r.left);
      if (t >= this.scale.t0 && t <= this.scale.t1) onSeek(t);
    });
    new ResizeObserver(() => this.draw()).observe(container);
  }

  /// One /schedule message: { t, tasks: [{ id, worker, start, end, predicted_end }] }.
  set(schedule) {
    this.tasks = schedule.tasks || [];
    this.draw();
  }

  setTime(t) {
    if (t !== this.time) {
      this.time = t;
      this.draw();
    }
  }

  draw() {
    const workers = [];
    for (const k of this.tasks) if (!workers.includes(k.worker)) workers.push(k.worker);
    const w = Math.max(200, this.container.clientWidth);
    const h = TOP + ROW * Math.max(1, workers.length) + AXIS_H;
    const dpr = window.devicePixelRatio || 1;
    if (this.canvas.width !== Math.round(w * dpr) || this.canvas.height !== Math.round(h * dpr)) {
      this.canvas.width = Math.round(w * dpr);  // (re)allocates: only when the size changes
      this.canvas.height = Math.round(h * dpr);
      this.canvas.style.width = w + 'px';
      this.canvas.style.height = h + 'px';
    }
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    ctx.font = '11px system-ui, sans-serif';
    if (this.tasks.length === 0) {
      ctx.fillStyle = '#8b949e';
      ctx.fillText('no schedule yet', LEFT, TOP + 16);
      this.scale = null;
      this.stats = { workers: 0, bars: 0, estimates: 0 };
      return;
    }
    let t0 = Infinity, t1 = -Infinity;
    for (const k of this.tasks) {
      t0 = Math.min(t0, k.start);
      t1 = Math.max(t1, k.end, isFinite(k.predicted_end) ? k.predicted_end : -Infinity);
    }
    if (this.duration > 0) t1 = Math.max(t1, this.duration);
    t0 = Math.min(t0, 0);
    if (!(t1 > t0)) t1 = t0 + 1;
    const x = (t) => LEFT + ((t - t0) / (t1 - t0)) * (w - LEFT - PAD_R);
    this.scale = { t0, t1, inv: (px) => t0 + ((px - LEFT) / (w - LEFT - PAD_R)) * (t1 - t0) };

    // Rows and worker names.
    workers.forEach((name, i) => {
      const y = TOP + i * ROW;
      ctx.fillStyle = i % 2 ? 'rgba(240,246,252,0.03)' : 'rgba(240,246,252,0.06)';
      ctx.fillRect(LEFT, y, w - LEFT - PAD_R, ROW);
      ctx.fillStyle = '#c9d1d9';
      ctx.textAlign = 'right';
      ctx.fillText(String(name), LEFT - 8, y + ROW / 2 + 4);
    });
    ctx.textAlign = 'left';
    this.stats = { workers: workers.length, bars: this.tasks.length,
                   estimates: this.tasks.filter((k) => isFinite(k.predicted_end)).length };
    const hues = ['#58a6ff', '#3fb950', '#d2a8ff', '#e3b341', '#56d4dd', '#ffa657'];
    for (const k of this.tasks) {
      const row = workers.indexOf(k.worker);
      const y = TOP + row * ROW + 4, bh = ROW - 8;
      const color = hues[row % hues.length];
      const xs = x(k.start), xe = x(k.end);
      ctx.fillStyle = color + '55';
      ctx.strokeStyle = color;
      ctx.lineWidth = 1;
      ctx.fillRect(xs, y, Math.max(1, xe - xs), bh);
      ctx.strokeRect(xs + 0.5, y + 0.5, Math.max(1, xe - xs) - 1, bh - 1);
      if (isFinite(k.predicted_end)) {
        const xp = x(k.predicted_end);
        const late = k.predicted_end > k.end;
        ctx.fillStyle = late ? 'rgba(248,81,73,0.45)' : 'rgba(63,185,80,0.45)';
        ctx.fillRect(Math.min(xe, xp), y + bh / 2 - 2, Math.abs(xp - xe), 4);
        ctx.fillStyle = late ? '#f85149' : '#3fb950';
        ctx.beginPath();
        ctx.moveTo(xp, y - 1);
        ctx.lineTo(xp + 4, y + bh / 2);
        ctx.lineTo(xp, y + bh + 1);
        ctx.lineTo(xp - 4, y + bh / 2);
        ctx.closePath();
        ctx.fill();
      }
      if (xe - xs > 24) {
        ctx.fillStyle = '#f0f6fc';
        ctx.save();
        ctx.beginPath();
        ctx.rect(xs, y, xe - xs, bh);
        ctx.clip();
        ctx.fillText(String(k.id), xs + 4, y + bh / 2 + 4);
        ctx.restore();
      }
    }

    // Time axis.
    const yAxis = TOP + ROW * workers.length;
    ctx.strokeStyle = 'rgba(240,246,252,0.2)';
    ctx.beginPath();
    ctx.moveTo(LEFT, yAxis + 0.5);
    ctx.lineTo(w - PAD_R, yAxis + 0.5);
    ctx.stroke();
    const step = niceStep((t1 - t0) / 6);
    ctx.fillStyle = '#8b949e';
    ctx.textAlign = 'center';
    for (let t = Math.ceil(t0 / step) * step; t <= t1 + 1e-9; t += step) {
      ctx.fillRect(x(t), yAxis, 1, 4);
      ctx.fillText(String(+t.toFixed(6)), x(t), yAxis + 15);
    }
    ctx.textAlign = 'right';
    ctx.fillText('time [s]', LEFT - 8, yAxis + 15);
    ctx.textAlign = 'left';

    if (isFinite(this.time) && this.time >= t0 && this.time <= t1) {
      ctx.strokeStyle = '#f778ba';
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(x(this.time), TOP);
      ctx.lineTo(x(this.time), yAxis);
      ctx.stroke();
    }
  }
}

function niceStep(raw) {
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}
