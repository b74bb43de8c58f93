#!/usr/bin/env python3
"""Writes fuzz_c_api's seed inputs (corpus/c_api/) from the committed scenarios:
each scenario's obstacles as a handplan_set_scene call, a query at the rig's
start and goal, and the rig's own configuration, in the byte layout
fuzz_c_api.cpp reads. Run from anywhere: python3 tests/fuzz/make_c_api_seeds.py"""
import json, math, os, struct

here = os.path.dirname(os.path.abspath(__file__))
config = os.path.join(here, "..", "..", "config")
out = os.path.join(here, "corpus", "c_api")
os.makedirs(out, exist_ok=True)

def rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    # R = Rz(yaw) Ry(pitch) Rx(roll), row-major
    return [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
            -sp, cp * sr, cp * cr]

def flags_for(type_code, bits):
    for f in range(256):
        if f & 0x80 == 0 and f % 6 == type_code and f & 0x70 == bits:
            return f
    raise ValueError

TYPES = {"sphere": 0, "capsule": 1, "cylinder": 2, "box": 3, "convex": 4}

def scene_seed(scenario):
    to_rad = math.pi / 180 if scenario["angles"] == "deg" else 1.0
    obstacles = scenario["obstacles"]
    b = bytes([0, len(obstacles) + 2])
    for o in obstacles:
        t = TYPES[o["type"]]
        verts = o.get("vertices", [])
        bits = (0x20 if verts else 0) | (0x10 if "name" in o else 0)
        b += bytes([flags_for(t, bits)])
        radius = o.get("radius", 0.0)
        half_length = 0.5 * o.get("length", 0.0)
        half_extents = [0.5 * v for v in o.get("size", [0, 0, 0])]
        rot = rpy(*[v * to_rad for v in o.get("rpy", [0, 0, 0])])
        b += struct.pack("<2d", radius, half_length) + struct.pack("<3d", *half_extents)
        b += struct.pack("<3d", *o["xyz"]) + struct.pack("<9d", *rot)
        b += bytes([len(verts) + 2])
        for v in verts:
            b += struct.pack("<3d", *v)
        if "name" in o:
            b += o["name"].encode()[:39].ljust(40, b"\0")
    return b + bytes([0])

def write(name, data):
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)

for name in sorted(os.listdir(os.path.join(config, "scenarios"))):
    with open(os.path.join(config, "scenarios", name)) as f:
        write("scene-" + name[:-5], scene_seed(json.load(f)))
# A query at the rig's start and goal (offsets 0), seed 1, max_checks 0, all
# dimensions, lazy edges, four steps of 100 checks, then the path.
arm_dofs, dofs = 3, 16
write("plan-rig", bytes([3, 0]) + bytes([2, 2] * dofs) + struct.pack("<Q", 1) + bytes([0, 2, 0]) +
      bytes([100] * 4) + bytes([66]))
# The rig's configuration, re-initialized as it is.
write("config-rig", bytes([7, 0, 1]))
