#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/): small valid inputs of
each format, written from the formats' definitions (no dataset file is copied). Standard library
only. Usage: tests/fuzz/make_seeds.py"""
import gzip
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def put(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def ply_ascii():
    return ("ply\nformat ascii 1.0\ncomment seed\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int label\n"
            "element face 2\nproperty list uchar int vertex_indices\nproperty int category_id\nend_header\n"
            "0 0 0 0 0 1 255 0 0 1\n1 0 0 0 0 1 0 255 0 2\n0 1 0 0 0 1 0 0 255 5\n1 1 0 0 0 1 9 9 9 0\n"
            "3 0 1 2 1\n4 0 1 3 2 3\n")


def ply_binary(endian):
    fmt = "<" if endian == "little" else ">"
    head = ("ply\nformat binary_%s_endian 1.0\nelement vertex 3\nproperty double x\nproperty float y\n"
            "property float z\nproperty ushort label\nproperty int instance\nelement face 1\n"
            "property list uchar uint vertex_indices\nend_header\n" % endian).encode()
    body = b"".join(struct.pack(fmt + "dffHi", x, y, 0.5, lab, 7) for x, y, lab in
                    [(0.0, 0.0, 1), (1.0, 0.0, 3), (0.0, 1.0, 40)])
    body += struct.pack(fmt + "BIII", 3, 0, 1, 2)
    return head + body


def npy(descr, shape, values, fortran=False, version=1):
    header = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (
        descr, "True" if fortran else "False", "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")")
    magic = b"\x93NUMPY" + bytes([version, 0])
    size_fmt = "<H" if version == 1 else "<I"
    pre = len(magic) + struct.calcsize(size_fmt)
    pad = (64 - (pre + len(header) + 1) % 64) % 64
    header = header + " " * pad + "\n"
    return magic + struct.pack(size_fmt, len(header)) + header.encode() + values


def png16(width, height, pixels, bit_depth=16, color_type=0):
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    raw = b""
    for y in range(height):
        raw += b"\x00" + b"".join(struct.pack(">H", p) for p in pixels[y * width:(y + 1) * width])
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def sens(compression, frames, width=4, height=3):
    ident = struct.pack("<16f", *[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])
    intr = struct.pack("<16f", *[3, 0, 2, 0, 0, 3, 1.5, 0, 0, 0, 1, 0, 0, 0, 0, 1])
    out = struct.pack("<IQ", 4, 6) + b"seed-s" + intr + ident + intr + ident
    out += struct.pack("<iiIIIIf", 2, compression, 8, 6, width, height, 1000.0)
    out += struct.pack("<Q", frames)
    for i in range(frames):
        depth = b"".join(struct.pack("<H", 1000 + 10 * i + k) for k in range(width * height))
        if compression == 1:
            depth = zlib.compress(depth)
        color = b"\xff\xd8jpeg"
        out += ident + struct.pack("<QQQQ", i, i, len(color), len(depth)) + color + depth
    return out + struct.pack("<Q", 0)


def main():
    put("ply", "ascii.ply", ply_ascii())
    put("ply", "binary_le.ply", ply_binary("little"))
    put("ply", "binary_be.ply", ply_binary("big"))
    put("label_ply", "labels.ply", ply_ascii())
    put("label_ply", "binary_le.ply", ply_binary("little"))

    put("npy", "f4_2x3.npy", npy("<f4", (2, 3), struct.pack("<6f", 1, 2, 3, 4, 5, 6)))
    put("npy", "f2_4.npy", npy("<f2", (4,), struct.pack("<4e", 1, -2, 0.5, 65504)))
    put("npy", "f8_be_2x2.npy", npy(">f8", (2, 2), struct.pack(">4d", 1, 2, 3, 4)))
    put("npy", "i8_3.npy", npy("<i8", (3,), struct.pack("<3q", -1, 0, 1 << 40)))
    put("npy", "u1_2x2x2.npy", npy("|u1", (2, 2, 2), bytes(range(8))))
    put("npy", "i4_v2_2x1.npy", npy("<i4", (2, 1), struct.pack("<2i", 7, 8), version=2))
    put("npy", "u2_v3_0x4.npy", npy("<u2", (0, 4), b"", version=3))

    put("class_list", "names.txt", "wall\nfloor\n# comment\n\nchair\n")
    put("class_list", "ids.txt", "wall\t1\nfloor\t2\nsofa\t6\n")

    put("sens", "zlib_2.sens", sens(1, 2))
    put("sens", "raw_1.sens", sens(0, 1))

    put("png16", "gray16_3x2.png", png16(3, 2, [0, 1000, 65535, 5, 6, 7]))
    put("png16", "gray16_1x1.png", png16(1, 1, [1]))

    put("label_text", "ids.txt", "1\n2\n3\n0\n40\n")
    put("label_text", "crlf.txt", "5\r\n6\r\n")

    put("label_set", "plain.tsv", "1\twall\n2\tfloor\n5\tchair\n")
    put("label_set", "header.tsv", "# space: nyu40\n# max_id: 40\nid\tname\tr\tg\tb\n1\twall\t174\t199\t232\n3\tcabinet\t31\t119\t180\n")

    put("tsv", "scannet.tsv", "id\traw_category\tcategory\tcount\tnyu40id\n1\twall\twall\t8277\t1\n2\tchair\tchair\t4646\t5\n22\tbooks\tbook\t1678\t23\n")
    put("tsv", "matterport.tsv", "index\traw_category\tcategory\tcount\tnyuId\tnyu40id\n1\twall\twall\t7667\t1\t1\n2\tdoor\tdoor\t2544\t8\t8\n3\tceiling\tceiling\t2363\t22\t22\n")

    agg = {"segGroups": [{"label": "wall", "segments": [0]}, {"label": "chair", "segments": [7]}]}
    segs = {"segIndices": [0, 0, 7, 7]}
    put("scannet_aggregation", "agg.json", b"\x00" + json.dumps(agg).encode())
    put("scannet_aggregation", "segs.json", b"\x01" + json.dumps(segs).encode())

    plan = {"tool": "utto", "vertices": 4, "scene": {"path": "s.ply", "bytes": 10, "crc32": "0badf00d"},
            "augmentations": [{"index": 0, "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]}
    put("plan_json", "plan.json", json.dumps(plan, indent=2))
    put("plan_json", "run.json", json.dumps({"tool": "utto", "mesh": {"vertices": 10}, "tracking": {},
                                            "ground_truth": {"alignment_matrix": [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}))

    ocr = {"engine": "fake", "version": "1", "lines": [{"text": "HELLO 42", "box": [1, 2, 30, 8], "confidence": 0.97},
                                                      {"text": "caf\u00e9", "box": [0, 0, 1, 1], "confidence": 0}]}
    put("ocr_json", "lines.json", json.dumps(ocr))
    put("ocr_json", "empty.json", json.dumps({"lines": []}))

    put("clip_text", "chair.txt", "a photo of a chair.")
    put("clip_text", "mixed.txt", "Don't &amp; it's 3 CAFÉ  Ελληνικά 東京 <|endoftext|> &#x41;")
    merges = "#version: 0.2\n" + "t h\ni n\nth e</w>\na </w>\n"
    put("clip_vocab", "head.txt", merges)
    put("clip_vocab", "head.txt.gz", gzip.compress(merges.encode(), mtime=0))


if __name__ == "__main__":
    main()
