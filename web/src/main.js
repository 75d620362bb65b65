// voxprm's scene viewer. The page that voxprm writes holds the scene as JSON in
// <script id="voxprm-scene" type="application/json"> (see src/voxprm/scene/html_viewer.h for the
// layout) and this script, bundled with three.js. It builds the 3D scene, the controls (play,
// pause, scrub, speed, layer toggles) and exposes window.voxprmViewer for scripts and tests.
// Nothing is fetched: every byte the page needs is inside it.
import {
  BufferAttribute,
  BufferGeometry,
  Box3,
  Color,
  DirectionalLight,
  DoubleSide,
  EdgesGeometry,
  Group,
  HemisphereLight,
  Line,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshStandardMaterial,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Quaternion,
  Scene,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { buildUi } from './ui.js';

function decode(b64, Type) {
  const text = atob(b64 || '');
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  return new Type(bytes.buffer);
}

function rgb(c) {
  return new Color().setRGB(c[0] / 255, c[1] / 255, c[2] / 255, 'srgb');
}

function meshGeometry(m) {
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(decode(m.positions, Float32Array), 3));
  g.setIndex(new BufferAttribute(decode(m.indices, Uint32Array), 1));
  g.computeBoundingBox();
  g.computeBoundingSphere();
  return g;
}

function setPose(object, pose) {
  object.position.set(pose.p[0], pose.p[1], pose.p[2]);
  object.quaternion.set(pose.q[0], pose.q[1], pose.q[2], pose.q[3]);
}

/// The robot's pose at normalised arc length u: lerp / slerp inside the segment around u.
class PathSampler {
  constructor(path) {
    this.n = path.count;
    this.p = decode(path.positions, Float32Array);
    this.q = decode(path.quaternions, Float32Array);
    this.u = decode(path.u, Float32Array);
  }
  apply(object, u) {
    const n = this.n;
    let j = 1;
    while (j < n - 1 && this.u[j] <= u) ++j;
    if (n === 1) j = 0;
    const i = Math.max(0, j - 1);
    const span = this.u[j] - this.u[i];
    const t = n === 1 || span <= 0 ? 0 : Math.min(1, Math.max(0, (u - this.u[i]) / span));
    const a = new Vector3(this.p[3 * i], this.p[3 * i + 1], this.p[3 * i + 2]);
    const b = new Vector3(this.p[3 * j], this.p[3 * j + 1], this.p[3 * j + 2]);
    object.position.copy(a.lerp(b, t));
    const qa = new Quaternion(this.q[4 * i], this.q[4 * i + 1], this.q[4 * i + 2], this.q[4 * i + 3]);
    const qb = new Quaternion(this.q[4 * j], this.q[4 * j + 1], this.q[4 * j + 2], this.q[4 * j + 3]);
    object.quaternion.slerpQuaternions(qa, qb, t);
  }
  polyline() {
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(this.p, 3));
    return g;
  }
}

function fail(message) {
  const div = document.createElement('div');
  div.textContent = 'voxprm viewer: ' + message;
  div.style.cssText = 'font:16px sans-serif;padding:2em;color:#a00';
  document.body.appendChild(div);
  window.voxprmViewer = { ready: false, error: message };
}

function main() {
  const element = document.getElementById('voxprm-scene');
  if (!element) return fail('no scene data in the page');
  const data = JSON.parse(element.textContent);

  let renderer;
  try {
    renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    return fail('WebGL is not available in this browser (' + e.message + ')');
  }
  document.body.style.cssText = 'margin:0;overflow:hidden;background:#eef1f4';
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.domElement.style.display = 'block';
  document.body.appendChild(renderer.domElement);

  const scene = new Scene();
  scene.background = new Color(0xeef1f4);
  const camera = new PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.01, 1e7);
  scene.add(new HemisphereLight(0xffffff, 0x8d8d8d, 1.6));
  const sun = new DirectionalLight(0xffffff, 1.8);
  camera.add(sun);
  sun.position.set(0.3, 1, 0.5);
  scene.add(camera);

  // Every toggleable layer: {name, kind, count, object}.
  const layers = [];
  const addLayer = (name, kind, count, object, visible = true) => {
    object.name = name;
    object.visible = visible;
    scene.add(object);
    layers.push({ name, kind, count, object });
    return object;
  };

  let worldMaterial = null;
  if (data.world) {
    const geometry = meshGeometry(data.world);
    worldMaterial = new MeshStandardMaterial({
      color: rgb(data.colors.world),
      flatShading: true,
      side: DoubleSide,
      transparent: true,
      opacity: 0.45,
      depthWrite: false,
      roughness: 0.9,
      metalness: 0,
    });
    const group = new Group();
    group.add(new Mesh(geometry, worldMaterial));
    const edges = new LineSegments(
      new EdgesGeometry(geometry, 25),
      new LineBasicMaterial({ color: 0x555a60, transparent: true, opacity: 0.6 }),
    );
    group.add(edges);
    addLayer('world', 'mesh', data.world.triangles, group);
  }

  let robot = null;
  let robotGeometry = null;
  const robotMaterial = (c, opacity) =>
    new MeshStandardMaterial({
      color: rgb(c),
      flatShading: true,
      side: DoubleSide,
      transparent: opacity < 1,
      opacity,
      depthWrite: opacity >= 1,
      roughness: 0.6,
      metalness: 0,
    });
  if (data.robot) {
    robotGeometry = meshGeometry(data.robot);
    robot = addLayer('robot', 'mesh', data.robot.triangles, new Mesh(robotGeometry, robotMaterial(data.colors.robot, 1)));
    if (data.start) setPose(robot, data.start);
    for (const [name, pose, color] of [
      ['start', data.start, data.colors.start],
      ['goal', data.goal, data.colors.goal],
    ]) {
      if (!pose) continue;
      const m = new Mesh(robotGeometry, robotMaterial(color, 0.55));
      setPose(m, pose);
      addLayer(name, 'pose', 1, m);
    }
    if (data.ghosts.length > 0) {
      const group = new Group();
      const material = robotMaterial(data.colors.robot, 0.18);
      for (const pose of data.ghosts) {
        const m = new Mesh(robotGeometry, material);
        setPose(m, pose);
        group.add(m);
      }
      addLayer('ghosts', 'poses', data.ghosts.length, group, false);
    }
  }

  let sampler = null;
  if (data.path) {
    sampler = new PathSampler(data.path);
    const line = new Line(sampler.polyline(), new LineBasicMaterial({ color: 0x1f2a44 }));
    addLayer('path', 'line', data.path.count, line);
  }

  for (const set of data.pointSets) {
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(decode(set.positions, Float32Array), 3));
    g.setAttribute('color', new BufferAttribute(decode(set.colors, Uint8Array), 3, true));
    // Without attenuation the size is in framebuffer pixels: scale CSS pixels by the pixel ratio.
    const m = new PointsMaterial({
      size: set.sizePx * (window.devicePixelRatio || 1),
      sizeAttenuation: false,
      vertexColors: true,
    });
    addLayer(set.name, 'points', set.count, new Points(g, m), set.visible);
  }
  for (const set of data.lineSets) {
    const perSegment = decode(set.colors, Uint8Array);
    const perVertex = new Uint8Array(perSegment.length * 2);
    for (let s = 0; s < set.count; ++s)
      for (let k = 0; k < 3; ++k) {
        perVertex[6 * s + k] = perSegment[3 * s + k];
        perVertex[6 * s + 3 + k] = perSegment[3 * s + k];
      }
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(decode(set.positions, Float32Array), 3));
    g.setAttribute('color', new BufferAttribute(perVertex, 3, true));
    const m = new LineBasicMaterial({ vertexColors: true });
    addLayer(set.name, 'lines', set.count, new LineSegments(g, m), set.visible);
  }

  // Frame everything: look at the centre of the bounds from above and to the side.
  const bounds = new Box3();
  for (const l of layers) bounds.expandByObject(l.object);
  if (bounds.isEmpty()) bounds.set(new Vector3(-1, -1, -1), new Vector3(1, 1, 1));
  const center = bounds.getCenter(new Vector3());
  const radius = Math.max(bounds.getSize(new Vector3()).length() / 2, 1e-6);
  camera.position.copy(center).add(new Vector3(0.55, 0.6, 1.0).normalize().multiplyScalar(radius * 2.6));
  camera.near = radius / 1000;
  camera.far = radius * 100;
  camera.updateProjectionMatrix();
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();

  const state = { u: 0, playing: false, speed: 1, last: null };
  const duration = data.durationS > 0 ? data.durationS : 10;

  const render = () => renderer.render(scene, camera);
  const setTime = (u) => {
    state.u = Math.min(1, Math.max(0, Number(u) || 0));
    if (robot && sampler) sampler.apply(robot, state.u);
    ui.showTime(state.u, duration);
    render();
  };

  const ui = buildUi({
    title: data.title,
    layers: layers.map((l) => ({ name: l.name, kind: l.kind, count: l.count, visible: l.object.visible })),
    pointSets: data.pointSets,
    hasPath: !!sampler,
    onPlay: () => api.play(),
    onPause: () => api.pause(),
    onScrub: (u) => {
      api.pause();
      setTime(u);
    },
    onSpeed: (s) => api.setSpeed(s),
    onToggle: (name, on) => api.setVisible(name, on),
    onWorldOpacity: worldMaterial
      ? (a) => {
          worldMaterial.opacity = a;
          worldMaterial.transparent = a < 1;
          worldMaterial.depthWrite = a >= 1;
          worldMaterial.needsUpdate = true;
          render();
        }
      : null,
    worldOpacity: worldMaterial ? worldMaterial.opacity : 1,
  });

  const api = {
    ready: true,
    objectCount: layers.length,
    objects: layers.map((l) => ({ name: l.name, kind: l.kind, count: l.count })),
    setTime,
    time: () => state.u,
    play() {
      if (!sampler) return;
      if (state.u >= 1) setTime(0);
      state.playing = true;
      state.last = null;
      ui.showPlaying(true);
    },
    pause() {
      state.playing = false;
      ui.showPlaying(false);
    },
    playing: () => state.playing,
    setSpeed(s) {
      state.speed = Math.max(0, Number(s) || 0);
      ui.showSpeed(state.speed);
    },
    visible(name) {
      const l = layers.find((x) => x.name === name);
      return l ? l.object.visible : undefined;
    },
    setVisible(name, on) {
      const l = layers.find((x) => x.name === name);
      if (!l) return false;
      l.object.visible = !!on;
      ui.showVisible(name, !!on);
      render();
      return true;
    },
    /// The robot's bounding box projected to CSS pixels {x0, y0, x1, y1}, or null.
    robotScreenBox() {
      if (!robot) return null;
      robot.updateMatrixWorld(true);
      const box = new Box3().setFromObject(robot);
      const rect = renderer.domElement.getBoundingClientRect();
      let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
      for (let k = 0; k < 8; ++k) {
        const v = new Vector3(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
        v.project(camera);
        const x = rect.left + ((v.x + 1) / 2) * rect.width;
        const y = rect.top + ((1 - v.y) / 2) * rect.height;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x);
        y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
      return { x0, y0, x1, y1 };
    },
    /// Moves the camera towards (f > 1) or away from (f < 1) the orbit target.
    zoom(f) {
      const k = Number(f);
      if (!(k > 0)) return;
      camera.position.sub(controls.target).multiplyScalar(1 / k).add(controls.target);
      controls.update();
      render();
    },
    render,
  };
  window.voxprmViewer = api;

  // Centre the scene in the part of the window the panel leaves free.
  const layout = () => {
    const w = window.innerWidth, h = window.innerHeight;
    camera.aspect = w / h;
    const panel = ui.panelWidth();
    if (panel > 0 && w > 2.5 * panel) camera.setViewOffset(w, h, -panel / 2, 0, w, h);
    else camera.clearViewOffset();
    camera.updateProjectionMatrix();
    renderer.setSize(w, h);
  };
  layout();
  window.addEventListener('resize', () => {
    layout();
    render();
  });
  window.addEventListener('keydown', (e) => {
    if (e.target !== document.body) return;
    if (e.code === 'Space') {
      e.preventDefault();
      state.playing ? api.pause() : api.play();
    } else if (e.key === 'h') {
      ui.toggle();
      layout();
      render();
    }
  });

  const frame = (now) => {
    if (state.playing) {
      if (state.last !== null) {
        let u = state.u + ((now - state.last) / 1000) * (state.speed / duration);
        if (u > 1) u -= Math.floor(u);
        setTime(u);
      }
      state.last = now;
    }
    controls.update();
    render();
    requestAnimationFrame(frame);
  };
  setTime(0);
  requestAnimationFrame(frame);
}

main();
