#!/usr/bin/env python3
"""Writes the seed corpora in fuzz/corpus/<target>/: small valid files of every kind each parser
reads, plus a few broken ones. Crash inputs found by fuzzing are added beside them by hand
(named crash-*, timeout-*, oom-*) and kept. Run from anywhere: python3 fuzz/make_seeds.py"""
import os
import struct
import shutil
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CORPUS = os.path.join(HERE, "corpus")
COLMAP_SEPARATOR = b"\n--- images ---\n"


def write(target, name, data):
    folder = os.path.join(CORPUS, target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def pipeline_seeds():
    os.makedirs(os.path.join(CORPUS, "fuzz_pipeline"), exist_ok=True)
    for name in ("utexgen.json", "tile_local.json", "ci.json"):
        shutil.copy(os.path.join(ROOT, "pipelines", name), os.path.join(CORPUS, "fuzz_pipeline", name))
    shutil.copy(os.path.join(ROOT, "tests", "graph", "data", "five_mistakes.json"),
                os.path.join(CORPUS, "fuzz_pipeline", "five_mistakes.json"))
    write("fuzz_pipeline", "valid.json", """{"name": "demo", "on_error": "stop", "max_tiles_in_flight": 3, "nodes": {
  "text": {"type": "Describe", "inputs": {"value": "sum.sum"}},
  "sum":  {"type": "Add", "inputs": {"a": "read.value", "b": "base.base"}},
  "read": {"type": "Read", "params": {"offset": 3, "scale": 2.5, "mode": "negate", "label": "x",
           "weights": [0.5, 1], "fail_tiles": ["t1"], "cache_mb": 8}, "inputs": {"tile": "tile"}},
  "base": {"type": "Base", "impl": "times", "params": {"factor": 2}, "inputs": {"config": "scene"}}
}}""")
    write("fuzz_pipeline", "errors.json", """{"name": 1, "nodez": {}, "plugins": ["a.so", 3], "nodes": {
  "a": {"type": "Add", "inputs": {"a": "b.sum", "b": "a.sum", "c": "scene"}},
  "b": {"type": "Add", "impl": "nope", "inputs": {"a": "a.sum", "b": "nowhere.x", "d": 1}},
  "r": {"type": "Read", "params": {"offset": 1.5, "scale": 99, "mode": "sideways", "weights": [2], "extra": null},
        "inputs": {"tile": "scene"}},
  "base": {"type": "Base", "inputs": {"config": "read.value"}},
  "x.y": {"type": "Describ"},
  "scene": {"type": "Describe", "inputs": {"value": "text"}},
  "r": {"typ": "Read"}
}}""")
    write("fuzz_pipeline", "syntax_error.json", '{"nodes": {"a": {"type": "Read",,}}}')


def json_seeds():
    write("fuzz_scene_json", "colmap.json",
          '{"cameras": {"format": "colmap", "path": "colmap/sparse/0"}, "images": "images", "tiles": "tiles.json"}')
    write("fuzz_scene_json", "cam.json", '{"cameras": {"format": "cam", "path": "cams"}}')
    write("fuzz_scene_json", "bad.json", '{"cameras": {"format": "bundler", "path": 3}, "images": [], "tiles": null}')
    write("fuzz_scene_json", "not_object.json", '[1, 2, {"cameras": {}}]')
    write("fuzz_tiles_json", "two_tiles.json", """{"tiles": [
  {"id": "0_0", "mesh": "tiles/tile_0_0.ply", "box": {"min": [0, 0, -1], "max": [1, 1, 1]}},
  {"id": "0_1", "mesh": "tiles/tile_0_1.obj", "box": {"min": [1, 0, -1.5e3], "max": [2, 1, 1e3]},
   "cameras": ["img_0001.png", "img_0002.png"], "note": "ignored"}
]}""")
    write("fuzz_tiles_json", "bad.json", """{"tiles": [
  {"id": "", "mesh": 1, "box": {"min": [0, 0], "max": [1, 1, "x"]}},
  {"id": "a", "mesh": "m.ply", "box": {"min": [2, 2, 2], "max": [1, 1, 1]}, "cameras": "all"},
  {"id": "a", "mesh": "m.ply", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}, "cameras": [1]},
  3
]}""")


CAMERAS_TXT = """# Camera list with one line of data per camera:
1 SIMPLE_PINHOLE 640 480 500 320 240
2 PINHOLE 640 480 500 510 320 240
3 SIMPLE_RADIAL 800 600 700 400 300 0.01
4 RADIAL 800 600 700 400 300 0.01 -0.002
5 OPENCV 1024 768 900 905 512 384 0.1 -0.05 0.001 0.002
"""
IMAGES_TXT = """# Image list with two lines of data per image:
1 1 0 0 0 0 0 5 1 img_0001.png
100 200 1 300 2 -1
2 0.7071 0.7071 0 0 1 2 3 2 img_0002.png

3 0.5 0.5 0.5 0.5 -1 -2 -3 5 sub/img_0003.jpg
10 20 -1
"""


def colmap_text_seeds():
    write("fuzz_colmap_text", "model.txt", CAMERAS_TXT.encode() + COLMAP_SEPARATOR + IMAGES_TXT.encode())
    bad_cameras = "1 FISHEYE 640 480 1 2 3\n2 PINHOLE -5 480 0 0 0 0\n2 PINHOLE 640 480 1 1 1 x\nabc\n"
    bad_images = "1 1 0 0 0 0 0 0 9 a.png\n\n2 0 0 0 0 nan 0 0 1 b.png\n\n3 1 0 0 0 0 0 0 1 a.png\n"
    write("fuzz_colmap_text", "bad.txt", bad_cameras.encode() + COLMAP_SEPARATOR + bad_images.encode())


def colmap_binary_cameras(cameras):
    out = struct.pack("<Q", len(cameras))
    for camera_id, model_id, width, height, params in cameras:
        out += struct.pack("<IiQQ", camera_id, model_id, width, height) + struct.pack("<%dd" % len(params), *params)
    return out


def colmap_binary_images(images):
    out = struct.pack("<Q", len(images))
    for image_id, q, t, camera_id, name, points in images:
        out += struct.pack("<I", image_id) + struct.pack("<7d", *q, *t) + struct.pack("<I", camera_id)
        out += name.encode() + b"\0" + struct.pack("<Q", len(points))
        for x, y, point_id in points:
            out += struct.pack("<ddQ", x, y, point_id)
    return out


def colmap_binary_seeds():
    cameras = colmap_binary_cameras([
        (1, 0, 640, 480, [500, 320, 240]),
        (2, 1, 640, 480, [500, 510, 320, 240]),
        (3, 2, 800, 600, [700, 400, 300, 0.01]),
        (4, 3, 800, 600, [700, 400, 300, 0.01, -0.002]),
        (5, 4, 1024, 768, [900, 905, 512, 384, 0.1, -0.05, 0.001, 0.002]),
    ])
    images = colmap_binary_images([
        (1, (1, 0, 0, 0), (0, 0, 5), 1, "img_0001.png", [(100, 200, 1), (300, 2, 2**64 - 1)]),
        (2, (0.7071, 0.7071, 0, 0), (1, 2, 3), 2, "img_0002.png", []),
        (3, (0.5, 0.5, 0.5, 0.5), (-1, -2, -3), 5, "sub/img_0003.jpg", [(10, 20, 7)]),
    ])
    write("fuzz_colmap_binary", "model.bin", cameras + COLMAP_SEPARATOR + images)
    bad_cameras = colmap_binary_cameras([(1, 9, 640, 480, [])])
    bad_images = colmap_binary_images([(1, (0, 0, 0, 0), (0, 0, 0), 7, "a.png", [])])[:-3]
    write("fuzz_colmap_binary", "bad.bin", bad_cameras + COLMAP_SEPARATOR + bad_images)
    write("fuzz_colmap_binary", "huge_counts.bin", struct.pack("<Q", 2**40) + COLMAP_SEPARATOR + struct.pack("<Q", 4 * 10**9))


PLY_ASCII = """ply
format ascii 1.0
comment two triangles and a quad
element vertex 5
property float x
property float y
property float z
property uchar red
property uchar green
property uchar blue
element face 3
property list uchar int vertex_indices
end_header
0 0 0 255 0 0
1 0 0 0 255 0
1 1 0 0 0 255
0 1 0 255 255 255
5 5 5 0 0 0
3 0 1 2
4 0 1 2 3
3 0 0 1
"""


def ply_binary(endian, with_colours):
    e = "<" if endian == "little" else ">"
    header = "ply\nformat binary_%s_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n" % endian
    if with_colours:
        header += "property ushort r\nproperty ushort g\nproperty ushort b\n"
    header += "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
    header += "element face 2\nproperty list uchar uint vertex_indices\nproperty float quality\nend_header\n"
    body = b""
    for i, (x, y, z) in enumerate([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]):
        body += struct.pack(e + "3d", x, y, z)
        if with_colours:
            body += struct.pack(e + "3H", 1000 * i, 65535, 0)
    body += struct.pack(e + "2i", 0, 1)
    body += struct.pack(e + "B3I", 3, 0, 1, 2) + struct.pack(e + "f", 0.5)
    body += struct.pack(e + "B4I", 4, 0, 2, 3, 1) + struct.pack(e + "f", 1.0)
    return header.encode() + body


def ply_seeds():
    write("fuzz_ply", "ascii.ply", PLY_ASCII)
    write("fuzz_ply", "binary_le.ply", ply_binary("little", True))
    write("fuzz_ply", "binary_be.ply", ply_binary("big", False))
    write("fuzz_ply", "short_types.ply",
          "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float32 x\nproperty float32 y\n"
          "property float32 z\nproperty int8 red\nproperty uint8 green\nproperty int16 blue\n"
          "element face 1\nproperty list uint16 int32 vertex_index\nend_header\n".encode()
          + struct.pack("<3fbBh", 0, 0, 0, -1, 2, 3) + struct.pack("<3fbBh", 1, 0, 0, 4, 5, 6)
          + struct.pack("<3fbBh", 0, 1, 0, 7, 8, 9) + struct.pack("<H3i", 3, 0, 1, 2))
    write("fuzz_ply", "huge_count.ply",
          "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
          "property float y\nproperty float z\nend_header\n\0\0\0\0")


def obj_seeds():
    write("fuzz_obj", "quad.obj", """# a quad and a triangle
mtllib quad.mtl
o quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0 1.0
vt 0 0
vn 0 0 1
g group
usemtl m
f 1/1/1 2/1/1 3/1/1 4/1/1
f -4//1 -3//1 -2//1
s off
""")
    write("fuzz_obj", "colours.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\nf 3 2 1\nf 1 1 2\n")
    write("fuzz_obj", "bad.obj", "v 0 0\nv 1 x 0\nv nan 0 0\nf 1 2\nf 0 1 2\nf 1 2 99\nv 1 0 0 1 0 0\n")


def png_bytes(width, height, depth, colour, rows, filters, interlace=0, extra=(), crc_damage=False):
    """A PNG of the given rows (bytes per row, as stored after unfiltering), each row stored with
    the filter byte of `filters` (cycled) and its bytes left as they are: the decoded values are
    whatever the filters make of them, which is all a fuzzer seed needs."""
    def chunk(kind, data):
        crc = zlib.crc32(kind + data) ^ (0xFFFFFFFF if crc_damage and kind == b"IDAT" else 0)
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)
    raw = b"".join(bytes([filters[y % len(filters)]]) + rows[y] for y in range(height))
    header = struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, interlace)
    data = zlib.compress(raw, 6)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + b"".join(chunk(k, d) for k, d in extra) + chunk(b"IDAT", data[: len(data) // 2]) +
            chunk(b"IDAT", data[len(data) // 2:]) + chunk(b"IEND", b""))


def png_seeds():
    def rows(width, height, pixel_bytes):
        return [bytes((x * 7 + y * 13) % 256 for x in range(width * pixel_bytes)) for y in range(height)]
    write("fuzz_png", "rgb8_every_filter.png", png_bytes(5, 6, 8, 2, rows(5, 6, 3), [0, 1, 2, 3, 4]))
    write("fuzz_png", "rgba16.png", png_bytes(3, 4, 16, 6, rows(3, 4, 8), [4, 3]))
    write("fuzz_png", "grey8.png", png_bytes(7, 2, 8, 0, rows(7, 2, 1), [1, 2]))
    write("fuzz_png", "grey_alpha8.png", png_bytes(4, 4, 8, 4, rows(4, 4, 2), [3, 4]))
    write("fuzz_png", "rgba8.png", png_bytes(4, 3, 8, 6, rows(4, 3, 4), [4, 3, 1]))
    write("fuzz_png", "palette.png", png_bytes(4, 2, 8, 3, rows(4, 2, 1), [0],
                                               extra=[(b"PLTE", b"\x00\x00\x00")]))
    write("fuzz_png", "adam7.png", png_bytes(4, 4, 8, 2, rows(4, 4, 3), [0], interlace=1))
    write("fuzz_png", "bad_filter.png", png_bytes(4, 4, 8, 2, rows(4, 4, 3), [0, 9]))
    write("fuzz_png", "bad_crc.png", png_bytes(4, 4, 8, 2, rows(4, 4, 3), [2], crc_damage=True))


def sfm_export_seeds():
    """NVM and Bundler as COLMAP exports them (tests/scene/data/sfm_exports), cut to a few
    cameras, with points, and broken ones; ODM's coords.txt."""
    exports = os.path.join(ROOT, "tests", "scene", "data", "sfm_exports")
    with open(os.path.join(exports, "brighton.nvm")) as f:
        lines = f.read().split("\n")
    cameras = lines[3:6]
    nvm = "NVM_V3\n\n3\n" + "\n".join(cameras) + "\n\n2\n1 2 3 255 0 0 2 0 5 10.5 20.5 1 7 30 40\n4 5 6 0 255 0 1 2 0 1 1\n\n0\n"
    write("fuzz_nvm", "colmap_export.nvm", nvm)
    write("fuzz_nvm", "odm_layout.nvm", "NVM_V3\n\n1\nimages/a.JPG.tif 700 1 0 0 0 1 2 3 0 0\n\n0\n0\n\n0")
    write("fuzz_nvm", "radial.nvm", "NVM_V3\n\n1\na.jpg 700 1 0 0 0 1 2 3 0.05 0\n")
    write("fuzz_nvm", "truncated.nvm", "NVM_V3\n\n3\n" + cameras[0] + "\n")
    with open(os.path.join(exports, "radial.bundle.out")) as f:
        bundle_lines = f.read().split("\n")
    with open(os.path.join(exports, "radial.list.txt")) as f:
        names = f.read().split("\n")[:3]
    bundle = "# Bundle file v0.3\n3 1\n" + "\n".join(bundle_lines[2:12]) + "\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n"
    bundle += "1 2 3\n255 0 0\n2 0 5 10.5 -20.5 1 7 30 40\n"
    write("fuzz_bundler", "colmap_export.txt", bundle + "--- list ---\n" + names[0] + "\n" + names[1] + " 0 590.9\n" + names[2] + "\n")
    write("fuzz_bundler", "list_mismatch.txt", bundle + "--- list ---\n" + names[0] + "\n")
    write("fuzz_odm_coords", "coords.txt", "WGS84 UTM 30N\n699000 5633000\n")
    write("fuzz_odm_coords", "south.txt", "WGS84 UTM 56S\n250000 6100000\n-35.2 150.2 10\n")
    write("fuzz_odm_coords", "bad.txt", "WGS84 UTM 0X\n1e400 -3\n")


if __name__ == "__main__":
    pipeline_seeds()
    json_seeds()
    colmap_text_seeds()
    colmap_binary_seeds()
    ply_seeds()
    obj_seeds()
    png_seeds()
    sfm_export_seeds()
