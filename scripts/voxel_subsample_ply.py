#!/usr/bin/env python3
"""Voxel-grid subsample of a binary little-endian PLY's vertices (x y z [nx ny nz], float32):
one vertex per occupied cell (the one nearest the cell centre), written as a point cloud with
normals. Used by recon_synthrooms.sh to feed a 1 cm reconstruction (millions of vertices) to
`utto segment` at a density like the reference meshes'. Standard library only.
Usage: voxel_subsample_ply.py IN.ply OUT.ply [CELL_M]"""
import math
import struct
import sys


def main():
    src, dst = sys.argv[1], sys.argv[2]
    cell = float(sys.argv[3]) if len(sys.argv) > 3 else 0.03
    data = open(src, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").split("\n")
    if "format binary_little_endian 1.0" not in header:
        sys.exit(f"{src}: only binary little-endian PLY is supported")
    nv, props, in_vertex = 0, [], False
    for line in header:
        t = line.split()
        if t[:1] == ["element"]:
            in_vertex = t[1] == "vertex"
            if in_vertex:
                nv = int(t[2])
        elif t[:1] == ["property"] and in_vertex:
            if t[1] != "float":
                sys.exit(f"{src}: vertex property {t[-1]} is not float32")
            props.append(t[2])
    if props[:3] != ["x", "y", "z"]:
        sys.exit(f"{src}: vertices must start with x y z")
    has_n = props[3:6] == ["nx", "ny", "nz"]
    stride = 4 * len(props)
    best = {}
    for i, v in enumerate(struct.iter_unpack("<%df" % len(props), data[end:end + nv * stride])):
        key = (math.floor(v[0] / cell), math.floor(v[1] / cell), math.floor(v[2] / cell))
        d = sum((v[k] - (key[k] + 0.5) * cell) ** 2 for k in range(3))
        if key not in best or d < best[key][0]:
            best[key] = (d, v[:6] if has_n else v[:3])
    rows = [best[k][1] for k in sorted(best)]
    names = ["x", "y", "z"] + (["nx", "ny", "nz"] if has_n else [])
    out = ["ply", "format binary_little_endian 1.0", f"comment voxel subsample ({cell} m) of {src}",
           f"element vertex {len(rows)}"] + [f"property float {n}" for n in names] + ["end_header", ""]
    with open(dst + ".tmp", "wb") as f:
        f.write("\n".join(out).encode("ascii"))
        for r in rows:
            f.write(struct.pack("<%df" % len(names), *r))
    import os
    os.replace(dst + ".tmp", dst)
    print(f"{src}: {nv} vertices -> {len(rows)} at {cell} m")


if __name__ == "__main__":
    main()
