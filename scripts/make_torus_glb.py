#!/usr/bin/env python3
"""Writes presets/meshes/torus.glb, the mesh of presets/mesh_file_torus.json: a torus about +Z
(ring radius 1, tube radius 0.4), uv 4 repeats around the ring and 1 around the tube (v grows
down the image, glTF's convention), with glTF TANGENT (unit dP/du; w such that cross(n, t) * w points up the image,
as glTF normal maps' green does). Written
from the glTF 2.0 specification (GLB header, JSON and BIN chunks); standard library only.

    python3 scripts/make_torus_glb.py [OUT.glb]
"""
import json
import math
import struct
import sys

RING, TUBE, R, r = 64, 32, 1.0, 0.4
U_REPEATS, V_REPEATS = 4.0, 1.0


def torus():
    pos, nrm, uv, tan, idx = [], [], [], [], []
    for j in range(TUBE + 1):
        for i in range(RING + 1):
            a, b = 2 * math.pi * i / RING, 2 * math.pi * j / TUBE
            radial = (math.cos(a), math.sin(a), 0.0)
            n = tuple(math.cos(b) * radial[k] + math.sin(b) * (0, 0, 1)[k] for k in range(3))
            pos += [R * radial[k] + r * n[k] for k in range(3)]
            nrm += list(n)
            uv += [U_REPEATS * i / RING, V_REPEATS * j / TUBE]
            t = (-math.sin(a), math.cos(a), 0.0)  # along +u
            bt = tuple(-math.sin(b) * radial[k] + math.cos(b) * (0, 0, 1)[k] for k in range(3))  # along +v
            c = (n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0])
            # glTF: bitangent = cross(n, t) * w points up the image (toward decreasing v).
            w = -1.0 if sum(c[k] * bt[k] for k in range(3)) >= 0 else 1.0
            tan += list(t) + [w]
    at = lambda i, j: j * (RING + 1) + i
    for j in range(TUBE):
        for i in range(RING):
            # dP/du x dP/dv is along +n: counter-clockwise seen from outside.
            idx += [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)]
    return pos, nrm, uv, tan, idx


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "presets/meshes/torus.glb"
    pos, nrm, uv, tan, idx = torus()
    bin_, views, accessors = b"", [], []

    def add(values, fmt, comps, type_, target, extra=None):
        nonlocal bin_
        data = struct.pack("<%d%s" % (len(values), fmt), *values)
        views.append({"buffer": 0, "byteOffset": len(bin_), "byteLength": len(data), "target": target})
        bin_ += data + b"\0" * (-len(data) % 4)
        acc = {"bufferView": len(views) - 1, "componentType": 5125 if fmt == "I" else 5126,
               "count": len(values) // comps, "type": type_}
        acc.update(extra or {})
        accessors.append(acc)
        return len(accessors) - 1

    lo = [min(pos[k::3]) for k in range(3)]
    hi = [max(pos[k::3]) for k in range(3)]
    attributes = {"POSITION": add(pos, "f", 3, "VEC3", 34962, {"min": lo, "max": hi}),
                  "NORMAL": add(nrm, "f", 3, "VEC3", 34962),
                  "TEXCOORD_0": add(uv, "f", 2, "VEC2", 34962),
                  "TANGENT": add(tan, "f", 4, "VEC4", 34962)}
    indices = add(idx, "I", 1, "SCALAR", 34963)
    doc = {"asset": {"version": "2.0", "generator": "plab scripts/make_torus_glb.py"},
           "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": "torus"}],
           "meshes": [{"name": "torus", "primitives": [{"attributes": attributes, "indices": indices, "mode": 4}]}],
           "buffers": [{"byteLength": len(bin_)}], "bufferViews": views, "accessors": accessors}
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(bin_)
    with open(out, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, total))
        f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
        f.write(struct.pack("<II", len(bin_), 0x004E4942) + bin_)
    print(out, total, "bytes")


if __name__ == "__main__":
    main()
