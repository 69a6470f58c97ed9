#!/usr/bin/env python3
"""Writes the hand-made seeds of the fuzz corpora (fuzz/seeds/<target>/): a tetrahedron in every
mesh encoding the readers support (STL ASCII/binary, PLY ASCII/little/big endian with a label,
VTP ASCII/inline base64/appended raw and base64, each with and without zlib), index files and
small motions. The real repository files (meshes, models, motions, scenes) are added by run.sh.
Run from anywhere: python3 fuzz/seeds/generate.py"""
import base64, os, struct, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
V = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
T = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def put(target, name, data):
    os.makedirs(os.path.join(HERE, target), exist_ok=True)
    with open(os.path.join(HERE, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def stl():
    s = "solid tetra\n"
    for t in T:
        s += "facet normal 0 0 0\n outer loop\n"
        s += "".join("  vertex %r %r %r\n" % V[i] for i in t)
        s += " endloop\nendfacet\n"
    put("stl", "tetra_ascii.stl", s + "endsolid tetra\n")
    b = b"solid binary header".ljust(80, b" ") + struct.pack("<I", len(T))
    for t in T:
        b += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *V[i]) for i in t) + b"\0\0"
    put("stl", "tetra_binary.stl", b)


def ply():
    head = lambda fmt: (
        "ply\nformat %s 1.0\ncomment tetra\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property double z\nelement face 4\nproperty list uchar int vertex_indices\n"
        "property int label\nelement edge 0\nproperty int vertex1\nend_header\n" % fmt)
    s = head("ascii") + "".join("%r %r %r\n" % v for v in V)
    s += "".join("3 %d %d %d %d\n" % (t + (k % 2,)) for k, t in enumerate(T))
    put("ply", "tetra_ascii.ply", s)
    for fmt, e in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
        b = head(fmt).encode()
        b += b"".join(struct.pack(e + "ffd", *v) for v in V)
        b += b"".join(struct.pack(e + "B3ii", 3, *t, k % 2) for k, t in enumerate(T))
        put("ply", "tetra_%s.ply" % fmt, b)


def vtp():
    arrays = [("Float64", "NumberOfComponents=\"3\"", b"".join(struct.pack("<3d", *v) for v in V)),
              ("Int32", "Name=\"connectivity\"", b"".join(struct.pack("<3i", *t) for t in T)),
              ("Int32", "Name=\"offsets\"", b"".join(struct.pack("<i", 3 * (k + 1)) for k in range(4)))]

    def encode(data, z):
        if not z:
            return struct.pack("<I", len(data)), data
        c = zlib.compress(data)
        return struct.pack("<4I", 1, len(data), len(data), len(c)), c

    def doc(body, comp, appended=""):
        c = ' compressor="vtkZLibDataCompressor"' if comp else ""
        return ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" '
                'byte_order="LittleEndian"%s>\n<PolyData>\n<Piece NumberOfPoints="4" NumberOfPolys="4">\n'
                "%s</Piece>\n</PolyData>\n%s</VTKFile>\n" % (c, body, appended)).encode()

    def wrap(a):
        return "<Points>\n%s</Points>\n<Polys>\n%s%s</Polys>\n" % a

    ascii_vals = ["0 0 0 1 0 0 0 1 0 0 0 1", "0 2 1 0 1 3 0 3 2 1 2 3", "3 6 9 12"]
    put("vtp", "tetra_ascii.vtp", doc(wrap(tuple(
        '<DataArray type="%s" %s format="ascii">\n%s\n</DataArray>\n' % (a[0], a[1], v)
        for a, v in zip(arrays, ascii_vals))), True))
    for z in (False, True):
        inline = []
        for ty, attr, data in arrays:
            h, p = encode(data, z)
            text = base64.b64encode(h).decode() + base64.b64encode(p).decode()
            inline.append('<DataArray type="%s" %s format="binary">\n%s\n</DataArray>\n' % (ty, attr, text))
        put("vtp", "tetra_binary_z%d.vtp" % z, doc(wrap(tuple(inline)), z))
        for enc in ("raw", "base64"):
            offset, refs, blob = 0, [], b""
            for ty, attr, data in arrays:
                h, p = encode(data, z)
                part = h + p if enc == "raw" else base64.b64encode(h) + base64.b64encode(p)
                refs.append('<DataArray type="%s" %s format="appended" offset="%d"/>\n' % (ty, attr, offset))
                offset += len(part)
                blob += part
            b = doc(wrap(tuple(refs)), z, "@@")
            b = b.replace(b"@@", b'<AppendedData encoding="' + enc.encode() + b'">\n_' + blob + b"\n</AppendedData>\n")
            put("vtp", "tetra_appended_%s_z%d.vtp" % (enc, z), b)


def obj():
    s = "# tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\ng base\nf 1/1/1 3//1 2\no sides\n"
    s += "f -4 -3 -1\nf 1 4 3\ng base\nf 2 3 4 1\n# End of File"
    put("obj", "tetra_groups.obj", s)


def index_file():
    # First two bytes: the mesh's vertex count (u16, little-endian).
    put("index_file", "five.idx", struct.pack("<H", 500) + b"# head\n3\n\n 7 # comment\n24\n499\n")


def motion():
    put("motion", "knee.csv", "R_knee_angle,pelvis_tx\n-1.2,0.1\n-1.1,0.2\n")
    put("motion", "hip.sto", "x\nversion=1\nnRows=2\nnColumns=4\ninDegrees=yes\nendheader\n"
        "time\t/jointset/R_hip/R_hip_extension/value\tpelvis_ty\tunknown\n0\t30\t1.1\t3\n0.01\t35\t1.2\t4\n")


for f in (stl, ply, vtp, obj, index_file, motion):
    f()
