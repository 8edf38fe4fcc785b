#!/usr/bin/env python3
"""Writes scene.gltf, scene.bin and textures/checker.png: a small asset with everything an asset
conversion must keep. Mesh 0 (two triangle primitives, two materials) is instanced by two nodes,
one placed by TRS and one by a matrix, the second primitive with a TANGENT; mesh 1 is LINES; mesh 2 is skinned and animated; mesh 3
has vertex colours; a camera; mesh 4 reads the very accessors of mesh 0's plane, with
another material; two scenes, the second the default. Run it from this folder."""
import json, struct, zlib

def png(width, height, rgb_rows):
    def chunk(kind, data):
        return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data))
    raw = b''.join(b'\x00' + bytes(row) for row in rgb_rows)
    return (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', width, height, 8, 2, 0, 0, 0)) +
            chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))

buf = bytearray()
views, accessors = [], []

def add(data, fmt, count, type_, component, target=None, minmax=False, values=None):
    while len(buf) % 4: buf.append(0)
    view = {'buffer': 0, 'byteOffset': len(buf), 'byteLength': len(data)}
    if target: view['target'] = target
    buf.extend(data)
    views.append(view)
    acc = {'bufferView': len(views) - 1, 'componentType': component, 'count': count, 'type': type_}
    if minmax:
        n = len(values[0])
        acc['min'] = [min(v[k] for v in values) for k in range(n)]
        acc['max'] = [max(v[k] for v in values) for k in range(n)]
    accessors.append(acc)
    return len(accessors) - 1

def floats(values, type_, target=34962, minmax=False):
    flat = [x for v in values for x in v]
    return add(struct.pack('<%df' % len(flat), *flat), None, len(values), type_, 5126, target, minmax, values)

def indices(values):
    return add(struct.pack('<%dH' % len(values), *values), None, len(values), 'SCALAR', 5123, 34963)

# A cube split at its normal seams: 6 faces x 4 vertices, each face its own UV square.
faces = [((1, 0, 0), (0, 1, 0), (0, 0, 1)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
         ((0, 1, 0), (0, 0, 1), (1, 0, 0)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
         ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (0, 1, 0), (1, 0, 0))]
pos, nor, uv, idx = [], [], [], []
for n, a, b in faces:
    base = len(pos)
    for i, (s, t) in enumerate([(-1, -1), (1, -1), (1, 1), (-1, 1)]):
        pos.append(tuple(0.5 * (n[k] + s * a[k] + t * b[k]) for k in range(3)))
        nor.append(n)
        uv.append(((s + 1) / 2, (t + 1) / 2))
    idx += [base, base + 1, base + 2, base, base + 2, base + 3]
cube = {'attributes': {'POSITION': floats(pos, 'VEC3', minmax=True), 'NORMAL': floats(nor, 'VEC3'),
                       'TEXCOORD_0': floats(uv, 'VEC2')}, 'indices': indices(idx), 'material': 0}
plane_pos = [(-1, -0.6, -1), (1, -0.6, -1), (1, -0.6, 1), (-1, -0.6, 1)]
plane = {'attributes': {'POSITION': floats(plane_pos, 'VEC3', minmax=True),
                        'NORMAL': floats([(0, 1, 0)] * 4, 'VEC3'),
                        'TANGENT': floats([(1, 0, 0, 1)] * 4, 'VEC4')},
         'indices': indices([0, 2, 1, 0, 3, 2]), 'material': 1}
lines = {'attributes': {'POSITION': floats([(0, 0, 0), (0, 1, 0), (1, 1, 0)], 'VEC3', minmax=True)},
         'indices': indices([0, 1, 1, 2]), 'mode': 1}
tri = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
skinned = {'attributes': {
    'POSITION': floats(tri, 'VEC3', minmax=True),
    'JOINTS_0': add(bytes([0, 0, 0, 0] * 3), None, 3, 'VEC4', 5121, 34962),
    'WEIGHTS_0': floats([(1, 0, 0, 0)] * 3, 'VEC4')}, 'material': 1}
colored = {'attributes': {'POSITION': floats(tri, 'VEC3', minmax=True),
                          'COLOR_0': floats([(1, 0, 0), (0, 1, 0), (0, 0, 1)], 'VEC3')}}
ibm = add(struct.pack('<16f', *[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]), None, 1, 'MAT4', 5126)
times = add(struct.pack('<2f', 0, 1), None, 2, 'SCALAR', 5126, None, True, [(0,), (1,)])
turns = add(struct.pack('<8f', 0, 0, 0, 1, 0, 0.7071068, 0, 0.7071068), None, 2, 'VEC4', 5126)

doc = {
    'asset': {'version': '2.0', 'generator': 'make_scene.py', 'copyright': 'fdtess test data'},
    'scene': 1,
    'scenes': [{'name': 'Lines only', 'nodes': [3]}, {'name': 'Main', 'nodes': [0, 4]}],
    'nodes': [
        {'name': 'Root', 'children': [1, 2, 5, 6, 7, 8], 'rotation': [0, 0.3826834, 0, 0.9238795]},
        {'name': 'Cube A', 'mesh': 0, 'translation': [-1.5, 0, 0], 'scale': [1, 2, 1]},
        {'name': 'Cube B', 'mesh': 0, 'matrix': [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1.5, 0, 0, 1]},
        {'name': 'Lines', 'mesh': 1},
        {'name': 'Skinned', 'mesh': 2, 'skin': 0},
        {'name': 'Joint', 'translation': [0, 2, 0]},
        {'name': 'Camera', 'camera': 0, 'translation': [0, 1, 6]},
        {'name': 'Colored', 'mesh': 3, 'translation': [0, -2, 0]},
        {'name': 'Plane copy', 'mesh': 4, 'translation': [0, -3, 0]},
    ],
    'meshes': [{'name': 'Cube and plane', 'primitives': [cube, plane]}, {'name': 'Lines', 'primitives': [lines]},
               {'name': 'Skinned triangle', 'primitives': [skinned]},
               {'name': 'Coloured triangle', 'primitives': [colored]},
               {'name': 'Plane again', 'primitives': [dict(plane, material=2)]}],
    'skins': [{'name': 'Skin', 'joints': [5], 'inverseBindMatrices': ibm}],
    'animations': [{'name': 'Turn', 'channels': [{'sampler': 0, 'target': {'node': 5, 'path': 'rotation'}}],
                    'samplers': [{'input': times, 'output': turns}]}],
    'cameras': [{'name': 'View', 'type': 'perspective', 'perspective': {'yfov': 0.8, 'znear': 0.1}}],
    'materials': [{'name': 'Checker', 'pbrMetallicRoughness': {'baseColorTexture': {'index': 0}, 'metallicFactor': 0}},
                  {'name': 'Red', 'pbrMetallicRoughness': {'baseColorFactor': [0.8, 0.1, 0.1, 1]}, 'doubleSided': True},
                  {'name': 'Blue', 'pbrMetallicRoughness': {'baseColorFactor': [0.1, 0.1, 0.8, 1]}}],
    'textures': [{'name': 'Checker texture', 'sampler': 0, 'source': 0}],
    'samplers': [{'magFilter': 9728, 'minFilter': 9728}],
    'images': [{'name': 'Checker image', 'uri': 'textures/checker.png'}],
    'accessors': accessors, 'bufferViews': views,
    'buffers': [{'byteLength': len(buf), 'uri': 'scene.bin'}],
}
open('scene.bin', 'wb').write(buf)
open('scene.gltf', 'w').write(json.dumps(doc, indent=1) + '\n')
rows = [[c for x in range(4) for c in ((230, 230, 230) if (x + y) % 2 else (40, 40, 40))] for y in range(4)]
open('textures/checker.png', 'wb').write(png(4, 4, rows))
