// The event log of /events ({ t, kind, text }): rows sorted by time, each event once (a replay
// seek resends events the page already shows), the newest kept in view while the log is
// scrolled to its end. Clicking a row seeks to its time.

const MAX_ROWS = 1000;

export class EventLog {
  constructor(container, { onSeek } = {}) {
    this.container = container;
    this.onSeek = onSeek;
    this.list = document.createElement('ol');
    this.list.className = 'event-log';
    container.appendChild(this.list);
    this.seen = new Set();
    this.times = [];
    this.count = 0;
  }

  add(t, ev) {
    const key = `${t}|${ev.kind}|${ev.text}`;
    if (this.seen.has(key)) return;
    this.seen.add(key);
    const li = document.createElement('li');
    li.dataset.kind = ev.kind || '';
    const time = document.createElement('span');
    time.className = 'ev-time';
    time.textContent = t.toFixed(3);
    const kind = document.createElement('span');
    kind.className = 'ev-kind';
    kind.textContent = ev.kind || '';
    const text = document.createElement('span');
    text.className = 'ev-text';
    text.textContent = ev.text || '';
    li.append(time, kind, text);
    li.addEventListener('click', () => this.onSeek?.(t));
    const atEnd = this.container.scrollTop + this.container.clientHeight >= this.container.scrollHeight - 4;
    let i = this.times.length;
    while (i > 0 && this.times[i - 1] > t) --i;
    this.list.insertBefore(li, this.list.children[i] || null);
    this.times.splice(i, 0, t);
    ++this.count;
    if (this.past !== undefined) {  // keep setTime's count of past rows
      const future = t > this.time + 1e-9;
      li.classList.toggle('future', future);
      if (!future) ++this.past;
    }
    if (this.times.length > MAX_ROWS) {
      this.list.firstChild.remove();
      this.times.shift();
      if (this.past > 0) --this.past;
    }
    if (atEnd) this.container.scrollTop = this.container.scrollHeight;
  }

  /// Marks the events after t (the replay time) as still to come; touches only the rows whose
  /// state changes.
  setTime(t) {
    let n = 0;  // rows at or before t
    while (n < this.times.length && this.times[n] <= t + 1e-9) ++n;
    const lis = this.list.children;
    const past = this.past ?? 0;
    if (this.past === undefined) for (let i = 0; i < lis.length; ++i) lis[i].classList.toggle('future', i >= n);
    else for (let i = Math.min(n, past); i < Math.max(n, past) && i < lis.length; ++i) lis[i].classList.toggle('future', i >= n);
    this.past = n;
    this.time = t;
  }
}
