#!/usr/bin/env python3
"""Regenerates tests/data/heads/: heads as other people's tools export them, derived from the
shipped ICT-FaceKit head (tests/data/assets/ict-facekit/), for the assets tests.

    python3 scripts/make_test_heads.py

Python 3 standard library only (json, struct, zlib). Every variant is a small .gltf that shares
ict.bin (the ICT GLB's BIN chunk, byte for byte); variants that need more data get a small .bin or
image of their own:

  scaled_scene_graph.gltf   a scene graph that scales a centimetre head (the ICT metres under a
                            node scale of 100) by a root scale of 0.068: the head (with its neck)
                            stands 2.3 units tall, a height in no unit
  cm_facing_neg_z.gltf      centimetres (node scale 100), the head turned to look along -Z
  cm_facing_pos_x.gltf      centimetres, the head turned to look along +X
  split_eyes.gltf           the four eye primitives (sclera, iris, both sides) moved to meshes of
                            their own under nodes "Auge_L" / "Auge_R" (as a German Blender export
                            names them) with translation, rotation and scale; their vertices are
                            stored relative to their node in eyes.bin; no morph target moves them
  skinned.gltf              the head as avatar tools export it: a 3-joint skin (Hips, Head, Jaw;
                            the file poses the jaw 10 degrees away from its bind pose), JOINTS_0 /
                            WEIGHTS_0 in skin.bin, the mesh node under a translated "Armature"
  textured.gltf             the face and back of the head with a base-colour PNG, a normal PNG and
                            an occlusion JPEG (small, made here), read through TEXCOORD_0

The output is deterministic: running the script again gives the same bytes.
"""
import json
import math
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCE = os.path.join(ROOT, "tests", "data", "assets", "ict-facekit", "ICTFaceModel_57targets_sparse.glb")
OUT = os.path.join(ROOT, "tests", "data", "heads")

EYE_PRIMITIVES = {"L": (4, 5), "R": (6, 7)}  # M_ScleraLeft, M_IrisLeft / M_ScleraRight, M_IrisRight


# ---- reading the GLB ---------------------------------------------------------------------------
def read_glb(path):
    data = open(path, "rb").read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    assert magic == 0x46546C67 and version == 2 and length == len(data)
    jlen, jtype = struct.unpack_from("<II", data, 12)
    gltf = json.loads(data[20:20 + jlen])
    blen, btype = struct.unpack_from("<II", data, 20 + jlen)
    assert btype == 0x004E4942
    return gltf, data[28 + jlen:28 + jlen + blen]


COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
FORMATS = {5126: "f", 5125: "I", 5123: "H", 5121: "B"}


def read_accessor(gltf, binary, index):
    a = gltf["accessors"][index]
    n = COMPONENTS[a["type"]]
    fmt = FORMATS[a["componentType"]]
    size = struct.calcsize(fmt)
    out = [[0] * n for _ in range(a["count"])]
    if "bufferView" in a:
        view = gltf["bufferViews"][a["bufferView"]]
        stride = view.get("byteStride", n * size)
        base = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        for k in range(a["count"]):
            out[k] = list(struct.unpack_from("<" + fmt * n, binary, base + k * stride))
    assert "sparse" not in a, "only dense accessors are read here"
    return out


# ---- small maths ---------------------------------------------------------------------------------
def quat_matrix(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def transposed_times(m, v):  # m^T v: the inverse of a rotation
    return [sum(m[r][c] * v[r] for r in range(3)) for c in range(3)]


def sphere_fit(points):
    """Least-squares sphere |p|^2 = 2 c.p + d (Gauss-Jordan on the 4x4 normal equations)."""
    a = [[0.0] * 5 for _ in range(4)]
    for x, y, z in points:
        row = [2 * x, 2 * y, 2 * z, 1.0]
        t = x * x + y * y + z * z
        for i in range(4):
            a[i][4] += row[i] * t
            for k in range(4):
                a[i][k] += row[i] * row[k]
    for i in range(4):
        piv = max(range(i, 4), key=lambda r: abs(a[r][i]))
        a[i], a[piv] = a[piv], a[i]
        for r in range(4):
            if r != i:
                f = a[r][i] / a[i][i]
                for k in range(i, 5):
                    a[r][k] -= f * a[i][k]
    return [a[i][4] / a[i][i] for i in range(3)]


def f32(x):
    """The shortest decimal that reads back as the same float32 (keeps min/max exact, the JSON small)."""
    target = struct.unpack("<f", struct.pack("<f", x))[0]
    for digits in range(1, 18):
        s = "%.*g" % (digits, target)
        if struct.unpack("<f", struct.pack("<f", float(s)))[0] == target:
            return float(s)
    return target


# ---- writing -------------------------------------------------------------------------------------
class Buffer:
    """An extra .bin: bufferViews and accessors appended to a glTF document."""

    def __init__(self, gltf, uri):
        self.gltf, self.uri, self.data = gltf, uri, bytearray()
        self.index = len(gltf["buffers"])
        gltf["buffers"].append({"uri": uri, "byteLength": 0})

    def add(self, fmt, rows, type_, component, normalized=False, minmax=False, target=None):
        while len(self.data) % 4:
            self.data.append(0)
        offset = len(self.data)
        for r in rows:
            self.data += struct.pack("<" + fmt * len(r), *r)
        view = {"buffer": self.index, "byteOffset": offset, "byteLength": len(self.data) - offset}
        if target:
            view["target"] = target
        self.gltf["bufferViews"].append(view)
        acc = {"bufferView": len(self.gltf["bufferViews"]) - 1, "componentType": component,
               "count": len(rows), "type": type_}
        if normalized:
            acc["normalized"] = True
        if minmax:
            acc["min"] = [f32(min(r[k] for r in rows)) for k in range(len(rows[0]))]
            acc["max"] = [f32(max(r[k] for r in rows)) for k in range(len(rows[0]))]
        self.gltf["accessors"].append(acc)
        return len(self.gltf["accessors"]) - 1

    def finish(self, folder):
        while len(self.data) % 4:
            self.data.append(0)
        self.gltf["buffers"][self.index]["byteLength"] = len(self.data)
        write(os.path.join(folder, self.uri), bytes(self.data))


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def write_gltf(folder, name, gltf):
    for a in gltf["accessors"]:
        for key in ("min", "max"):
            if key in a:
                a[key] = [f32(v) if isinstance(v, float) else v for v in a[key]]
    write(os.path.join(folder, name), (json.dumps(gltf, separators=(",", ":")) + "\n").encode())


def png(width, height, channels, pixel):
    """A PNG (8-bit RGB or RGBA), pixel(x, y) -> tuple of `channels` bytes."""
    raw = bytearray()
    for y in range(height):
        raw.append(0)
        for x in range(width):
            raw += bytes(pixel(x, y))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6 if channels == 4 else 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")


def jpeg_gray(width, height, level):
    """A baseline greyscale JPEG whose 8x8 blocks are flat: level(bx, by) -> 0..255 per block. Only
    DC coefficients are coded (quantisation 1, the standard DC luminance Huffman table, an AC table
    holding just end-of-block), which is all a standard decoder needs."""
    assert width % 8 == 0 and height % 8 == 0

    def segment(marker, body):
        return struct.pack(">BBH", 0xFF, marker, len(body) + 2) + body

    dc_bits = [0, 1, 5, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0]
    dc_codes, code, symbol = {}, 0, 0
    for length, count in enumerate(dc_bits, start=1):
        for _ in range(count):
            dc_codes[symbol] = (code, length)
            code, symbol = code + 1, symbol + 1
        code <<= 1
    out = bytearray(b"\xFF\xD8")
    out += segment(0xDB, bytes([0]) + bytes([1] * 64))
    out += segment(0xC0, struct.pack(">BHHB", 8, height, width, 1) + bytes([1, 0x11, 0]))
    out += segment(0xC4, bytes([0x00]) + bytes(dc_bits) + bytes(range(12)))
    out += segment(0xC4, bytes([0x10]) + bytes([1] + [0] * 15) + bytes([0]))
    out += segment(0xDA, bytes([1, 1, 0x00, 0, 63, 0]))
    bits = []

    def put(value, length):
        bits.extend((value >> (length - 1 - i)) & 1 for i in range(length))

    previous = 0
    for by in range(height // 8):
        for bx in range(width // 8):
            dc = 8 * (level(bx, by) - 128)
            diff, previous = dc - previous, dc
            category = abs(diff).bit_length()
            put(*dc_codes[category])
            if category:
                put(diff if diff >= 0 else diff + (1 << category) - 1, category)
            put(0, 1)  # end of block: the AC table's only code
    while len(bits) % 8:
        bits.append(1)
    for i in range(0, len(bits), 8):
        byte = int("".join(map(str, bits[i:i + 8])), 2)
        out.append(byte)
        if byte == 0xFF:
            out.append(0)
    return bytes(out) + b"\xFF\xD9"


# ---- the variants ---------------------------------------------------------------------------------
def base(gltf, binary):
    g = json.loads(json.dumps(gltf))
    g["buffers"] = [{"uri": "ict.bin", "byteLength": len(binary)}]
    g["asset"]["generator"] = "scripts/make_test_heads.py (from the ICT-FaceKit head, see ATTRIBUTION.txt)"
    return g


def scaled_scene_graph(gltf, binary):
    g = base(gltf, binary)
    g["nodes"] = [{"name": "Scene_Root", "scale": [0.068, 0.068, 0.068], "children": [1]},
                  {"name": "Head_cm", "scale": [100.0, 100.0, 100.0], "mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    return g


def turned(gltf, binary, rotation):
    g = base(gltf, binary)
    g["nodes"] = [{"name": "Head", "rotation": rotation, "scale": [100.0, 100.0, 100.0], "mesh": 0}]
    return g


def split_eyes(gltf, binary, folder):
    g = base(gltf, binary)
    mesh = g["meshes"][0]
    eye_prims = [mesh["primitives"][p] for side in "LR" for p in EYE_PRIMITIVES[side]]
    mesh["primitives"] = [p for i, p in enumerate(mesh["primitives"]) if i not in (4, 5, 6, 7)]
    extra = Buffer(g, "eyes.bin")
    names = {"L": "Auge_L", "R": "Auge_R"}
    s = math.sqrt(0.5)
    rotations = {"L": [s, 0.0, 0.0, s], "R": [0.0, s, 0.0, s]}  # 90 degrees about X / about Y
    scale = 2.0
    g["nodes"][0]["name"] = "Kopf"
    g["nodes"][0]["children"] = []
    for side in "LR":
        prims = [gltf["meshes"][0]["primitives"][p] for p in EYE_PRIMITIVES[side]]
        positions = [v for p in prims for v in read_accessor(gltf, binary, p["attributes"]["POSITION"])]
        centre = sphere_fit(positions)
        rot = quat_matrix(rotations[side])
        new_prims = []
        for p, material in zip(prims, ("Weiss.001", "Regenbogenhaut.001")):
            pos = read_accessor(gltf, binary, p["attributes"]["POSITION"])
            nrm = read_accessor(gltf, binary, p["attributes"]["NORMAL"])
            uv = read_accessor(gltf, binary, p["attributes"]["TEXCOORD_0"])
            idx = read_accessor(gltf, binary, p["indices"])
            local = [[c / scale for c in transposed_times(rot, [v[k] - centre[k] for k in range(3)])] for v in pos]
            local_n = [transposed_times(rot, n) for n in nrm]
            g["materials"].append({"name": material, "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0]}})
            new_prims.append({
                "attributes": {"POSITION": extra.add("f", local, "VEC3", 5126, minmax=True, target=34962),
                               "NORMAL": extra.add("f", local_n, "VEC3", 5126, target=34962),
                               "TEXCOORD_0": extra.add("f", uv, "VEC2", 5126, target=34962)},
                "indices": extra.add("H", idx, "SCALAR", 5123, target=34963),
                "material": len(g["materials"]) - 1, "mode": 4})
        g["meshes"].append({"name": "Kugel." + ("001" if side == "L" else "002"), "primitives": new_prims})
        g["nodes"].append({"name": names[side], "mesh": len(g["meshes"]) - 1, "translation": centre,
                           "rotation": rotations[side], "scale": [scale] * 3})
        g["nodes"][0]["children"].append(len(g["nodes"]) - 1)
    extra.finish(folder)
    return g


def translation(t):
    return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, t[0], t[1], t[2], 1]  # column-major


def skinned(gltf, binary, folder):
    g = base(gltf, binary)
    extra = Buffer(g, "skin.bin")
    # Bind pose (world): Armature at (0, 1.2, 0.1); Hips +0.1 up; Head +0.5 up; Jaw down and forward.
    armature, hips, head, jaw = [0, 1.2, 0.1], [0, 0.1, 0], [0, 0.5, 0], [0, -0.03, 0.06]
    world_hips = [armature[k] + hips[k] for k in range(3)]
    world_head = [world_hips[k] + head[k] for k in range(3)]
    world_jaw = [world_head[k] + jaw[k] for k in range(3)]
    ibm = [translation([-c for c in w]) for w in (world_hips, world_head, world_jaw)]
    ibm_acc = extra.add("f", ibm, "MAT4", 5126)
    for p in g["meshes"][0]["primitives"]:
        pos = read_accessor(gltf, binary, p["attributes"]["POSITION"])
        joints = [[1, 2, 0, 0] for _ in pos]
        weights = [[128, 127, 0, 0] if v[1] < -0.03 and v[2] > 0.04 else [255, 0, 0, 0] for v in pos]
        p["attributes"]["JOINTS_0"] = extra.add("B", joints, "VEC4", 5121, target=34962)
        p["attributes"]["WEIGHTS_0"] = extra.add("B", weights, "VEC4", 5121, normalized=True, target=34962)
    a = math.radians(10.0)
    g["nodes"] = [
        {"name": "Armature", "translation": armature, "children": [1, 4]},
        {"name": "Hips", "translation": hips, "children": [2]},
        {"name": "Head", "translation": head, "children": [3]},
        {"name": "Jaw", "translation": jaw, "rotation": [math.sin(a / 2), 0.0, 0.0, math.cos(a / 2)]},
        {"name": "Wolf3D_Head", "mesh": 0, "skin": 0},
    ]
    g["skins"] = [{"name": "Armature", "joints": [1, 2, 3], "inverseBindMatrices": ibm_acc, "skeleton": 0}]
    extra.finish(folder)
    return g


def textured(gltf, binary, folder):
    g = base(gltf, binary)

    def base_colour(x, y):  # warm skin tone with a soft vertical gradient and a fine deterministic grain
        grain = ((x * 73 + y * 151) % 17) - 8
        return (min(255, 214 + grain - y // 8), min(255, 168 + grain // 2 - y // 6), 140 - y // 4, 255)

    def normal(x, y):  # a gentle bump field: tangent-space normals around +Z
        nx = 0.25 * math.sin(2 * math.pi * x / 32)
        ny = 0.25 * math.cos(2 * math.pi * y / 32)
        nz = math.sqrt(max(0.0, 1 - nx * nx - ny * ny))
        return tuple(int(round((c * 0.5 + 0.5) * 255)) for c in (nx, ny, nz))

    write(os.path.join(folder, "skin_basecolor.png"), png(64, 64, 4, base_colour))
    write(os.path.join(folder, "skin_normal.png"), png(32, 32, 3, normal))
    write(os.path.join(folder, "skin_occlusion.jpg"), jpeg_gray(32, 32, lambda bx, by: 255 - 24 * by - 8 * bx))
    g["images"] = [{"uri": "skin_basecolor.png", "name": "skin base colour"},
                   {"uri": "skin_normal.png", "name": "skin normal"},
                   {"uri": "skin_occlusion.jpg", "name": "skin occlusion"}]
    g["samplers"] = [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}]
    g["textures"] = [{"source": i, "sampler": 0} for i in range(3)]
    for m in g["materials"][:2]:  # M_Face, M_BackHead
        m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
        m["pbrMetallicRoughness"]["baseColorFactor"] = [1.0, 1.0, 1.0, 1.0]
        m["normalTexture"] = {"index": 1, "scale": 1.0}
        m["occlusionTexture"] = {"index": 2, "strength": 0.8}
    return g


def main():
    gltf, binary = read_glb(SOURCE)
    os.makedirs(OUT, exist_ok=True)
    write(os.path.join(OUT, "ict.bin"), binary)
    s = math.sqrt(0.5)
    write_gltf(OUT, "scaled_scene_graph.gltf", scaled_scene_graph(gltf, binary))
    write_gltf(OUT, "cm_facing_neg_z.gltf", turned(gltf, binary, [0.0, 1.0, 0.0, 0.0]))
    write_gltf(OUT, "cm_facing_pos_x.gltf", turned(gltf, binary, [0.0, s, 0.0, s]))
    write_gltf(OUT, "split_eyes.gltf", split_eyes(gltf, binary, OUT))
    write_gltf(OUT, "skinned.gltf", skinned(gltf, binary, OUT))
    write_gltf(OUT, "textured.gltf", textured(gltf, binary, OUT))
    total = sum(os.path.getsize(os.path.join(OUT, f)) for f in os.listdir(OUT))
    print("make_test_heads: wrote %s (%.2f MB)" % (os.path.relpath(OUT, ROOT), total / 1e6))


if __name__ == "__main__":
    main()
