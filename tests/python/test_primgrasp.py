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


@pytest.fixture(scope="module")
def pinch_scene(tmp_path_factory):
    """A synthetic tabletop whose one object the Franka Hand pinches in ways that hold its weight
    and in ways that do not."""
    out = tmp_path_factory.mktemp("pinch_scene")
    cli("generate", "--seed", "5", "--objects", "1", "--out", str(out))
    return out


def test_objects_and_grasps_carry_the_plans_weight_fields(pinch_scene):
    """graspable, reason, weight, grip, up, lift and holds_weight are grasps.json's."""
    cloud = str(pinch_scene / "cloud.pcd")
    jaw = primgrasp.plan_cloud(cloud, hand="franka", threads=2)
    barrett = primgrasp.plan_cloud(cloud, threads=2)
    for res in (jaw, barrett):
        doc = json.loads(res.to_json(True))
        for o, jo in zip(res.objects, doc["objects"], strict=True):
            assert o.graspable == jo["graspable"] and o.reason == jo.get("reason", "")
            assert o.weight == pytest.approx(jo["weight"], abs=1e-9) and o.weight > 0
            assert (o.grip is None) == (jo["grip"] is None)
            np.testing.assert_allclose(o.up, jo["up"], atol=1e-12)
            assert abs(np.linalg.norm(o.up) - 1) < 1e-9
            for g, jg in zip(o.grasps, jo["grasps"], strict=True):
                assert g.lift == pytest.approx(jg["lift"], abs=1e-12)
                assert g.holds_weight == jg["holds_weight"]
    # The Franka Hand's two fingers push 20 N each; the Barrett hand's grip is not known.
    assert jaw.objects[0].grip == pytest.approx(40.0)
    assert {g.holds_weight for g in jaw.objects[0].grasps} == {True, False}
    assert barrett.objects[0].grip is None
    assert all(g.holds_weight is None for g in barrett.objects[0].grasps)


def test_object_density_scales_the_weight(scene):
    cloud = str(scene / "cloud.pcd")
    base = primgrasp.plan_cloud(cloud, hand="franka", threads=2).objects[0]
    heavy = primgrasp.plan_cloud(cloud, hand="franka", threads=2, object_density=1000).objects[0]
    assert heavy.weight == pytest.approx(2 * base.weight, rel=1e-12)
    weightless = primgrasp.plan_cloud(cloud, hand="franka", threads=2, object_density=0).objects[0]
    assert weightless.weight == 0 and all(g.holds_weight is None for g in weightless.grasps)
    with pytest.raises(ValueError, match="object_density"):
        primgrasp.plan_model(MUG, object_density=-1)


def test_an_object_wider_than_the_jaw_is_not_graspable(tmp_path):
    ball = tmp_path / "ball.yaml"
    ball.write_text(
        "units: m\nframe: world\nobjects:\n  - name: ball\n    material: plastic\n"
        "    primitives:\n      - name: ball\n        type: sphere\n"
        "        position: [0, 0, 0.1]\n        orientation: [0, 0, 0, 1]\n"
        "        radius: 0.1\nobstacles: []\n"
    )
    obj = primgrasp.plan_model(str(ball), hand="franka", threads=2).objects[0]
    assert not obj.graspable and obj.grasps == []
    assert "0.200 m" in obj.reason and "span 0.080 m" in obj.reason
    # A ball of 20 cm at 500 kg/m^3: 4/3 pi r^3 rho g.
    assert obj.weight == pytest.approx(4 / 3 * np.pi * 0.1**3 * 500 * 9.81, rel=1e-3)
    assert obj.up is None
    assert primgrasp.plan_model(str(ball), threads=2).objects[0].graspable  # the Barrett hand's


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
