#!/usr/bin/env node
// Reads a Draco-compressed .glb or .gltf with glTF Transform and the draco3dgltf decoder (an
// independent Draco build, not the library fdtess links) and prints one JSON line:
//
//   {"primitives":N,"vertices":V,"triangles":T,"min":[..],"max":[..]}
//
// vertices and triangles are summed over the primitives as decoded; min/max are those of the
// decoded positions over all primitives. Exit status 1 on any failure.
'use strict';

const path = require('path');
const here = path.join(__dirname, '..', 'gltf-transform', 'node_modules');
const { NodeIO } = require(path.join(here, '@gltf-transform/core'));
const { KHRDracoMeshCompression } = require(path.join(here, '@gltf-transform/extensions'));
const draco3d = require(path.join(here, 'draco3dgltf'));

async function main(file) {
  const io = new NodeIO()
    .registerExtensions([KHRDracoMeshCompression])
    .registerDependencies({ 'draco3d.decoder': await draco3d.createDecoderModule() });
  const doc = await io.read(file);
  const out = { primitives: 0, vertices: 0, triangles: 0, min: [Infinity, Infinity, Infinity],
                max: [-Infinity, -Infinity, -Infinity] };
  for (const mesh of doc.getRoot().listMeshes()) {
    for (const prim of mesh.listPrimitives()) {
      const position = prim.getAttribute('POSITION');
      out.primitives += 1;
      out.vertices += position.getCount();
      out.triangles += prim.getIndices().getCount() / 3;
      const a = position.getArray();
      for (let k = 0; k < a.length; k += 3) {
        for (let c = 0; c < 3; ++c) {
          out.min[c] = Math.min(out.min[c], a[k + c]);
          out.max[c] = Math.max(out.max[c], a[k + c]);
        }
      }
    }
  }
  console.log(JSON.stringify(out));
}

main(process.argv[2]).catch((e) => {
  console.error('read_draco.js: ' + (e && e.message ? e.message : e));
  process.exit(1);
});
