// tandem's live page: reads tandem view's WebSocket (foxglove.websocket.v1, the same server that
// serves this page), subscribes to the two JSON channels tandem/scene (foxglove.SceneUpdate, ENU)
// and tandem/live (the plotted figures and the status line), draws the scene with three.js
// (z up) and the figures as scrolling plots of the last 30 s of simulated time.
import * as THREE from "three";

const status = document.getElementById("status");
const canvas = document.getElementById("scene");
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x151515);
const camera = new THREE.PerspectiveCamera(50, 1, 0.1, 1000);
camera.up.set(0, 0, 1);  // ENU: z up
scene.add(new THREE.AmbientLight(0xffffff, 0.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.2);
sun.position.set(20, -30, 50);
scene.add(sun);
const grid = new THREE.GridHelper(100, 50, 0x444444, 0x2a2a2a);
grid.rotation.x = Math.PI / 2;  // the ground plane z = 0
scene.add(grid);

// ---- the scene: one group per SceneUpdate entity id, rebuilt when the entity comes again
const groups = new Map();
let focus = new THREE.Vector3(0, 0, 5);
const mat = (c) => new THREE.MeshStandardMaterial({ color: new THREE.Color(c.r, c.g, c.b), transparent: c.a < 1, opacity: c.a, depthWrite: c.a >= 1 });
const place = (obj, pose) => {
  obj.position.set(pose.position.x, pose.position.y, pose.position.z);
  obj.quaternion.set(pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w);
};
const boxGeo = new THREE.BoxGeometry(1, 1, 1), sphereGeo = new THREE.SphereGeometry(0.5, 16, 12);
const cylGeo = new THREE.CylinderGeometry(0.5, 0.5, 1, 24).rotateX(Math.PI / 2);  // axis along z, as Foxglove's
function buildEntity(e) {
  const g = new THREE.Group();
  for (const c of e.cubes) { const m = new THREE.Mesh(boxGeo, mat(c.color)); place(m, c.pose); m.scale.set(c.size.x, c.size.y, c.size.z); g.add(m); }
  for (const s of e.spheres) { const m = new THREE.Mesh(sphereGeo, mat(s.color)); place(m, s.pose); m.scale.set(s.size.x, s.size.y, s.size.z); g.add(m); }
  for (const c of e.cylinders) { const m = new THREE.Mesh(cylGeo, mat(c.color)); place(m, c.pose); m.scale.set(c.size.x, c.size.y, c.size.z); g.add(m); }
  for (const l of e.lines) {
    const geo = new THREE.BufferGeometry().setFromPoints(l.points.map((p) => new THREE.Vector3(p.x, p.y, p.z)));
    const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: new THREE.Color(l.color.r, l.color.g, l.color.b) }));
    place(line, l.pose);
    g.add(line);
  }
  for (const a of e.arrows) {
    const dir = new THREE.Vector3(1, 0, 0).applyQuaternion(new THREE.Quaternion(a.pose.orientation.x, a.pose.orientation.y, a.pose.orientation.z, a.pose.orientation.w));
    const p = a.pose.position;
    g.add(new THREE.ArrowHelper(dir, new THREE.Vector3(p.x, p.y, p.z), a.shaft_length + a.head_length, new THREE.Color(a.color.r, a.color.g, a.color.b), a.head_length, a.head_diameter));
  }
  return g;
}
function applySceneUpdate(u) {
  for (const e of u.entities) {
    const old = groups.get(e.id);
    if (old) { scene.remove(old); old.traverse((o) => { if (o.geometry && ![boxGeo, sphereGeo, cylGeo].includes(o.geometry)) o.geometry.dispose(); }); }
    const g = buildEntity(e);
    groups.set(e.id, g);
    scene.add(g);
    if (e.id === "payload" && e.spheres[0]) { const p = e.spheres[0].pose.position; focus.set(p.x, p.y, p.z); }
  }
  dirty = true;
}
let dirty = true;  // drawn again only when a scene update came (software WebGL is costly)
function render() {
  requestAnimationFrame(render);
  if (!dirty) return;
  dirty = false;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== h) { renderer.setSize(w, h, false); camera.aspect = w / h; camera.updateProjectionMatrix(); }
  camera.position.set(focus.x - 14, focus.y - 22, focus.z + 12);
  camera.lookAt(focus);
  renderer.render(scene, camera);
}
requestAnimationFrame(render);

// ---- the plots: the last 30 s of simulated time
const series = [];  // tandem/live samples
const WINDOW_S = 30;
function plot(id, lines, fixed) {
  const c = document.getElementById(id);
  const w = (c.width = c.clientWidth), h = (c.height = c.clientHeight);
  const g = c.getContext("2d");
  g.fillStyle = "#1a1a1a"; g.fillRect(0, 0, w, h);
  if (series.length < 2) return;
  const t1 = series[series.length - 1].t_s, t0 = t1 - WINDOW_S;
  const vals = series.flatMap((s) => lines.map((l) => s[l.key]).filter((v) => typeof v === "number"));
  let lo = fixed ? fixed[0] : Math.min(...vals), hi = fixed ? fixed[1] : Math.max(...vals);
  if (hi - lo < 1e-9) { hi += 0.5; lo -= 0.5; }
  g.fillStyle = "#777"; g.font = "10px sans-serif";
  g.fillText(hi.toPrecision(3), 2, 10); g.fillText(lo.toPrecision(3), 2, h - 2);
  for (const l of lines) {
    g.strokeStyle = l.color; g.lineWidth = 1.5; g.beginPath();
    let first = true;
    for (const s of series) {
      const v = s[l.key];
      if (typeof v !== "number" || s.t_s < t0) continue;
      const x = ((s.t_s - t0) / WINDOW_S) * w, y = h - ((v - lo) / (hi - lo)) * (h - 4) - 2;
      if (first) { g.moveTo(x, y); first = false; } else g.lineTo(x, y);
    }
    g.stroke();
  }
}
let lastWall = performance.now(), lastSim, rtf;
function onLive(s) {
  series.push(s);
  while (series.length && series[0].t_s < s.t_s - WINDOW_S - 1) series.shift();
  const now = performance.now();
  if (lastSim === undefined || s.t_s < lastSim) { lastSim = s.t_s; lastWall = now; }
  else if (now - lastWall > 1000) { rtf = (s.t_s - lastSim) / ((now - lastWall) / 1000); lastSim = s.t_s; lastWall = now; }
  const members = s.members.map((m) => `${m.name} ${m.step}`).join(", ");
  status.textContent = `sim time ${s.t_s.toFixed(2)} s · real-time factor ${rtf === undefined ? "…" : rtf.toFixed(2)}` +
    (s.inputs_missing ? " · STALE INPUTS (controller without fresh inputs)" : "") + ` · steps: ${members || "…"}`;
}
setInterval(() => {
  plot("p-error", [{ key: "e_xy_m", color: "#e6c229" }, { key: "e_altitude_m", color: "#3cc" }]);
  plot("p-d", [{ key: "d_m", color: "#e6c229" }]);
  plot("p-share", [{ key: "load_share", color: "#e6c229" }, { key: "rho", color: "#3cc" }], [0, 1]);
  plot("p-task1", [{ key: "active_obstacles", color: "#e6c229" }, { key: "potential_V", color: "#3cc" }]);
}, 250);

// ---- the protocol: JSON channels only; binary messageData = 0x01, u32 subscription, u64 time, payload
const ws = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
ws.binaryType = "arraybuffer";
const handlers = new Map();  // subscription id -> handler
const td = new TextDecoder();
ws.onopen = () => (status.textContent = "connected; waiting for the run…");
ws.onclose = () => (status.textContent += " · disconnected");
ws.onmessage = (ev) => {
  if (typeof ev.data === "string") {
    const m = JSON.parse(ev.data);
    if (m.op === "advertise") {
      const subs = [];
      for (const ch of m.channels) {
        const h = ch.topic === "tandem/scene" ? applySceneUpdate : ch.topic === "tandem/live" ? onLive : null;
        if (!h) continue;
        const id = handlers.size + 1;
        handlers.set(id, h);
        subs.push({ id, channelId: ch.id });
      }
      if (subs.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
    } else if (m.op === "status" && m.level >= 2) {
      console.warn(`server: ${m.message}`);
    }
    return;
  }
  const v = new DataView(ev.data);
  if (v.getUint8(0) !== 0x01) return;  // time messages: the plots use each sample's own time
  const h = handlers.get(v.getUint32(1, true));
  if (h) h(JSON.parse(td.decode(new Uint8Array(ev.data, 13))));
};
