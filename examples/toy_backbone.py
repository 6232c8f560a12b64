#!/usr/bin/python3
"""A toy external backbone showing the `utto tta-plan` / `utto refine` contract.

Usage: toy_backbone.py VIEW.ply OUT.npy [--dim 768]

Reads one augmented view written by `utto tta-plan` (binary little-endian PLY: float x y z,
optional nx ny nz, then faces), and writes OUT.npy: V x d float32 embeddings in the same vertex
order. The "model" is a fixed random projection of simple per-vertex geometry (height, normal,
position), so it is NOT an open-vocabulary model: it only exercises the interface end to end.
A real backbone (OpenScene3D, Mosaic3D, SAS) replaces it.
"""
import sys

import numpy as np


def read_vertices(path):
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line == "end_header":
                break
        if "format binary_little_endian 1.0" not in header:
            raise SystemExit(f"{path}: expected a binary little-endian PLY")
        count, props, in_vertex = 0, [], False
        for line in header:
            words = line.split()
            if words[:1] == ["element"]:
                in_vertex = words[1] == "vertex"
                if in_vertex:
                    count = int(words[2])
            elif words[:1] == ["property"] and in_vertex:
                if words[1] != "float":
                    raise SystemExit(f"{path}: vertex property {words[-1]} is not float")
                props.append(words[2])
        data = np.frombuffer(f.read(count * 4 * len(props)), dtype="<f4").reshape(count, len(props))
    return {name: data[:, i] for i, name in enumerate(props)}


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    dim = int(sys.argv[sys.argv.index("--dim") + 1]) if "--dim" in sys.argv else 768
    v = read_vertices(sys.argv[1])
    n = len(v["x"])
    nz = v["nz"] if "nz" in v else np.ones(n, np.float32)
    geo = np.stack([v["z"], np.abs(nz), v["x"] * 0.1, v["y"] * 0.1, np.ones(n, np.float32)], axis=1)
    proj = np.random.default_rng(0).standard_normal((geo.shape[1], dim)).astype(np.float32)
    emb = np.tanh(geo @ proj).astype(np.float32)
    np.save(sys.argv[2], emb)


if __name__ == "__main__":
    main()
