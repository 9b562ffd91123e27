// The 3D view: the site (glTF from the station), the soil surface, the
// machine's spheres (one instanced mesh per link, posed by the link's world
// transform) coloured by link and by clearance, and the teeth path.
// World frame as the project's: metres, z up.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

// Tracks, house, boom, stick, bucket, then any attachments.
export const LINK_COLOURS = ['#5a5f66', '#f2b705', '#e8701a', '#2a9d8f', '#7b3fb8', '#3a6fd8', '#b8336a', '#2f8f2f'];
const CLEAR_RED = new THREE.Color('#ff1f1f');
const MAX_PATH_POINTS = 50000;

export class View3D {
  constructor(container) {
    this.container = container;
    // preserveDrawingBuffer: the tests read the pixels back from screenshots.
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color('#dfe7ef');
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 500);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.scene.add(new THREE.HemisphereLight('#ffffff', '#8a7a66', 1.6));
    const sun = new THREE.DirectionalLight('#ffffff', 1.6);
    sun.position.set(-6, -10, 14);
    this.scene.add(sun);
    this.links = [];
    this.k_m = 0.1;
    this.focus = new THREE.Vector3(4, 0, 0);
    this.addPath();
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
    this.orbitPreset();
    // Drawn on demand, at most 30 times a second: a machine without a GPU (software WebGL) has the
    // controller running beside the browser.
    this.dirty = true;
    this.controls.addEventListener('change', () => { this.dirty = true; });
    let last = 0;
    const loop = (now) => {
      if (this.dirty && now - last >= 33) {
        this.dirty = false;
        last = now;
        this.renderer.render(this.scene, this.camera);
      }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  addPath() {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(MAX_PATH_POINTS * 3), 3));
    geometry.setDrawRange(0, 0);
    this.path = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: '#e6007e' }));
    this.path.frustumCulled = false;
    this.pathCount = 0;
    this.scene.add(this.path);
  }

  clearPath() { this.pathCount = 0; this.path.geometry.setDrawRange(0, 0); this.dirty = true; }

  addPathPoint(p) {
    if (this.pathCount >= MAX_PATH_POINTS) return;
    const a = this.path.geometry.attributes.position;
    a.setXYZ(this.pathCount++, p[0], p[1], p[2]);
    a.needsUpdate = true;
    this.path.geometry.setDrawRange(0, this.pathCount);
    this.dirty = true;
  }

  setModel(model, k_m) {
    this.k_m = k_m;
    const sphere = new THREE.SphereGeometry(1, 16, 10);
    const m = new THREE.Matrix4();
    model.links.forEach((link, l) => {
      const base = new THREE.Color(LINK_COLOURS[l % LINK_COLOURS.length]);
      const material = new THREE.MeshLambertMaterial({ color: base.clone() });
      const mesh = new THREE.InstancedMesh(sphere, material, Math.max(1, link.spheres.length));
      link.spheres.forEach(([x, y, z, r], i) => mesh.setMatrixAt(i, m.makeScale(r, r, r).setPosition(x, y, z)));
      mesh.count = link.spheres.length;
      mesh.frustumCulled = false;
      const group = new THREE.Group();
      group.matrixAutoUpdate = false;
      group.add(mesh);
      group.visible = false;
      this.scene.add(group);
      this.links.push({ name: link.name, spheres: link.spheres, group, material, base });
    });
  }

  // A moment: L (one 3x4 row-major world transform per link), cl (mm per link), teeth.
  setPose(sample) {
    this.links.forEach((link, l) => {
      const t = sample.L[l];
      if (!t) return;
      link.group.matrix.set(t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[9], t[10], t[11], 0, 0, 0, 1);
      link.group.matrixWorldNeedsUpdate = true;
      link.group.visible = true;
      link.material.color.copy(this.clearanceColour(link.base, sample.cl ? sample.cl[l] : undefined));
    });
    if (sample.teeth) this.focus.set(sample.teeth[0], sample.teeth[1], sample.teeth[2]);
    this.dirty = true;
  }

  // The link's own colour while clear of 2k, red at k and below.
  clearanceColour(base, clearance_mm) {
    if (clearance_mm === undefined || clearance_mm === null) return base;
    const k = this.k_m * 1000;
    const f = Math.min(1, Math.max(0, (2 * k - clearance_mm) / k));
    return base.clone().lerp(CLEAR_RED, f);
  }

  setSoil(soil) {
    const { nx, ny, x0, y0, cell, z } = soil;
    const positions = new Float32Array(nx * ny * 3);
    for (let iy = 0; iy < ny; ++iy) {
      for (let ix = 0; ix < nx; ++ix) {
        const i = iy * nx + ix;
        positions.set([x0 + (ix + 0.5) * cell, y0 + (iy + 0.5) * cell, z[i] / 1000], 3 * i);
      }
    }
    const index = [];
    for (let iy = 0; iy + 1 < ny; ++iy) {
      for (let ix = 0; ix + 1 < nx; ++ix) {
        const a = iy * nx + ix, b = a + 1, c = a + nx, d = c + 1;
        index.push(a, b, d, a, d, c);
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setIndex(index);
    geometry.computeVertexNormals();
    // See-through, so the stencils and the bucket below the ground stay in view.
    const material = new THREE.MeshLambertMaterial({ color: '#a07850', side: THREE.DoubleSide, transparent: true,
      opacity: 0.72, depthWrite: false });
    if (this.soil) this.scene.remove(this.soil.mesh);
    this.soil = { mesh: new THREE.Mesh(geometry, material), initial: Float32Array.from(z), nx };
    this.scene.add(this.soil.mesh);
  }

  // cells: [[index, z_mm], ...].
  updateSoil(cells) {
    if (!this.soil) return;
    const a = this.soil.mesh.geometry.attributes.position;
    for (const [i, z] of cells) if (i >= 0 && i < a.count) a.setZ(i, z / 1000);
    a.needsUpdate = true;
    this.dirty = true;
    if (!this.soilNormalsTimer) {
      // Normals are the costly part: at most a few times a second.
      this.soilNormalsTimer = setTimeout(() => {
        this.soilNormalsTimer = null;
        this.soil.mesh.geometry.computeVertexNormals();
        this.dirty = true;
      }, 200);
    }
  }

  resetSoil() {
    if (!this.soil) return;
    const a = this.soil.mesh.geometry.attributes.position;
    for (let i = 0; i < a.count; ++i) a.setZ(i, this.soil.initial[i] / 1000);
    a.needsUpdate = true;
    this.soil.mesh.geometry.computeVertexNormals();
  }

  async loadSite(url) {
    const gltf = await new GLTFLoader().loadAsync(url);
    gltf.scene.traverse((o) => {
      if (o.isMesh) o.material.depthWrite = !o.material.transparent;
    });
    this.scene.add(gltf.scene);
    this.dirty = true;
  }

  floorGrid(z) {
    const grid = new THREE.GridHelper(40, 40, '#8895a5', '#b8c2cf');
    grid.rotation.x = Math.PI / 2;
    grid.position.z = z;
    this.scene.add(grid);
  }

  // Presets look at the bucket: the arm plane from the side, or from above.
  sidePreset() { this.look(new THREE.Vector3(0, -1, 0.08), 16); }
  planPreset() { this.look(new THREE.Vector3(0.001, 0, 1), 22); }
  orbitPreset() { this.look(new THREE.Vector3(-0.8, -1, 0.7), 20); }

  look(direction, distance) {
    const target = new THREE.Vector3(this.focus.x * 0.5, this.focus.y * 0.5, Math.max(this.focus.z, -1));
    this.controls.target.copy(target);
    this.camera.position.copy(target).addScaledVector(direction.normalize(), distance);
    this.camera.lookAt(target);
    this.controls.update();
    this.dirty = true;
  }

  // Where a world point lands on the canvas, in CSS pixels from its top left (for the tests).
  project(x, y, z) {
    this.camera.updateMatrixWorld();
    const p = new THREE.Vector3(x, y, z).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return { x: r.left + (p.x + 1) / 2 * r.width, y: r.top + (1 - p.y) / 2 * r.height, depth: p.z };
  }

  // The world centre of sphere i of link l as the view placed it.
  sphereCentre(l, i) {
    const [x, y, z] = this.links[l].spheres[i];
    return new THREE.Vector3(x, y, z).applyMatrix4(this.links[l].group.matrix);
  }
}
