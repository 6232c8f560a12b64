"""The utto module against the CLI on the same inputs, and its memory and threading contract.

Run by CTest (PythonBindings) with PYTHONPATH=build/python and UTTO_BINARY=the utto binary.
"""

import json
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import utto

UTTO = os.environ.get("UTTO_BINARY", "utto")


def run_cli(*args):
    subprocess.run([UTTO, "--quiet", *map(str, args)], check=True)


def planted(seed=0, nx=60, ny=40, c=4, d=16, m=4):
    """Points on a plane strip in c label bands; each view embeds a vertex as its class prototype
    plus noise partly shared across views."""
    rng = np.random.default_rng(seed)
    xs, ys = np.meshgrid(np.arange(nx) * 0.02, np.arange(ny) * 0.02, indexing="ij")
    points = np.stack([xs.ravel(), ys.ravel(), np.zeros(nx * ny)], 1).astype(np.float32)
    truth = (np.arange(nx * ny) // ny) * c // nx
    text = rng.normal(size=(c, d)).astype(np.float32)
    text /= np.linalg.norm(text, axis=1, keepdims=True)
    shared = 0.5 * rng.normal(size=(nx * ny, d))
    views = [
        (text[truth] + shared + 0.4 * rng.normal(size=(nx * ny, d))).astype(np.float32)
        for _ in range(m)
    ]
    return points, views, text, truth


@pytest.fixture()
def planted_files(tmp_path):
    points, views, text, truth = planted()
    utto.write_ply(str(tmp_path / "s.ply"), points)
    run_cli("tta-plan", "--scene", tmp_path / "s.ply", "--out", tmp_path / "plan", "--views", len(views))
    for m, v in enumerate(views):
        np.save(tmp_path / f"view_{m}.npy", v)
    np.save(tmp_path / "text.npy", text)
    (tmp_path / "classes.txt").write_text("".join(f"class{i}\n" for i in range(len(text))))
    return tmp_path, points, views, text, truth


def cli_refine(d, out, *flags):
    run_cli("refine", "--scene", d / "s.ply", "--plan", d / "plan" / "plan.json",
            "--features", d / "view_{m}.npy", "--text", d / "text.npy",
            "--classes", d / "classes.txt", "--out", d / out, *flags)
    return d / out


def test_refine_gives_the_cli_outputs_bit_for_bit(planted_files):
    d, points, views, text, truth = planted_files
    for flags, options in (((), {}), (("--lambda-g", "3", "--eta", "0.1", "--w-min", "0.1"),
                                       {"lambda_g": 3, "eta": 0.1, "w_min": 0.1})):
        out = cli_refine(d, "cli_" + str(len(flags)), *flags)
        r = utto.refine(points, views, text, **options)
        assert np.array_equal(np.load(out / "probs.npy"), r.probs)
        assert np.array_equal(np.load(out / "unary.npy"), r.unary)
        ply = utto.read_ply(str(out / "labels.ply"))
        assert np.array_equal(ply["scalars"]["label"].astype(np.int32), r.labels)
        assert np.array_equal(ply["scalars"]["uncertainty"].astype(np.float32), r.uncertainty)
        run = json.loads((out / "run.json").read_text())
        assert run["solver"]["iterations"] == r.solver["iterations"]
    assert (r.labels == truth).mean() > 0.9  # and it solves the planted problem


def test_tta_plan_gives_the_cli_plan(planted_files):
    d, points, views, _, _ = planted_files
    plan = json.loads((d / "plan" / "plan.json").read_text())
    ours = utto.tta_plan(points, views=len(views))
    assert len(ours) == len(plan["augmentations"])
    for view, aug in zip(ours, plan["augmentations"]):
        assert np.array_equal(view["matrix"], np.array(aug["matrix"]))
        assert view["view"].yaw == aug["yaw"] and view["view"].scale == aug["scale"]
        cli_points = utto.read_ply(str(d / "plan" / aug["file"]))["points"]
        assert np.array_equal(view["points"], cli_points)
    assert np.array_equal(ours[0]["matrix"], np.eye(4))


def test_evaluate_gives_the_cli_metrics(tmp_path):
    rng = np.random.default_rng(1)
    points = rng.uniform(0, 3, size=(500, 3)).astype(np.float32)
    gt = np.where(points[:, 2] < 1, 2, 1).astype(np.float64)  # floor low, wall high (NYU40)
    pred = gt.copy()
    pred[:60] = 5  # some chairs that are not
    utto.write_ply(str(tmp_path / "gt.ply"), points, scalars={"label": gt})
    utto.write_ply(str(tmp_path / "pred.ply"), points + 0.01, scalars={"label": pred})
    for convention in ("scannet", "openscene"):
        out = tmp_path / f"m_{convention}.json"
        run_cli("eval", "--pred", tmp_path / "pred.ply", "--gt", tmp_path / "gt.ply",
                "--convention", convention, "--out", out)
        cli = json.loads(out.read_text())
        ours = utto.evaluate(str(tmp_path / "pred.ply"), str(tmp_path / "gt.ply"),
                             convention=convention)
        for key in ours:
            assert ours[key] == cli[key], key


def test_result_arrays_share_the_cpp_results_memory(planted_files):
    _, points, views, text, _ = planted_files
    r = utto.refine(points, views, text)
    probs = r.probs
    assert not probs.flags.owndata
    probs[0, 0] = 42.0
    assert r.probs[0, 0] == 42.0  # the same buffer on every access, no copy
    assert r.probs.ctypes.data == probs.ctypes.data
    del r
    assert probs[0, 0] == 42.0  # the array keeps the result alive


def test_inputs_are_read_in_place_when_float32_c_contiguous(planted_files):
    _, points, views, text, _ = planted_files
    assert utto.refine(points, views, text).converted_inputs == []
    as_double = [v.astype(np.float64) for v in views]
    fortran = [np.asfortranarray(views[0])] + views[1:]
    assert utto.refine(points, as_double, text).converted_inputs == [
        f"view_features[{m}]" for m in range(len(views))
    ]
    assert utto.refine(points, fortran, text).converted_inputs == ["view_features[0]"]
    # Converted or not, the same result.
    assert np.array_equal(utto.refine(points, fortran, text).probs, utto.refine(points, views, text).probs)


def test_other_threads_run_while_refine_computes():
    points, views, text, _ = planted(nx=400, ny=300, d=64, m=4)

    def spin(seconds):
        ticks, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            ticks += 1
        return ticks

    rate = spin(0.2) / 0.2  # loop turns per second with nothing else running
    done = threading.Event()
    thread = threading.Thread(target=lambda: (utto.refine(points, views, text), done.set()))
    start = time.perf_counter()
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.perf_counter()
    elapsed = time.perf_counter() - start
    thread.join()
    # Holding the GIL for the C++ call would leave this loop one switch interval (5 ms) of turns;
    # released, it runs alongside (sharing the cores with the solve).
    assert elapsed > 0.1
    assert ticks > 0.1 * rate * elapsed, (ticks, rate, elapsed)


def test_bad_options_and_inputs_raise_value_error(planted_files):
    _, points, views, text, _ = planted_files
    with pytest.raises(ValueError, match="lamda_g"):
        utto.refine(points, views, text, lamda_g=1.0)
    with pytest.raises(ValueError, match="w_min|w-min"):
        utto.refine(points, views, text, w_min=-1.0)
    with pytest.raises(ValueError, match="reliability"):
        utto.refine(points, views, text, reliability="votes")
    with pytest.raises(ValueError, match="view_features\\[1\\]"):
        utto.refine(points, [views[0], views[1][:10]], text)
    with pytest.raises(ValueError, match="points"):
        utto.refine(points[:, :2], views, text)
    with pytest.raises(ValueError, match="missing.ply"):
        utto.read_ply("missing.ply")


def test_import_loads_neither_libtorch_nor_open3d():
    code = (
        "import numpy as np, utto\n"
        "p = np.random.default_rng(0).uniform(size=(200, 3)).astype(np.float32)\n"
        "t = np.eye(3, 8, dtype=np.float32)\n"
        "utto.refine(p, [np.ones((200, 8), np.float32)], t)\n"
        "print(open('/proc/self/maps').read())\n"
    )
    maps = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                          text=True, env=os.environ).stdout
    assert "libtorch" not in maps and "libc10" not in maps
    assert "Open3D" not in maps
    assert "_utto" in maps


def test_ground_gives_the_cli_goals(tmp_path):
    run_cli("synth", "--seed", 1, "--frames", 1, "--width", 64, "--height", 48, "--out", tmp_path / "s")
    room = tmp_path / "s" / "synth_000001" / "synth_000001_gt.ply"
    run_cli("ground", "--map", room, "--classes", "scannet40", "--query", "toilet", "--query", "door",
            "--out", tmp_path / "cli")
    cli = json.loads((tmp_path / "cli" / "goals.json").read_text())
    ours = utto.ground(str(room), ["toilet", "door"], str(tmp_path / "py"), classes="scannet40")
    assert ours == json.loads((tmp_path / "py" / "goals.json").read_text())
    for key in ("grid", "labelset", "map", "parameters", "queries", "start"):
        assert ours[key] == cli[key], key
    assert any(q["candidates"] for q in ours["queries"])


def test_fuse2d_gives_the_cli_outputs(tmp_path):
    run_cli("synth", "--seed", 2, "--frames", 6, "--width", 64, "--height", 48, "--out", tmp_path / "s")
    scan = tmp_path / "s" / "synth_000002"
    scene = scan / "synth_000002_gt.ply"
    # Feature maps in a 2-d text space (a table encoder: wall = x, floor = y): "floor" in the lower
    # half of every frame, "wall" above.
    np.save(tmp_path / "text.npy", np.eye(2, dtype=np.float32))
    (tmp_path / "names.txt").write_text("wall\nfloor\n")
    maps = tmp_path / "maps"
    maps.mkdir()
    frame = np.zeros((24, 32, 2), np.float32)
    frame[:12, :, 0] = 1.0
    frame[12:, :, 1] = 1.0
    for n in range(6):
        np.save(maps / f"{n}.npy", frame)
    encoder = f"table:{tmp_path / 'text.npy'},{tmp_path / 'names.txt'}"
    run_cli("fuse2d", "--scene", scene, "--frames", scan, "--classes", "wall,floor", "--border", 2,
            "--pixel-features", maps / "{n}.npy", "--text-encoder", encoder, "--out", tmp_path / "cli")
    run = utto.fuse2d(str(scene), str(scan), str(tmp_path / "py"), pixel_features=str(maps / "{n}.npy"),
                      classes="wall,floor", text_encoder=encoder, border=2)
    assert run["views"]["unseen"] < run["shapes"]["vertices"]
    for name in ("probs.npy", "views.npy"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    ours = utto.read_ply(str(tmp_path / "py" / "labels.ply"))["scalars"]
    cli = utto.read_ply(str(tmp_path / "cli" / "labels.ply"))["scalars"]
    assert np.array_equal(ours["label"], cli["label"]) and set(np.unique(ours["label"])) <= {-1, 0, 1}
    with pytest.raises(ValueError, match="exactly one"):
        utto.fuse2d(str(scene), str(scan), str(tmp_path / "bad"), classes="wall,floor")
    assert not (tmp_path / "bad").exists()


def test_encode_text_segment_and_reconstruct_give_the_cli_outputs(tmp_path):
    classes = ["wall", "floor", "chair", "table"]
    run_cli("encode-text", "--classes", ",".join(classes), "--templates", "clip7", "--out",
            tmp_path / "t.npy")
    ours = utto.encode_text(classes, templates="clip7")
    assert np.array_equal(ours, np.load(tmp_path / "t.npy"))
    prototypes = utto.encode_text(classes, templates="clip7", prototypes=True)
    assert prototypes.shape == (4, ours.shape[2])
    assert np.allclose(np.linalg.norm(prototypes, axis=1), 1.0, atol=1e-6)

    run_cli("synth", "--seed", 5, "--frames", 8, "--width", 80, "--height", 60, "--out", tmp_path / "s")
    scan = tmp_path / "s" / "synth_000005"
    run_cli("reconstruct", "--input", scan, "--out", tmp_path / "rec_cli")
    utto.reconstruct(str(scan), str(tmp_path / "rec_py"))
    for name in ("mesh.ply", "trajectory.txt"):
        assert (tmp_path / "rec_py" / name).read_bytes() == (tmp_path / "rec_cli" / name).read_bytes(), name

    scene = tmp_path / "rec_cli" / "mesh.ply"
    run_cli("segment", "--scene", scene, "--classes", "scannet20", "--out", tmp_path / "seg_cli")
    utto.segment(str(scene), str(tmp_path / "seg_py"), classes="scannet20")
    for name in ("labels.ply", "probs.npy", "unary.npy"):
        assert (tmp_path / "seg_py" / name).read_bytes() == (tmp_path / "seg_cli" / name).read_bytes(), name
