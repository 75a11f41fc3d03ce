#!/usr/bin/python3
"""Writes the seed corpora tests/fuzz/corpus/{kernels,mesh,checks}/ (committed).

Run from anywhere: /usr/bin/python3 tests/fuzz/make_seeds.py
Deterministic: rerunning rewrites the same bytes. The kernels input layout
is described at the top of fuzz_kernels.cpp, the mesh one in fuzz_mesh.cpp.
"""
import math
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
NAN = float("nan")
INF = float("inf")


def f32(x):
    return struct.pack("<f", x)


def bits(u):
    return struct.pack("<I", u)


def kernels_input(tris, h_uniform, offset=0, shininess_byte=112, split=0, cutoff_byte=0, null_when_empty=False):
    """tris: list of (a, b, c, h) 3-tuples of floats (or raw bytes of 4)."""
    assert len(tris) <= 64 and 0 <= offset < 16
    out = bytearray([len(tris), offset | (16 if null_when_empty else 0), shininess_byte, split, cutoff_byte])

    def vec(v):
        for x in v:
            out.extend(x if isinstance(x, (bytes, bytearray)) else f32(x))

    vec(h_uniform)
    for a, b, c, h in tris:
        vec(a), vec(b), vec(c), vec(h)
    return bytes(out)


def polar(p_deg, a_deg):
    p, a = math.radians(p_deg), math.radians(a_deg)
    return (math.sin(p) * math.cos(a), math.sin(p) * math.sin(a), math.cos(p))


def cap_triangle(rng, centre_polar, centre_az, radius):
    return tuple(polar(centre_polar + radius * math.cos(math.radians(t)), centre_az + radius * math.sin(math.radians(t)))
                 for t in (rng.uniform(0, 90), rng.uniform(120, 210), rng.uniform(240, 330)))


def typical(rng, n):
    tris = []
    for i in range(n):
        cp, ca, r = rng.uniform(0, 180), rng.uniform(0, 360), rng.uniform(0.5, 30)
        a, b, c = cap_triangle(rng, cp, ca, r)
        mode = i % 3
        if mode == 0:
            h = polar(cp, ca)  # near the centre: inside
        elif mode == 1:
            h = polar(cp + rng.uniform(0, 2 * r), ca + rng.uniform(-r, r))  # near the boundary
        else:
            h = polar(rng.uniform(0, 180), rng.uniform(0, 360))
        tris.append((a, b, c, h))
    return tris


def kernel_seeds():
    rng = random.Random(20240611)
    octant = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    seeds = {}
    seeds["typical_8"] = kernels_input([t for t in typical(rng, 8)], (0.2, 0.3, 0.93), split=3)
    seeds["typical_64_offset_7"] = kernels_input(typical(rng, 64), (-0.5, 0.1, 0.86), offset=7, split=37,
                                                 shininess_byte=200)
    seeds["count_17_offset_3"] = kernels_input(typical(rng, 17), (0.0, 0.0, 1.0), offset=3, split=16,
                                               shininess_byte=40, cutoff_byte=128)
    seeds["count_0"] = kernels_input([], (0.0, 0.0, 1.0), offset=5)
    seeds["count_0_null"] = kernels_input([], (0.0, 0.0, 1.0), null_when_empty=True)
    seeds["boundary_octant"] = kernels_input(
        [octant + ((1.0, 1.0, 1.0),), octant + ((1.0, 0.0, 0.0),), octant + ((1.0, 1.0, 0.0),),
         octant + ((1.0, 1.0, -1e-7),), octant + ((-1.0, -1.0, -1.0),),
         (octant[0], octant[2], octant[1], (0.0, 1.0, 0.0))],
        (0.0, 1.0, 1.0), split=2)
    nan_bits = bits(0x7FC00001)
    seeds["nan"] = kernels_input(
        [((NAN, 0.0, 1.0),) + octant[1:] + ((1.0, 1.0, 1.0),),
         (octant[0], (0.0, nan_bits, 1.0), octant[2], (1.0, 1.0, 1.0)),
         octant + ((1.0, NAN, 1.0),),
         octant + ((bits(0xFFFFFFFF), 1.0, 1.0),)],
        (NAN, NAN, NAN), split=1)
    seeds["inf"] = kernels_input(
        [((INF, 0.0, 0.0),) + octant[1:] + ((1.0, 1.0, 1.0),),
         octant + ((-INF, 1.0, 1.0),),
         ((INF, INF, INF), (-INF, 0.0, 0.0), (0.0, 0.0, INF), (0.0, 0.0, 1.0))],
        (1.0, INF, 0.0))
    seeds["zero"] = kernels_input(
        [((0.0, 0.0, 0.0),) + octant[1:] + ((1.0, 1.0, 1.0),),
         octant + ((0.0, 0.0, 0.0),),
         octant + ((-0.0, -0.0, -0.0),),
         ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))],
        (0.0, 0.0, 0.0), split=2)
    denorm = bits(1)  # 2^-149
    seeds["tiny"] = kernels_input(
        [(tuple(x * 1e-38 for x in a), tuple(x * 1e-38 for x in b), tuple(x * 1e-38 for x in c), h)
         for a, b, c, h in typical(rng, 4)] +
        [((denorm, 0.0, 0.0), (0.0, denorm, 0.0), (0.0, 0.0, denorm), (denorm, denorm, denorm)),
         ((1e-45, 1e-44, 0.0), (0.0, 1e-40, 1e-41), (1e-42, 0.0, 1e-39), (1e-40, 1e-40, 1e-40)),
         octant + ((1e-45, 1e-45, 1e-45),)],
        (1e-44, 2e-45, 1e-45), split=4, shininess_byte=255)
    seeds["huge"] = kernels_input(
        [(tuple(x * 1e38 for x in a), tuple(x * 1e38 for x in b), tuple(x * 1e38 for x in c), tuple(x * 3e38 for x in h))
         for a, b, c, h in typical(rng, 4)] +
        [((3.4e38, 0.0, 0.0), (0.0, 3.4e38, 0.0), (0.0, 0.0, 3.4e38), (3.4e38, 3.4e38, 3.4e38)),
         ((3.4e38, 3.4e38, 3.4e38), (-3.4e38, 3.4e38, 3.4e38), (3.4e38, -3.4e38, 3.4e38), (1.0, 1.0, 1e-30))],
        (3.4e38, -3.4e38, 3.4e38), split=5, shininess_byte=0)
    v = polar(30, 40)
    seeds["degenerate"] = kernels_input(
        [(v, v, v, v), (v, v, v, polar(31, 40)),
         ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0, 0.0), (1.0, 1.0, 0.0)),  # one great circle
         ((1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0)),  # antipodal corners
         ((0.0, 0.0, 1.0), (1e-7, 0.0, 1.0), (0.0, 1e-7, 1.0), (0.0, 0.0, 1.0))],  # tiny
        v, split=1)
    return seeds


def obj(text):
    return b"o" + text.encode()


def ply_ascii():
    return b"p" + b"""ply
format ascii 1.0
comment a tetrahedron with vertex normals
element vertex 4
property float x
property float y
property float z
property float nx
property float ny
property float nz
element face 4
property list uchar int vertex_indices
end_header
0 0 0 -0.577 -0.577 -0.577
1 0 0 1 0 0
0 1 0 0 1 0
0 0 1 0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
4 1 2 3 1
"""


def ply_binary():
    verts = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3, 4)]
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
            % (len(verts), len(faces))).encode()
    body = b"".join(struct.pack("<3f", *v) for v in verts)
    body += b"".join(struct.pack("<B%di" % len(f), len(f), *f) for f in faces)
    return b"p" + head + body


def stl_ascii():
    return b"s" + b"""solid two
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0.577 0.577 0.577
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid two
"""


def stl_binary():
    tris = [((0, 0, -1), (0, 0, 0), (0, 1, 0), (1, 0, 0)),
            ((0.577, 0.577, 0.577), (1, 0, 0), (0, 1, 0), (0, 0, 1)),
            ((-1, 0, 0), (0, 0, 0), (0, 0, 1), (0, 1, 0))]
    head = b"binary stl seed for glint fuzz_mesh".ljust(80, b" ")
    body = struct.pack("<I", len(tris))
    for n, a, b, c in tris:
        body += struct.pack("<12fH", *n, *a, *b, *c, 0)
    return b"s" + head + body


def gltf_scene():
    """glTF 2.0, buffer as a data: URI: a tetrahedron drawn by nested nodes
    (matrix and TRS, a mirror, a zero scale, instancing), two materials."""
    import base64
    import json
    pos = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    nor = [(-0.577, -0.577, -0.577), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    idx = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    blob = b"".join(struct.pack("<3f", *v) for v in pos) + b"".join(struct.pack("<3f", *v) for v in nor)
    blob += struct.pack("<12H", *idx)
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 48},
             {"buffer": 0, "byteOffset": 96, "byteLength": 24}]
    accessors = [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
                 {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
                 {"bufferView": 2, "componentType": 5123, "count": 12, "type": "SCALAR"}]
    prim = {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 3]}],
        "nodes": [
            {"name": "a", "mesh": 0, "children": [1], "matrix": [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1]},
            {"name": "mirror", "mesh": 1, "children": [2], "scale": [-1, 1, 1], "rotation": [0, 0.3826834, 0, 0.9238795]},
            {"name": "flat", "mesh": 0, "scale": [1, 0, 1]},
            {"name": "b", "mesh": 0, "translation": [0, 3, 0]},
        ],
        "meshes": [{"primitives": [dict(prim, material=0)]}, {"primitives": [dict(prim, material=1)]}],
        "materials": [{"name": "rough", "pbrMetallicRoughness": {"roughnessFactor": 0.4}},
                      {"name": "gloss", "extensions": {"KHR_materials_pbrSpecularGlossiness": {"glossinessFactor": 0.9}}}],
        "extensionsUsed": ["KHR_materials_pbrSpecularGlossiness"],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
    }
    return b"g" + json.dumps(doc, separators=(",", ":")).encode()


def collada_scene():
    """Collada: a triangle instanced by a node, a mirrored child, a projective child, <shininess>."""
    return b"d" + b"""<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<library_effects><effect id="fx"><profile_COMMON><technique sid="t"><phong><shininess><float>42</float></shininess>
</phong></technique></profile_COMMON></effect></library_effects>
<library_materials><material id="mat" name="phong42"><instance_effect url="#fx"/></material></library_materials>
<library_geometries><geometry id="tri"><mesh><source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/>
<param name="Z" type="float"/></accessor></technique_common></source><vertices id="v"><input semantic="POSITION" source="#p"/>
</vertices><triangles count="1" material="m"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node id="a" name="a"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
<instance_geometry url="#tri"><bind_material><technique_common><instance_material symbol="m" target="#mat"/>
</technique_common></bind_material></instance_geometry>
<node id="b" name="b"><matrix>-1 0 0 2 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
<node id="c" name="c"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0.5 0 0 1</matrix><instance_geometry url="#tri"/></node>
</node></visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>
"""


def mesh_seeds():
    return {
        "scene_nodes_materials.gltf": gltf_scene(),
        "scene_mirror_projective.dae": collada_scene(),
        "tetra_normals.obj": obj("# tetrahedron with normals\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                 "vn -0.577 -0.577 -0.577\nvn 1 0 0\nvn 0 1 0\nvn 0 0 1\n"
                                 "f 1//1 3//3 2//2\nf 1//1 2//2 4//4\nf 1//1 4//4 3//3\nf 2//2 3//3 4//4\n"),
        "quad_no_normals.obj": obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nvt 0 0\n"
                                   "f 1/1 2/1 3/1 4/1\nf 1 2 5\nf -1 -2 -3\nl 1 2\np 3\n"),
        "tetra_ascii.ply": ply_ascii(),
        "tetra_binary_le.ply": ply_binary(),
        "two_ascii.stl": stl_ascii(),
        "three_binary.stl": stl_binary(),
    }


def glb_scene():
    """The glTF scene as a GLB: its data: buffer moved into the BIN chunk."""
    import base64
    import json
    doc = json.loads(gltf_scene()[1:])
    data = base64.b64decode(doc["buffers"][0].pop("uri").split(",", 1)[1])
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    data += b"\0" * (-len(data) % 4)
    total = 12 + 8 + len(text) + 8 + len(data)
    return (b"b" + struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(text), b"JSON") + text +
            struct.pack("<I4s", len(data), b"BIN\0") + data)


def checks_seeds():
    # The first byte picks the check (fuzz_checks.cpp): g glTF, b GLB, p PLY.
    return {
        "scene.gltf": gltf_scene(),
        "scene.glb": glb_scene(),
        "tetra_ascii.ply": ply_ascii(),
        "tetra_binary_le.ply": ply_binary(),
    }


def write(directory, files, limit):
    os.makedirs(directory, exist_ok=True)
    for name, data in files.items():
        assert len(data) < limit, name
        with open(os.path.join(directory, name), "wb") as f:
            f.write(data)
        print("%s/%s: %d bytes" % (os.path.relpath(directory, HERE), name, len(data)))


if __name__ == "__main__":
    write(os.path.join(HERE, "corpus", "kernels"), kernel_seeds(), 4096)
    write(os.path.join(HERE, "corpus", "mesh"), mesh_seeds(), 2048)
    write(os.path.join(HERE, "corpus", "checks"), checks_seeds(), 4096)
