#!/usr/bin/env node
// Renders a .glb/.gltf file to a PNG with three.js in headless Chromium, as a glTF viewer
// would show it (see render.js for the camera and lights).
//
//   node render.mjs IN.glb OUT.png [--azimuth DEG] [--elevation DEG] [--size PX]
//                                  [--frame-from OTHER.glb]
//
// --frame-from frames the camera from OTHER's bounding box instead of IN's, so that an input
// and a model made from it render at the same scale. Serves this folder and the models'
// folders over HTTP on 127.0.0.1 (a free port), drives Debian's /usr/bin/chromium (or
// $CHROMIUM) through playwright-core, and writes the canvas's pixels. A load or render failure
// exits 1 with one line on standard error.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

const kHere = path.dirname(fileURLToPath(import.meta.url));
const kTimeoutMs = 60000;
const kMime = {
  '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm',
  '.json': 'application/json', '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream', '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg',
  '.webp': 'image/webp', '.ktx2': 'image/ktx2',
};

// WebGL without a GPU: ANGLE on SwiftShader, Chromium's CPU Vulkan, which newer Chromium
// enables for WebGL only on request. The sandbox cannot start as root. playwright-core passes
// some of these by default today; naming them keeps the harness independent of its defaults.
export function chromiumArgs() {
  const args = ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'];
  if (process.getuid && process.getuid() === 0) args.push('--no-sandbox');
  return args;
}

function die(message) {
  process.stderr.write(`render: ${message}\n`);
  process.exit(1);
}

function parseArgs(argv) {
  const options = { azimuth: 30, elevation: 20, size: 512, frameFrom: null, positional: [] };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) die(`${a} needs a value`);
      return argv[++i];
    };
    const number = () => {
      const v = Number(value());
      if (!Number.isFinite(v)) die(`${a} needs a number`);
      return v;
    };
    if (a === '--azimuth') options.azimuth = number();
    else if (a === '--elevation') options.elevation = number();
    else if (a === '--size') options.size = number();
    else if (a === '--frame-from') options.frameFrom = value();
    else if (a.startsWith('--')) die(`unknown option ${a}`);
    else options.positional.push(a);
  }
  if (options.positional.length !== 2) {
    die('usage: render.mjs IN.glb OUT.png [--azimuth DEG] [--elevation DEG] [--size PX] [--frame-from OTHER.glb]');
  }
  if (!(options.size >= 16 && options.size <= 4096)) die('--size must be 16 to 4096');
  return options;
}

// Serves `mounts` (URL prefix -> folder); nothing outside those folders is reachable.
function serve(mounts) {
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname);
    for (const [prefix, folder] of Object.entries(mounts)) {
      if (!url.startsWith(prefix)) continue;
      const file = path.resolve(folder, '.' + url.slice(prefix.length - 1));
      if (file !== folder && !file.startsWith(folder + path.sep)) break;
      fs.readFile(file, (err, data) => {
        if (err) {
          res.writeHead(404).end();
          return;
        }
        res.writeHead(200, { 'Content-Type': kMime[path.extname(file).toLowerCase()] ?? 'application/octet-stream' });
        res.end(data);
      });
      return;
    }
    res.writeHead(404).end();
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => resolve(server));
  });
}

// The page's URL query and the folders to serve for one job.
function pageFor(job) {
  const input = path.resolve(job.input);
  const mounts = { '/model/': path.dirname(input), '/': kHere };
  const query = new URLSearchParams({
    model: '/model/' + encodeURIComponent(path.basename(input)),
    size: String(job.size ?? 512), azimuth: String(job.azimuth ?? 30), elevation: String(job.elevation ?? 20),
  });
  if (job.frameFrom) {
    const frame = path.resolve(job.frameFrom);
    mounts['/frame/'] = path.dirname(frame);
    query.set('frame', '/frame/' + encodeURIComponent(path.basename(frame)));
  }
  // Longest prefix first, so that /model/ and /frame/ win over the harness's own folder.
  return { query, mounts: Object.fromEntries(Object.entries(mounts).sort((a, b) => b[0].length - a[0].length)) };
}

async function renderOne(browser, job) {
  for (const file of [job.input, job.frameFrom].filter(Boolean)) {
    if (!fs.existsSync(file)) throw new Error(`${file}: no such file`);
  }
  const { query, mounts } = pageFor(job);
  const server = await serve(mounts);
  const size = job.size ?? 512;
  const page = await browser.newPage({ viewport: { width: size, height: size }, deviceScaleFactor: 1 });
  try {
    const consoleErrors = [];
    page.on('console', (m) => {
      if (process.env.RENDER_DEBUG) process.stderr.write(`console: ${m.text()}\n`);
      if (m.type() === 'error') consoleErrors.push(m.text());
    });
    page.on('pageerror', (e) => consoleErrors.push(e.message));
    await page.goto(`http://127.0.0.1:${server.address().port}/index.html?${query}`);
    await page.waitForFunction(() => window.renderStatus !== undefined, null, { timeout: kTimeoutMs });
    const status = await page.evaluate(() => window.renderStatus);
    if (status !== 'rendered') {
      throw new Error(`${job.input}: ${status}` + (consoleErrors.length ? ` (${consoleErrors[0]})` : ''));
    }
    const { width, height, rgba } = await page.evaluate(() => window.readPixels());
    const png = new PNG({ width, height });
    Buffer.from(rgba, 'base64').copy(png.data);
    fs.writeFileSync(job.output, PNG.sync.write(png, { colorType: 2 }));
  } finally {
    await page.close();
    server.close();
  }
}

// Renders each job ({input, output, frameFrom?, azimuth?, elevation?, size?}) in one browser.
// Throws on the first failure, with a one-line message.
export async function renderFiles(jobs) {
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: chromiumArgs(),
  });
  try {
    for (const job of jobs) await renderOne(browser, job);
  } finally {
    await browser.close();
  }
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const o = parseArgs(process.argv.slice(2));
  const job = { input: o.positional[0], output: o.positional[1], frameFrom: o.frameFrom,
                azimuth: o.azimuth, elevation: o.elevation, size: o.size };
  renderFiles([job]).catch((e) => die(String(e.message ?? e).replace(/\s+/g, ' ').trim()));
}
