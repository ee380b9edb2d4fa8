#!/usr/bin/env python3
"""Writes the hostile-input fixtures into this folder (deterministic; run from anywhere).

Each file reproduces one finding of the hardening probe; test/test_hostile_inputs.cpp loads every one and
expects one clear MapLoadError (or a clean load where the input is legal). See README.md here.
"""
import json
import pathlib

HERE = pathlib.Path(__file__).resolve().parent
MAPS = "../../../maps"  # relative to this folder

YAML = """image: {image}
resolution: {res}
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
"""


def write(name, data):
    (HERE / name).write_bytes(data if isinstance(data, bytes) else data.encode())


# ---- OctoMap binary trees, written node by node as OctoMap's writeBinary does ----
def child_index(key, level):  # level 15 (below the root) .. 0 (the leaves)
    return ((key[0] >> level) & 1) | (((key[1] >> level) & 1) << 1) | (((key[2] >> level) & 1) << 2)


def build(leaves, level=15):
    """leaves: {key: occupied} at the depth that `level` reaches; returns {child: subtree or bool}."""
    node = {}
    for key, occ in leaves.items():
        node.setdefault(child_index(key, level), {})[key] = occ
    return {c: (next(iter(sub.values())) if level == stop_level[0] else build(sub, level - 1))
            for c, sub in node.items()}


stop_level = [0]


def stream(node):
    bits = 0
    for c, child in node.items():
        code = 3 if isinstance(child, dict) else (1 if child else 2)  # 1 occupied, 2 free, 3 inner
        bits |= code << (2 * c)
    out = bytes([bits & 0xFF, bits >> 8])
    for c in sorted(node):
        if isinstance(node[c], dict):
            out += stream(node[c])
    return out


def count(node):
    return 1 + sum(count(ch) if isinstance(ch, dict) else 1 for ch in node.values())


def bt(name, tree, res="0.1", header_lines=None, data_line="data"):
    lines = header_lines or ["id OcTree", "size %d" % count(tree), "res " + res]
    text = "# Octomap OcTree binary file\n" + "\n".join(lines) + "\n" + data_line + "\n"
    write(name, text.encode() + stream(tree))


C = 32768  # OctoMap's centre key
Z = C + 2  # a voxel layer inside the default height band [0, 0.5] m at 0.1 m

# A 9 x 9 voxel patch at the tree's lowest x keys: at robot radius 0.075 the image corner is aligned below
# key 0 (the slice bounds wrapped: std::length_error).
stop_level[0] = 0
patch = {(x, C + y, Z): (x in (0, 8) or y in (0, 8)) for x in range(9) for y in range(9)}
bt("keys_below_zero.bt", build(patch))

# Three nodes: two leaves of half the tree each, so the slice spans 65536 x 65536 voxels (33 s, 2.1 GB).
stop_level[0] = 15
huge = {(0, 0, C): True, (C, C, C): False}
bt("huge_extent.bt", build(huge))

# OctoMap ends its header at the token 'data' anywhere, here on the 'res' line; the package's old line-based
# check skipped the '#' line after it as a comment and validated the valid stream after the next 'data' line,
# while OctoMap reads the comment's 0xff bytes as nodes nesting without end (SIGSEGV).
stop_level[0] = 0
small = {(C + x, C + y, Z): (x in (0, 3) or y in (0, 3)) for x in range(4) for y in range(4)}
tree = build(small)
write("data_on_res_line.bt", ("# Octomap OcTree binary file\nid OcTree\nsize %d\nres 0.1 data\n"
                              % count(tree)).encode() + b"#" + b"\xff" * 200 + b"\ndata\n" + stream(tree))
# The same header with the valid stream right after OctoMap's end of header: legal, must load.
write("data_on_res_line_valid.bt", ("# Octomap OcTree binary file\nid OcTree\nsize %d\nres 0.1 data\n" % count(tree))
      .encode() + stream(tree))

# The same walled square as a full OctoMap file (.ot): per node a float log-odds and a byte of child bits.
def ot_stream(node, value=0.0):
    import struct
    bits = 0
    for c in node:
        bits |= 1 << c
    out = struct.pack("<f", value) + bytes([bits])
    for c in sorted(node):
        child = node[c]
        out += ot_stream(child) if isinstance(child, dict) else struct.pack("<f", 2.0 if child else -2.0) + b"\0"
    return out


write("small_full.ot", ("# Octomap OcTree file\nid OcTree\nsize %d\nres 0.1\ndata\n" % count(tree)).encode()
      + ot_stream(tree))

# Resolutions whose key arithmetic overflows in OctoMap's coordToKey.
bt("res_tiny.bt", tree, res="1e-300")
bt("res_denormal.bt", tree, res="5e-324")

# ---- map_server YAML + images ----
write("long_image_name.yaml", YAML.format(image="x" * 300 + ".pgm", res=0.02))
w = h = 20
write("truncated.pgm", b"P5\n%d %d\n255\n" % (w, h) + b"\xfe" * (w * h // 2))  # half the rows missing
write("truncated.yaml", YAML.format(image="truncated.pgm", res=0.02))
write("huge_declared.pgm", b"P5\n30000 30000\n255\n" + b"\xfe" * 9600)  # 9.6 KB claiming 9e8 pixels
write("huge_declared.yaml", YAML.format(image="huge_declared.pgm", res=0.02))
write("header_only.pgm", b"P5\n# x\n46000 46000\n255\n")  # a 23-byte header claiming 2.1e9 pixels
write("header_only.yaml", YAML.format(image="header_only.pgm", res=0.02))
write("resolution_30.yaml", YAML.format(image=MAPS + "/map1.pgm", res=30))  # 8.4e9 tiles of 0.2 m

# A 100 x 100 grey PNG whose image data inflates to 50 MB (10 KB of deflate): stb_image inflates it all.
def png_chunk(kind, data):
    import struct
    import zlib
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png_bomb():
    import struct
    import zlib
    ihdr = struct.pack(">IIBBBBB", 100, 100, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", zlib.compress(b"\0" * 50_000_000, 9))
            + png_chunk(b"IEND", b""))


write("png_bomb.png", png_bomb())
write("png_bomb.yaml", YAML.format(image="png_bomb.png", res=0.02))

# ---- run JSON: a real run of coverage_bench on maps/test/empty_room (TWPS, eq5), then one field changed ----
base = {
    "map": MAPS + "/test/empty_room.yaml", "planner": "TWPS", "sensor": "neighbours", "criterion": "eq5",
    "selection": "euclidean", "robot_radius": 0.1, "tile_size": 0.2, "grid_origin": [0.0, 0.0],
    "grid_size": [14, 10], "start": [6, 4],
    "regions": [{"index": 0, "start": [6, 4], "end": [6, 5], "tiles": [[6, 4], [6, 5]]}],
    "backtracks": [{"from": [6, 5], "to": [5, 5], "waypoints": [[1.3, 1.1], [1.1, 1.1]], "length": 1.0,
                    "expanded": 1, "peak_held": 2, "seconds": 2e-06, "fallback": False}],
    "metrics": {"coverage_length": 2.0, "boustrophedon_length": 1.0, "backtracking_length": 1.0, "regions": 1,
                "backtracks": 1, "covered_tiles": 2, "reachable_tiles": 96, "coverage_rate": 0.02,
                "expanded": 1, "peak_held": 2},
}


def run(name, change):
    r = json.loads(json.dumps(base))
    change(r)
    write(name, json.dumps([r], indent=1) + "\n")


run("run_valid.json", lambda r: None)
run("run_generated_huge.json", lambda r: r.update(map="generated:rooms:60000x60000"))
run("run_tiny_radius.json", lambda r: r.update(robot_radius=6.7e-5))
run("run_grid_size_double.json", lambda r: r.update(grid_size=[14.5, 10]))
run("run_waypoint_1e300.json", lambda r: r["backtracks"][0].update(waypoints=[[1e300, 1.1]]))
run("run_expanded_double.json", lambda r: r["metrics"].update(expanded=2.5))
run("run_index_1e10.json", lambda r: r["regions"][0].update(index=1e10))
