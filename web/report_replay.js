// report.html's 3D replay, offline (file://): plays the frames of replay/data.js
// (window.TANDEM_REPLAY, written by tandem from the run's /capsules, app/offline_replay.hpp)
// in the page's own 3D view (scene3d.js) at the run's pace, with play/pause and a time slider.
// A classic script: THREE (with THREE.OrbitControls) comes from replay/three.js.
(function () {
  'use strict';
  const data = window.TANDEM_REPLAY;
  const root = document.getElementById('tandem-replay');
  if (!data || !root || !data.frames.length) return;
  const view = globalThis.TandemScene3D.create(THREE, THREE.OrbitControls,
                                               root.querySelector('.replay-view'));
  const play = root.querySelector('.replay-play');
  const seek = root.querySelector('.replay-seek');
  const clock = root.querySelector('.replay-time');
  const frames = data.frames;
  const t0 = frames[0][0], t1 = frames[frames.length - 1][0];
  seek.max = String(frames.length - 1);

  const point = (a, i) => [a[i], a[i + 1], a[i + 2]];
  function capsules(flat, names, valid) {
    const out = [];
    for (let i = 0, k = 0; i + 6 < flat.length; i += 7, ++k)
      out.push({ name: names[k], a: point(flat, i), b: point(flat, i + 3), radius: flat[i + 6],
                 valid: valid ? valid[k] !== 0 : true });
    return out;
  }
  // A compact frame back to the /capsules message the view draws (docs/live-view.md).
  function decode(f) {
    let v = 0;
    const people = f[2].map((flat, p) => {
      const names = data.people[p] || [];
      const valid = f[3].slice(v, v + flat.length / 7);
      v += flat.length / 7;
      return capsules(flat, names, valid);
    });
    const c = f[4];
    const closest = c.length === 7 ? { robot: point(c, 0), person: point(c, 3), distance: c[6] } : null;
    return { t: f[0], robot: capsules(f[1], data.robot, null), people, closest, d_s: data.d_s };
  }

  let index = 0, playing = true, last = performance.now(), time = t0, rendered = 0;
  function show(i) {
    index = Math.max(0, Math.min(frames.length - 1, i));
    const frame = decode(frames[index]);
    view.update(frame);
    seek.value = String(index);
    const d = frame.closest ? ` · clearance ${(1e3 * frame.closest.distance).toFixed(1)} mm` : '';
    clock.textContent = `t = ${frame.t.toFixed(2)} / ${t1.toFixed(2)} s${d}`;
  }
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? 'Pause' : 'Play';
    if (playing && index === frames.length - 1) time = t0;
  });
  seek.addEventListener('input', () => {
    show(+seek.value);
    time = frames[index][0];
  });

  // Test hook (web/test/report_replay.test.cjs).
  window.__tandemReplay = {
    get frames() { return rendered; },
    get index() { return index; },
    get count() { return frames.length; },
    get robotCapsules() { return view.stats.robotCapsules; },
    get personCapsules() { return view.stats.personCapsules; },
  };

  function tick(now) {
    if (playing) {
      time += (now - last) / 1e3;
      if (time > t1) time = t0;  // loop
      let i = index;
      while (i + 1 < frames.length && frames[i + 1][0] <= time) ++i;
      if (frames[i][0] > time) i = 0;
      if (i !== index || rendered === 0) show(i);
    }
    last = now;
    if (view.render()) ++rendered;
    requestAnimationFrame(tick);
  }
  show(0);
  requestAnimationFrame(tick);
})();
