// Draws one glTF/GLB model as a person would look at it in a glTF viewer: three.js's
// GLTFLoader (Draco through DRACOLoader), image-based light from RoomEnvironment plus one
// directional light, Khronos PBR Neutral tone mapping, on a white background. The camera looks
// at the centre of a bounding box from a fixed direction and distance, so two models framed
// from the same box render at the same scale and can be compared pixel by pixel.
//
// Query parameters: model (URL), frame (URL of the model whose box frames the camera; default
// the model itself), size (pixels, square), azimuth and elevation (degrees).
// Sets window.renderStatus to "rendered" when the canvas holds the image, or to
// "error: ..." when something failed; render.mjs waits for either.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { RoomEnvironment } from 'three/addons/environments/RoomEnvironment.js';

const params = new URLSearchParams(location.search);
const size = Number(params.get('size') ?? 512);
const azimuth = THREE.MathUtils.degToRad(Number(params.get('azimuth') ?? 30));
const elevation = THREE.MathUtils.degToRad(Number(params.get('elevation') ?? 20));
// The bounding sphere fills this fraction of the view's height, leaving a margin around it.
const kFill = 0.9;
const kFovDegrees = 40;
const kEnvironmentIntensity = 0.8;
// The environment map's cube size: 64 gives the same pictures as three's default 256 for the
// rough materials of the test models, for a sixteenth of the prefiltering work on the CPU.
const kEnvironmentSize = 64;

function fail(error) {
  window.renderStatus = 'error: ' + (error && error.message ? error.message : String(error));
}
window.addEventListener('error', (e) => fail(e.error ?? e.message));
window.addEventListener('unhandledrejection', (e) => fail(e.reason));

function makeLoader() {
  const draco = new DRACOLoader();
  draco.setDecoderPath('/node_modules/three/examples/jsm/libs/draco/');
  const loader = new GLTFLoader();
  loader.setDRACOLoader(draco);
  return loader;
}

// A camera on the sphere around `box`, looking at its centre from azimuth/elevation.
function frameCamera(box) {
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const radius = Math.max(sphere.radius, 1e-6);
  const fov = THREE.MathUtils.degToRad(kFovDegrees);
  const distance = radius / Math.sin(fov / 2) / kFill;
  const camera = new THREE.PerspectiveCamera(kFovDegrees, 1, distance - radius * 1.5, distance + radius * 1.5);
  camera.near = Math.max(camera.near, distance * 1e-3);
  const direction = new THREE.Vector3(
    Math.cos(elevation) * Math.sin(azimuth), Math.sin(elevation), Math.cos(elevation) * Math.cos(azimuth));
  camera.position.copy(sphere.center).addScaledVector(direction, distance);
  camera.lookAt(sphere.center);
  camera.updateProjectionMatrix();
  return camera;
}

function nextFrame() { return new Promise((resolve) => requestAnimationFrame(resolve)); }

async function main() {
  const canvas = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(size, size, false);
  renderer.setClearColor(0xffffff, 1);
  renderer.toneMapping = THREE.NeutralToneMapping;
  renderer.outputColorSpace = THREE.SRGBColorSpace;

  const loader = makeLoader();
  const gltf = await loader.loadAsync(params.get('model'));
  const model = gltf.scene;
  const frameFrom = params.get('frame') ? (await loader.loadAsync(params.get('frame'))).scene : model;
  frameFrom.updateMatrixWorld(true);
  const box = new THREE.Box3().setFromObject(frameFrom);
  if (box.isEmpty()) throw new Error('the scene has no geometry to frame');

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const pmrem = new THREE.PMREMGenerator(renderer);
  scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04, 0.1, 100, { size: kEnvironmentSize }).texture;
  // Dimmer than RoomEnvironment's default, so that a white surface facing the light stays
  // visibly darker than the white background (compare.mjs tells them apart).
  scene.environmentIntensity = kEnvironmentIntensity;
  const camera = frameCamera(box);
  // A key light above and beside the camera, so that faces at different angles differ in
  // brightness as well as in the environment's reflections.
  const key = new THREE.DirectionalLight(0xffffff, 1.0);
  key.position.copy(camera.position).add(new THREE.Vector3(-1, 2, 0).multiplyScalar(box.getSize(new THREE.Vector3()).length()));
  key.target.position.copy(box.getCenter(new THREE.Vector3()));
  scene.add(key, key.target, model);

  renderer.render(scene, camera);
  await nextFrame();
  renderer.render(scene, camera);
  await nextFrame();
  window.readPixels = () => readPixels(renderer);
  window.renderStatus = 'rendered';
}

// The canvas's pixels, RGBA rows from the top, base64: what the viewer shows. Read from the
// drawing buffer itself and encoded to PNG once, in Node, rather than by canvas.toDataURL.
function readPixels(renderer) {
  const gl = renderer.getContext();
  const width = gl.drawingBufferWidth, height = gl.drawingBufferHeight;
  const bottomUp = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, bottomUp);
  const rows = new Uint8Array(bottomUp.length);
  const stride = width * 4;
  for (let y = 0; y < height; ++y) rows.set(bottomUp.subarray((height - 1 - y) * stride, (height - y) * stride), y * stride);
  let text = '';
  for (let i = 0; i < rows.length; i += 0x8000) text += String.fromCharCode(...rows.subarray(i, i + 0x8000));
  return { width, height, rgba: btoa(text) };
}

main().catch(fail);
