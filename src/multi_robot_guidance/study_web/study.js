// The browser study's page (docs/study.md): shows the step the server sends over the websocket
// and, while walking, a first-person three.js view of the map (walls extruded from the
// occupancy grid), steered by the keyboard, with the robots the participant's controller
// places. World (x, y) on the map is three.js (x, -z); y is up.
import * as THREE from "/three/build/three.module.js";

const EYE = 1.6;          // m, eye height
const RADIUS = 0.25;      // m, the avatar's size for collisions
const TURN_RATE = 1.6;    // rad/s
const POSE_PERIOD = 100;  // ms: 10 Hz samples
const COLOURS = { sky: 0x9fb8d0, floor: 0x6e6e6e, wall: 0xc8bb98, robot: 0xff7a00,
                  goal: 0x18c040 };

const params = new URLSearchParams(location.search);
const preview = location.pathname.replace(/\/+$/, "").endsWith("/preview");
const pid = params.get("pid");

// everything a test may look at: window.study
const S = window.study = { step: null, pose: null, robots: new Map(), connected: false,
                           walking: false, goal: null, camera: null, renderer: null };

// ---- the server ---------------------------------------------------------------------------
let socket = null;
let unsent = [];          // samples not yet sent (kept while the connection is down)

function connect() {
  const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/socket";
  socket = new WebSocket(url);
  socket.onopen = () => {
    S.connected = true;
    socket.send(JSON.stringify({ type: "hello", pid: pid, preview: preview,
                                 user_agent: navigator.userAgent }));
  };
  socket.onmessage = (e) => onMessage(JSON.parse(e.data));
  socket.onclose = () => {
    S.connected = false;
    if (S.step && S.step.kind === "end") return;
    hud("Connection lost; reconnecting ...");
    setTimeout(connect, 1000);
  };
}

function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) {
    socket.send(JSON.stringify(message));
    return true;
  }
  return false;
}

function show(id) {
  for (const panel of ["consent", "walk", "questions", "end", "message"]) {
    document.getElementById(panel).hidden = panel !== id;
  }
}

function onMessage(m) {
  if (m.type === "step") {
    const same = S.step && S.step.kind === "walk" && m.kind === "walk" && S.step.trial === m.trial;
    S.step = m;
    if (m.kind === "consent") {
      document.getElementById("consent-count").textContent = String(m.instances);
      show("consent");
    } else if (m.kind === "walk") {
      startWalk(m, same);
    } else if (m.kind === "questions") {
      S.walking = false;
      showQuestions(m);
    } else if (m.kind === "end") {
      S.walking = false;
      document.getElementById("end-code").textContent = m.code;
      show("end");
    }
  } else if (m.type === "robot") {
    if (m.event === "released") {
      removeRobot(m.id);
    } else {
      setRobot(m);
    }
  } else if (m.type === "reached") {
    S.walking = false;
    hud("You have reached the goal.");
  } else if (m.type === "timeout") {
    S.walking = false;
    hud("Time is up for this route.");
  } else if (m.type === "node") {
    // the controller has acted on the avatar's arrival at a node: for scripted participants
    // (test/python/study_harness.py ModelBot); the page shows the robots it sent before
  } else if (m.type === "error") {
    if (S.step && S.step.kind === "walk") {
      hud(m.message);
    } else {
      document.getElementById("message-text").textContent = m.message;
      show("message");
    }
  }
}

document.getElementById("consent-button").onclick = () => send({ type: "consent" });

// ---- questionnaire ------------------------------------------------------------------------
function showQuestions(m) {
  const form = document.getElementById("questions-form");
  const button = document.getElementById("questions-button");
  form.innerHTML = "";
  document.getElementById("questions-title").textContent =
      "About route " + m.trial + " of " + m.of;
  for (const q of m.questions) {
    const div = document.createElement("div");
    div.className = "question";
    div.innerHTML = "<div></div><div class=scale></div>";
    div.firstChild.textContent = q.text;
    const scale = div.lastChild;
    const low = document.createElement("span");
    low.className = "anchor";
    low.textContent = q.low || "";
    scale.appendChild(low);
    for (let v = 1; v <= m.scale; v++) {
      const label = document.createElement("label");
      label.innerHTML = "<input type=radio>" + v;
      const input = label.firstChild;
      input.name = q.id;
      input.value = String(v);
      input.id = "q-" + q.id + "-" + v;
      scale.appendChild(label);
    }
    const high = document.createElement("span");
    high.className = "anchor";
    high.textContent = q.high || "";
    scale.appendChild(high);
    form.appendChild(div);
  }
  const shown = Date.now();
  const answers = () => {
    const out = {};
    for (const q of m.questions) {
      const checked = form.querySelector("input[name='" + q.id + "']:checked");
      if (!checked) return null;
      out[q.id] = parseInt(checked.value, 10);
    }
    return out;
  };
  form.onchange = () => { button.disabled = answers() === null; };
  button.disabled = true;
  button.onclick = () => {
    const a = answers();
    if (a) send({ type: "answers", trial: m.trial, answers: a, shown: shown });
  };
  show("questions");
}

// ---- the 3-D view -------------------------------------------------------------------------
const canvas = document.getElementById("view");
const renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: false,
                                           preserveDrawingBuffer: true });
S.renderer = renderer;
const scene = new THREE.Scene();
scene.background = new THREE.Color(COLOURS.sky);
const camera = new THREE.PerspectiveCamera(70, 1, 0.05, 120);
S.camera = camera;
scene.add(new THREE.HemisphereLight(0xffffff, 0x505050, 0.85));
const sun = new THREE.DirectionalLight(0xffffff, 0.45);
sun.position.set(0.4, 1.0, 0.25);
scene.add(sun);

let world = null;          // the map's group (walls, floor)
let grid = null;           // {blocked bits, width, height, resolution, origin}
let goalMarker = null;
const maps = {};

async function loadMap(url) {
  if (!maps[url]) {
    const response = await fetch(url);
    const m = await response.json();
    const bytes = Uint8Array.from(atob(m.blocked), (c) => c.charCodeAt(0));
    maps[url] = { data: m, bytes: bytes, group: buildWorld(m) };
  }
  return maps[url];
}

function buildWorld(m) {
  const group = new THREE.Group();
  const h = m.wall_height;
  const positions = [];
  const normals = [];
  const quad = (a, b, c, d, n) => {
    for (const p of [a, b, c, a, c, d]) { positions.push(p[0], p[1], p[2]); normals.push(...n); }
  };
  for (const [x0, y0, x1, y1] of m.walls) {
    const z0 = -y0, z1 = -y1;
    quad([x0, h, z0], [x1, h, z0], [x1, h, z1], [x0, h, z1], [0, 1, 0]);        // top
    quad([x0, 0, z0], [x1, 0, z0], [x1, h, z0], [x0, h, z0], [0, 0, 1]);        // y0 side
    quad([x1, 0, z1], [x0, 0, z1], [x0, h, z1], [x1, h, z1], [0, 0, -1]);       // y1 side
    quad([x0, 0, z1], [x0, 0, z0], [x0, h, z0], [x0, h, z1], [-1, 0, 0]);       // x0 side
    quad([x1, 0, z0], [x1, 0, z1], [x1, h, z1], [x1, h, z0], [1, 0, 0]);        // x1 side
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute("normal", new THREE.Float32BufferAttribute(normals, 3));
  group.add(new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: COLOURS.wall })));
  const w = m.width * m.resolution, d = m.height * m.resolution;
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(w, d),
                               new THREE.MeshLambertMaterial({ color: COLOURS.floor }));
  floor.rotation.x = -Math.PI / 2;
  floor.position.set(m.origin[0] + w / 2, 0, -(m.origin[1] + d / 2));
  group.add(floor);
  return group;
}

function blocked(x, y) {
  const g = grid;
  const cx = Math.floor((x - g.data.origin[0]) / g.data.resolution);
  const cy = Math.floor((y - g.data.origin[1]) / g.data.resolution);
  if (cx < 0 || cy < 0 || cx >= g.data.width || cy >= g.data.height) return true;
  const i = cy * g.data.width + cx;
  return (g.bytes[i >> 3] >> (7 - (i & 7))) & 1;
}

function free(x, y) {
  if (blocked(x, y)) return false;
  for (let k = 0; k < 8; k++) {
    const a = k * Math.PI / 4;
    if (blocked(x + RADIUS * Math.cos(a), y + RADIUS * Math.sin(a))) return false;
  }
  return true;
}

async function startWalk(m, same) {
  const map = await loadMap(m.map);
  if (world !== map.group) {
    if (world) scene.remove(world);
    world = map.group;
    scene.add(world);
  }
  grid = map;
  if (!same || !S.pose) {
    S.pose = { x: m.pose.x, y: m.pose.y, yaw: m.pose.yaw };
    S.seq = m.next_seq;
    unsent = [];
    for (const id of [...S.robots.keys()]) removeRobot(id);
  }
  for (const r of m.robots) setRobot(r);
  if (goalMarker) scene.remove(goalMarker);
  goalMarker = new THREE.Group();
  const column = new THREE.Mesh(new THREE.CylinderGeometry(0.35, 0.35, 3.2, 16),
                                new THREE.MeshLambertMaterial({ color: COLOURS.goal,
                                                                emissive: 0x0a5018 }));
  column.position.y = 1.6;
  goalMarker.add(column);
  goalMarker.position.set(m.goal.x, 0, -m.goal.y);
  scene.add(goalMarker);
  S.goal = m.goal;
  S.speed = m.speed;
  S.visibility = m.visibility;
  S.trial = m.trial;
  S.walking = true;
  document.getElementById("hud-trial").textContent =
      m.practice ? "Practice route" : "Route " + m.trial + " of " + m.of;
  hud("Walk to the green column; the robots' arrows show the way. Arrow keys or W A S D.");
  show("walk");
  resize();
}

function hud(text) { document.getElementById("hud-text").textContent = text; }

// robots: a body, a head and a screen that turns to face the participant; the screen shows the
// robot's arrow as seen from where the participant stands (up = straight ahead), or a stop sign
function robotModel() {
  const g = new THREE.Group();
  const material = new THREE.MeshLambertMaterial({ color: COLOURS.robot });
  const body = new THREE.Mesh(new THREE.CylinderGeometry(0.3, 0.35, 1.0, 16), material);
  body.position.y = 0.5;
  g.add(body);
  const head = new THREE.Mesh(new THREE.BoxGeometry(0.5, 0.1, 0.5), material);
  head.position.y = 1.05;
  g.add(head);
  const screenCanvas = document.createElement("canvas");
  screenCanvas.width = screenCanvas.height = 128;
  const texture = new THREE.CanvasTexture(screenCanvas);
  const screen = new THREE.Mesh(new THREE.PlaneGeometry(0.6, 0.6),
                                new THREE.MeshBasicMaterial({ map: texture }));
  screen.position.y = 1.45;
  g.add(screen);
  g.userData = { screen: screen, canvas: screenCanvas, texture: texture, drawn: null };
  return g;
}

function setRobot(r) {
  let entry = S.robots.get(r.id);
  if (!entry) {
    entry = { model: robotModel() };
    scene.add(entry.model);
    S.robots.set(r.id, entry);
  }
  Object.assign(entry, { x: r.x, y: r.y, arrow: r.arrow, stop: r.stop, node: r.node });
  entry.model.position.set(r.x, 0, -r.y);
}

function removeRobot(id) {
  const entry = S.robots.get(id);
  if (entry) {
    scene.remove(entry.model);
    S.robots.delete(id);
  }
}

function drawScreen(entry) {
  const u = entry.model.userData;
  const relative = entry.arrow === null || entry.arrow === undefined ? null
      : entry.arrow - S.pose.yaw;
  const key = entry.stop ? "stop" : relative === null ? "blank" : relative.toFixed(2);
  if (u.drawn === key) return;
  u.drawn = key;
  const c = u.canvas.getContext("2d");
  c.fillStyle = "#101820";
  c.fillRect(0, 0, 128, 128);
  if (entry.stop) {
    c.fillStyle = "#d01010";
    c.beginPath();
    for (let k = 0; k < 8; k++) {
      const a = Math.PI / 8 + k * Math.PI / 4;
      c.lineTo(64 + 56 * Math.cos(a), 64 + 56 * Math.sin(a));
    }
    c.fill();
    c.fillStyle = "#fff";
    c.font = "bold 30px sans-serif";
    c.textAlign = "center";
    c.fillText("STOP", 64, 75);
  } else if (relative !== null) {
    c.save();
    c.translate(64, 64);
    c.rotate(-relative);
    c.fillStyle = "#40ff60";
    c.beginPath();
    c.moveTo(0, -52); c.lineTo(34, -10); c.lineTo(13, -10); c.lineTo(13, 50);
    c.lineTo(-13, 50); c.lineTo(-13, -10); c.lineTo(-34, -10);
    c.closePath();
    c.fill();
    c.restore();
  }
  u.texture.needsUpdate = true;
}

// ---- steering -----------------------------------------------------------------------------
const keys = new Set();
const KEYMAP = { ArrowUp: "f", KeyW: "f", ArrowDown: "b", KeyS: "b", ArrowLeft: "l", KeyA: "l",
                 ArrowRight: "r", KeyD: "r" };
window.addEventListener("keydown", (e) => {
  if (KEYMAP[e.code]) { keys.add(KEYMAP[e.code]); e.preventDefault(); }
});
window.addEventListener("keyup", (e) => {
  if (KEYMAP[e.code]) { keys.delete(KEYMAP[e.code]); e.preventDefault(); }
});
window.addEventListener("blur", () => keys.clear());

function step(dt) {
  const p = S.pose;
  if (keys.has("l")) p.yaw += TURN_RATE * dt;
  if (keys.has("r")) p.yaw -= TURN_RATE * dt;
  p.yaw = Math.atan2(Math.sin(p.yaw), Math.cos(p.yaw));
  const v = (keys.has("f") ? 1 : 0) - (keys.has("b") ? 1 : 0);
  if (v !== 0) {
    const dx = v * S.speed * dt * Math.cos(p.yaw), dy = v * S.speed * dt * Math.sin(p.yaw);
    if (free(p.x + dx, p.y)) p.x += dx;   // each axis on its own: slide along walls
    if (free(p.x, p.y + dy)) p.y += dy;
  }
}

setInterval(() => {
  if (!S.walking || !S.pose) return;
  unsent.push({ type: "pose", trial: S.trial, seq: S.seq++, t: Date.now() / 1000,
                x: S.pose.x, y: S.pose.y, yaw: S.pose.yaw });
  while (unsent.length && send(unsent[0])) unsent.shift();
  if (unsent.length > 6000) unsent.splice(0, unsent.length - 6000);
}, POSE_PERIOD);

function resize() {
  const w = window.innerWidth, h = window.innerHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", resize);

let last = performance.now();
function frame(now) {
  const dt = Math.min(0.1, (now - last) / 1000);
  last = now;
  if (S.step && S.step.kind === "walk" && S.pose && grid) {
    if (S.walking) step(dt);
    const p = S.pose;
    camera.position.set(p.x, EYE, -p.y);
    camera.rotation.set(0, p.yaw - Math.PI / 2, 0);
    for (const entry of S.robots.values()) {
      const screen = entry.model.userData.screen;
      screen.rotation.y = Math.atan2(p.x - entry.x, -p.y + entry.y);  // face the participant
      drawScreen(entry);
    }
    if (goalMarker) {
      goalMarker.visible = Math.hypot(p.x - S.goal.x, p.y - S.goal.y) < S.visibility;
    }
    renderer.render(scene, camera);
    S.frames = (S.frames || 0) + 1;
  }
  requestAnimationFrame(frame);
}

if (!pid && !preview) {
  document.getElementById("message-text").textContent =
      "No participant id: please open the link you were given (it ends in ?pid=...).";
  show("message");
} else {
  connect();
  requestAnimationFrame(frame);
}
