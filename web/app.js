// augscope web viewer, second part (boot.js, the first, made the renderer). Reads
// window.AUGSCOPE_DATA (data.js, written by `augscope export-web`; format in web/README.md) and draws
// one step of one augmentation with three.js (classic scripts, so the folder works from file://);
// the steps' contact marks come after the first frame, from contacts.js. The page only places what the data gives: forward
// kinematics, contact marks and penetration checks were done in C++.
//
// State in the URL hash: #run=0&aug=3&step=40&hide=bbox,contacts&camera=engine&robot=-1&ui=0
// (step: a trace step, or "result"; hide: arrow groups (target, bbox, valid, occupancy,
// delta_min_distance, robot, total) and layers (rope, original, target_ghost, robot_model,
// grippers, workspace, contacts, penetrations); ui=0 hides the panels, so the
// canvas alone fills the window).
"use strict";

(function () {
  try {
    main();
  } catch (e) {
    // A file:// page reports its own scripts' errors as "Script error.": name it here.
    window.augscopeReport(e && e.stack ? e.stack : e);
  }
})();

function main() {
  const boot = window.augscopeBoot;
  if (!boot) return;  // boot.js reported why
  const bench = parseInt(new URLSearchParams(location.hash.slice(1)).get("bench"), 10);
  const marks = Object.assign({}, boot.marks, { start: performance.now() });
  window.augscopeTimings = marks;
  const data = window.AUGSCOPE_DATA;
  const header = data.header;

  // ---- The binary buffers and their typed arrays: data.js's, and contacts.js's once loaded.
  function decode(text) {
    const raw = atob(text);
    const out = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; ++i) out[i] = raw.charCodeAt(i);
    return out;
  }
  const bytes = decode(data.binary);
  let deferredBytes = null;
  marks.decoded = performance.now();
  const kTypes = { f32: Float32Array, u32: Uint32Array, u16: Uint16Array, u8: Uint8Array };
  // null for an array of contacts.js before it has loaded.
  function arr(ref) {
    const buffer = ref.buffer === 1 ? deferredBytes : bytes;
    if (!buffer) return null;
    const T = kTypes[ref.type];
    return new T(buffer.buffer, ref.offset, ref.count);
  }

  const scene = header.scene;
  const radius = scene.rope_radius;
  const groups = header.groups;
  const kinds = header.contribution_kinds;
  // rigid_gradient holds these groups' gradients, 6 numbers each, in group order.
  const kRigidGroups = groups.filter((g) => !g.per_point).map((g) => g.name);
  const kLayers = [
    ["rope", "rope"], ["original", "original ghost"], ["target_ghost", "target ghost"],
    ["robot_model", "robot"], ["grippers", "grippers"], ["workspace", "workspace"],
    ["contacts", "contacts"], ["penetrations", "penetrations"],
  ];
  const kArrowLength = 0.12;  // the longest arrow of each kind, metres (render's --arrow-length)
  const { renderer, color3, lambert, unlit } = boot;
  const css = (c) => "rgb(" + c.map((v) => Math.round(255 * v)).join(",") + ")";

  // ---- State.
  const state = {
    run: 0, aug: 0, step: 0, camera: "", robot: -1,
    hidden: new Set(["contacts"]), ui: true, playing: false, pair: false,
  };
  const runs = header.runs;
  const currentRun = () => runs[state.run];
  const currentAug = () => currentRun().augmentations[state.aug];
  const stepCount = () => currentAug().steps.count;
  const atResult = () => state.step >= stepCount();

  function readHash() {
    const params = new URLSearchParams(location.hash.slice(1));
    const int = (key, fallback) => {
      const v = parseInt(params.get(key), 10);
      return Number.isFinite(v) ? v : fallback;
    };
    state.run = Math.min(Math.max(int("run", 0), 0), runs.length - 1);
    const augs = currentRun().augmentations;
    state.aug = Math.min(Math.max(int("aug", 0), 0), Math.max(augs.length - 1, 0));
    if (augs.length) {
      const step = params.get("step");
      state.step = step === "result" || step === null && stepCount() === 0 ? stepCount()
          : Math.min(Math.max(int("step", 0), 0), stepCount());
    }
    if (params.has("hide")) state.hidden = new Set(params.get("hide").split(",").filter((s) => s));
    const names = scene.cameras.map((c) => c.name);
    state.camera = names.includes(params.get("camera")) ? params.get("camera")
        : names.includes("engine") ? "engine" : names[0];
    state.robot = int("robot", -1);
    state.ui = params.get("ui") !== "0";
    state.pair = params.has("pair") ? params.get("pair") === "1" : !!header.side_by_side;
  }
  function writeHash() {
    const params = new URLSearchParams();
    params.set("run", state.run);
    params.set("aug", state.aug);
    params.set("step", atResult() ? "result" : state.step);
    params.set("hide", [...state.hidden].join(","));
    params.set("camera", state.camera);
    params.set("robot", state.robot);
    if (state.pair) params.set("pair", "1");
    if (!state.ui) params.set("ui", "0");
    const hash = "#" + params.toString().replace(/%2C/g, ",");
    if (location.hash !== hash) history.replaceState(null, "", hash);
    document.body.dataset.hash = hash;  // for the tests: the link that restores this view
  }

  // ---- three.js scene.
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableKeys = false;  // the arrow keys step the timeline
  let ready = false;  // no frame before the first update()
  controls.addEventListener("change", () => { if (ready) draw(); });

  function flatGeometry(ref) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(arr(ref.positions), 3));
    g.setIndex(new THREE.BufferAttribute(arr(ref.triangles), 1));
    const flat = g.toNonIndexed();  // flat faces, as render/ shades the low-poly meshes
    flat.computeVertexNormals();
    return flat;
  }
  // Every mesh is an InstancedMesh with boot.js's lambert or unlit material, so the page uses the
  // two shader programs boot.js compiled: software WebGL (SwiftShader) takes a good part of a
  // second per program.
  // One placed copy of a geometry (a pose of the robot's links: setPose).
  function single(geometry, material) {
    const mesh = new THREE.InstancedMesh(geometry.clone(), material, 1);  // see Instances
    mesh.setMatrixAt(0, new THREE.Matrix4());
    mesh.frustumCulled = false;
    return mesh;
  }
  const pose = new THREE.Matrix4();
  function setPose(mesh, a, offset) {
    pose.set(a[offset], a[offset + 1], a[offset + 2], a[offset + 3],
        a[offset + 4], a[offset + 5], a[offset + 6], a[offset + 7],
        a[offset + 8], a[offset + 9], a[offset + 10], a[offset + 11], 0, 0, 0, 1);
    mesh.setMatrixAt(0, pose);
    mesh.instanceMatrix.needsUpdate = true;
  }

  // Instanced meshes (one draw call per geometry and material; r111 has no per-instance colour),
  // refilled each frame: begin(), add(matrix)..., end(). They grow as needed.
  class Instances {
    constructor(geometry, material, renderOrder, parent) {
      // Its own copy: three.js r111 keeps the vertex attributes bound between two draws of one
      // geometry with one program, instance matrices included, so two instanced meshes sharing a
      // geometry would draw with the first one's matrices.
      this.geometry = geometry.clone();
      this.material = material;
      this.renderOrder = renderOrder || 0;
      this.parent = parent;
      this.mesh = null;
      this.n = 0;
      this.matrices = [];
    }
    begin() { this.n = 0; }
    add(matrix) {
      if (this.matrices.length <= this.n) this.matrices.push(new THREE.Matrix4());
      this.matrices[this.n++].copy(matrix);
    }
    end() {
      if (!this.mesh || this.mesh.capacity < this.n) {
        if (this.mesh) this.parent.remove(this.mesh);
        const capacity = Math.max(16, 2 * this.n);
        this.mesh = new THREE.InstancedMesh(this.geometry, this.material, capacity);
        this.mesh.capacity = capacity;
        this.mesh.renderOrder = this.renderOrder;
        this.mesh.frustumCulled = false;  // its bounds are the geometry's, not the instances'
        this.parent.add(this.mesh);
      }
      for (let i = 0; i < this.n; ++i) this.mesh.setMatrixAt(i, this.matrices[i]);
      this.mesh.count = this.n;
      this.mesh.visible = this.n > 0;
      this.mesh.instanceMatrix.needsUpdate = true;
    }
  }

  // Tubes: a cylinder per segment and a sphere per point (the rope's real radius).
  const cylinder = new THREE.CylinderBufferGeometry(1, 1, 1, 16, 1, true);
  const sphere = new THREE.SphereBufferGeometry(1, 16, 10);
  const up = new THREE.Vector3(0, 1, 0);
  const tmp = { m: new THREE.Matrix4(), q: new THREE.Quaternion(), s: new THREE.Vector3(),
    p: new THREE.Vector3(), d: new THREE.Vector3() };
  function placed(position, direction, sx, sy, sz) {
    if (direction) tmp.q.setFromUnitVectors(up, direction); else tmp.q.set(0, 0, 0, 1);
    return tmp.m.compose(position, tmp.q, tmp.s.set(sx, sy, sz));
  }
  class Tube {
    constructor(world, materials, r, renderOrder) {
      this.group = new THREE.Group();
      this.r = r;
      this.sets = materials.map((m) => [new Instances(sphere, m, renderOrder, this.group),
        new Instances(cylinder, m, renderOrder, this.group)]);
      world.add(this.group);
    }
    // polylines: [[THREE.Vector3...], ...]; materialOf(k): the material index of polyline k.
    set(polylines, materialOf) {
      for (const [a, b] of this.sets) { a.begin(); b.begin(); }
      const r = this.r, d = tmp.d;
      polylines.forEach((points, k) => {
        const [spheres, cylinders] = this.sets[materialOf ? materialOf(k) : k];
        points.forEach((p, i) => {
          spheres.add(placed(p, null, r, r, r));
          if (i === 0) return;
          d.subVectors(p, points[i - 1]);
          const length = d.length();
          if (length === 0) return;
          tmp.p.addVectors(p, points[i - 1]).multiplyScalar(0.5);
          cylinders.add(placed(tmp.p, d.divideScalar(length), r, length, r));
        });
      });
      for (const [a, b] of this.sets) { a.end(); b.end(); }
    }
    set visible(v) { this.group.visible = v; }
  }

  // Arrows: shaft + head, drawn over everything (render's default), one instanced pair per colour.
  const cone = new THREE.ConeBufferGeometry(1, 1, 12);
  const arrowMaterials = new Map();
  class Arrows {
    constructor(world) {
      this.group = new THREE.Group();
      this.sets = new Map();
      world.add(this.group);
    }
    set(rgb) {
      const key = rgb.join(",");
      if (!arrowMaterials.has(key)) {
        arrowMaterials.set(key, unlit(rgb, true));
      }
      if (!this.sets.has(key)) {
        const material = arrowMaterials.get(key);
        this.sets.set(key, [new Instances(cylinder, material, 10, this.group),
          new Instances(cone, material, 10, this.group)]);
      }
      return this.sets.get(key);
    }
    begin() { for (const [a, b] of this.sets.values()) { a.begin(); b.begin(); } }
    end() { for (const [a, b] of this.sets.values()) { a.end(); b.end(); } }
    // origin, vector: THREE.Vector3 (vector already scaled), rgb: [r, g, b].
    add(origin, vector, rgb, shaftRadius) {
      const [shafts, heads] = this.set(rgb);
      const length = vector.length();
      const dir = vector.clone().divideScalar(length);
      const head = Math.min(0.45 * length, 7 * shaftRadius);
      const neck = origin.clone().addScaledVector(dir, length - head);
      shafts.add(placed(origin.clone().add(neck).multiplyScalar(0.5), dir, shaftRadius,
          Math.max(length - head, 1e-9), shaftRadius));
      heads.add(placed(neck.clone().addScaledVector(dir, head / 2), dir, 2.5 * shaftRadius, head,
          2.5 * shaftRadius));
    }
  }

  function stateColors(n) {
    const a = scene.colors.rope_first, b = scene.colors.rope_last;
    const out = [];
    for (let s = 0; s < n; ++s) {
      const f = n > 1 ? s / (n - 1) : 0;
      out.push([0, 1, 2].map((k) => a[k] + f * (b[k] - a[k])));
    }
    return out;
  }
  function materials(colors, opacity) {
    // Ghosts write depth too, so their spheres and cylinders blend as one tube.
    return colors.map((c) => lambert(c, { transparent: opacity < 1, opacity }));
  }
  const maxStates = Math.max(...runs.map((r) => r.layout.states));
  const colors = stateColors(maxStates);
  const ropeMaterials = materials(colors, 1), originalMaterials = materials(colors, 0.28),
      targetMaterials = materials(colors, 0.14);
  const gripperMaterial = lambert(scene.colors.gripper);
  const collisionMaterial = unlit(scene.colors.collision, true);
  const markMaterials = header.supports.map((s) => unlit(s.color, true));
  markMaterials.push(unlit(scene.colors.original_contact, true));
  const meshGeometries = scene.meshes.map((m) => flatGeometry(m));
  const meshMaterials = scene.meshes.map((m) => lambert(m.color));
  const robotGeometries = header.robot ? header.robot.visuals.map((v) => flatGeometry(v)) : [];
  // The workspace box's edges, as thin tubes (about render's 1.5 px lines at the presets' distances).
  const workspaceMaterial = unlit([0.35, 0.35, 0.4], false);
  const workspaceEdges = (function () {
    const lo = scene.workspace.min, hi = scene.workspace.max;
    const corner = (i) => new THREE.Vector3(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
    const edges = [];
    for (let i = 0; i < 8; ++i) {
      for (const bit of [1, 2, 4]) if (!(i & bit)) edges.push([corner(i), corner(i | bit)]);
    }
    return edges;
  })();

  // Points of a flat Float32Array (n × 3) moved by a 3×4 matrix M (or none), as Vector3s.
  function moved(points, M, first, count) {
    const out = [];
    for (let i = first; i < first + count; ++i) {
      const x = points[3 * i], y = points[3 * i + 1], z = points[3 * i + 2];
      out.push(M ? new THREE.Vector3(M[0] * x + M[1] * y + M[2] * z + M[3],
          M[4] * x + M[5] * y + M[6] * z + M[7], M[8] * x + M[9] * y + M[10] * z + M[11])
        : new THREE.Vector3(x, y, z));
    }
    return out;
  }
  function ropesOf(points, M, states, perState) {
    const out = [];
    for (let s = 0; s < states; ++s) out.push(moved(points, M, s * perState, perState));
    return out;
  }
  const cache = new Map();  // typed arrays by run/aug
  function arrays(run, aug) {
    const key = run + "/" + aug;
    if (!cache.has(key)) {
      const a = runs[run].augmentations[aug];
      const s = a.steps, m = s.marks;
      // Contact arrays are null until contacts.js has loaded (the cache is cleared then).
      const marks = (mk) => ({
        contactOffsets: arr(mk.contact_offsets), contactSurface: arr(mk.contact_surface),
        contactNormal: arr(mk.contact_normal), contactSupport: arr(mk.contact_support),
        penetrationOffsets: arr(mk.penetration_offsets), penetrations: arr(mk.penetrations),
      });
      cache.set(key, {
        X: arr(s.X), phase: arr(s.phase), outer: arr(s.outer), cost: arr(s.cost), rigid: arr(s.rigid_gradient),
        offsets: arr(s.contribution_offsets), point: arr(s.contribution_point),
        kind: arr(s.contribution_kind), vector: arr(s.contribution_vector), marks: marks(m),
        resultRope: arr(a.result.rope), resultGrippers: arr(a.result.grippers),
        resultRobot: a.result.robot && { poses: arr(a.result.robot.poses), colliding: arr(a.result.robot.colliding) },
        resultMarks: marks(a.result.marks),
      });
    }
    return cache.get(key);
  }
  const runArrays = runs.map((r) => ({
    moved: arr(r.moved_points), rope: arr(r.original.rope), grippers: arr(r.original.grippers),
    robot: r.original.robot && { poses: arr(r.original.robot.poses), colliding: arr(r.original.robot.colliding) },
  }));

  function shown(name) { return !state.hidden.has(name); }

  // A pane: its own three.js scene of the environment, the robot and one augmentation's step.
  class Pane {
    constructor() {
      const world = this.world = new THREE.Scene();
      world.background = color3(scene.colors.background);
      this.headlight = boot.lights(world);
      meshGeometries.forEach((g, i) => world.add(single(g, meshMaterials[i])));
      this.workspace = new Tube(world, [workspaceMaterial], 0.0007);
      this.workspace.set(workspaceEdges, () => 0);
      // Robot: one mesh per link visual (own material: colliding links turn red).
      this.robotMeshes = robotGeometries.map((g) => {
        const mesh = single(g, lambert(scene.colors.robot));
        world.add(mesh);
        return mesh;
      });
      this.rope = new Tube(world, ropeMaterials, radius);
      this.originalGhost = new Tube(world, originalMaterials, radius, 1);
      this.targetGhost = new Tube(world, targetMaterials, radius, 1);
      this.grippers = new Tube(world, [gripperMaterial], 1.8 * radius);
      this.penetrations = new Tube(world, [collisionMaterial], 1.15 * radius, 5);
      this.contactDots = new Tube(world, markMaterials, 0.5 * radius, 9);
      this.originalDots = new Tube(world, markMaterials, 0.35 * radius, 9);
      this.arrows = new Arrows(world);
      this.frame = null;
    }
    light() {
      this.headlight.position.copy(camera.localToWorld(new THREE.Vector3(0.3, 0.6, 1)));
      this.headlight.target.position.copy(controls.target);
    }
      // Shows step k of augmentation augIndex of run runIndex (k ≥ its step count: the result).
      show(runIndex, augIndex, k) {
      const { rope, originalGhost, targetGhost, grippers, penetrations, contactDots, originalDots,
        robotMeshes, workspace } = this;
      const run = runs[runIndex], ra = runArrays[runIndex];
      const L = run.layout, P = L.rope_points, S = L.states;
      const aug = run.augmentations[augIndex];
      const a = arrays(runIndex, augIndex);
      const result = k >= aug.steps.count;
      const M = result ? null : a.X.subarray(12 * k, 12 * k + 12);
      const phase = result ? "check" : header.phases[a.phase[k]];
      const afterIk = result || phase === "ik" || phase === "check";
      const ropes = result ? ropesOf(a.resultRope, null, S, P) : ropesOf(ra.rope, M, S, P);
      rope.set(ropes);
      rope.visible = shown("rope");
      const grip = result ? ropesOf(a.resultGrippers, null, S, 2) : ropesOf(ra.grippers, M, S, 2);
      grippers.set(grip.map((g) => [g[0]]).concat(grip.map((g) => [g[1]])), () => 0);
      grippers.visible = shown("grippers");
      originalGhost.set(ropesOf(ra.rope, null, S, P));
      originalGhost.visible = shown("original");
      targetGhost.set(ropesOf(ra.rope, aug.target, S, P));
      targetGhost.visible = shown("target_ghost") && aug.method === "optimize";
      workspace.visible = shown("workspace");

      // Marks: contacts of the shown rope and the original; penetrating segments from IK on.
      const mk = result ? a.resultMarks : a.marks;
      const f = result ? 0 : k;
      const dots = [], normals = [];  // normals: 4 rope radii long, as render --contacts
      for (let i = mk.contactOffsets ? mk.contactOffsets[f] : 0;
        mk.contactOffsets && i < mk.contactOffsets[f + 1]; ++i) {
        dots.push({ p: moved(mk.contactSurface, null, i, 1), m: mk.contactSupport[i] });
        normals.push({ p: dots[dots.length - 1].p[0], n: moved(mk.contactNormal, null, i, 1)[0],
          color: header.supports[mk.contactSupport[i]].color });
      }
      contactDots.set(dots.map((d) => d.p), (i) => dots[i].m);
      contactDots.visible = shown("contacts");
      const orig = run.original.marks;
      const oo = arr(orig.contact_offsets), os = arr(orig.contact_surface), on = arr(orig.contact_normal);
      const od = [];
      for (let i = oo[0]; i < oo[1]; ++i) {
        od.push(moved(os, null, i, 1));
        if (shown("original")) {
          normals.push({ p: od[od.length - 1][0], n: moved(on, null, i, 1)[0], color: scene.colors.original_contact });
        }
      }
      originalDots.set(od, () => markMaterials.length - 1);
      originalDots.visible = shown("contacts") && shown("original");
      const segs = [];
      for (let i = mk.penetrationOffsets[f]; i < mk.penetrationOffsets[f + 1]; ++i) {
        const s = mk.penetrations[2 * i], seg = mk.penetrations[2 * i + 1];
        segs.push([ropes[s][seg], ropes[s][seg + 1]]);
      }
      penetrations.set(segs, () => 0);
      penetrations.visible = shown("penetrations");

      // Robot at one state: recorded joints (translucent) before IK, the IK solution after.
      const robot = afterIk ? a.resultRobot : ra.robot;
      const rs = state.robot < 0 ? S + state.robot : Math.min(state.robot, S - 1);
      const drawRobot = shown("robot_model") && robot && rs >= 0 && rs < S;
      robotMeshes.forEach((mesh, i) => {
        mesh.visible = !!drawRobot;
        if (!drawRobot) return;
        const V = robotMeshes.length;
        setPose(mesh, robot.poses, 12 * (rs * V + i));
        const red = robot.colliding[rs * V + i];
        mesh.material.color.copy(color3(red ? scene.colors.collision : scene.colors.robot));
        mesh.material.transparent = !afterIk;
        mesh.material.opacity = afterIk ? 1 : 0.4;
        mesh.material.depthWrite = afterIk;
      });

      // Arrows: per-point contributions at the moved points, rigid groups as their motion field at
      // every third recorded rope point; one length scale per kind (the longest is 0.12 m).
      const arrows = [];
      const q = (i) => moved(ra.moved, M, i, 1)[0];
      if (!result) {
        for (let i = a.offsets[k]; i < a.offsets[k + 1]; ++i) {
          const kind = kinds[a.kind[i]];
          const v = new THREE.Vector3(a.vector[3 * i], a.vector[3 * i + 1], a.vector[3 * i + 2]);
          const at = q(a.point[i]);
          const group = groups[kind.group].name;
          arrows.push({ group, rigid: false, point: a.point[i], kind: kind.name,
            origin: group === "robot" ? at.clone().sub(v) : at, vector: v, color: kind.color });
        }
        const c = moved(new Float32Array(run.centroid), M, 0, 1)[0];
        kRigidGroups.forEach((name, g) => {
          const stride = 6 * kRigidGroups.length;
          const G = a.rigid.subarray(stride * k + 6 * g, stride * k + 6 * g + 6);
          if (G.every((x) => x === 0)) return;
          const color = groups.find((x) => x.name === name).color;
          for (let s = 0; s < S; ++s) {
            for (let i = 0; i < P; i += 3) {
              const point = s * ((P - 1) * L.points_per_segment + 1) + i * L.points_per_segment;
              const p = q(point);
              const w = new THREE.Vector3(G[3], G[4], G[5]).cross(p.clone().sub(c));
              const v = new THREE.Vector3(G[0], G[1], G[2]).add(w).negate();
              arrows.push({ group: name, rigid: true, point, origin: p, vector: v, color });
            }
          }
        });
      }
      const visible = arrows.filter((x) => shown(x.group));
      const longest = [0, 0];
      for (const x of visible) longest[+x.rigid] = Math.max(longest[+x.rigid], x.vector.length());
      this.arrows.begin();
      for (const x of visible) {
        const scale = longest[+x.rigid] > 0 ? kArrowLength / longest[+x.rigid] : 1;
        const v = x.vector.clone().multiplyScalar(scale);
        const length = v.length();
        if (length === 0) continue;
        if (length < 1.5 * radius) v.multiplyScalar(1.5 * radius / length);
        this.arrows.add(x.origin, v, x.color, (x.rigid ? 0.15 : 0.25) * radius);
      }
      if (shown("contacts")) {
        for (const x of normals) this.arrows.add(x.p, x.n.clone().multiplyScalar(4 * radius), x.color, 0.12 * radius);
      }
      this.arrows.end();

      this.frame = { ropes, arrows, phase, k, result, run: runIndex, aug: augIndex };
    }
  }

  // The panes: one, or two side by side (pair=1: runs 0 and 1, one camera, one timeline, the
  // second run's step aligned by phase).
  const panes = [new Pane()];
  const paired = () => state.pair && runs.length >= 2;
  // The step of (run, aug) that corresponds to step k of the first pane's augmentation: the same
  // phase and outer iteration, at the same fraction of that block (the block's last step when
  // the other run has fewer outer iterations).
  function alignedStep(runIndex, augIndex) {
    const other = runs[runIndex].augmentations[augIndex];
    if (!other) return null;
    if (atResult() || other.steps.count === 0) return other.steps.count;
    const a = arrays(state.run, state.aug), b = arrays(runIndex, augIndex);
    const block = (x, k) => {
      let first = k, last = k;
      const same = (i) => x.phase[i] === x.phase[k] && x.outer[i] === x.outer[k];
      while (first > 0 && same(first - 1)) --first;
      while (last + 1 < x.phase.length && same(last + 1)) ++last;
      return [first, last];
    };
    const k = state.step;
    const [first, last] = block(a, k);
    const f = last > first ? (k - first) / (last - first) : 0;
    let match = -1;
    for (let i = 0; i < b.phase.length; ++i) {
      if (b.phase[i] !== a.phase[k]) continue;
      if (b.outer[i] <= a.outer[k]) match = i;  // the block of the same outer, else the last before
      if (b.outer[i] === a.outer[k]) break;
    }
    if (match < 0) return Math.min(k, other.steps.count - 1);
    const [bf, bl] = block(b, match);
    return bf + Math.round(f * (bl - bf));
  }

  function update() {
    if (!currentAug()) return;
    panes[0].show(state.run, state.aug, state.step);
    if (paired()) {
      if (panes.length < 2) panes.push(new Pane());
      const other = state.run === 0 ? 1 : 0;
      const aug = Math.min(state.aug, runs[other].augmentations.length - 1);
      if (aug >= 0) panes[1].show(other, aug, alignedStep(other, aug));
    }
    updatePanel();
    writeHash();
    draw();
  }

  // ---- Camera.
  function applyCamera() {
    const p = scene.cameras.find((c) => c.name === state.camera) || scene.cameras[0];
    if (!p) return;
    renderer.setSize(window.innerWidth, window.innerHeight);
    camera.fov = p.fov_y_deg;
    camera.aspect = paneWidth() / window.innerHeight;
    const d = Math.hypot(p.eye[0] - p.target[0], p.eye[1] - p.target[1], p.eye[2] - p.target[2]);
    camera.near = Math.min(0.01, 0.05 * d);  // render/camera.cpp's lookAt
    camera.far = 100 * d + 10;
    camera.up.set(p.up[0], p.up[1], p.up[2]);
    camera.position.set(p.eye[0], p.eye[1], p.eye[2]);
    controls.target.set(p.target[0], p.target[1], p.target[2]);
    camera.lookAt(controls.target);
    camera.updateProjectionMatrix();
    controls.update();
  }
  // Two panes split the window's width (the left one gets the odd pixel).
  function paneWidth() { return paired() ? Math.floor(window.innerWidth / 2) : window.innerWidth; }
  function resize() {
    renderer.setSize(window.innerWidth, window.innerHeight);
    camera.aspect = paneWidth() / window.innerHeight;
    camera.updateProjectionMatrix();
    draw();
  }

  let firstFrame = true;
  function draw() {
    const n = paired() ? 2 : 1, w = paneWidth(), h = window.innerHeight;
    renderer.setScissorTest(n > 1);
    for (let i = 0; i < n; ++i) {
      if (!panes[i]) continue;
      panes[i].light();
      renderer.setViewport(i * w, 0, w, h);
      renderer.setScissor(i * w, 0, w, h);
      renderer.render(panes[i].world, camera);
    }
    updateLabels();
    drawPlot();
    if (firstFrame) {
      firstFrame = false;
      // Load time to the first frame, drawn (finish: WebGL only queues the commands), for the
      // browser tests and docs/benchmarks.md.
      renderer.getContext().finish();
      document.body.dataset.firstFrameMs = performance.now().toFixed(1);
    }
  }

  // ---- Panel.
  const $ = (id) => document.getElementById(id);
  // Side by side: a label over each pane naming its run, augmentation, status and step.
  function updateLabels() {
    const labels = [$("label-a"), $("label-b")];
    labels.forEach((label, i) => {
      const f = paired() && panes[i] && panes[i].frame;
      label.style.display = f ? "block" : "none";
      if (!f) return;
      const run = runs[f.run], aug = run.augmentations[f.aug];
      // The first pane's label starts right of the panel.
      const left = i * paneWidth() + (i === 0 && state.ui ? 270 : 8);
      label.style.left = left + "px";
      label.style.maxWidth = ((i + 1) * paneWidth() - left - 24) + "px";
      label.className = "ui pane-label " + (aug.accepted ? "accepted" : "rejected");
      label.textContent = run.example + " (" + run.solver + " solver) aug " + aug.index + ": " +
          aug.status + (aug.reasons.length && !aug.accepted ? " (" + aug.reasons.join("; ") + ")" : "") +
          " · " + (f.result ? "result" : "step " + f.k + " " + f.phase);
    });
  }
  const augSelect = $("aug");
  runs.forEach((run, r) => {
    run.augmentations.forEach((a, i) => {
      const option = document.createElement("option");
      option.value = r + "/" + i;
      option.textContent = (runs.length > 1 ? run.example + " " : "") + "aug " + a.index + " · " + a.status;
      augSelect.appendChild(option);
    });
  });
  augSelect.addEventListener("change", () => {
    const [r, i] = augSelect.value.split("/").map(Number);
    selectAug(r, i);
  });
  function selectAug(r, i) {
    const step = atResult() ? Infinity : state.step;
    state.run = r;
    state.aug = i;
    state.step = Math.min(step, stepCount());
    update();
  }
  function checkbox(parent, name, label, rgb) {
    const l = document.createElement("label");
    const box = document.createElement("input");
    box.type = "checkbox";
    box.dataset.name = name;
    box.checked = shown(name);
    box.addEventListener("change", () => toggle(name, box.checked));
    l.appendChild(box);
    if (rgb) {
      const swatch = document.createElement("span");
      swatch.className = "swatch";
      swatch.style.background = css(rgb);
      l.appendChild(swatch);
    }
    l.appendChild(document.createTextNode(label));
    parent.appendChild(l);
  }
  groups.forEach((g) => checkbox($("groups"), g.name, g.label, g.color));
  kLayers.forEach(([name, label]) => checkbox($("layers"), name, label));
  function toggle(name, on) {
    if (on) state.hidden.delete(name); else state.hidden.add(name);
    update();
  }
  for (const c of scene.cameras) {
    const option = document.createElement("option");
    option.value = option.textContent = c.name;
    $("camera").appendChild(option);
  }
  $("camera").addEventListener("change", () => { state.camera = $("camera").value; applyCamera(); update(); });
  $("robot-state").addEventListener("change", () => { state.robot = parseInt($("robot-state").value, 10); update(); });
  $("save").addEventListener("click", () => {
    const link = document.createElement("a");
    link.download = "augscope_" + currentRun().example.replace(/[^A-Za-z0-9_.-]/g, "_") + "_aug" +
        currentAug().index + "_" + (atResult() ? "result" : "step" + state.step) + ".png";
    link.href = renderer.domElement.toDataURL("image/png");
    link.click();
  });

  function updatePanel() {
    const run = currentRun(), aug = currentAug();
    $("title").textContent = run.example + " (" + run.solver + " solver)";
    augSelect.value = state.run + "/" + state.aug;
    const status = $("status");
    status.textContent = "aug " + aug.index + " (attempt " + aug.attempt + ", seed " + aug.seed + "): " +
        aug.status + (aug.resim_error !== null ? ", resim " + (1000 * aug.resim_error).toFixed(1) + " mm" : "");
    status.className = aug.accepted ? "accepted" : "rejected";
    const reasons = $("reasons");
    reasons.replaceChildren(...aug.reasons.map((r) => {
      const li = document.createElement("li");
      li.textContent = r;
      return li;
    }));
    const a = arrays(state.run, state.aug);
    const lines = groups.map((g, i) => {
      const v = atResult() ? (i < 5 ? aug.final_costs[i] : i === 5 ? aug.final_costs[5] : aug.final_costs.slice(1, 5).reduce((x, y) => x + y, 0))
          : a.cost[7 * state.step + i];
      return g.label.padEnd(15) + (Number.isFinite(v) ? v.toExponential(2) : "-");
    });
    $("costs").textContent = "weighted cost" + (atResult() ? " (result)" : "") + "\n" + lines.join("\n");
    for (const box of document.querySelectorAll("fieldset input")) box.checked = shown(box.dataset.name);
    $("camera").value = state.camera;
    $("pair").checked = state.pair;
    $("pair-label").style.display = runs.length >= 2 ? "block" : "none";
    const rs = $("robot-state");
    if (rs.options.length !== run.layout.states) {
      rs.replaceChildren();
      for (let s = 0; s < run.layout.states; ++s) {
        const option = document.createElement("option");
        option.value = s - run.layout.states;
        option.textContent = "state " + s;
        rs.appendChild(option);
      }
    }
    rs.value = state.robot < 0 ? state.robot : state.robot - run.layout.states;
    const slider = $("slider");
    slider.max = stepCount();
    slider.value = state.step;
    $("step-label").textContent = atResult() ? "result (" + stepCount() + " steps)"
        : "step " + state.step + "/" + (stepCount() - 1) + " " + panes[0].frame.phase;
    $("play").textContent = state.playing ? "pause" : "play";
    document.body.classList.toggle("bare", !state.ui);
  }

  // ---- Cost plot: the weighted cost of each group per step (log scale), the step marked.
  const plot = $("plot");
  function plotX(step) { return 4 + (plot.width - 8) * (stepCount() > 1 ? step / (stepCount() - 1) : 0.5); }
  function drawPlot() {
    const ctx = plot.getContext("2d");
    ctx.clearRect(0, 0, plot.width, plot.height);
    const n = stepCount();
    if (!n) {
      ctx.fillStyle = "#888";
      ctx.fillText("no trace (result only)", 8, plot.height / 2);
      return;
    }
    const a = arrays(state.run, state.aug);
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < a.cost.length; ++i) {
      if (a.cost[i] > 0) { lo = Math.min(lo, Math.log10(a.cost[i])); hi = Math.max(hi, Math.log10(a.cost[i])); }
    }
    if (!(hi > lo)) { lo = -6; hi = 0; }
    lo = Math.max(lo, hi - 8);
    const y = (v) => plot.height - 4 - (plot.height - 8) * (Math.log10(v) - lo) / (hi - lo);
    groups.forEach((g, gi) => {
      if (!shown(g.name)) return;
      ctx.strokeStyle = css(g.color);
      ctx.lineWidth = g.name === "total" ? 2 : 1;
      ctx.beginPath();
      let pen = false;
      for (let s = 0; s < n; ++s) {
        const v = a.cost[7 * s + gi];
        if (!(v > 0)) { pen = false; continue; }
        const py = Math.max(2, y(v));
        if (pen) ctx.lineTo(plotX(s), py); else ctx.moveTo(plotX(s), py);
        pen = true;
      }
      ctx.stroke();
    });
    ctx.strokeStyle = "#000";
    ctx.lineWidth = 1;
    const x = atResult() ? plot.width - 2 : plotX(state.step);
    ctx.beginPath();
    ctx.moveTo(x, 0);
    ctx.lineTo(x, plot.height);
    ctx.stroke();
  }
  plot.addEventListener("click", (e) => {
    const n = stepCount();
    if (!n) return;
    const rect = plot.getBoundingClientRect();
    const f = (e.clientX - rect.left - 4) / (rect.width - 8);
    state.step = Math.min(Math.max(Math.round(f * (n - 1)), 0), n - 1);
    update();
  });

  // ---- Timeline and keys.
  function step(delta) {
    state.step = Math.min(Math.max(state.step + delta, 0), stepCount());
    update();
  }
  function nextAug(delta) {
    const flat = [];
    runs.forEach((run, r) => run.augmentations.forEach((_, i) => flat.push([r, i])));
    const at = flat.findIndex(([r, i]) => r === state.run && i === state.aug);
    const [r, i] = flat[(at + delta + flat.length) % flat.length];
    selectAug(r, i);
  }
  let timer = null;
  function play(on) {
    state.playing = on;
    clearInterval(timer);
    if (on) {
      if (atResult()) state.step = 0;
      timer = setInterval(() => {
        if (atResult()) { play(false); return; }
        step(1);
      }, 1000 / 30);
    }
    updatePanel();
  }
  $("play").addEventListener("click", () => play(!state.playing));
  $("prev").addEventListener("click", () => step(-1));
  $("next").addEventListener("click", () => step(1));
  $("slider").addEventListener("input", () => { state.step = parseInt($("slider").value, 10); update(); });
  const groupKeys = "1234567";
  window.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT" || e.ctrlKey || e.metaKey || e.altKey) return;
    const k = e.key;
    if (k === "ArrowRight" || k === "l") step(1);
    else if (k === "ArrowLeft" || k === "h") step(-1);
    else if (k === "Home") { state.step = 0; update(); }
    else if (k === "End") { state.step = stepCount(); update(); }
    else if (k === " ") play(!state.playing);
    else if (k === "n") nextAug(1);
    else if (k === "p") nextAug(-1);
    else if (k === "[" || k === "]") {
      const S = currentRun().layout.states;
      const rs = (state.robot < 0 ? S + state.robot : state.robot) + (k === "]" ? 1 : -1);
      state.robot = Math.min(Math.max(rs, 0), S - 1) - S;
      update();
    } else if (groupKeys.includes(k)) toggle(groups[groupKeys.indexOf(k)].name, !shown(groups[groupKeys.indexOf(k)].name));
    else if (k === "o") toggle("original", !shown("original"));
    else if (k === "t") toggle("target_ghost", !shown("target_ghost"));
    else if (k === "r") toggle("robot_model", !shown("robot_model"));
    else if (k === "c") {
      const names = scene.cameras.map((c) => c.name);
      state.camera = names[(names.indexOf(state.camera) + 1) % names.length];
      applyCamera();
      update();
    } else return;
    e.preventDefault();
  });

  // ---- Hover: the rope point under the mouse, its index and each objective's contribution.
  const hover = $("hover");
  renderer.domElement.addEventListener("mousemove", (e) => {
    // The pane under the mouse.
    const rect0 = renderer.domElement.getBoundingClientRect();
    const i = paired() && e.clientX - rect0.left >= paneWidth() ? 1 : 0;
    const frame = panes[i] && panes[i].frame;
    if (!frame) return;
    const rect = { left: rect0.left + i * paneWidth(), top: rect0.top, width: paneWidth(), height: rect0.height };
    const mx = e.clientX - rect.left, my = e.clientY - rect.top;
    let best = null, bestD = 12;
    frame.ropes.forEach((points, s) => points.forEach((p, i) => {
      const v = p.clone().project(camera);
      if (v.z > 1) return;
      const px = (v.x + 1) / 2 * rect.width, py = (1 - v.y) / 2 * rect.height;
      const d = Math.hypot(px - mx, py - my);
      if (d < bestD) { bestD = d; best = { s, i, p }; }
    }));
    if (!best) { hover.style.display = "none"; return; }
    const L = runs[frame.run].layout;
    const point = best.s * ((L.rope_points - 1) * L.points_per_segment + 1) + best.i * L.points_per_segment;
    const fmt = (v) => "[" + [v.x, v.y, v.z].map((x) => x.toExponential(2)).join(", ") + "]";
    const lines = ["state " + best.s + ", rope point " + best.i + " (moved point " + point + ")",
      "at " + fmt(best.p) + " m"];
    for (const x of frame.arrows) {
      if (x.point === point) lines.push((x.kind || x.group).padEnd(18) + fmt(x.vector));
    }
    if (lines.length === 2) lines.push(frame.result ? "(result: no contributions)" : "no contribution here");
    hover.textContent = lines.join("\n");
    hover.style.display = "block";
    hover.style.left = Math.min(e.clientX + 14, window.innerWidth - 330) + "px";
    hover.style.top = (e.clientY + 14) + "px";
  });
  renderer.domElement.addEventListener("mouseleave", () => { hover.style.display = "none"; });

  window.addEventListener("hashchange", () => { readHash(); applyCamera(); update(); });
  $("pair").addEventListener("change", () => { state.pair = $("pair").checked; resize(); update(); });
  window.addEventListener("resize", resize);
  marks.built = performance.now();
  readHash();
  applyCamera();
  const writeTimings = () => {
    document.body.dataset.timings = JSON.stringify(marks, (k, v) => typeof v === "number" ? +v.toFixed(1) : v);
  };
  function drawFirstFrame() {
    ready = true;
    if (currentAug()) update(); else draw();
    marks.first_frame = performance.now();
    writeTimings();
  }
  // #bench=N: step through N frames once everything has loaded (each update() renders one), for
  // the scrubbing frame rate.
  function runBench() {
    if (!(bench > 0 && stepCount() > 0)) return;
    const t0 = performance.now();
    for (let i = 0; i < bench; ++i) {
      state.step = (state.step + 1) % stepCount();
      update();
    }
    renderer.getContext().finish();
    marks.bench_ms_per_frame = (performance.now() - t0) / bench;
  }
  // The steps' contact marks: hidden by default and two thirds of the data, so they load after the
  // first frame, unless the first frame shows them. (A dynamically added script delays the page's
  // load event as a parsed one does, so a screenshot taken at load has them.)
  const showContactsFirst = shown("contacts");
  const script = document.createElement("script");
  script.src = "contacts.js";
  script.onload = () => {
    try {
      deferredBytes = decode(window.AUGSCOPE_DEFERRED);
      window.AUGSCOPE_DEFERRED = null;
      cache.clear();
      marks.contacts = performance.now();
      if (showContactsFirst) drawFirstFrame(); else if (shown("contacts")) update();
      runBench();
      writeTimings();
    } catch (e) {
      window.augscopeReport(e && e.stack ? e.stack : e);
    }
  };
  script.onerror = () => window.augscopeReport("contacts.js: could not be loaded (the steps' contact marks)");
  if (!showContactsFirst) drawFirstFrame();
  document.body.appendChild(script);
}
