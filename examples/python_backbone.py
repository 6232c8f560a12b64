#!/usr/bin/python3
"""A PyTorch backbone refined in-process with the utto module: no files between the two.

Usage: PYTHONPATH=build/python examples/python_backbone.py [SCENE.ply]

The "backbone" is a TorchScript module scripted here, standing in for OpenScene3D, Mosaic3D or
SAS: it embeds each point as the one-hot vector of its height band (floor, seat, table, wall) in a
4-d "text" space, with a smooth mix near the bands' borders, so its answer is known. utto makes the
test-time views, the backbone embeds each, and UTTO refines their agreement. Without a scene it
uses four plates at the bands' heights.
"""
import sys

import numpy as np
import torch

import utto

CLASSES = ["floor", "chair", "table", "wall"]


class HeightBands(torch.nn.Module):
    def forward(self, points: torch.Tensor) -> torch.Tensor:
        z = points[:, 2:3]
        centres = torch.tensor([[0.0, 0.5, 1.0, 1.5]])
        return torch.softmax(-((z - centres) ** 2) / 0.02, dim=1)


def plates():
    grid = np.stack(np.meshgrid(np.linspace(0, 1, 30), np.linspace(0, 1, 30)), -1).reshape(-1, 2)
    return np.concatenate(
        [np.c_[grid[:, 0] + 1.3 * k, grid[:, 1], np.full(len(grid), h)] for k, h in
         enumerate([0.0, 0.5, 1.0, 1.5])]
    ).astype(np.float32)


def main():
    points = utto.read_ply(sys.argv[1])["points"] if len(sys.argv) > 1 else plates()
    backbone = torch.jit.script(HeightBands())
    views = utto.tta_plan(points, views=8)  # identity first; rotated, scaled, mirrored copies
    with torch.no_grad():
        features = [backbone(torch.from_numpy(v["points"])).numpy() for v in views]
    text = np.eye(len(CLASSES), dtype=np.float32)  # the backbone's text space: one axis a class
    result = utto.refine(points, features, text, tau=10)  # in-process, arrays shared
    counts = np.bincount(result.labels, minlength=len(CLASSES))
    for name, count in zip(CLASSES, counts):
        print(f"{name:6s} {count:6d} points")
    print(f"mean uncertainty {result.uncertainty.mean():.3f}; "
          f"solve {result.solver['iterations']} CG iterations, {result.times['total']:.3f} s in C++")


if __name__ == "__main__":
    main()
