#!/usr/bin/env python3
"""Regenerates the hostile regression files in this folder (tests/data/hostile/).

Each file reproduces one defect found against the importer; tests/assets/hostile_test.cpp loads
each and checks it is refused with a clear error (or loaded within bounds), never a crash.
Run from anywhere: python3 tests/data/hostile/make_hostile.py
"""
import json
import pathlib
import struct

HERE = pathlib.Path(__file__).resolve().parent
ASSETS = HERE.parent / "assets"


def glb(doc, bin_chunk=b""):
    """A GLB container around `doc` (JSON) and an optional BIN chunk."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = bin_chunk + b"\0" * (-len(bin_chunk) % 4)
    out = struct.pack("<I", len(text)) + b"JSON" + text
    if body:
        out += struct.pack("<I", len(body)) + b"BIN\0" + body
    return struct.pack("<III", 0x46546C67, 2, 12 + len(out)) + out


def split_glb(data):
    jlen = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + jlen])
    rest = data[20 + jlen:]
    bin_chunk = b""
    if len(rest) >= 8:
        blen = struct.unpack_from("<I", rest, 0)[0]
        bin_chunk = rest[8:8 + blen]
    return doc, bin_chunk


def weld_strip(count):
    """One VEC3 float POSITION accessor without a bufferView (all zeros), mode 5 (triangle strip),
    no indices: every vertex welds into one group of `count` vertices."""
    return {"asset": {"version": "2.0"},
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 5}]}],
            "accessors": [{"componentType": 5126, "count": count, "type": "VEC3"}]}


def write(name, data):
    (HERE / name).write_bytes(data)
    print(f"{name}: {len(data)} bytes")


def main():
    # 1. uint32 offset sum in build_topology wrapped (65,538 x 65,536): heap overflow.
    doc = weld_strip(65538)
    write("weld_group_overflow.gltf", json.dumps(doc, separators=(",", ":")).encode())
    write("weld_group_overflow.glb", glb(doc))
    # 2. The vertex -> triangle table was quadratic in a weld group's size: 3.5 GB for 30,000.
    write("weld_group_quadratic.gltf", json.dumps(weld_strip(30000), separators=(",", ":")).encode())

    # 3. BoxMeshopt whose fallback buffer states a byteLength just inside the caps: the fallback was
    #    zero-filled (and copied) before anything was decoded into it.
    doc, bin_chunk = split_glb((ASSETS / "unsupported-ext" / "BoxMeshopt.glb").read_bytes())
    doc["buffers"][1]["byteLength"] = (1 << 30) - 228  # with buffer 0's 228 bytes: exactly the 1 GiB total cap
    write("meshopt_huge_fallback.glb", glb(doc, bin_chunk))

    # 4. The Box with its mesh node scaled by 1e39: finite in the JSON (a double), every position
    #    +-inf once the transform is applied in float.
    doc, bin_chunk = split_glb((ASSETS / "draco-box" / "google-draco" / "Box.glb").read_bytes())
    doc["nodes"][1]["scale"] = [1e39, 1e39, 1e39]
    write("box_scale_1e39.glb", glb(doc, bin_chunk))


if __name__ == "__main__":
    main()
