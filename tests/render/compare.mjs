#!/usr/bin/env node
// Compares two renders of render.mjs (same size, white background) and prints one JSON object:
//
//   object_fraction_a/b   share of the image the object covers (non-background pixels)
//   iou                   silhouette overlap: |A and B| / |A or B| of the object pixels
//   b_inside_a            |A and B| / |B|: the share of B's silhouette that A covers too
//   mean_abs_rgb          mean |A - B| over every pixel and channel, 0-255
//   mean_abs_rgb_overlap  the same over the pixels both objects cover
//   mean_color_a/b        mean RGB of each object's pixels, 0-255
//   mean_color_distance   Euclidean distance between the two mean colours, 0-255 units
//
//   node compare.mjs A.png B.png [--side-by-side OUT.png]
//
// --side-by-side also writes A and B next to each other, A on the left, for a person to look at.
//
// A pixel is background when every channel is within kBackgroundTolerance of white: the
// renderer clears to pure white, and anti-aliased edges and lit surfaces stay darker than that.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';

const kBackgroundTolerance = 3;

export function isObject(data, i) {
  return 255 - data[i] > kBackgroundTolerance || 255 - data[i + 1] > kBackgroundTolerance ||
         255 - data[i + 2] > kBackgroundTolerance;
}

export function compare(a, b) {
  if (a.width !== b.width || a.height !== b.height) {
    throw new Error(`the images differ in size: ${a.width}x${a.height} and ${b.width}x${b.height}`);
  }
  const pixels = a.width * a.height;
  let inA = 0, inB = 0, both = 0, either = 0, absAll = 0, absBoth = 0;
  const sumA = [0, 0, 0], sumB = [0, 0, 0];
  for (let p = 0; p < pixels; ++p) {
    const i = 4 * p;
    const oa = isObject(a.data, i), ob = isObject(b.data, i);
    let diff = 0;
    for (let c = 0; c < 3; ++c) {
      diff += Math.abs(a.data[i + c] - b.data[i + c]);
      if (oa) sumA[c] += a.data[i + c];
      if (ob) sumB[c] += b.data[i + c];
    }
    absAll += diff;
    inA += oa; inB += ob;
    if (oa && ob) { ++both; absBoth += diff; }
    if (oa || ob) ++either;
  }
  const mean = (sum, n) => sum.map((s) => (n ? s / n : 0));
  const colorA = mean(sumA, inA), colorB = mean(sumB, inB);
  const round = (x) => Math.round(x * 10000) / 10000;
  return {
    width: a.width, height: a.height,
    object_fraction_a: round(inA / pixels), object_fraction_b: round(inB / pixels),
    iou: round(either ? both / either : 1),
    b_inside_a: round(inB ? both / inB : 1),
    mean_abs_rgb: round(absAll / (3 * pixels)),
    mean_abs_rgb_overlap: round(both ? absBoth / (3 * both) : 0),
    mean_color_a: colorA.map(round), mean_color_b: colorB.map(round),
    mean_color_distance: round(Math.hypot(...colorA.map((x, c) => x - colorB[c]))),
  };
}

export function readPng(file) {
  return PNG.sync.read(fs.readFileSync(file));
}

// Writes `images` in a row, left to right, as one RGB PNG.
export function writeRow(images, file) {
  const out = new PNG({
    width: images.reduce((w, i) => w + i.width, 0), height: Math.max(...images.map((i) => i.height)),
  });
  out.data.fill(255);
  let x = 0;
  for (const image of images) {
    PNG.bitblt(image, out, 0, 0, image.width, image.height, x, 0);
    x += image.width;
  }
  fs.writeFileSync(file, PNG.sync.write(out, { colorType: 2 }));
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  try {
    const args = process.argv.slice(2);
    const side = args.indexOf('--side-by-side');
    const sideFile = side >= 0 ? args.splice(side, 2)[1] : null;
    if (args.length !== 2 || (side >= 0 && !sideFile)) {
      throw new Error('usage: compare.mjs A.png B.png [--side-by-side OUT.png]');
    }
    const [a, b] = args.map(readPng);
    console.log(JSON.stringify(compare(a, b)));
    if (sideFile) writeRow([a, b], sideFile);
  } catch (e) {
    process.stderr.write(`compare: ${String(e.message ?? e).split('\n')[0]}\n`);
    process.exit(1);
  }
}
