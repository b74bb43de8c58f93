// The handplan viewer's page script (docs/VIEWER.md). It only draws: every
// pose comes from the page's data (handplan-view/1), computed by the host
// from the planner's own geometry. Names from the files are set with
// textContent only. window.handplanView is the hook the browser test drives.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('handplan-view-data').textContent);
  const byId = (id) => document.getElementById(id);
  const setText = (id, text) => { byId(id).textContent = text; };

  // ---- the panels (text only) ----------------------------------------------
  const run = data.run;
  setText('scenario-name', data.scenario.name);
  setText('robot-name', data.robot.name);
  setText('planner', run ? run.planner + (run.mode ? ' (' + run.mode + ', seed ' + run.seed + ')' : '') : 'no result: start and goal');
  setText('dimension', run && run.dimension !== null ? String(run.dimension) : '-');
  setText('status', run ? run.status : '-');
  const validation = data.validation;
  const contact = validation && !validation.valid ? validation : null;
  if (validation) {
    const v = byId('validation');
    if (validation.valid) {
      v.textContent = 'valid (' + validation.samples + ' samples checked)';
    } else {
      v.textContent = 'invalid: ' + validation.reason + ' (segment ' + validation.segment + ', t = ' + validation.t.toFixed(3) + ' s)';
      v.className = 'invalid';
    }
  }
  const listItem = (colour, text) => {
    const li = document.createElement('li');
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = colour;
    li.appendChild(sw);
    li.appendChild(document.createTextNode(text));
    return li;
  };
  const obstacleList = byId('obstacle-list');
  data.obstacles.forEach((o) => obstacleList.appendChild(listItem(o.colour, o.name + ' (' + o.shape.type + ')')));
  const legend = byId('robot-legend');
  legend.appendChild(listItem(data.colours.robot, data.robot.shapes.length + ' collision shapes'));
  legend.appendChild(listItem(data.colours.robot + '55', 'goal (ghost)'));
  if (contact) legend.appendChild(listItem(data.colours.contact, 'first contact'));

  // ---- the scene -------------------------------------------------------------
  const canvas = byId('view');
  const renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f4);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x9a9a9a, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(1, -2, 3);
  scene.add(sun);

  // Capsules and cylinders lie along their z axis (three's along y).
  function geometryOf(shape) {
    let g;
    if (shape.type === 'sphere') {
      g = new THREE.SphereGeometry(shape.radius, 24, 16);
    } else if (shape.type === 'capsule') {
      g = new THREE.CapsuleGeometry(shape.radius, 2 * shape.half_length, 8, 20);
      g.rotateX(Math.PI / 2);
    } else if (shape.type === 'cylinder') {
      g = new THREE.CylinderGeometry(shape.radius, shape.radius, 2 * shape.half_length, 28);
      g.rotateX(Math.PI / 2);
    } else if (shape.type === 'box') {
      const h = shape.half_extents;
      g = new THREE.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]);
    } else {
      // A convex hull: the host's triangles, each with its own normal.
      const pos = [];
      shape.faces.forEach((f) => f.forEach((i) => pos.push(shape.vertices[i][0], shape.vertices[i][1], shape.vertices[i][2])));
      g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
      g.computeVertexNormals();
    }
    return g;
  }
  function meshOf(shape, material) {
    if (shape.type === 'convex' && shape.faces.length === 0) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(shape.vertices.flat(), 3));
      return new THREE.Points(g, new THREE.PointsMaterial({ color: material.color, size: 3, sizeAttenuation: false }));
    }
    return new THREE.Mesh(geometryOf(shape), material);
  }
  function place(object, p, k) {
    object.position.set(p[k], p[k + 1], p[k + 2]);
    object.quaternion.set(p[k + 3], p[k + 4], p[k + 5], p[k + 6]);
  }

  const obstacleMeshes = data.obstacles.map((o) => {
    const m = meshOf(o.shape, new THREE.MeshLambertMaterial({ color: o.colour }));
    place(m, o.pose, 0);
    scene.add(m);
    return m;
  });
  const obstacleMaterials = obstacleMeshes.map((m) => m.material);
  const robotMaterial = new THREE.MeshLambertMaterial({ color: data.colours.robot });
  const contactMaterial = new THREE.MeshLambertMaterial({ color: data.colours.contact });
  const ghostMaterial = new THREE.MeshLambertMaterial({ color: data.colours.robot, transparent: true, opacity: 0.22, depthWrite: false });
  const robotMeshes = data.robot.shapes.map((s) => { const m = meshOf(s.shape, robotMaterial); scene.add(m); return m; });
  // The shapes of the first contact also drawn over everything (no depth
  // test): a finger inside an obstacle stays visible.
  const contactOverlay = new THREE.MeshBasicMaterial({ color: data.colours.contact, depthTest: false, transparent: true, opacity: 0.75 });
  const overlays = robotMeshes.map((m) => { const o = new THREE.Mesh(m.geometry, contactOverlay); o.renderOrder = 10; o.visible = false; scene.add(o); return o; });
  const ghost = new THREE.Group();
  data.robot.shapes.forEach((s, i) => { const m = meshOf(s.shape, ghostMaterial); place(m, data.goal_poses, 7 * i); ghost.add(m); });
  scene.add(ghost);

  // Visual meshes, translucent over the collision shapes, placed by their frames.
  const visual = data.visual;
  const visualMaterial = new THREE.MeshLambertMaterial({ color: 0xb0b0b0, transparent: true, opacity: 0.5, depthWrite: false, side: THREE.DoubleSide });
  const visualGeometries = visual.available ? visual.meshes.map((m) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
    g.setIndex(m.triangles);
    g.computeVertexNormals();
    return g;
  }) : [];
  const visualMeshes = visual.available ? visual.instances.map((inst) => { const m = new THREE.Mesh(visualGeometries[inst.mesh], visualMaterial); m.renderOrder = 5; scene.add(m); return m; }) : [];
  const layerCollision = byId('layer-collision'), layerVisual = byId('layer-visual');
  if (!visual.available) {
    layerVisual.checked = false;
    layerVisual.disabled = true;
    setText('visual-note', visual.reason);
  }
  function applyLayers() {
    robotMeshes.forEach((m) => { m.visible = layerCollision.checked; });
    visualMeshes.forEach((m) => { m.visible = layerVisual.checked; });
  }
  layerCollision.addEventListener('change', () => { applyLayers(); render(); });
  layerVisual.addEventListener('change', () => { applyLayers(); render(); });

  // ---- the camera and its controls (orbit about the target, zoom) ----------
  const cam = data.camera;
  const camera = new THREE.PerspectiveCamera(cam.fov_deg, 1, cam.near, cam.far);
  camera.up.set(cam.up[0], cam.up[1], cam.up[2]);
  const target = new THREE.Vector3(cam.target[0], cam.target[1], cam.target[2]);
  const orbit = { radius: 1, azimuth: 0, elevation: 0 };
  function resetCamera() {
    target.set(cam.target[0], cam.target[1], cam.target[2]);
    const off = new THREE.Vector3(cam.position[0], cam.position[1], cam.position[2]).sub(target);
    orbit.radius = off.length();
    orbit.azimuth = Math.atan2(off.y, off.x);
    orbit.elevation = Math.asin(off.z / orbit.radius);
    applyCamera();
  }
  function applyCamera() {
    const ce = Math.cos(orbit.elevation);
    camera.position.set(target.x + orbit.radius * ce * Math.cos(orbit.azimuth),
                        target.y + orbit.radius * ce * Math.sin(orbit.azimuth),
                        target.z + orbit.radius * Math.sin(orbit.elevation));
    camera.lookAt(target);
    camera.near = Math.max(cam.near * orbit.radius / 10, 1e-4);
    camera.updateProjectionMatrix();
  }
  // Drag: orbit; shift-drag or the right button: pan the target in the view plane.
  let drag = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (drag.pan) {
      const perPixel = 2 * orbit.radius * Math.tan((camera.fov * Math.PI) / 360) / Math.max(canvas.clientHeight, 1);
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
      const up = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
      target.addScaledVector(right, -dx * perPixel).addScaledVector(up, dy * perPixel);
    } else {
      orbit.azimuth -= dx * 0.008;
      orbit.elevation = Math.min(1.55, Math.max(-1.55, orbit.elevation + dy * 0.008));
    }
    drag = { x: e.clientX, y: e.clientY, pan: drag.pan };
    applyCamera();
    render();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.radius *= Math.exp(e.deltaY * 0.001);
    applyCamera();
    render();
  }, { passive: false });
  canvas.addEventListener('dblclick', () => { resetCamera(); render(); });

  // ---- time: frames from the host, interpolated between neighbours ---------
  const frames = data.frames;
  const count = frames.t.length;
  const duration = data.duration;
  const contactFrame = contact ? frames.t.reduce((best, t, k) => (Math.abs(t - contact.t) < Math.abs(frames.t[best] - contact.t) ? k : best), 0) : -1;
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  let time = 0;
  let frameNumber = 0;

  function frameAt(t) {
    let lo = 0, hi = count - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (frames.t[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
  function showTime(t) {
    time = Math.min(Math.max(t, 0), duration);
    const k = frameAt(time);
    const k1 = Math.min(k + 1, count - 1);
    const span = frames.t[k1] - frames.t[k];
    const a = span > 0 ? Math.min(Math.max((time - frames.t[k]) / span, 0), 1) : 0;
    const pa = frames.poses[k], pb = frames.poses[k1];
    robotMeshes.forEach((m, i) => {
      const j = 7 * i;
      m.position.set(pa[j] + a * (pb[j] - pa[j]), pa[j + 1] + a * (pb[j + 1] - pa[j + 1]), pa[j + 2] + a * (pb[j + 2] - pa[j + 2]));
      qa.set(pa[j + 3], pa[j + 4], pa[j + 5], pa[j + 6]);
      qb.set(pb[j + 3], pb[j + 4], pb[j + 5], pb[j + 6]);
      m.quaternion.copy(qa).slerp(qb, a);
    });
    const va = frames.visual_poses[k], vb = frames.visual_poses[k1];
    visualMeshes.forEach((m, i) => {
      const j = 7 * i;
      m.position.set(va[j] + a * (vb[j] - va[j]), va[j + 1] + a * (vb[j + 1] - va[j + 1]), va[j + 2] + a * (vb[j + 2] - va[j + 2]));
      qa.set(va[j + 3], va[j + 4], va[j + 5], va[j + 6]);
      qb.set(vb[j + 3], vb[j + 4], vb[j + 5], vb[j + 6]);
      m.quaternion.copy(qa).slerp(qb, a);
    });
    // Red at the first contact: when the nearest frame is the contact's.
    const nearest = a < 0.5 ? k : k1;
    const atContact = contact && contact.contact && nearest === contactFrame;
    robotMeshes.forEach((m, i) => {
      const red = atContact && (i === contact.contact.a || (contact.contact.kind === 'self' && i === contact.contact.b));
      m.material = red ? contactMaterial : robotMaterial;
      overlays[i].visible = !!red;
      if (red) { overlays[i].position.copy(m.position); overlays[i].quaternion.copy(m.quaternion); }
    });
    obstacleMeshes.forEach((m, i) => {
      m.material = atContact && contact.contact.kind === 'scene' && i === contact.contact.b ? contactMaterial : obstacleMaterials[i];
    });
    const seg = frames.segment[nearest], u = frames.u[nearest];
    const waypoints = data.waypoints.length;
    let where = waypoints === 0 ? 'start (goal as ghost)' : 'waypoint ' + (u < 1e-6 ? seg : u > 1 - 1e-6 ? seg + 1 : seg + ' \u2192 ' + (seg + 1)) + ' of ' + (waypoints - 1);
    if (atContact) where += ', first contact';
    setText('readout', 't = ' + time.toFixed(3) + ' / ' + duration.toFixed(3) + ' s' + (data.timing === 'nominal' ? ' (nominal)' : '') + ', ' + where);
    byId('scrubber').value = String(duration > 0 ? Math.round(1000 * time / duration) : 0);
    render();
  }
  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * renderer.getPixelRatio()) || canvas.height !== Math.round(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
    }
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
  function render() {
    resize();
    renderer.render(scene, camera);
    frameNumber += 1;
    document.body.setAttribute('data-frame-ready', String(frameNumber));
  }
  window.addEventListener('resize', () => render());

  // ---- play, pause, scrubber -------------------------------------------------
  let playing = false, last = 0;
  const playButton = byId('play');
  function tick(now) {
    if (!playing) return;
    time += (now - last) / 1000;
    last = now;
    if (time >= duration) { time = duration; setPlaying(false); }
    showTime(time);
    if (playing) requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on && duration > 0;
    playButton.textContent = playing ? 'Pause' : 'Play';
    if (playing) {
      if (time >= duration) time = 0;
      last = performance.now();
      requestAnimationFrame(tick);
    }
  }
  playButton.addEventListener('click', () => setPlaying(!playing));
  byId('scrubber').addEventListener('input', (e) => { setPlaying(false); showTime(duration * Number(e.target.value) / 1000); });
  if (contact) {
    const b = byId('contact');
    b.hidden = false;
    b.addEventListener('click', () => { setPlaying(false); showTime(contact.t); });
  }
  if (duration === 0) { playButton.disabled = true; byId('scrubber').disabled = true; }

  // The test hook: a fixed camera, a time, a frame counter after each render.
  window.handplanView = {
    data: data,
    setTime: (t) => { setPlaying(false); showTime(t); return frameNumber; },
    resetCamera: () => { resetCamera(); render(); return frameNumber; },
    setGhost: (on) => { ghost.visible = !!on; render(); return frameNumber; },
    setLayers: (layers) => {
      if ('collision' in layers) layerCollision.checked = !!layers.collision;
      if ('visual' in layers) layerVisual.checked = !!layers.visual && visual.available;
      applyLayers();
      render();
      return frameNumber;
    },
    contactTime: contact ? contact.t : null,
    duration: duration,
  };
  applyLayers();
  resetCamera();
  showTime(0);
})();
