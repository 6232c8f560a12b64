#!/usr/bin/python3
"""The utto module's cost over the C++ it calls, and `import utto`.

Usage: PYTHONPATH=build/python bench/bench_python.py [OUT.json] [--vertices 150000] [--dim 768]

1. utto.refine on a planted problem (V vertices, C = 20, M = 8, d): wall time of the Python call
   against the C++ refinement inside it (result.times["total"]), median of 3; with glibc's default
   heap, then after utto.configure_heap() (the utto binary's allocator settings).
2. The same inputs through files: `utto refine` as a process on .npy views written once (the
   writing not timed), median of 3.
3. `python3 -c "import utto"` as a process against `python3 -c "pass"`, median of 5.
Writes OUT.json (default bench/results/python.json) with the machine described.
"""
import argparse
import json
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import utto


def machine():
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    return {"cpu_model": cpu, "cores": os.cpu_count(), "loadavg": open("/proc/loadavg").read().split()[:3],
            "python": platform.python_version(), "numpy": np.__version__, "utto": utto.__version__,
            "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def planted(n, c, d, m, seed=0):
    rng = np.random.default_rng(seed)
    side = int(np.ceil(np.sqrt(n)))
    idx = np.arange(n)
    points = np.stack([(idx % side) * 0.02, (idx // side) * 0.02, np.zeros(n)], 1).astype(np.float32)
    truth = (idx % side) * c // side
    text = rng.normal(size=(c, d)).astype(np.float32)
    text /= np.linalg.norm(text, axis=1, keepdims=True)
    views = []
    for _ in range(m):
        v = rng.standard_normal(size=(n, d), dtype=np.float32)
        v *= 0.4
        v += text[truth]
        views.append(v)
    return points, views, text


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out", nargs="?", default="bench/results/python.json")
    ap.add_argument("--vertices", type=int, default=150000)
    ap.add_argument("--dim", type=int, default=768)
    ap.add_argument("--classes", type=int, default=20)
    ap.add_argument("--views", type=int, default=8)
    ap.add_argument("--utto", default="build/apps/utto/utto")
    a = ap.parse_args()
    points, views, text = planted(a.vertices, a.classes, a.dim, a.views)
    doc = {"machine": machine(), "vertices": a.vertices, "classes": a.classes, "views": a.views,
           "dim": a.dim}

    def timed(key):
        walls, inner = [], []
        for _ in range(3):
            t0 = time.perf_counter()
            r = utto.refine(points, views, text)
            walls.append(time.perf_counter() - t0)
            inner.append(r.times["total"])
            del r
        doc[key] = {"wall_median": statistics.median(walls), "cpp_median": statistics.median(inner),
                    "walls": walls, "cpp": inner,
                    "overhead": statistics.median(walls) / statistics.median(inner) - 1.0}

    timed("python_refine_s")  # glibc's default heap: fresh pages for every call's buffers
    utto.configure_heap()  # as the utto binary sets it
    timed("python_refine_configured_heap_s")

    with tempfile.TemporaryDirectory() as tmp:
        d = pathlib.Path(tmp)
        utto.write_ply(str(d / "s.ply"), points)
        subprocess.run([a.utto, "-q", "tta-plan", "--scene", d / "s.ply", "--out", d / "plan",
                        "--views", str(a.views)], check=True)
        for m, v in enumerate(views):
            np.save(d / f"view_{m}.npy", v)
        np.save(d / "text.npy", text)
        (d / "classes.txt").write_text("".join(f"c{i}\n" for i in range(a.classes)))
        del views
        cli = []
        for k in range(3):
            t0 = time.perf_counter()
            subprocess.run([a.utto, "-q", "refine", "--scene", d / "s.ply", "--plan", d / "plan" / "plan.json",
                            "--features", d / "view_{m}.npy", "--text", d / "text.npy",
                            "--classes", d / "classes.txt", "--out", d / f"out{k}"], check=True)
            cli.append(time.perf_counter() - t0)
        doc["cli_refine_s"] = {"median": statistics.median(cli), "runs": cli}

    def spawn(code):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, env=os.environ)
        return time.perf_counter() - t0

    bare = [spawn("pass") for _ in range(5)]
    imp = [spawn("import utto") for _ in range(5)]
    doc["import_s"] = {"python_bare_median": statistics.median(bare), "import_utto_median": statistics.median(imp),
                       "import_cost": statistics.median(imp) - statistics.median(bare)}
    pathlib.Path(a.out).write_text(json.dumps(doc, indent=2) + "\n")
    print(json.dumps(doc, indent=2))


if __name__ == "__main__":
    main()
