"""examples/python_backbone.py end to end: a TorchScript backbone scripted there, refined in-process."""

import os
import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python_backbone.py"


def test_the_example_labels_each_plate_as_its_band():
    out = subprocess.run([sys.executable, str(EXAMPLE)], check=True, capture_output=True,
                         text=True, env=os.environ).stdout
    counts = {line.split()[0]: int(line.split()[1]) for line in out.splitlines()[:4]}
    assert counts == {"floor": 900, "chair": 900, "table": 900, "wall": 900}, out
