#!/usr/bin/env python3
"""Writes the seed corpora under tests/fuzz/corpus/<target>/ (committed; run
again only to change the seeds). Deterministic. Needs ncgen (netcdf-bin) for
the NetCDF seeds. Usage: tests/fuzz/make_seeds.py"""
import os
import random
import shutil
import struct
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))
CORPUS = os.path.join(HERE, "corpus")
rng = random.Random(7)


def put(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def u16(v):
    return struct.pack("<H", v & 0xFFFF)


# ---- can_decode: 11-byte records (protocol id index, flags, len, 8 data bytes)
def frame(sel, flags=1, length=8, data=bytes(8)):
    return bytes([sel, flags, length]) + data


for i in range(11):
    put("can_decode", "zero_%02d" % i, frame(i))
    put("can_decode", "rand_%02d" % i, frame(i, data=bytes(rng.randrange(256) for _ in range(8))))
put("can_decode", "mixed", b"".join(frame(i % 11, data=bytes([i] * 8)) for i in range(40)))
# DiagnosticsTx (index 11) came later; appended so the seeds above keep their bytes
put("can_decode", "zero_11", frame(11))
put("can_decode", "diag_tx_11", frame(11, data=bytes.fromhex("E101000000050000")))
put("can_decode", "flags", frame(1, flags=0) + frame(2, flags=3) + frame(3, flags=5) + frame(4, length=7))
put("can_decode", "foreign", bytes([0x80]) + struct.pack("<I", 0x123) + bytes([1, 8]) + bytes(8))


# ---- node_frames: programs for the harness (fuzz_node_frames.cpp)
def node_program(dim3, ops, tiny_queue=False):
    out = bytearray([1 if dim3 else 0])
    out += u16(6) + u16(6) + (u16(2) if dim3 else b"")  # 8 x 8 (x 3): range(2, 8), range(1, 3)
    out += bytes([1 if tiny_queue else 0]) + (u16(5) if tiny_queue else b"")
    out += u16(0)  # no static obstacles
    out += u16(7) + u16(150) + u16(7) + u16(200)  # rx 8, expansions 151, tx 8, cells 201
    out += bytes([1])  # start_on_goal
    out += ops
    return bytes(out)


def cellb(x, y, z, dim3):
    # cell(1) reads range(-1, W) per axis: value + 1
    return u16(x + 1) + u16(y + 1) + (u16(z + 1) if dim3 else b"")


def ops_basic(dim3):
    o = bytearray()
    o += bytes([3]) + cellb(7, 7, 2, dim3) + bytes([1])  # goal, counter in sequence
    o += bytes([1]) + cellb(1, 1, 1, dim3) + u16(1) + u16(1) + u16(1) + bytes([1])  # position
    o += bytes([7]) + u16(7)  # 8 ticks
    o += bytes([2]) + cellb(3, 3, 0, dim3) + cellb(4, 4, 2, dim3) + bytes([1, 1])  # box appear
    o += bytes([8]) + u16(7)
    o += bytes([4]) + cellb(3, 3, 1, dim3) + bytes([10, 246, 0, 1, 1])  # current
    o += bytes([9]) + u16(7)
    return bytes(o)


for dim3 in (True, False):
    tag = "3d" if dim3 else "2d"
    base = ops_basic(dim3)
    put("node_frames", "basic_" + tag, node_program(dim3, base))
    put("node_frames", "busoff_" + tag, node_program(dim3, base + bytes([12, 7]) + u16(3) + bytes([12, 7]) + u16(3)))
    put("node_frames", "txfull_" + tag, node_program(dim3, base + bytes([15]) + u16(1) + bytes([7]) + u16(7)))
    put("node_frames", "clock_" + tag, node_program(dim3, base + bytes([11]) + u16(5000) + bytes([7]) + u16(3) + bytes([10]) + u16(9000) + bytes([7]) + u16(3)))
    put("node_frames", "tinyq_" + tag, node_program(dim3, base, tiny_queue=True))
    put("node_frames", "flood_" + tag, node_program(dim3, base + bytes([6]) + u16(39) + cellb(2, 2, 0, dim3) * 40 + bytes([7]) + u16(7)))
    put("node_frames", "raw_" + tag, node_program(dim3, base + bytes([5, 0, 7, 1, 8]) + bytes(8) + bytes([14, 9, 7]) + u16(2)))

# ---- planner: byte programs; random ones of a few sizes
for i in range(12):
    put("planner", "rand_%02d" % i, bytes(rng.randrange(256) for _ in range(rng.choice([16, 64, 200, 400]))))

# ---- scenario: the bundled scenarios, plus small ones reaching the file readers
for name in sorted(os.listdir(os.path.join(TOP, "tools", "scenarios"))):
    p = os.path.join(TOP, "tools", "scenarios", name)
    if os.path.isfile(p) and os.path.getsize(p) < 8000:
        put("scenario", name, open(p, "rb").read())
put("scenario", "movingai.yaml", "grid: {size: [8, 6]}\nstart: [0, 0]\ngoal: [7, 5]\nobstacles:\n  - movingai: m.map\n")
put("scenario", "current_file.yaml", "grid: {size: [8, 6]}\nstart: [0, 0]\ngoal: [7, 5]\ncost:\n  current: {a: 1, model: energy}\nvehicle: {speed: 1.0}\ncurrent: {file: c.txt}\n")
put("scenario", "events.json", '{"grid": {"size": [6, 6, 3]}, "start": [0, 0, 0], "goal": [5, 5, 2], '
    '"cost": {"obstacle": {"c": 0.5, "r_min": 0, "r_max": 2}, "turn": {"k": 1, "mode": "greedy"}}, '
    '"events": [{"after_moves": 1, "add": [{"box": [[2, 2, 0], [3, 3, 2]]}], "clear": [{"cell": [2, 2, 0]}]}]}\n')
put("scenario", "vortex.yaml", "grid: {size: [10, 10]}\nstart: [0, 0]\ngoal: [9, 9]\ncost: {current: {a: 1, model: paper}}\n"
    "current: {vortex: {centre: [5, 5], radius: 3, peak: 0.5}}\n")
put("scenario", "bad_syntax.yaml", "grid: {size: [15, 15}\nstart: [1, 1]\n")

# ---- movingai: map NUL scen
small_map = open(os.path.join(TOP, "tests", "tools", "movingai_small", "small.map")).read()
small_scen = open(os.path.join(TOP, "tests", "tools", "movingai_small", "small.map.scen")).read().replace("small.map", "f.map")
put("movingai", "small", small_map + "\0" + small_scen)
put("movingai", "header_only", "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n\0version 1\n0 f.map 3 2 0 0 2 1 2.41421356\n")
put("movingai", "crlf", small_map.replace("\n", "\r\n") + "\0" + small_scen)

# ---- current_import: 0 + NetCDF bytes, 1 + current text
cdl = """netcdf a {
dimensions:
 time = 1 ; depth = 2 ; lat = 3 ; lon = 4 ;
variables:
 double time(time) ; time:standard_name = "time" ; time:units = "hours since 2024-01-01" ;
 float depth(depth) ; depth:units = "m" ; depth:positive = "down" ;
 float lat(lat) ; lat:units = "degrees_north" ;
 float lon(lon) ; lon:units = "degrees_east" ;
 short uo(time, depth, lat, lon) ; uo:standard_name = "eastward_sea_water_velocity" ;
   uo:scale_factor = 0.0005 ; uo:_FillValue = -32767s ;
 short vo(time, depth, lat, lon) ; vo:standard_name = "northward_sea_water_velocity" ;
   vo:scale_factor = 0.002 ; vo:add_offset = 0.1 ;
 float wo(time, depth, lat, lon) ; wo:standard_name = "upward_sea_water_velocity" ;
data:
 time = 0 ;
 depth = 0, 10 ;
 lat = 10, 10.01, 10.02 ;
 lon = 20, 20.01, 20.02, 20.03 ;
 uo = %s ;
 vo = %s ;
 wo = %s ;
}
""" % (", ".join(str(100 * i) for i in range(24)), ", ".join(str(5 * i) for i in range(24)),
       ", ".join("0.001" for _ in range(24)))
tmp = tempfile.mkdtemp()
try:
    for fmt, flag in (("classic", "-k classic"), ("64bit", "-k 64-bit-offset")):
        c = os.path.join(tmp, "a.cdl")
        n = os.path.join(tmp, "a.nc")
        open(c, "w").write(cdl)
        subprocess.run("ncgen %s -o %s %s" % (flag, n, c), shell=True, check=True)
        put("current_import", "nc_" + fmt, b"\0" + open(n, "rb").read())
finally:
    shutil.rmtree(tmp)
put("current_import", "text_ok", "\1auvplan-current 1\n# comment\ndims 2 1 1\n0.1 0 0\n0 0.2 0\n")
put("current_import", "text_crlf", "\1auvplan-current 1\r\ndims 1 1 1\r\n1e-3 -2 0\r\n")
print("seeds written to", CORPUS)
