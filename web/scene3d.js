// The 3D view of the cell: robot link capsules, person capsules coloured by their clearance to
// the robot, the closest segment with its distance, and the nominal and executed tip paths.
// A classic script (no import/export) so that the page (ES modules, three.js from /vendor) and
// report.html's offline replay (file://, where module imports are blocked) share it: it takes
// THREE and OrbitControls as arguments and sets globalThis.TandemScene3D.
// Frames: REP-103, world z up, metres (docs/live-view.md).
(function (root) {
  'use strict';

  const COLORS = {
    background: 0x11151c,
    robot: 0xa9b8cc,
    red: 0xf85149,
    amber: 0xe3b341,
    green: 0x3fb950,
    invalid: 0x6e7681,
    closest: 0xffffff,
    nominal: 0x8b949e,
    executed: 0x58a6ff,
  };

  function clamp01(x) {
    return x < 0 ? 0 : x > 1 ? 1 : x;
  }

  // Closest distance between segments p0-p1 and q0-q1 (arrays [x,y,z]); Ericson, Real-Time
  // Collision Detection, 5.1.9.
  function segmentDistance(p0, p1, q0, q1) {
    const d1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
    const d2 = [q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]];
    const r = [p0[0] - q0[0], p0[1] - q0[1], p0[2] - q0[2]];
    const dot = (u, v) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    const a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
    let s = 0, t = 0;
    if (a <= 1e-12 && e <= 1e-12) {
      s = t = 0;
    } else if (a <= 1e-12) {
      t = clamp01(f / e);
    } else {
      const c = dot(d1, r);
      if (e <= 1e-12) {
        s = clamp01(-c / a);
      } else {
        const b = dot(d1, d2), denom = a * e - b * b;
        s = denom > 1e-12 ? clamp01((b * f - c * e) / denom) : 0;
        t = (b * s + f) / e;
        if (t < 0) { t = 0; s = clamp01(-c / a); } else if (t > 1) { t = 1; s = clamp01((b - c) / a); }
      }
    }
    const x = r[0] + d1[0] * s - d2[0] * t, y = r[1] + d1[1] * s - d2[1] * t,
          z = r[2] + d1[2] * s - d2[2] * t;
    return Math.sqrt(x * x + y * y + z * z);
  }

  // WebGL in software (SwiftShader: headless Chromium, no GPU) draws each pixel on the CPU:
  // there the view drops antialiasing and the device pixel ratio.
  function softwareGl() {
    try {
      const gl = document.createElement('canvas').getContext('webgl2');
      const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
      const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
      gl?.getExtension('WEBGL_lose_context')?.loseContext();
      return /swiftshader|llvmpipe|software/i.test(name);
    } catch (e) {
      return false;
    }
  }

  function create(THREE, OrbitControls, container, options) {
    const opts = Object.assign({ labels: true }, options || {});
    const software = softwareGl();
    const renderer = new THREE.WebGLRenderer({ antialias: !software });
    // Dynamic resolution: while frames come back to back (a replay at 50 Hz) slower than
    // 36/s, the drawing buffer shrinks (down to half the CSS size); it grows back when there is
    // time. What a software renderer costs goes with the pixels.
    const fullRatio = software ? 1 : Math.min(root.devicePixelRatio || 1, 2);
    let ratio = fullRatio, interval = 0, lastDraw = 0, drewLastTick = false, lastAdapt = 0;
    renderer.setPixelRatio(ratio);
    renderer.outputColorSpace = THREE.SRGBColorSpace;
    container.appendChild(renderer.domElement);

    const scene = new THREE.Scene();
    scene.background = new THREE.Color(COLORS.background);
    const camera = new THREE.PerspectiveCamera(42, 1, 0.02, 50);
    camera.up.set(0, 0, 1);
    camera.position.set(2.4, -2.2, 1.7);
    const controls = new OrbitControls(camera, renderer.domElement);
    controls.target.set(0.3, 0, 0.5);
    controls.enableDamping = true;
    controls.dampingFactor = 0.12;
    let needsRender = true;
    controls.addEventListener('change', () => { needsRender = true; });
    controls.update();

    scene.add(new THREE.HemisphereLight(0xdfe8f5, 0x2a2f38, 2.2));
    const key = new THREE.DirectionalLight(0xffffff, 1.6);
    key.position.set(2, -3, 5);
    scene.add(key);
    const rim = new THREE.DirectionalLight(0x9fb8ff, 0.5);
    rim.position.set(-3, 2, 2);
    scene.add(rim);

    // Floor: a 4 m x 4 m grid (10 cm cells) parallel to the world xy plane, at the people's feet
    // once they are seen, and the world axes (x red, y green, z blue, 0.3 m). No floor plane: a
    // software renderer pays for every pixel filled.
    const grid = new THREE.GridHelper(4, 40, 0x3d4654, 0x232a33);
    grid.rotation.x = Math.PI / 2;
    scene.add(grid);
    scene.add(new THREE.AxesHelper(0.3));

    // Capsules are instances (a few draw calls for all of them, which is what a software
    // renderer pays for): per body, one instanced open cylinder and one instanced sphere (two
    // per capsule), unit geometries scaled by the instance matrix.
    const sphereGeo = new THREE.SphereGeometry(1, 16, 10);
    // Turned so its end rings meet the spheres' equators vertex on vertex (no seam): a sphere's
    // vertex at longitude u sits where the cylinder's sits at u - 90 degrees.
    const cylinderGeo = new THREE.CylinderGeometry(1, 1, 1, 16, 1, true).rotateY(-Math.PI / 2);
    const yAxis = new THREE.Vector3(0, 1, 0);
    const va = new THREE.Vector3(), vb = new THREE.Vector3(), dir = new THREE.Vector3();
    const mid = new THREE.Vector3(), scale = new THREE.Vector3(), quat = new THREE.Quaternion();
    const m4 = new THREE.Matrix4(), color = new THREE.Color();

    function material(opacity) {
      return new THREE.MeshPhongMaterial({
        color: 0xffffff, shininess: 38, specular: 0x333333, transparent: opacity < 1, opacity,
        depthWrite: opacity >= 1,
      });
    }

    function makeBody(capacity, opacity, hex) {
      const mat = material(opacity);
      const body = { capacity, mat, count: 0, hex };
      body.cyl = new THREE.InstancedMesh(cylinderGeo, mat, capacity);
      body.sph = new THREE.InstancedMesh(sphereGeo, mat, 2 * capacity);
      for (const m of [body.cyl, body.sph]) {
        m.count = 0;
        m.frustumCulled = false;  // the instances move; the unit geometry's bounds do not
        scene.add(m);
      }
      return body;
    }
    // Makes room for n capsules (a new, larger pair of instanced meshes when needed).
    function reserve(body, n) {
      if (n <= body.capacity) return body;
      scene.remove(body.cyl, body.sph);
      body.cyl.dispose();
      body.sph.dispose();
      return makeBody(Math.max(n, 2 * body.capacity), body.mat.opacity, body.hex);
    }
    function setCapsule(body, i, a, b, r, hex) {
      va.set(a[0], a[1], a[2]);
      vb.set(b[0], b[1], b[2]);
      dir.subVectors(vb, va);
      const len = dir.length();
      mid.addVectors(va, vb).multiplyScalar(0.5);
      if (len > 1e-9) quat.setFromUnitVectors(yAxis, dir.multiplyScalar(1 / len));
      else quat.identity();
      body.cyl.setMatrixAt(i, m4.compose(mid, quat, scale.set(r, Math.max(len, 1e-6), r)));
      scale.setScalar(r);
      body.sph.setMatrixAt(2 * i, m4.compose(va, quat, scale));  // poles on the capsule's axis
      body.sph.setMatrixAt(2 * i + 1, m4.compose(vb, quat, scale));
      color.setHex(hex);
      body.cyl.setColorAt(i, color);
      body.sph.setColorAt(2 * i, color);
      body.sph.setColorAt(2 * i + 1, color);
    }
    function finish(body, n) {
      body.count = n;
      body.cyl.count = n;
      body.sph.count = 2 * n;
      for (const m of [body.cyl, body.sph]) {
        m.instanceMatrix.needsUpdate = true;
        if (m.instanceColor) m.instanceColor.needsUpdate = true;
      }
    }

    let robotBody = makeBody(16, 1, COLORS.robot);
    let personBody = makeBody(24, 1, COLORS.green);

    // The closest segment: a thin cylinder (WebGL lines are 1 px wide).
    const closestMat = new THREE.MeshBasicMaterial({ color: COLORS.closest });
    const closest = new THREE.Mesh(cylinderGeo, closestMat);
    closest.visible = false;
    scene.add(closest);
    function placeSegment(mesh, a, b, r) {
      va.set(a[0], a[1], a[2]);
      vb.set(b[0], b[1], b[2]);
      dir.subVectors(vb, va);
      const len = dir.length();
      mesh.position.addVectors(va, vb).multiplyScalar(0.5);
      if (len > 1e-9) mesh.quaternion.setFromUnitVectors(yAxis, dir.multiplyScalar(1 / len));
      mesh.scale.set(r, Math.max(len, 1e-6), r);
      mesh.visible = true;
    }

    // Tip paths: nominal dashed grey, executed solid blue.
    function makeLine(color, dashed) {
      const m = dashed ? new THREE.LineDashedMaterial({ color, dashSize: 0.02, gapSize: 0.015 })
                       : new THREE.LineBasicMaterial({ color });
      const line = new THREE.Line(new THREE.BufferGeometry(), m);
      line.userData.dashed = dashed;
      scene.add(line);
      return line;
    }
    const nominalLine = makeLine(COLORS.nominal, true);
    const executedLine = makeLine(COLORS.executed, false);
    function setLine(line, points) {
      const flat = new Float32Array(points.length * 3);
      points.forEach((p, i) => flat.set(p, 3 * i));
      line.geometry.dispose();
      line.geometry = new THREE.BufferGeometry();
      line.geometry.setAttribute('position', new THREE.BufferAttribute(flat, 3));
      if (line.userData.dashed) line.computeLineDistances();
    }

    let label = null;
    if (opts.labels) {
      label = document.createElement('div');
      label.className = 'tandem-distance-label';
      label.style.cssText = 'position:absolute;pointer-events:none;transform:translate(-50%,-130%);' +
        'font:600 12px/1.2 ui-monospace,monospace;color:#fff;background:rgba(13,17,23,.82);' +
        'border:1px solid rgba(255,255,255,.25);border-radius:4px;padding:2px 6px;display:none;';
      if (getComputedStyle(container).position === 'static') container.style.position = 'relative';
      container.appendChild(label);
    }
    const labelPos = new THREE.Vector3();

    const stats = { robotCapsules: 0, personCapsules: 0, clearance: NaN, time: NaN, pixelRatio: 1 };
    let framed = false, floored = false;

    // Puts the camera so the first frame's capsules fill the view.
    function frameView(points) {
      const box = new THREE.Box3();
      points.forEach((p) => box.expandByPoint(new THREE.Vector3(p[0], p[1], p[2])));
      if (box.isEmpty()) return;
      const c = box.getCenter(new THREE.Vector3());
      const size = box.getSize(new THREE.Vector3()).length();
      controls.target.copy(c);
      // From the front right, far enough to see the robot's reach and a person beside it.
      const offset = new THREE.Vector3(1.0, -1.15, 0.62).normalize().multiplyScalar(Math.max(3.2, 3 * size));
      camera.position.copy(c).add(offset);
      controls.update();
    }

    function colorFor(d, ds) {
      if (!(ds > 0)) return COLORS.green;
      return d < ds ? COLORS.red : d < 2 * ds ? COLORS.amber : COLORS.green;
    }

    /// One /capsules message (docs/live-view.md).
    function update(frame) {
      const robot = frame.robot || [];
      const people = frame.people || [];
      robotBody = reserve(robotBody, robot.length);
      robot.forEach((c, i) => setCapsule(robotBody, i, c.a, c.b, c.radius, COLORS.robot));
      finish(robotBody, robot.length);
      let n = 0;
      for (const person of people) n += person.length;
      personBody = reserve(personBody, n);
      let i = 0;
      for (const person of people)
        for (const c of person) {
          let hex = COLORS.invalid;
          if (c.valid !== false) {
            let d = Infinity;
            for (const rc of robot)
              d = Math.min(d, segmentDistance(rc.a, rc.b, c.a, c.b) - rc.radius - c.radius);
            hex = colorFor(d, frame.d_s);
          }
          setCapsule(personBody, i++, c.a, c.b, c.radius, hex);
        }
      finish(personBody, n);
      const cl = frame.closest;
      if (cl && cl.robot && cl.person && isFinite(cl.distance)) {
        placeSegment(closest, cl.robot, cl.person, 0.004);
        closestMat.color.setHex(cl.distance < frame.d_s ? COLORS.red : COLORS.closest);
        labelPos.set((cl.robot[0] + cl.person[0]) / 2, (cl.robot[1] + cl.person[1]) / 2,
                     (cl.robot[2] + cl.person[2]) / 2);
        if (label) label.textContent = (1e3 * cl.distance).toFixed(1) + ' mm';
        stats.clearance = cl.distance;
      } else {
        closest.visible = false;
        stats.clearance = NaN;
      }
      stats.robotCapsules = robot.length;
      stats.personCapsules = n;
      stats.time = frame.t;
      if (!floored && n > 0) {
        // The floor under the people's feet (the world frame is the robot's base, which may
        // stand on a table).
        let z = 0;
        people.forEach((p) => p.forEach((c) => { z = Math.min(z, c.a[2] - c.radius, c.b[2] - c.radius); }));
        grid.position.z = z;
        floored = true;
      }
      if (!framed && robot.length > 0) {  // on the robot: a person may start metres away
        const pts = [];
        robot.forEach((c) => pts.push(c.a, c.b));
        frameView(pts);
        framed = true;
      }
      needsRender = true;
    }

    /// Tip paths as arrays of [x,y,z]; either may be omitted.
    function setPaths(paths) {
      if (paths.nominal) setLine(nominalLine, paths.nominal);
      if (paths.executed) setLine(executedLine, paths.executed);
      needsRender = true;
    }

    function resize() {
      const w = container.clientWidth, h = container.clientHeight;
      if (w === 0 || h === 0) return;
      renderer.setSize(w, h, false);
      stats.pixelRatio = ratio;
      renderer.domElement.style.width = '100%';
      renderer.domElement.style.height = '100%';
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      needsRender = true;
    }

    /// Draws the view if anything changed (a frame, the camera, the size); true if it drew.
    function adapt(now) {
      if (drewLastTick) interval = interval ? 0.9 * interval + 0.1 * (now - lastDraw) : now - lastDraw;
      lastDraw = now;
      if (!drewLastTick || now - lastAdapt < 500) return;
      let next = ratio;
      if (interval > 1e3 / 36) next = Math.max(0.5 * fullRatio, ratio * 0.85);
      else if (interval < 1e3 / 52) next = Math.min(fullRatio, ratio * 1.1);
      if (Math.abs(next - ratio) > 1e-3) {
        ratio = next;
        lastAdapt = now;
        renderer.setPixelRatio(ratio);
        resize();
      }
    }

    function render() {
      controls.update();  // damping: emits 'change' while the camera still moves
      if (!needsRender) {
        drewLastTick = false;
        // Idle (paused, or between frames of a slow stream): draw once more at full resolution.
        if (ratio < fullRatio && performance.now() - lastDraw > 400) {
          ratio = fullRatio;
          renderer.setPixelRatio(ratio);
          resize();
        }
        return false;
      }
      needsRender = false;
      adapt(performance.now());
      drewLastTick = true;
      renderer.render(scene, camera);
      if (label) {
        if (closest.visible) {
          const p = labelPos.clone().project(camera);
          label.style.left = ((p.x + 1) / 2) * container.clientWidth + 'px';
          label.style.top = ((1 - p.y) / 2) * container.clientHeight + 'px';
          label.style.display = p.z < 1 ? 'block' : 'none';
        } else {
          label.style.display = 'none';
        }
      }
      return true;
    }

    resize();
    if (root.ResizeObserver) new root.ResizeObserver(resize).observe(container);
    return { update, setPaths, render, resize, stats, software, colors: COLORS };
  }

  root.TandemScene3D = { create, segmentDistance, COLORS };
})(globalThis);
