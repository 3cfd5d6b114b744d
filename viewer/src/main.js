// The replay viewer: reads a recording (MCAP, evolver_node/recording.hpp) with @mcap/core,
// loads the robot's URDF with urdf-loader (its collision shapes: the project's URDFs have no
// visuals) and plays the episode: the trunk's pose and every joint's angle per tick, and under
// the scene a strip of every IHU's output and the paw contacts. #status says, for people and
// for the headless test, how many ticks the page read, which it shows and the trunk pose of the
// robot drawn there.

import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import URDFLoader from "urdf-loader";
import { McapIndexedReader } from "@mcap/core";

const params = new URLSearchParams(location.search);
const recordingUrl = params.get("recording") ?? "recording.mcap";
const urdfUrl = params.get("urdf") ?? "robot/robot.urdf";
const status = document.getElementById("status");

function fail(why) {
  status.textContent = `error: ${why}`;
  document.body.dataset.ready = "error";
  throw new Error(why);
}

// --- the recording --------------------------------------------------------------------------

async function loadRecording(url) {
  const response = await fetch(url);
  if (!response.ok) fail(`${url}: HTTP ${response.status}`);
  const bytes = new Uint8Array(await response.arrayBuffer());
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const meta = {};
  for await (const m of reader.readMetadata({ name: "episode" })) Object.assign(meta, Object.fromEntries(m.metadata));
  const decoder = new TextDecoder();
  const byTopic = {};
  for (const c of reader.channelsById.values()) byTopic[c.topic] = [];
  for await (const message of reader.readMessages()) {
    const topic = reader.channelsById.get(message.channelId).topic;
    byTopic[topic].push(JSON.parse(decoder.decode(message.data)));
  }
  const need = ["/trunk_pose", "/joints", "/contacts", "/ihu_outputs", "/scene"];
  for (const t of need) if (!byTopic[t]?.length) fail(`${url}: no ${t} messages`);
  return { meta, topics: byTopic, ticks: byTopic["/trunk_pose"].length };
}

// --- the scene -------------------------------------------------------------------------------

function buildScene(canvas, recording, robot) {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x2b3036);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(1.5, 3, 2);
  scene.add(sun);

  // the recording's frames are z-up, three.js's y-up
  const world = new THREE.Group();
  world.rotation.x = -Math.PI / 2;
  scene.add(world);
  const worldEntity = recording.topics["/scene"][0].entities.find((e) => e.frame_id === "world");
  for (const cube of worldEntity?.cubes ?? []) {
    const mesh = new THREE.Mesh(
      new THREE.BoxGeometry(cube.size.x, cube.size.y, cube.size.z),
      new THREE.MeshStandardMaterial({ color: new THREE.Color(cube.color.r, cube.color.g, cube.color.b) }),
    );
    mesh.position.set(cube.pose.position.x, cube.pose.position.y, cube.pose.position.z);
    const q = cube.pose.orientation;
    mesh.quaternion.set(q.x, q.y, q.z, q.w);
    world.add(mesh);
  }
  const grid = new THREE.GridHelper(4, 40, 0x6c7580, 0x4a5159);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = 0.0005;
  world.add(grid);
  world.add(robot);

  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
  const controls = new OrbitControls(camera, canvas);
  const resize = () => {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  };
  resize();
  window.addEventListener("resize", resize);
  return { renderer, scene, camera, controls, world };
}

async function loadRobot(url) {
  const response = await fetch(url);
  if (!response.ok) fail(`${url}: HTTP ${response.status}`);
  const loader = new URDFLoader();
  loader.parseVisual = false;
  loader.parseCollision = true;
  const robot = loader.parse(await response.text());
  const trunk = new THREE.MeshStandardMaterial({ color: 0xeeeee6, roughness: 0.6 });
  const limb = new THREE.MeshStandardMaterial({ color: 0x4070b3, roughness: 0.5 });
  robot.traverse((o) => {
    if (o.isURDFCollider) o.visible = true;
    if (o.isMesh) o.material = o.parent?.parent === robot ? trunk : limb;
  });
  return robot;
}

// --- the strip: IHU outputs and paw contacts over the episode --------------------------------

function drawStrip(canvas, recording, tick) {
  const outputs = recording.topics["/ihu_outputs"];
  const contacts = recording.topics["/contacts"];
  const names = outputs[0].name;
  const paws = contacts[0].name;
  const w = (canvas.width = canvas.clientWidth);
  const h = canvas.height;
  const g = canvas.getContext("2d");
  g.fillStyle = "#1d2125";
  g.fillRect(0, 0, w, h);
  const left = 110;
  const rows = names.length + paws.length + 1;
  const rowH = Math.max(2, Math.floor((h - 18) / rows));
  const colW = (w - left - 8) / recording.ticks;
  g.font = `${Math.min(11, rowH)}px ui-monospace, monospace`;
  g.textBaseline = "middle";
  for (let i = 0; i < names.length; ++i) {
    const y = i * rowH;
    g.fillStyle = "#9aa5b1";
    if (rowH >= 6) g.fillText(names[i], 4, y + rowH / 2);
    for (let t = 0; t < recording.ticks; ++t) {
      const v = outputs[t].output[i] ?? 0;
      // 0 dark blue .. 0.5 grey .. 1 orange
      const r = Math.round(40 + 200 * v);
      const b = Math.round(200 - 160 * v);
      g.fillStyle = `rgb(${r},${Math.round(70 + 80 * (1 - Math.abs(v - 0.5) * 2))},${b})`;
      g.fillRect(left + t * colW, y, Math.ceil(colW), rowH - 1);
    }
  }
  const top = (names.length + 1) * rowH;
  for (let p = 0; p < paws.length; ++p) {
    const y = top + p * rowH;
    g.fillStyle = "#9aa5b1";
    g.fillText(paws[p], 4, y + rowH / 2);
    g.fillStyle = "#3a4047";
    g.fillRect(left, y, w - left - 8, rowH - 1);
    g.fillStyle = "#f2f2f2";
    for (let t = 0; t < recording.ticks; ++t) {
      if (contacts[t].down[p]) g.fillRect(left + t * colW, y, Math.ceil(colW), rowH - 1);
    }
  }
  g.fillStyle = "#9aa5b1";
  g.fillText("IHU outputs (0 blue, 1 orange); paw contacts (white: down)", left, h - 8);
  g.fillStyle = "#ffd23f";
  g.fillRect(left + tick * colW, 0, Math.max(2, colW), top + paws.length * rowH);
}

// --- playback --------------------------------------------------------------------------------

async function main() {
  const [recording, robot] = await Promise.all([loadRecording(recordingUrl), loadRobot(urdfUrl)]);
  const period = Number(recording.meta.control_period_s) || 0.032;
  document.getElementById("title").textContent =
    `${recording.meta.robot ?? "robot"}: ${recording.meta.task ?? ""} from ${recording.meta.pose ?? ""}`;
  document.getElementById("about").textContent =
    `${recording.ticks} ticks of ${period * 1000} ms, seed ${recording.meta.seed ?? "?"}, ${recording.meta.engine ?? ""}`;
  const view = buildScene(document.getElementById("scene"), recording, robot);
  const scrub = document.getElementById("scrub");
  const play = document.getElementById("play");
  const speed = document.getElementById("speed");
  const clock = document.getElementById("clock");
  const strip = document.getElementById("strip");
  scrub.max = String(recording.ticks - 1);
  if (params.get("speed")) speed.value = params.get("speed");

  let tick = 0;
  let playing = false;
  let clockS = 0;
  const show = (t) => {
    tick = Math.max(0, Math.min(recording.ticks - 1, t));
    const p = recording.topics["/trunk_pose"][tick].pose;
    robot.position.set(p.position.x, p.position.y, p.position.z);
    robot.quaternion.set(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
    const joints = recording.topics["/joints"][tick];
    for (let j = 0; j < joints.name.length; ++j) {
      if (joints.position[j] !== null && robot.joints[joints.name[j]]) robot.setJointValue(joints.name[j], joints.position[j]);
    }
    // the camera follows the trunk over the floor
    const target = new THREE.Vector3(p.position.x, p.position.z, -p.position.y);
    view.controls.target.lerp(target, tick === 0 ? 1 : 0.2);
    scrub.value = String(tick);
    clock.textContent = `tick ${tick} / ${recording.ticks}  (${((tick + 1) * period).toFixed(3)} s)`;
    drawStrip(strip, recording, tick);
    const q = robot.quaternion;
    status.textContent =
      `ticks ${recording.ticks} tick ${tick} trunk ${robot.position.x} ${robot.position.y} ${robot.position.z}` +
      ` ${q.x} ${q.y} ${q.z} ${q.w}`;
  };
  view.camera.position.set(0.55, 0.35, 0.65);
  show(0);
  view.camera.position.add(view.controls.target);

  scrub.addEventListener("input", () => {
    playing = false;
    play.textContent = "Play";
    show(Number(scrub.value));
  });
  play.addEventListener("click", () => {
    playing = !playing;
    if (playing && tick >= recording.ticks - 1) tick = 0;
    clockS = tick * period;
    play.textContent = playing ? "Pause" : "Play";
  });

  let last = performance.now();
  const frame = (now) => {
    const dt = (now - last) / 1000;
    last = now;
    if (playing) {
      clockS += dt * Number(speed.value);
      const t = Math.floor(clockS / period);
      if (t >= recording.ticks) {
        playing = false;
        play.textContent = "Play";
        show(recording.ticks - 1);
      } else if (t !== tick) {
        show(t);
      }
    }
    view.controls.update();
    view.renderer.render(view.scene, view.camera);
    requestAnimationFrame(frame);
  };
  const at = params.get("tick");
  if (at !== null) show(Number(at));
  else if (params.get("play") !== "0") {
    playing = true;
    play.textContent = "Pause";
  }
  view.controls.update();
  view.renderer.render(view.scene, view.camera);
  // what a person sees, counted: pixels of the robot's limb colour in the drawn scene
  const gl = view.renderer.getContext();
  const w = gl.drawingBufferWidth;
  const h = gl.drawingBufferHeight;
  const pixels = new Uint8Array(4 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  let robotPixels = 0;
  for (let i = 0; i < pixels.length; i += 4) {
    if (pixels[i + 2] > pixels[i] + 40 && pixels[i + 2] > pixels[i + 1] + 20) ++robotPixels;
  }
  status.textContent += ` robot_pixels ${robotPixels} of ${w * h}`;
  document.body.dataset.ready = "1";
  requestAnimationFrame(frame);
}

main().catch((e) => {
  if (document.body.dataset.ready !== "error") {
    status.textContent = `error: ${e.message}`;
    document.body.dataset.ready = "error";
  }
});
