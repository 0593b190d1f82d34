// gaitswarm view: draws the frames gaitswarm-view sends over /ws (view/frames.hpp) with Three.js
// (the THREE global of Debian's libjs-three). World frame as on the wire: metres, +x towards the
// right team's goal, +z up. window.gsView tells a test what the page has drawn.
"use strict";

(function () {
  const stage = document.getElementById("stage");
  const labelsEl = document.getElementById("labels");
  const banner = document.getElementById("banner");
  const followSel = document.getElementById("follow");
  const pauseBtn = document.getElementById("pause");

  const state = {
    webgl: false, error: "", frames: { hello: 0, status: 0, scene: 0, run: 0, own: 0, compare: 0, log: 0 }, seq: 0,
    robots: 0, bodies: 0, rendered: 0, rows: 0, link: "connecting", paused: false, mode: "sim",
    game_time: null, sim_time: null, torso: null, trail: 0, planned: 0, footprints: 0, camera: null,
    own: null,
  };
  window.gsView = {
    state: () => JSON.parse(JSON.stringify(state)),
    compare: () => (window.gsCompare ? window.gsCompare.state() : null),
  };
  window.gsFormat = fmt;  // the page's number format, for compare.js too
  window.addEventListener("error", ev => { state.error = String(ev.message); });
  let dirty = true;  // whether the next animation frame must render

  // ---- renderer, camera, controls ------------------------------------------------------------
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    state.webgl = true;
  } catch (e) {
    state.error = "WebGL is not available: " + e.message;
    showBanner(state.error);
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0x2a3a48);
  stage.insertBefore(renderer.domElement, labelsEl);

  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 500);
  camera.up.set(0, 0, 1);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.maxPolarAngle = Math.PI / 2 - 0.02;
  controls.addEventListener("change", () => { dirty = true; });
  // the first camera: ?camera=x,y,z&target=x,y,z (m) when given, else the whole field from the side
  const params = new URLSearchParams(location.search);
  function triple(name, fallback) {
    const v = (params.get(name) || "").split(",").map(Number);
    return v.length === 3 && v.every(isFinite) ? v : fallback;
  }
  function home() {
    camera.position.set(...triple("camera", [0, -21, 13]));
    controls.target.set(...triple("target", [0, 0, 0]));
    controls.update();
  }
  home();
  document.getElementById("home").onclick = () => { followSel.value = ""; wantFollow = ""; home(); };

  scene.add(new THREE.HemisphereLight(0xeef4ff, 0x304020, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.7);
  sun.position.set(-8, -12, 20);
  scene.add(sun);

  function resize() {
    const w = stage.clientWidth, h = stage.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    dirty = true;
  }
  window.addEventListener("resize", resize);
  resize();

  // ---- the field: grass, lines, goals --------------------------------------------------------
  let fieldGroup = null, fieldKey = "";
  const white = new THREE.MeshBasicMaterial({ color: 0xf4f4f4 });
  function strip(group, x0, y0, x1, y1, w) {
    const len = Math.hypot(x1 - x0, y1 - y0);
    const m = new THREE.Mesh(new THREE.PlaneBufferGeometry(len, w), white);
    m.position.set((x0 + x1) / 2, (y0 + y1) / 2, 0.003);
    m.rotation.z = Math.atan2(y1 - y0, x1 - x0);
    group.add(m);
  }
  function goal(group, f, side) {
    const sx = side < 0 ? -1 : 1, x = sx * f.length / 2, hw = f.goal_width / 2, r = 0.05;
    const mat = new THREE.MeshLambertMaterial({ color: side < 0 ? 0xf2d22e : 0x4fb3ff });
    const post = new THREE.CylinderBufferGeometry(r, r, f.goal_height, 12);
    post.rotateX(Math.PI / 2);
    for (const y of [-hw, hw]) {
      const p = new THREE.Mesh(post, mat);
      p.position.set(x, y, f.goal_height / 2);
      group.add(p);
    }
    const bar = new THREE.Mesh(new THREE.CylinderBufferGeometry(r, r, f.goal_width + 2 * r, 12), mat);
    bar.position.set(x, 0, f.goal_height);
    group.add(bar);
    // the net box behind the line
    const net = new THREE.Mesh(new THREE.BoxBufferGeometry(f.goal_depth, f.goal_width, f.goal_height),
      new THREE.MeshLambertMaterial({ color: 0xdddddd, transparent: true, opacity: 0.25 }));
    net.position.set(x + sx * f.goal_depth / 2, 0, f.goal_height / 2);
    group.add(net);
  }
  function buildField(f) {
    const key = JSON.stringify(f);
    if (key === fieldKey) return;
    fieldKey = key;
    if (fieldGroup) scene.remove(fieldGroup);
    fieldGroup = new THREE.Group();
    const L = f.length, W = f.width, lw = 0.05;
    const surround = new THREE.Mesh(new THREE.PlaneBufferGeometry(L + 6, W + 6),
      new THREE.MeshLambertMaterial({ color: 0x2e6b35 }));
    surround.position.z = -0.002;
    fieldGroup.add(surround);
    const grass = new THREE.Mesh(new THREE.PlaneBufferGeometry(L, W), new THREE.MeshLambertMaterial({ color: 0x3f9a47 }));
    fieldGroup.add(grass);
    // border, halfway line, centre circle and penalty areas (rcssserver3d 0.7.3: circle radius 2 m, areas 1.8 m x
    // 6 m: soccer.rsg adds the goal width 2.1 m to PenaltyWidth 3.9 m)
    strip(fieldGroup, -L / 2, -W / 2, L / 2, -W / 2, lw);
    strip(fieldGroup, -L / 2, W / 2, L / 2, W / 2, lw);
    strip(fieldGroup, -L / 2, -W / 2, -L / 2, W / 2, lw);
    strip(fieldGroup, L / 2, -W / 2, L / 2, W / 2, lw);
    strip(fieldGroup, 0, -W / 2, 0, W / 2, lw);
    const ring = new THREE.Mesh(new THREE.RingBufferGeometry(2 - lw / 2, 2 + lw / 2, 72), white);
    ring.position.z = 0.003;
    fieldGroup.add(ring);
    for (const s of [-1, 1]) {
      const x = s * L / 2, xi = s * (L / 2 - 1.8), hy = (3.9 + 2.1) / 2;
      strip(fieldGroup, x, -hy, xi, -hy, lw);
      strip(fieldGroup, x, hy, xi, hy, lw);
      strip(fieldGroup, xi, -hy, xi, hy, lw);
      goal(fieldGroup, f, s);
    }
    scene.add(fieldGroup);
  }

  // ---- robots and ball -----------------------------------------------------------------------
  let models = {};
  const robots = new Map();  // key -> {group, bodies: Map(name -> mesh), label, data}
  const teamMat = {
    left: new THREE.MeshLambertMaterial({ color: 0x3d7eff }),
    right: new THREE.MeshLambertMaterial({ color: 0xff4d3d }),
    "": new THREE.MeshLambertMaterial({ color: 0x9a9a9a }),
  };
  const bodyMat = new THREE.MeshLambertMaterial({ color: 0xe9e9e4 });
  const darkMat = new THREE.MeshLambertMaterial({ color: 0x55595c });
  const ball = new THREE.Mesh(new THREE.SphereBufferGeometry(1, 20, 14), new THREE.MeshLambertMaterial({ color: 0xff8a1e }));
  ball.visible = false;
  scene.add(ball);

  function bodyMesh(type, name, side) {
    const shape = (models[type] || models["0"] || {})[name];
    const mat = name === "torso" ? teamMat[side] || teamMat[""] : /foot|toe/.test(name) ? darkMat : bodyMat;
    if (!shape) return new THREE.Mesh(new THREE.BoxBufferGeometry(0.05, 0.05, 0.05), mat);
    if (shape.shape === "box") return new THREE.Mesh(new THREE.BoxBufferGeometry(shape.size[0], shape.size[1], shape.size[2]), mat);
    if (shape.shape === "sphere") return new THREE.Mesh(new THREE.SphereBufferGeometry(shape.radius, 16, 12), mat);
    // a capsule along the body's z: a cylinder and two half spheres
    const g = new THREE.Group();
    const cyl = new THREE.CylinderBufferGeometry(shape.radius, shape.radius, shape.length, 12);
    cyl.rotateX(Math.PI / 2);
    g.add(new THREE.Mesh(cyl, mat));
    for (const s of [-1, 1]) {
      const cap = new THREE.Mesh(new THREE.SphereBufferGeometry(shape.radius, 12, 8), mat);
      cap.position.z = s * shape.length / 2;
      g.add(cap);
    }
    return g;
  }

  function robotKey(r, i) { return r.unum ? r.side + ":" + r.unum : "index:" + i; }
  function robotName(r) { return (r.side ? r.side[0].toUpperCase() : "?") + (r.unum || "?"); }

  function applyScene(f) {
    buildField(f.field);
    if (f.ball) {
      ball.visible = true;
      ball.scale.setScalar(f.field.ball_radius);
      ball.position.set(f.ball[0], f.ball[1], f.ball[2]);
    } else {
      ball.visible = false;
    }
    const seen = new Set();
    let bodies = 0;
    f.robots.forEach((r, i) => {
      const key = robotKey(r, i);
      seen.add(key);
      let rob = robots.get(key);
      if (!rob || rob.side !== r.side || rob.type !== r.type) {
        if (rob) removeRobot(key);
        rob = { group: new THREE.Group(), bodies: new Map(), side: r.side, type: r.type, label: document.createElement("div") };
        rob.label.className = "label " + r.side;
        labelsEl.appendChild(rob.label);
        scene.add(rob.group);
        robots.set(key, rob);
      }
      rob.data = r;
      for (const b of r.bodies) {
        let m = rob.bodies.get(b[0]);
        if (!m) {
          m = bodyMesh(String(r.type), b[0], r.side);
          rob.bodies.set(b[0], m);
          rob.group.add(m);
        }
        m.position.set(b[1], b[2], b[3]);
        m.quaternion.set(b[4], b[5], b[6], b[7]);
        ++bodies;
      }
      const p = r.particle;
      let text = "<b>" + robotName(r) + "</b> " + escapeHtml(r.team || "");
      if (p) {
        text += "<br><span class=sub>swarm " + p.swarm + " · particle " + p.client +
          (p.F !== null ? " · F " + fmt(p.F) : "") + (p.speed !== null ? " · " + p.speed.toFixed(3) + " m/s" : "") + "</span>";
      }
      if (rob.text !== text) { rob.label.innerHTML = text; rob.text = text; }
    });
    for (const key of Array.from(robots.keys())) if (!seen.has(key)) removeRobot(key);
    state.robots = robots.size;
    state.bodies = bodies;
    updateFollowList();
    state.game_time = f.time;
    showClock();
    document.getElementById("scene-info").textContent = f.robots.length + " robot" + (f.robots.length === 1 ? "" : "s") +
      " · score " + f.score[0] + ":" + f.score[1];
    watchRobots(f);
    dirty = true;
  }

  function removeRobot(key) {
    const rob = robots.get(key);
    scene.remove(rob.group);
    rob.label.remove();
    robots.delete(key);
  }

  // the robot to follow, kept while it is away (the view's own agent rejoins for every trial)
  let wantFollow = params.get("follow") || "";
  function updateFollowList() {
    const keys = Array.from(robots.keys()).sort();
    const have = Array.from(followSel.options).slice(1).map(o => o.value);
    const current = followSel.value;
    if (keys.join() !== have.join()) {
      while (followSel.options.length > 1) followSel.remove(1);
      for (const k of keys) {
        const o = document.createElement("option");
        o.value = k;
        o.textContent = robotName(robots.get(k).data) + " " + (robots.get(k).data.team || "");
        followSel.appendChild(o);
      }
    }
    // ?follow=left:1 (or the own agent's robot) is followed once it is there, and again when it comes back
    const wanted = wantFollow || current;
    if (keys.includes(wanted) && current !== wanted) chaseSnap = true;
    followSel.value = keys.includes(wanted) ? wanted : "";
  }

  // follow: a chase view, CHASE_BACK m behind the torso along its heading and CHASE_UP m above,
  // looking at it; the camera eases towards that place, so a robot's sway does not shake it
  const CHASE_BACK = 1.6, CHASE_SIDE = 0.9, CHASE_UP = 0.8;
  const torsoPos = new THREE.Vector3(), chaseGoal = new THREE.Vector3(), fwd = new THREE.Vector3();
  let chaseHeading = null, chaseSnap = true;
  function follow() {
    const rob = robots.get(followSel.value);
    if (!rob) return;
    const torso = rob.bodies.get("torso");
    if (!torso) return;
    torsoPos.copy(torso.position);
    // the heading: the torso's forward axis in the ground plane (the NAO model's y: x right, y forward)
    fwd.set(0, 1, 0).applyQuaternion(torso.quaternion);
    fwd.z = 0;
    if (fwd.lengthSq() > 1e-6) {
      const h = Math.atan2(fwd.y, fwd.x);
      if (chaseHeading === null || chaseSnap) chaseHeading = h;
      else chaseHeading += 0.05 * Math.atan2(Math.sin(h - chaseHeading), Math.cos(h - chaseHeading));
    }
    const c = Math.cos(chaseHeading || 0), s = Math.sin(chaseHeading || 0);
    chaseGoal.set(torsoPos.x - CHASE_BACK * c + CHASE_SIDE * s, torsoPos.y - CHASE_BACK * s - CHASE_SIDE * c,
      torsoPos.z + CHASE_UP);
    const jump = camera.position.distanceTo(chaseGoal) > 3;  // a new trial put the robot back at its start
    if (chaseSnap || jump) camera.position.copy(chaseGoal); else camera.position.lerp(chaseGoal, 0.15);
    controls.target.copy(torsoPos);
    controls.update();
    chaseSnap = false;
    dirty = true;
  }
  followSel.onchange = () => { wantFollow = followSel.value; chaseSnap = true; dirty = true; };

  // labels above the heads; robots that stand in one place (the training scene starts every
  // particle's robot at the same spot, each in a world of its own) get their labels stacked
  const v = new THREE.Vector3();
  function placeLabels() {
    const w = stage.clientWidth, h = stage.clientHeight;
    const shown = [];
    for (const rob of robots.values()) {
      const head = rob.bodies.get("head") || rob.bodies.get("torso");
      if (!head) continue;
      v.copy(head.position);
      v.z += 0.18;
      v.project(camera);
      const visible = v.z < 1 && Math.abs(v.x) < 1.2 && Math.abs(v.y) < 1.2;
      rob.label.style.display = visible ? "" : "none";
      if (visible) shown.push({ rob, x: (v.x + 1) / 2 * w, y: (1 - v.y) / 2 * h });
    }
    shown.sort((a, b) => b.y - a.y);
    const placed = [];
    for (const s of shown) {
      const lw = s.rob.label.offsetWidth, lh = s.rob.label.offsetHeight;
      let y = s.y;
      for (let moved = true; moved;) {
        moved = false;
        for (const p of placed) {
          if (Math.abs(p.x - s.x) < (p.w + lw) / 2 && y > p.y - p.h && y - lh < p.y) {
            y = p.y - p.h - 2;
            moved = true;
          }
        }
      }
      placed.push({ x: s.x, y, w: lw, h: lh });
      s.rob.label.style.left = s.x.toFixed(1) + "px";
      s.rob.label.style.top = y.toFixed(1) + "px";
    }
  }

  function frame() {
    requestAnimationFrame(frame);
    if (followSel.value) follow();
    if (!dirty) return;
    dirty = false;
    renderer.render(scene, camera);
    state.camera = [camera.position.x, camera.position.y, camera.position.z];
    placeLabels();
    ++state.rendered;
  }
  requestAnimationFrame(frame);

  // ---- the run panel -------------------------------------------------------------------------
  const run = { rows: [], walk: false, swarms: 0 };
  const swarmColours = ["#ff9f1c", "#2ec4b6", "#e71d36", "#a06cd5", "#8ac926", "#1982c4", "#ffca3a", "#ff595e"];

  function applyRun(f) {
    document.getElementById("run").classList.remove("hidden");
    document.getElementById("run-dir").textContent = f.dir;
    if (f.reset) run.rows = [];
    run.rows = run.rows.concat(f.rows);
    run.walk = f.walk;
    run.swarms = f.swarms;
    state.rows = run.rows.length;
    const last = run.rows[run.rows.length - 1];
    const what = run.walk ? "F (higher is better)" : "fitness (lower is better)";
    document.getElementById("run-summary").textContent = last
      ? "round " + last[3] + " · " + last[0] + " evaluations · gBest " + fmt(last[1]) + " · " + what +
        (f.stop ? " · stopped: " + f.stop : "")
      : "no round yet";
    drawChart();
    const best = document.getElementById("best");
    let html = "";
    if (f.best) {
      html += "<tr><td>" + (run.walk ? "F" : "fitness") + "</td><td>" + fmt(f.best.fitness) + "</td></tr>";
      html += "<tr><td>speed</td><td>" + (f.best.speed !== null ? f.best.speed.toFixed(3) + " m/s" : "—") + "</td></tr>";
      html += "<tr><td>found</td><td>round " + f.best.round + "</td></tr>";
      f.best.names.forEach((n, i) => { html += "<tr><td>" + escapeHtml(n) + "</td><td>" + fmt(f.best.position[i]) + "</td></tr>"; });
    } else {
      html = "<tr><td>none yet</td></tr>";
    }
    best.innerHTML = html;
    let ph = "<tr><th>particle</th><th>robot</th><th>trials</th><th>F</th><th>m/s</th></tr>";
    for (const p of f.particles) {
      ph += "<tr><td>" + (p.swarm >= 0 ? p.swarm + "/" + p.client : escapeHtml(p.log)) + "</td><td>" +
        (p.unum ? (p.side[0] || "?").toUpperCase() + p.unum : "—") + "</td><td>" + p.trials + "</td><td>" + fmt(p.F) +
        (p.fell ? " (fell)" : "") + "</td><td>" + (p.speed !== null ? p.speed.toFixed(3) : "—") + "</td></tr>";
    }
    document.getElementById("particles").innerHTML = ph;
  }

  function drawChart() {
    const c = document.getElementById("chart"), g = c.getContext("2d");
    const W = c.width, H = c.height, left = 48, right = 8, top = 8, bottom = 22;
    g.clearRect(0, 0, W, H);
    const rows = run.rows;
    const values = [];
    for (const r of rows) {
      if (r[1] !== null) values.push(r[1]);
      for (const l of r[2]) if (l !== null) values.push(l);
    }
    g.fillStyle = "#8a978f";
    g.font = "11px sans-serif";
    if (!values.length) { g.fillText("waiting for the first round", left, H / 2); return; }
    // a benchmark function's values span decades: a log axis when they are all positive
    const logAxis = !run.walk && Math.min(...values) > 0 && Math.max(...values) / Math.min(...values) > 100;
    const ty = x => logAxis ? Math.log10(x) : x;
    let y0 = Math.min(...values.map(ty)), y1 = Math.max(...values.map(ty));
    if (y1 - y0 < 1e-12) { y0 -= 0.5; y1 += 0.5; }
    const pad = (y1 - y0) * 0.05; y0 -= pad; y1 += pad;
    const x1 = Math.max(1, rows[rows.length - 1][0]);
    const px = e => left + (W - left - right) * e / x1;
    const py = val => top + (H - top - bottom) * (1 - (ty(val) - y0) / (y1 - y0));
    g.strokeStyle = "#2b3a30";
    g.strokeRect(left, top, W - left - right, H - top - bottom);
    g.fillText(logAxis ? "1e" + y1.toFixed(1) : fmt(y1), 2, top + 8);
    g.fillText(logAxis ? "1e" + y0.toFixed(1) : fmt(y0), 2, H - bottom);
    g.fillText("0", left, H - 6);
    g.fillText(x1 + " evaluations", W - right - 90, H - 6);
    function line(get, colour, width) {
      g.strokeStyle = colour; g.lineWidth = width; g.beginPath();
      let on = false;
      for (const r of rows) {
        const val = get(r);
        if (val === null || val === undefined) { on = false; continue; }
        if (on) g.lineTo(px(r[0]), py(val)); else g.moveTo(px(r[0]), py(val));
        on = true;
      }
      g.stroke();
    }
    for (let s = 0; s < run.swarms; ++s) line(r => r[2][s], swarmColours[s % swarmColours.length], 1);
    line(r => r[1], "#ffffff", 2);
    let legend = "<span><i style='background:#fff'></i>gBest</span>";
    for (let s = 0; s < run.swarms; ++s)
      legend += "<span><i style='background:" + swarmColours[s % swarmColours.length] + "'></i>lBest " + s + "</span>";
    document.getElementById("legend").innerHTML = legend;
  }

  // ---- clocks, trail, footsteps (view/frames.hpp: scene, own) --------------------------------
  // the game time is the monitor's (it stands at 0 outside PlayOn); the simulation time is the
  // server's clock, which the view's own agent reports (the monitor stream does not carry it)
  function showClock() {
    const g = state.game_time === null ? "—" : state.game_time.toFixed(2) + " s";
    const sim = state.sim_time === null ? "" : "sim " + state.sim_time.toFixed(2) + " s · ";
    document.getElementById("clock").textContent = sim + "game " + g + " (" + (lastPlayMode || "?") + ")";
  }
  let lastPlayMode = "";
  const trailMat = new THREE.LineBasicMaterial({ color: 0xffe066 });
  const TRAIL_MAX = 4000;
  const trails = new Map();  // robot key -> {points: [Vector3], line, last}
  const planMat = new THREE.LineBasicMaterial({ color: 0x7fdcff });
  const printMat = new THREE.MeshBasicMaterial({ color: 0x20262a, transparent: true, opacity: 0.75 });
  const footGroup = new THREE.Group(), planGroup = new THREE.Group();
  scene.add(footGroup);
  scene.add(planGroup);
  const SOLE = [0.16, 0.08];  // a NAO sole's length and width, m (the model's foot box)
  const feet = new Map();      // "key/lfoot" -> {down, since, pos}
  let footprints = 0;

  function trailOf(key) {
    let t = trails.get(key);
    if (!t) {
      const geom = new THREE.BufferGeometry();
      geom.setAttribute("position", new THREE.BufferAttribute(new Float32Array(TRAIL_MAX * 3), 3));
      geom.setDrawRange(0, 0);
      t = { n: 0, line: new THREE.Line(geom, trailMat), last: null };
      t.line.frustumCulled = false;
      scene.add(t.line);
      trails.set(key, t);
    }
    return t;
  }
  function clearTrails() {
    for (const t of trails.values()) { t.n = 0; t.last = null; t.line.geometry.setDrawRange(0, 0); }
    while (footGroup.children.length) footGroup.remove(footGroup.children[0]);
    footprints = 0;
    feet.clear();
  }
  // every robot's torso path on the ground, and a footprint where a foot came to rest on it
  function watchRobots(f) {
    lastPlayMode = f.play_mode;
    f.robots.forEach((r, i) => {
      const key = robotKey(r, i);
      const torso = r.bodies.find(b => b[0] === "torso");
      if (!torso) return;
      if (i === 0 || key === followSel.value) state.torso = [torso[1], torso[2], torso[3]];
      const t = trailOf(key);
      // a jump of more than 1.5 m between frames is a new placement: the old path is done
      // NOTE: a busy browser loses scene frames (view/web_server.hpp), so a walk can move a
      // few decimetres from one frame it draws to the next
      if (t.last && Math.hypot(torso[1] - t.last[0], torso[2] - t.last[1]) > 1.5) clearTrails();
      if (!t.last || Math.hypot(torso[1] - t.last[0], torso[2] - t.last[1]) > 0.02) {
        if (t.n < TRAIL_MAX) {
          t.line.geometry.attributes.position.setXYZ(t.n++, torso[1], torso[2], 0.01);
          t.line.geometry.attributes.position.needsUpdate = true;
          t.line.geometry.setDrawRange(0, t.n);
        }
        t.last = [torso[1], torso[2]];
      }
      for (const name of ["lfoot", "rfoot"]) {
        const b = r.bodies.find(x => x[0] === name);
        if (!b) continue;
        const fk = key + "/" + name;
        let ft = feet.get(fk);
        if (!ft) { ft = { down: false, pos: null, still: 0 }; feet.set(fk, ft); }
        // down: the foot box's centre near its standing height and no longer moving
        const moved = ft.pos ? Math.hypot(b[1] - ft.pos[0], b[2] - ft.pos[1], b[3] - ft.pos[2]) : 1;
        ft.pos = [b[1], b[2], b[3]];
        // NOTE: a frame holds 1-2 cycles at real time: a swinging foot moves centimetres in one
        const low = b[3] < 0.03;
        ft.still = low && moved < 0.004 ? ft.still + 1 : 0;
        if (!low || moved > 0.01) ft.down = false;
        if (!ft.down && ft.still >= 1) {
          ft.down = true;
          const q = new THREE.Quaternion(b[4], b[5], b[6], b[7]);
          // the sole's width along the foot's x (right), its length along its y (forward)
          const ax = new THREE.Vector3(1, 0, 0).applyQuaternion(q);
          const m = new THREE.Mesh(new THREE.PlaneBufferGeometry(SOLE[1], SOLE[0]), printMat);
          m.position.set(b[1], b[2], 0.006);
          m.rotation.z = Math.atan2(ax.y, ax.x);
          footGroup.add(m);
          if (footGroup.children.length > 400) footGroup.remove(footGroup.children[0]);
          ++footprints;
        }
      }
    });
    state.trail = Array.from(trails.values()).reduce((a, t) => a + t.n, 0);
    state.footprints = footprints;
  }
  // the plan: an outline per planned landing, left blue, right red
  let planKey = "";
  function showPlan(plan) {
    const key = plan.trial + ":" + plan.steps.length;
    if (key === planKey) return;
    planKey = key;
    while (planGroup.children.length) planGroup.remove(planGroup.children[0]);
    const hl = SOLE[0] / 2, hw = SOLE[1] / 2;
    for (const [foot, x, y, yaw] of plan.steps) {
      const c = Math.cos(yaw), s = Math.sin(yaw);
      const pts = [[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw], [hl, hw]].map(([a, b]) =>
        new THREE.Vector3(x + c * a - s * b, y + s * a + c * b, 0.008));
      const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: foot === "left" ? 0x7fb2ff : 0xff8f7f }));
      planGroup.add(line);
    }
    state.planned = plan.steps.length;
    dirty = true;
  }

  // ---- the own simulator's gait: its figures -------------------------------------------------
  function applyHello(f) {
    models = f.models;
    state.mode = f.mode || "sim";
    document.body.classList.toggle("compare-mode", state.mode === "compare");
    if (state.mode === "compare") document.getElementById("link").textContent = "runs compared (no simulator)";
    if (state.mode === "gait") document.getElementById("own").classList.remove("hidden");
  }
  let ownFollowed = false;
  function applyOwn(f) {
    document.getElementById("own").classList.remove("hidden");
    state.sim_time = f.sim_time;
    showClock();
    if (f.plan && f.plan.steps.length) showPlan(f.plan);
    const done = f.trials;
    const speeds = done.map(t => t.speed);
    const mean = speeds.length ? speeds.reduce((a, b) => a + b, 0) / speeds.length : null;
    state.own = { phase: f.phase, trial: f.trial, finished: f.finished, falls: f.falls, mean_speed: mean,
      last_speed: done.length ? done[done.length - 1].speed : null };
    document.getElementById("own-gait").textContent = f.gait;
    document.getElementById("own-phase").textContent = f.phase + (f.phase === "walking" ? " trial " + f.trial : "") +
      (f.detail ? " · " + f.detail : "");
    document.getElementById("own-phase").className = f.phase === "stopped" || f.phase === "restarting" ? "bad" : "";
    if (f.phase === "stopped") showBanner("stopped: " + f.detail);
    let html = "<tr><td>speed, last " + done.length + " trials</td><td>" + (mean === null ? "—" : mean.toFixed(3) + " m/s") + "</td></tr>";
    html += "<tr><td>falls</td><td>" + f.falls + " of " + f.finished + "</td></tr>";
    html += "<tr><th>trial</th><th>m/s</th><th>F</th><th>walked</th></tr>";
    for (const t of done.slice(-8).reverse()) {
      html += "<tr><td>" + t.trial + "</td><td>" + t.speed.toFixed(3) + "</td><td>" + fmt(t.F) + "</td><td>" +
        t.walked.toFixed(1) + " s" + (t.fell ? " (fell)" : "") + "</td></tr>";
    }
    document.getElementById("own-trials").innerHTML = html;
    // the robot it walks: followed from the start unless the address says otherwise
    if (!ownFollowed && !params.get("follow")) {
      wantFollow = "left:1";
      ownFollowed = true;
      updateFollowList();
    }
  }

  // ---- the WebSocket -------------------------------------------------------------------------
  let ws = null;
  function connect() {
    ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws");
    ws.onopen = () => { if (state.paused) ws.send(JSON.stringify({ pause: true })); };
    ws.onmessage = ev => {
      let f;
      try { f = JSON.parse(ev.data); } catch (e) { return; }
      if (!(f.type in state.frames)) return;
      ++state.frames[f.type];
      if (f.type === "hello") applyHello(f);
      else if (f.type === "status") applyStatus(f);
      else if (f.type === "run") applyRun(f);
      else if (f.type === "own") applyOwn(f);
      else if (f.type === "compare" && window.gsCompare) window.gsCompare.apply(f);
      else if (f.type === "scene" && !state.paused) { state.seq = f.seq; applyScene(f); }
      else if (f.type === "log" && window.gsLogBar) gsLogBar.apply(f, sendLog);  // --log: log_bar.js
    };
    ws.onclose = () => {
      state.link = "view closed";
      setLink("the view is not reachable; trying again", true);
      setTimeout(connect, 1000);
    };
  }
  function sendLog(control) {
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify({ log: control }));
  }
  function applyStatus(f) {
    state.link = f.monitor;
    if (state.mode === "log") setLink("playing the " + f.detail, false);  // --log: "log FILE"
    else if (f.monitor === "connected") setLink("simulator: " + f.detail, false);
    else setLink("simulator " + f.monitor + (f.detail ? ": " + f.detail : ""), true);
  }
  function setLink(text, bad) {
    document.getElementById("link").textContent = text;
    if (bad) showBanner(text); else hideBanner();
  }
  function showBanner(text) { banner.textContent = text; banner.classList.remove("hidden"); }
  function hideBanner() { banner.classList.add("hidden"); }

  pauseBtn.onclick = () => {
    state.paused = !state.paused;
    pauseBtn.textContent = state.paused ? "resume" : "pause";
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify({ pause: state.paused }));
  };

  function fmt(x) {
    if (x === null || x === undefined || !isFinite(x)) return "—";
    const a = Math.abs(x);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) return x.toExponential(3);
    const s = x.toPrecision(5);
    return s.includes(".") ? s.replace(/\.?0+$/, "") : s;
  }
  function escapeHtml(s) { return String(s).replace(/[&<>"']/g, c => "&#" + c.charCodeAt(0) + ";"); }

  connect();
})();
