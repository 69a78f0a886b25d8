#!/usr/bin/env python3
"""Writes presets/textures/tiles_normal.png, the shipped normal-map preset's texture set in one file:
an 8-bit RGBA PNG whose RGB is a tangent-space normal map (opengl convention: green up the image,
which is -v in plab's texture space, docs/presets.md "normal_map") and whose alpha is the height.

Height: 4 x 4 bevelled tiles per repeat. Normals: the height's own slope for the relief's height
scale (HEIGHT_SCALE, the preset's height_scale) plus a hammered ripple on each tile face that only
the normal map has, so the lit picture shows detail the height map does not. Standard library only
(PNG chunks over zlib), so regenerating the asset needs nothing beyond python3:
    python3 scripts/make_tiles_normal.py
"""
import math
import os
import struct
import zlib

SIZE = 128
TILES = 4
HEIGHT_SCALE = 0.04  # presets/normal_map_tiles.json technique.height_scale
RIPPLE = 0.35         # slope of the normal-only ripple on the tile faces (rise per uv unit)


def smoothstep(e0, e1, x):
    t = min(max((x - e0) / (e1 - e0), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


def height(u, v):
    a, b = (u * TILES) % 1.0, (v * TILES) % 1.0
    d = min(a, 1.0 - a, b, 1.0 - b)
    return 0.1 + 0.9 * smoothstep(0.03, 0.16, d)


def normal(u, v):
    # Texture space (u right, v down the image, z out): n ~ (-s dh/du, -s dh/dv, 1), by central
    # differences of the continuous height, plus the ripple's slope on the tile faces.
    e = 1e-4
    hu = (height(u + e, v) - height(u - e, v)) / (2 * e)
    hv = (height(u, v + e) - height(u, v - e)) / (2 * e)
    face = smoothstep(0.9, 0.99, height(u, v))
    a, b = (u * TILES) % 1.0 - 0.5, (v * TILES) % 1.0 - 0.5
    r = math.hypot(a, b)
    ripple = RIPPLE * face * math.sin(2 * math.pi * 5 * r)
    gu = -HEIGHT_SCALE * hu + (ripple * a / r if r > 0 else 0.0)
    gv = -HEIGHT_SCALE * hv + (ripple * b / r if r > 0 else 0.0)
    n = (gu, gv, 1.0)
    length = math.sqrt(sum(c * c for c in n))
    return tuple(c / length for c in n)


def byte(x):
    return max(0, min(255, int(round(x * 255.0))))


def png(width, height_px, rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(row) for row in rows)  # filter type 0 on every row
    header = struct.pack(">IIBBBBB", width, height_px, 8, 6, 0, 0, 0)  # 8-bit RGBA
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def main():
    rows = []
    for j in range(SIZE):
        row = []
        for i in range(SIZE):
            u, v = (i + 0.5) / SIZE, (j + 0.5) / SIZE
            nu, nv, nz = normal(u, v)
            # opengl: green is up the image, -v.
            row += [byte(0.5 + 0.5 * nu), byte(0.5 - 0.5 * nv), byte(0.5 + 0.5 * nz), byte(height(u, v))]
        rows.append(row)
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "presets", "textures", "tiles_normal.png")
    with open(out, "wb") as f:
        f.write(png(SIZE, SIZE, rows))
    print(os.path.normpath(out))


if __name__ == "__main__":
    main()
