// compare.mjs's metrics on small images made here, whose answers can be worked out by hand.
//   node --test compare_test.mjs
import test from 'node:test';
import assert from 'node:assert/strict';
import { PNG } from 'pngjs';
import { compare } from './compare.mjs';

// A 10 x 10 white image with the pixels x0 <= x < x1, y0 <= y < y1 set to `rgb`.
function image(x0, y0, x1, y1, rgb) {
  const png = new PNG({ width: 10, height: 10 });
  png.data.fill(255);
  for (let y = y0; y < y1; ++y) {
    for (let x = x0; x < x1; ++x) png.data.set(rgb, 4 * (10 * y + x));
  }
  return png;
}

test('identical images: IoU 1, no difference', () => {
  const m = compare(image(2, 2, 6, 6, [10, 20, 30]), image(2, 2, 6, 6, [10, 20, 30]));
  assert.equal(m.object_fraction_a, 0.16);
  assert.equal(m.iou, 1);
  assert.equal(m.b_inside_a, 1);
  assert.equal(m.mean_abs_rgb, 0);
  assert.deepEqual(m.mean_color_a, [10, 20, 30]);
  assert.equal(m.mean_color_distance, 0);
});

test('a square inside a larger one: IoU is the area ratio, B lies inside A', () => {
  const m = compare(image(0, 0, 10, 10, [0, 0, 0]), image(0, 0, 5, 5, [0, 0, 0]));
  assert.equal(m.iou, 0.25);
  assert.equal(m.b_inside_a, 1);
  assert.equal(m.mean_abs_rgb, 0.75 * 255);  // white against black on 75 of the 100 pixels
  assert.equal(m.mean_abs_rgb_overlap, 0);
});

test('squares side by side do not overlap; colours are told apart', () => {
  const m = compare(image(0, 0, 5, 10, [255, 0, 0]), image(5, 0, 10, 10, [0, 0, 255]));
  assert.equal(m.iou, 0);
  assert.equal(m.b_inside_a, 0);
  assert.equal(m.mean_color_distance, Math.round(Math.hypot(255, 255) * 10000) / 10000);
});

test('near-white pixels are background, slightly darker ones are object', () => {
  const m = compare(image(0, 0, 10, 10, [253, 253, 253]), image(0, 0, 10, 10, [251, 255, 255]));
  assert.equal(m.object_fraction_a, 0);
  assert.equal(m.object_fraction_b, 1);
});

test('images of different sizes are refused', () => {
  assert.throws(() => compare(image(0, 0, 1, 1, [0, 0, 0]), new PNG({ width: 5, height: 5 })), /differ in size/);
});
