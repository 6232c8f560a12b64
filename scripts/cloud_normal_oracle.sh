#!/usr/bin/env bash
# What the point-cloud form of a mesh lacks: the 10 validation scenes' observable reference
# surfaces (SCENE_observable.ply: the faces a camera in the room can see, so no hidden backs)
# segmented with UTTO as a mesh, as the cloud of its vertices (`--as-cloud`: no faces, no normals),
# and as that cloud given normals without faces: the mesh's own, and the mesh's normal axes with the
# signs utto's free-space orientation chose. mIoU per scene, openscene convention, built-in models.
# Usage: scripts/cloud_normal_oracle.sh [OUT=cloud-oracle-out]   (needs a built tree)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-cloud-oracle-out}
utto=${UTTO:-build/apps/utto/utto}
generator=${GENERATOR:-2}
mkdir -p "$out/root"
"$utto" --quiet synth --generator "$generator" --count 10 --first-seed 0 --frames 1 --width 64 \
  --height 48 --out "$out/root"
seg() {  # seg SCENE INPUT NAME [FLAGS...]
  local scene=$1 input=$2 name=$3
  shift 3
  local o="$out/$name/$scene"
  [[ -f $o/labels.ply ]] || "$utto" --quiet segment --scene "$input" --classes scannet20 "$@" --out "$o"
  "$utto" --quiet eval --pred "$o/labels.ply" --gt "$out/root/$scene/${scene}_observable.ply" \
    --labelset scannet20 --convention openscene --out "$o/metrics.json"
}
for s in 0 1 2 3 4 5 6 7 8 9; do
  scene=$(printf 'synth_%06d' "$s")
  mesh="$out/root/$scene/${scene}_observable.ply"
  seg "$scene" "$mesh" mesh
  seg "$scene" "$mesh" cloud --as-cloud
  # Clouds with normals and no faces: the mesh's normals, and their axes signed as utto's were.
  /usr/bin/python3 - "$mesh" "$out/cloud/$scene/labels.ply" "$out/$scene" <<'PY'
import sys
import numpy as np
def vertices(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    if "format binary_little_endian 1.0" not in header:
        sys.exit(f"{path}: expected a binary little-endian PLY")
    count, props, in_vertex = 0, [], False
    for line in header:
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            count, in_vertex = int(w[2]), True
        elif w[0] == "element":
            in_vertex = False
        elif w[0] == "property" and in_vertex:
            props.append((w[2], {"float": "<f4", "int": "<i4"}[w[1]]))
    v = np.frombuffer(data[end:], dtype=np.dtype(props), count=count)
    return np.stack([v[a] for a in ("x", "y", "z")], 1), np.stack([v[a] for a in ("nx", "ny", "nz")], 1)
p, n_mesh = vertices(sys.argv[1])
_, n_utto = vertices(sys.argv[2])
signs = np.where((n_mesh * n_utto).sum(1) < 0, -1.0, 1.0)[:, None]
header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(p) +
          "".join(f"property float {a}\n" for a in ("x", "y", "z", "nx", "ny", "nz")) + "end_header\n")
for name, n in (("mesh_normals", n_mesh), ("mesh_axes", n_mesh * signs)):
    open(f"{sys.argv[3]}_{name}.ply", "wb").write(
        header.encode() + np.concatenate([p, n], 1).astype("<f4").tobytes())
PY
  seg "$scene" "$out/${scene}_mesh_normals.ply" cloud-mesh-normals
  seg "$scene" "$out/${scene}_mesh_axes.ply" cloud-mesh-axes
done
/usr/bin/python3 - "$out" <<'PY' | tee "$out/table.md"
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
names = ("mesh", "cloud", "cloud-mesh-normals", "cloud-mesh-axes")
print("| scene | mesh | cloud | cloud + mesh normals | cloud + mesh axes, utto's signs |")
print("|---|---:|---:|---:|---:|")
for s in sorted(p.name for p in (out / "mesh").iterdir()):
    row = [100 * json.loads((out / n / s / "metrics.json").read_text())["miou"] for n in names]
    print(f"| {s} | " + " | ".join(f"{v:.1f}" for v in row) + " |")
PY
