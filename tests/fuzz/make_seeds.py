#!/usr/bin/env python3
"""Regenerates the load fuzzer's seed corpus (tests/fuzz/corpus/load/).

Small seeds that reach each path of the loader from memory: a data: URI (base64) buffer, a sparse
morph-target accessor, a GLB with a BIN chunk, Draco and meshopt compression (the Khronos Box
samples, copied from tests/data/assets: CC BY 4.0, (c) 2017 Cesium, see
tests/data/assets/draco-box/ATTRIBUTION.txt) and SimpleMorph (CC0) with its buffers embedded.
Run from anywhere: python3 tests/fuzz/make_seeds.py
"""
import base64
import json
import pathlib
import shutil
import struct

HERE = pathlib.Path(__file__).resolve().parent
OUT = HERE / "corpus" / "load"
ASSETS = HERE.parent / "data" / "assets"


def data_uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(b).decode()


def dump(doc):
    return json.dumps(doc, separators=(",", ":")).encode()


def glb(doc, bin_chunk):
    text = dump(doc)
    text += b" " * (-len(text) % 4)
    body = bin_chunk + b"\0" * (-len(bin_chunk) % 4)
    out = struct.pack("<I", len(text)) + b"JSON" + text + struct.pack("<I", len(body)) + b"BIN\0" + body
    return struct.pack("<III", 0x46546C67, 2, 12 + len(out)) + out


def quad(sparse=False):
    """Two triangles (POSITION, NORMAL, uint16 indices) and a jawOpen target; the target dense, or
    sparse (two substituted vertices, no bufferView of its own)."""
    pos = [0, 0, 0, 0.1, 0, 0, 0.1, 0.25, 0, 0, 0.25, 0]
    nrm = [0, 0, 1] * 4
    idx = [0, 1, 2, 0, 2, 3]
    b = struct.pack("<12f", *pos) + struct.pack("<12f", *nrm) + struct.pack("<6H", *idx) + b"\0\0"
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 48},
             {"buffer": 0, "byteOffset": 96, "byteLength": 12}]
    if sparse:
        target = {"componentType": 5126, "count": 4, "type": "VEC3",
                  "sparse": {"count": 2, "indices": {"bufferView": 3, "componentType": 5123},
                             "values": {"bufferView": 4}}}
        views += [{"buffer": 0, "byteOffset": 108, "byteLength": 4}, {"buffer": 0, "byteOffset": 112, "byteLength": 24}]
        b += struct.pack("<2H", 2, 3) + struct.pack("<6f", 0, 0.01, 0, 0, 0.01, 0)
    else:
        target = {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC3"}
        views += [{"buffer": 0, "byteOffset": 108, "byteLength": 48}]
        b += struct.pack("<12f", 0, 0, 0, 0, 0, 0, 0, 0.01, 0, 0, 0.01, 0)
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"name": "quad", "extras": {"targetNames": ["jawOpen"]},
                       "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2,
                                       "targets": [{"POSITION": 3}]}]}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                          "min": [0, 0, 0], "max": [0.1, 0.25, 0]},
                         {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
                         {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}, target],
           "bufferViews": views, "buffers": [{"byteLength": len(b)}]}
    return doc, b


def quad_parts():
    """The quad with what the loader reads beyond geometry: base-colour (PNG) and occlusion (JPEG)
    textures as data: URIs (the synthetic images of tests/data/heads, made by
    scripts/make_test_heads.py), an eye on a node of its own, and a one-joint skin."""
    doc, b = quad()
    heads = HERE.parent / "data" / "heads"
    doc["images"] = [{"uri": data_uri((heads / "skin_basecolor.png").read_bytes())},
                     {"uri": data_uri((heads / "skin_occlusion.jpg").read_bytes())}]
    doc["textures"] = [{"source": 0}, {"source": 1}]
    doc["materials"] = [{"name": "Face", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
                         "occlusionTexture": {"index": 1}}, {"name": "Eye_L"}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    doc["meshes"].append({"name": "Eye_L", "primitives": [{"attributes": {"POSITION": 0}, "indices": 2,
                                                            "material": 1}]})
    doc["nodes"] = [{"mesh": 0, "skin": 0, "children": [1, 2]}, {"mesh": 1, "translation": [0.03, 0.1, 0.02]},
                    {"name": "Head", "translation": [0, 0.1, 0]}]
    doc["skins"] = [{"joints": [2]}]
    return doc, b


def embedded(path):
    """A .gltf with every external buffer turned into a data: URI."""
    doc = json.loads(path.read_text())
    for buf in doc.get("buffers", []):
        if "uri" in buf and not buf["uri"].startswith("data:"):
            buf["uri"] = data_uri((path.parent / buf["uri"]).read_bytes())
    return dump(doc)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    seeds = {}
    doc, b = quad()
    doc["buffers"][0]["uri"] = data_uri(b)
    seeds["quad_data_uri.gltf"] = dump(doc)
    doc, b = quad(sparse=True)
    doc["buffers"][0]["uri"] = data_uri(b)
    seeds["quad_sparse_target.gltf"] = dump(doc)
    doc, b = quad(sparse=True)
    seeds["quad_sparse_target.glb"] = glb(doc, b)
    doc, b = quad_parts()
    doc["buffers"][0]["uri"] = data_uri(b)
    seeds["quad_textures_parts_skin.gltf"] = dump(doc)
    seeds["simple_morph_embedded.gltf"] = embedded(ASSETS / "khronos-morph" / "SimpleMorph" / "glTF" / "SimpleMorph.gltf")
    for name, data in seeds.items():
        (OUT / name).write_bytes(data)
    for src in ["draco-box/google-draco/Box_Draco.glb", "draco-box/google-draco/Box.glb", "unsupported-ext/BoxMeshopt.glb"]:
        shutil.copyfile(ASSETS / src, OUT / pathlib.Path(src).name)
    for p in sorted(OUT.iterdir()):
        print(f"{p.name}: {p.stat().st_size} bytes")


if __name__ == "__main__":
    main()
