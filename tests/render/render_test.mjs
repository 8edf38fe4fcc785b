#!/usr/bin/env node
// The render test: renders a textured glTF input and fdtess's tessellation of it (the converted
// asset, and one merged mesh plain and Draco-compressed) with three.js, as a viewer shows them,
// and checks what a person would see.
//
//   node render_test.mjs --fdtess BIN --input IN.glb --work DIR [--depth D]
//
// Checks, each with its threshold and why (measured on BoxTextured at depth 3, 512 px):
// - neither render is blank;
// - the output's silhouette lies inside the input's (the limit surface stays inside the
//   control mesh's hull), and they overlap by IoU > kMinIou;
// - the Draco output looks like the plain one (quantization moves vertices by < 1e-4 of the
//   box, well under a pixel);
// - the colour check passes on the converted asset, which carries the input's materials,
//   textures and node transforms, and on a control: the merged mesh given the input's material
//   and node transform by graft_appearance.mjs.
// Prints the metrics of each comparison as JSON lines; exits 1 if a check fails.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { renderFiles } from './render.mjs';
import { compare, readPng } from './compare.mjs';

const kHere = path.dirname(fileURLToPath(import.meta.url));

// An object covers 40% of the input's render and 19% of the output's; blank is < 5%.
const kMinObjectFraction = 0.05;
// The cube's limit surface is a rounded blob inside it: IoU = the area ratio, measured 0.49.
// 0.4 fails an output that is misplaced, mis-scaled or missing faces.
const kMinIou = 0.4;
// Measured 1.0; anti-aliased edges where the two outlines touch may leave a few pixels out.
const kMinInside = 0.99;
// Draco against plain: measured IoU 0.9999, mean |RGB difference| 0.004 untextured and 0.04
// with the texture grafted on both.
const kMinDracoIou = 0.995;
const kMaxDracoAbsRgb = 0.5;
// Colour: mean object colour within kMaxColorDistance of the input's (measured 16 for the
// textured control, 110 for the untextured output) and mean |RGB difference| over the pixels
// both cover below kMaxOverlapAbsRgb (measured 33 for the control, 51 for the control without
// the node transform, i.e. the texture turned by the input's 90 degree node rotation, 58 for
// the untextured output).
const kMaxColorDistance = 40;
const kMaxOverlapAbsRgb = 45;

function parseArgs(argv) {
  const o = { depth: 3 };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (['--fdtess', '--input', '--work', '--depth'].includes(a) && i + 1 < argv.length) o[a.slice(2)] = argv[++i];
    else throw new Error(`unknown argument ${a}`);
  }
  for (const k of ['fdtess', 'input', 'work']) if (!o[k]) throw new Error(`--${k} is required`);
  return o;
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok' : 'FAILED'}: ${what}`);
  if (!ok) ++failures;
}

function report(name, metrics) {
  console.log(JSON.stringify({ comparison: name, ...metrics }));
  return metrics;
}

function checkColours(name, m) {
  check(m.mean_color_distance < kMaxColorDistance,
        `${name}: mean object colour ${m.mean_color_distance} from the input's (< ${kMaxColorDistance})`);
  check(m.mean_abs_rgb_overlap < kMaxOverlapAbsRgb,
        `${name}: mean |RGB difference| where both cover ${m.mean_abs_rgb_overlap} (< ${kMaxOverlapAbsRgb})`);
}

// A file that is not glTF must fail with exit status 1 and one line on standard error.
function checkLoadFailure(work) {
  const bad = path.join(work, 'not_gltf.glb');
  fs.writeFileSync(bad, 'this is not glTF\n');
  try {
    execFileSync(process.execPath, [path.join(kHere, 'render.mjs'), bad, path.join(work, 'not_gltf.png')],
                 { stdio: ['ignore', 'pipe', 'pipe'] });
    check(false, 'render.mjs fails on a file that is not glTF');
  } catch (e) {
    const lines = String(e.stderr).trim().split('\n');
    check(e.status === 1 && lines.length === 1 && lines[0].startsWith('render: '),
          `render.mjs fails on a file that is not glTF with one line: ${lines[0]}`);
  }
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  fs.mkdirSync(o.work, { recursive: true });
  const file = (name) => path.join(o.work, name);
  const tessellate = (out, ...extra) =>
    execFileSync(o.fdtess, ['tessellate', o.input, '-o', out, '-d', String(o.depth), '-q', ...extra], { stdio: 'inherit' });
  // One merged mesh, as --draco writes it, so that the two compare and the control can be given
  // the input's material and node transform (the default output of a glTF input keeps them).
  tessellate(file('asset.glb'));
  tessellate(file('out.glb'), '--single-mesh');
  tessellate(file('out_draco.glb'), '--draco');
  execFileSync(process.execPath, [path.join(kHere, 'graft_appearance.mjs'), o.input, file('out.glb'), file('control.glb')],
               { stdio: 'inherit' });

  checkLoadFailure(o.work);
  // Every render is framed from the input's box, so that the images line up pixel by pixel.
  const jobs = ['input', 'asset', 'out', 'out_draco', 'control'].map((name) => ({
    input: name === 'input' ? o.input : file(`${name}.glb`), output: file(`${name}.png`), frameFrom: o.input,
  }));
  await renderFiles(jobs);
  const [input, asset, out, draco, control] = jobs.map((j) => readPng(j.output));

  const m = report('input/output', compare(input, out));
  check(m.object_fraction_a > kMinObjectFraction, `input render not blank: object covers ${m.object_fraction_a}`);
  check(m.object_fraction_b > kMinObjectFraction, `output render not blank: object covers ${m.object_fraction_b}`);
  check(m.iou > kMinIou, `silhouettes overlap: IoU ${m.iou} (> ${kMinIou})`);
  check(m.b_inside_a > kMinInside, `output silhouette inside the input's: ${m.b_inside_a} (> ${kMinInside})`);

  const d = report('output/draco', compare(out, draco));
  check(d.iou > kMinDracoIou, `Draco silhouette matches: IoU ${d.iou} (> ${kMinDracoIou})`);
  check(d.mean_abs_rgb < kMaxDracoAbsRgb, `Draco colours match: mean |RGB difference| ${d.mean_abs_rgb} (< ${kMaxDracoAbsRgb})`);

  const a = report('input/asset', compare(input, asset));
  check(a.iou > kMinIou, `asset silhouettes overlap: IoU ${a.iou} (> ${kMinIou})`);
  check(a.b_inside_a > kMinInside, `asset silhouette inside the input's: ${a.b_inside_a} (> ${kMinInside})`);
  checkColours('asset', a);
  checkColours('control', report('input/control', compare(input, control)));

  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
}

main().catch((e) => {
  process.stderr.write(`render_test: ${String(e.message ?? e).split('\n')[0]}\n`);
  process.exit(1);
});
