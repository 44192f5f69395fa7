// augscope web viewer, first part: the WebGL renderer, the page's two kinds of material and its
// lights, one small warm-up draw with every material state the page uses, and the cost plot's
// canvas. index.html runs it before data.js, so software WebGL (SwiftShader) creates its context
// and compiles its shader programs and pipelines while the data script is still streaming in;
// app.js (the second part) then draws its first frame with all of them ready.
"use strict";

window.augscopeBoot = (function () {
  try {
    return boot();
  } catch (e) {
    window.augscopeReport(e && e.stack ? e.stack : e);
    return null;
  }
})();

function boot() {
  const marks = { boot: performance.now() };
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.setClearColor(0xffffff);
  document.getElementById("view").appendChild(renderer.domElement);
  marks.context = performance.now();
  // The cost plot's 2D canvas: its first stroke sets up the canvas's GPU resources, which costs
  // up to 0.2 s in the first frame otherwise.
  const plot = document.getElementById("plot").getContext("2d");
  plot.fillRect(0, 0, 1, 1);
  plot.clearRect(0, 0, 1, 1);

  const color3 = (c) => new THREE.Color(c[0], c[1], c[2]);
  // Lit meshes: double-sided Lambert (options: transparent, opacity, depthWrite).
  function lambert(rgb, options) {
    return new THREE.MeshLambertMaterial(Object.assign({ color: color3(rgb), side: THREE.DoubleSide }, options));
  }
  // Arrows, marks and the workspace: unlit; onTop draws over everything (render's default).
  function unlit(rgb, onTop) {
    return new THREE.MeshBasicMaterial({ color: color3(rgb), side: THREE.DoubleSide, depthTest: !onTop, depthWrite: !onTop });
  }
  // An ambient light, a light from above the lens (the returned one; placed from the camera each
  // frame) and a fixed key light.
  function lights(world) {
    world.add(new THREE.AmbientLight(0xffffff, 0.45));
    const headlight = new THREE.DirectionalLight(0xffffff, 0.55);
    world.add(headlight);
    world.add(headlight.target);
    const key = new THREE.DirectionalLight(0xffffff, 0.25);
    key.position.set(0.3, -0.5, 1);
    world.add(key);
    return headlight;
  }

  // The warm-up: every mesh of the page is an InstancedMesh with one of these states (opaque,
  // translucent with and without depth writes, unlit with and without depth test), drawn once into
  // a corner and cleared, in both vertex layouts the page has: three.js's indexed primitives
  // (tubes, arrows) and flat-shaded unindexed meshes with normals only (scene and robot). Keeping
  // the materials keeps three.js's programs for app.js's.
  const world = new THREE.Scene();
  lights(world);
  const white = [1, 1, 1];
  const states = [lambert(white), lambert(white, { transparent: true, opacity: 0.5 }),
    lambert(white, { transparent: true, opacity: 0.5, depthWrite: false }), unlit(white, false),
    unlit(white, true)];
  const indexed = new THREE.SphereBufferGeometry(1, 6, 4);
  const flat = new THREE.BufferGeometry();
  flat.setAttribute("position", indexed.toNonIndexed().getAttribute("position"));
  flat.computeVertexNormals();
  for (const geometry of [indexed, flat]) {
    states.forEach((material, i) => {
      const mesh = new THREE.InstancedMesh(geometry.clone(), material, 1);
      mesh.setMatrixAt(0, new THREE.Matrix4());
      mesh.frustumCulled = false;
      mesh.renderOrder = i;
      world.add(mesh);
    });
  }
  const camera = new THREE.PerspectiveCamera(45, 1, 0.1, 10);
  camera.position.set(0, 0, 3);
  renderer.setViewport(0, 0, 8, 8);
  renderer.render(world, camera);
  renderer.setViewport(0, 0, window.innerWidth, window.innerHeight);
  renderer.clear();
  renderer.getContext().flush();
  marks.warmed = performance.now();
  return { renderer, color3, lambert, unlit, lights, marks, warmUp: states };
}
