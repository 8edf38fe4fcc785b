#!/usr/bin/env node
// Gives OUT the look of SOURCE: every primitive gets SOURCE's first material (base colour
// factor, texture and sampler, metallic and roughness factors), and every node with a mesh the
// world transform of SOURCE's first node with a mesh. Writes the result to GRAFTED.
//
//   node graft_appearance.mjs SOURCE.glb OUT.glb GRAFTED.glb
//
// The render test uses it as a control for its colour check: a tessellation that carries the
// input's material and scene graph must pass the check, and this makes one from fdtess's
// geometry alone (it writes TEXCOORD_0), independently of how fdtess converts assets.
// Uses glTF Transform from tests/gltf-transform.
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const kHere = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(kHere, '../gltf-transform/package.json'));
const { NodeIO } = require('@gltf-transform/core');
const { ALL_EXTENSIONS } = require('@gltf-transform/extensions');
const draco3d = require('draco3dgltf');

async function graft(sourceFile, outFile, graftedFile) {
  const io = new NodeIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({
    'draco3d.decoder': await draco3d.createDecoderModule(),
    'draco3d.encoder': await draco3d.createEncoderModule(),
  });
  const source = await io.read(sourceFile);
  const from = source.getRoot().listMaterials()[0];
  if (!from) throw new Error(`${sourceFile} has no material`);
  const doc = await io.read(outFile);
  const to = doc.createMaterial(from.getName())
    .setBaseColorFactor(from.getBaseColorFactor())
    .setMetallicFactor(from.getMetallicFactor())
    .setRoughnessFactor(from.getRoughnessFactor())
    .setDoubleSided(from.getDoubleSided());
  const texture = from.getBaseColorTexture();
  if (texture) {
    const copy = doc.createTexture(texture.getName()).setImage(texture.getImage()).setMimeType(texture.getMimeType());
    const fromInfo = from.getBaseColorTextureInfo();
    to.setBaseColorTexture(copy).getBaseColorTextureInfo()
      .setTexCoord(0)
      .setMinFilter(fromInfo.getMinFilter()).setMagFilter(fromInfo.getMagFilter())
      .setWrapS(fromInfo.getWrapS()).setWrapT(fromInfo.getWrapT());
  }
  for (const mesh of doc.getRoot().listMeshes()) {
    for (const primitive of mesh.listPrimitives()) primitive.setMaterial(to);
  }
  const placed = source.getRoot().listNodes().find((n) => n.getMesh());
  if (placed) {
    for (const node of doc.getRoot().listNodes().filter((n) => n.getMesh())) {
      node.setMatrix(placed.getWorldMatrix());
    }
  }
  await io.write(graftedFile, doc);
}

if (process.argv.length !== 5) {
  process.stderr.write('usage: graft_appearance.mjs SOURCE.glb OUT.glb GRAFTED.glb\n');
  process.exit(2);
}
graft(...process.argv.slice(2)).catch((e) => {
  process.stderr.write(`graft_appearance: ${String(e.message ?? e).split('\n')[0]}\n`);
  process.exit(1);
});
