"""The Python module against the command line: same input and options, same grasps.json."""

import json
import os
import re
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import primgrasp

BINARY = os.environ["PRIMGRASP_BINARY"]
SOURCE = Path(os.environ["PRIMGRASP_SOURCE_ROOT"])
BUILD = Path(os.environ["PRIMGRASP_BUILD_DIR"])
MUG = str(SOURCE / "data" / "models" / "mug.yaml")


def cli(*args, cwd=None):
    return subprocess.run([BINARY, *args], cwd=cwd, check=True, capture_output=True, text=True)


def cli_grasps(source, out, *options):
    cli("plan", source, "--out", str(out), "--reproducible", "--no-pictures", *options)
    return (out / "grasps.json").read_text()


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    """A synthetic tabletop with one object: its cloud.pcd and truth.yaml."""
    out = tmp_path_factory.mktemp("scene")
    cli("generate", "--seed", "1", "--objects", "1", "--out", str(out))
    return out


def test_load_cloud_gives_finite_metres(scene):
    pts = primgrasp.load_cloud(str(scene / "cloud.pcd"))
    assert pts.dtype == np.float64 and pts.ndim == 2 and pts.shape[1] == 3
    assert len(pts) > 1000 and np.isfinite(pts).all()
    assert np.abs(pts).max() < 10  # metres, not millimetres


def test_plan_cloud_is_the_cli_plan(scene, tmp_path):
    cloud = str(scene / "cloud.pcd")
    res = primgrasp.plan_cloud(cloud, threads=2)
    assert res.to_json(reproducible=True) == cli_grasps(cloud, tmp_path, "--threads", "2")
    assert res.frame == "sensor" and res.source == cloud
    # Whatever the threads.
    assert primgrasp.plan_cloud(cloud, threads=1).to_json(True) == res.to_json(True)


def test_result_holds_the_grasps(scene):
    res = primgrasp.plan_cloud(str(scene / "cloud.pcd"), threads=2)
    assert len(res.objects) == 1
    obj = res.objects[0]
    assert obj.primitives and obj.primitives[0].type in ("sphere", "cylinder", "cone", "box")
    assert obj.primitives[0].pose.shape == (4, 4)
    assert obj.grasps and [g.rank for g in obj.grasps] == list(range(1, len(obj.grasps) + 1))
    g = obj.grasps[0]
    for pose in (g.pose, g.start_pose):
        assert pose.shape == (4, 4)
        np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-9)
        np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
    positions, normals = g.contacts
    assert positions.shape == normals.shape and positions.shape[1] == 3 and len(positions) > 0
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-9)
    assert g.force_closure and g.epsilon > 0 and g.volume > 0
    assert g.preshape in ("cylindrical", "spherical") and g.rule and len(g.dofs) == 4


def test_plan_of_points_with_the_identity_sensor_pose(scene):
    pts = primgrasp.load_cloud(str(scene / "cloud.pcd"))
    res = primgrasp.plan_cloud(pts, threads=2)
    assert res.source == "points" and len(res.objects) == 1 and res.objects[0].grasps
    posed = primgrasp.plan_cloud(pts, sensor_pose=np.eye(4), threads=2)
    assert posed.to_json(True) == res.to_json(True)


def test_plan_model_is_the_cli_plan(tmp_path):
    res = primgrasp.plan_model(MUG, threads=2)
    assert res.to_json(reproducible=True) == cli_grasps(MUG, tmp_path, "--threads", "2")
    assert [o.name for o in res.objects] == ["mug"] and res.frame == "world"


def test_evaluate_is_the_cli_evaluate(scene, tmp_path):
    cloud = str(scene / "cloud.pcd")
    truth = str(scene / "truth.yaml")
    res = primgrasp.plan_cloud(cloud, threads=2)
    verdicts = primgrasp.evaluate(res, truth, threads=2)
    assert len(verdicts) == sum(len(o.grasps) for o in res.objects)
    assert verdicts[0].closed_on is not None and verdicts[0].rank == 1
    cli_grasps(cloud, tmp_path, "--threads", "2")
    cli_json = cli("evaluate", str(tmp_path / "grasps.json"), "--model", truth, "--json", "--threads", "2")
    expected = [g for o in json.loads(cli_json.stdout)["objects"] for g in o["grasps"]]
    assert [(v.rank, v.closed_on, v.force_closure, v.epsilon, v.outcome) for v in verdicts] == [
        (g["rank"], g["closed_on"], g["force_closure"], g["epsilon"], g["outcome"])
        for g in expected
    ]
    # A grasps.json path does the same.
    from_file = primgrasp.evaluate(str(tmp_path / "grasps.json"), truth, threads=2)
    assert [v.epsilon for v in from_file] == [v.epsilon for v in verdicts]


def cli_error(*args):
    r = subprocess.run([BINARY, *args], capture_output=True, text=True)
    assert r.returncode != 0
    return re.sub(r"^primgrasp: error: ", "", r.stderr.strip())


def test_bad_input_raises_the_cli_message(tmp_path):
    with pytest.raises(OSError) as e:
        primgrasp.plan_cloud(str(tmp_path / "missing.pcd"))
    assert e.value.args[1] == cli_error("plan", str(tmp_path / "missing.pcd"), "--out", str(tmp_path))
    with pytest.raises(OSError):
        primgrasp.plan_model(str(tmp_path / "missing.yaml"))
    with pytest.raises(OSError):
        primgrasp.load_cloud(str(tmp_path / "missing.pcd"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects: 3\n")
    with pytest.raises(ValueError) as e:
        primgrasp.plan_model(str(bad))
    assert str(e.value) == cli_error("plan", str(bad), "--out", str(tmp_path))
    with pytest.raises(ValueError, match="unknown"):
        primgrasp.plan_model(MUG, object="unknown")
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        primgrasp.plan_cloud(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="sensor_pose"):
        primgrasp.plan_cloud(np.zeros((4, 3)), sensor_pose=np.zeros((4, 4)))
    with pytest.raises(ValueError, match="threads"):
        primgrasp.plan_model(MUG, threads=-1)


def test_the_gil_is_released_while_planning():
    ticks = 0
    done = threading.Event()

    def plan():
        primgrasp.plan_model(MUG, threads=1)
        done.set()

    t = threading.Thread(target=plan)
    t.start()
    while not done.is_set():
        ticks += 1
    t.join()
    assert ticks > 1000


def readme_blocks(section):
    """The fenced blocks of README.md's `## section`, as (language, text)."""
    text = (SOURCE / "README.md").read_text()
    body = text.split("## " + section + "\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```(\w+)\n(.*?)```", body, re.S)


def test_readme_python_example_runs():
    blocks = readme_blocks("Use from Python")
    assert [lang for lang, _ in blocks] == ["sh", "python"]
    env = dict(os.environ, PYTHONPATH=str(BUILD / "python"))
    build = os.path.relpath(BUILD, SOURCE)
    shell = blocks[0][1].replace("build/", build + "/")
    subprocess.run(["bash", "-euc", shell], cwd=SOURCE, env=env, check=True)
    code = blocks[1][1].replace("build/", build + "/")
    r = subprocess.run([sys.executable, "-c", code], cwd=SOURCE, env=env, check=True,
                       capture_output=True, text=True)
    assert "mug:" in r.stdout and "object_1:" in r.stdout


def test_readme_cpp_example_is_the_consumer_test():
    blocks = readme_blocks("Use from C++")
    consumer = SOURCE / "tests" / "install" / "consumer"
    texts = [t for _, t in blocks]
    assert (consumer / "CMakeLists.txt").read_text() in texts
    assert (consumer / "main.cc").read_text() in texts
