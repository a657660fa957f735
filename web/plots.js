// Time plots (uPlot) of the /plot/* channels: one store of samples per plot, sorted by time
// (a replay seek resends samples the page already has: they replace, never duplicate), all
// plots sharing one cursor (uPlot's sync key) and drawing the replay time as a vertical line.
// Clicking a plot asks for a seek to the time under the cursor.

import uPlot from 'uplot';

/// Index of the first element of the sorted array a that is >= x.
export function lowerBound(a, x) {
  let lo = 0, hi = a.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (a[mid] < x) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/// Samples of some fields of a channel's messages, sorted by t (s).
export class TimeSeries {
  constructor(fields) {
    this.fields = fields;
    this.t = [];
    this.columns = fields.map(() => []);
  }

  add(t, msg) {
    const values = this.fields.map((f) => (typeof msg[f] === 'number' ? msg[f] : null));
    const n = this.t.length;
    if (n === 0 || t > this.t[n - 1]) {
      this.t.push(t);
      values.forEach((v, k) => this.columns[k].push(v));
      return;
    }
    const i = lowerBound(this.t, t);
    if (this.t[i] === t) {
      values.forEach((v, k) => { this.columns[k][i] = v; });
    } else {
      this.t.splice(i, 0, t);
      values.forEach((v, k) => this.columns[k].splice(i, 0, v));
    }
  }

  /// The index of the sample nearest t, -1 when empty.
  nearest(t) {
    const n = this.t.length;
    if (n === 0) return -1;
    const i = lowerBound(this.t, t);
    if (i === 0) return 0;
    if (i === n) return n - 1;
    return t - this.t[i - 1] <= this.t[i] - t ? i - 1 : i;
  }

  /// The value of field nearest t (null when empty or missing).
  valueAt(field, t) {
    const i = this.nearest(t);
    const k = this.fields.indexOf(field);
    return i < 0 || k < 0 ? null : this.columns[k][i];
  }
}

const AXIS = {
  stroke: '#8b949e',
  grid: { stroke: 'rgba(240,246,252,0.07)', width: 1 },
  ticks: { stroke: 'rgba(240,246,252,0.15)', width: 1, size: 4 },
  font: '11px system-ui, sans-serif',
  labelFont: '11px system-ui, sans-serif',
};

/// One uPlot chart in a container. spec: { title, yLabel, height, yRange, series: [{ field,
/// label, color, dash, width }] }.
export class Plot {
  constructor(container, spec, { onSeek } = {}) {
    this.spec = spec;
    this.store = new TimeSeries(spec.series.map((s) => s.field));
    this.time = NaN;
    this.duration = NaN;
    this.dirty = false;
    const box = document.createElement('div');
    box.className = 'plot';
    const title = document.createElement('div');
    title.className = 'plot-title';
    title.textContent = spec.title;
    box.appendChild(title);
    container.appendChild(box);
    this.box = box;
    const self = this;
    const opts = {
      width: Math.max(200, container.clientWidth - 8),
      height: spec.height || 150,
      cursor: { sync: { key: 'tandem', setSeries: false }, drag: { x: false, y: false },
                points: { size: 6 } },
      legend: { live: true },
      scales: {
        x: { time: false, range: (u, lo, hi) => (self.duration > 0 ? [0, self.duration] : [lo, hi]) },
        y: spec.yRange ? { range: spec.yRange }
           : spec.yMax ? { range: (u, lo, hi) => [Math.min(0, lo), Math.min(hi, spec.yMax)] } : {},
        y2: {},
      },
      axes: [
        Object.assign({}, AXIS, { label: 'time [s]', size: 34, labelSize: 14 }),
        Object.assign({}, AXIS, { label: spec.yLabel, size: 52, labelSize: 14 }),
      ].concat(spec.y2Label ? [Object.assign({}, AXIS, { label: spec.y2Label, size: 52, labelSize: 14,
                                               scale: 'y2', side: 1, grid: { show: false } })]
                            : []),
      series: [{ label: 't [s]', value: (u, v) => (v == null ? '–' : v.toFixed(2)) }].concat(
        spec.series.map((s) => ({
          label: s.label, stroke: s.color, width: s.width || 1.6, dash: s.dash, spanGaps: false,
          scale: s.scale || 'y',
          points: { show: false },
          value: (u, v) => (v == null ? '–' : v.toFixed(s.digits ?? 3)),
        }))),
      hooks: {
        draw: [(u) => self.#drawTimeCursor(u)],
      },
    };
    this.u = new uPlot(opts, this.#data(), box);
    this.u.over.addEventListener('click', () => {
      const left = this.u.cursor.left;
      if (onSeek && left != null && left >= 0) onSeek(this.u.posToVal(left, 'x'));
    });
    new ResizeObserver(() => {
      const w = Math.max(200, container.clientWidth - 8);
      if (Math.abs(w - this.u.width) > 1) this.u.setSize({ width: w, height: opts.height });
    }).observe(container);
  }

  #data() {
    return [this.store.t].concat(this.store.columns);
  }

  #drawTimeCursor(u) {
    if (!isFinite(this.time)) return;
    const x = u.valToPos(this.time, 'x', true);
    if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) return;
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = '#f778ba';
    ctx.lineWidth = 1.5 * uPlot.pxRatio;
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  }

  add(t, msg) {
    this.store.add(t, msg);
    this.dirty = true;
  }

  setTime(t) {
    if (t !== this.time) {
      this.time = t;
      this.timeMoved = true;
    }
  }

  setDuration(d) {
    this.duration = d;
    this.dirty = true;
  }

  /// Redraws when something changed; called a few times a second, not per message. Without
  /// the mouse over a plot its legend shows the values at the replay time.
  refresh() {
    const changed = this.dirty || this.timeMoved;
    if (this.dirty) {
      this.u.setData(this.#data());
    } else if (this.timeMoved) {
      this.u.redraw(false, false);
    }
    this.dirty = this.timeMoved = false;
    if (changed && !(this.u.cursor.left >= 0) && isFinite(this.time)) {
      const i = this.store.nearest(this.time);
      if (i >= 0) this.u.setLegend({ idx: i }, false);
    }
  }
}

/// The plots the page knows, by channel (docs/live-view.md). Units: SI (m, J, ...).
export const PLOT_SPECS = {
  '/plot/safety': [
    { title: 'Robot–person clearance vs D_s (axis up to 1 m)', yLabel: 'distance [m]', height: 170,
      yMax: 1.0, series: [
      { field: 'clearance_m', label: 'clearance', color: '#58a6ff', width: 2, digits: 4 },
      { field: 'clearance_mujoco_m', label: 'MuJoCo', color: '#a5d6ff', width: 1, dash: [4, 3], digits: 4 },
      { field: 'd_s_m', label: 'D_s', color: '#f85149', width: 1.5, dash: [6, 4] },
    ] },
    { title: 'Path rate', yLabel: 'rate [–]', height: 120, yRange: [0, 1.05], series: [
      { field: 'rate', label: 'rate', color: '#3fb950', width: 1.8 },
    ] },
  ],
  '/plot/interaction': [
    { title: 'Oscillation index ψ vs threshold ε', yLabel: '[–]', height: 140, series: [
      { field: 'psi', label: 'ψ', color: '#d2a8ff', width: 1.8 },
      { field: 'epsilon', label: 'ε', color: '#f85149', width: 1.5, dash: [6, 4] },
    ] },
    { title: 'Energy tank', yLabel: 'energy [J]', height: 130, series: [
      { field: 'tank_j', label: 'tank', color: '#e3b341', width: 1.8 },
      { field: 'tank_min_j', label: 'minimum', color: '#f85149', width: 1.5, dash: [6, 4] },
    ] },
    { title: 'Admittance inertia and stiffness', yLabel: 'M [kg]', y2Label: 'K [N/m]', height: 130,
      series: [
      { field: 'inertia', label: 'M', color: '#79c0ff', width: 1.6 },
      { field: 'stiffness', label: 'K', color: '#ffa657', width: 1.6, scale: 'y2', digits: 1 },
    ] },
  ],
  '/plot/intention': [
    { title: 'Intention decisions: pause commanded (1) or not (0)', yLabel: '[–]', height: 120,
      yRange: [0, 1.02], series: [
      { field: 'pause', label: 'pause', color: '#f85149', width: 1.8 },
      { field: 'probability', label: 'p', color: '#56d4dd', width: 1.8 },
    ] },
  ],
};
