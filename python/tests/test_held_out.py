"""The held-out scenes (scenes/held_out/): their meshes are what the generator beside them writes, and
the scene files place them as their comments say."""

import subprocess
import sys

import pytest

import vantage


@pytest.mark.unit
def test_generator_writes_the_committed_meshes(source_dir, tmp_path):
    models = source_dir / "scenes" / "models" / "procedural"
    subprocess.run([sys.executable, str(models / "make_meshes.py"), str(tmp_path)], check=True,
                   capture_output=True)
    for name in ("process_skid.obj", "pipe_rack.obj"):
        assert (tmp_path / name).read_bytes() == (models / name).read_bytes(), name


@pytest.mark.unit
@pytest.mark.parametrize("name, size", [("process_skid", (6.8, 3.4, 4.18)), ("pipe_rack", (18.7, 4.27, 5.55))])
def test_scene_files_place_the_objects(source_dir, name, size):
    scene = vantage.Scene.load(source_dir / "scenes" / "held_out" / f"{name}.yaml")
    assert scene.name == name
    b = scene.object_bounds
    assert [b[3] - b[0], b[4] - b[1], b[5] - b[2]] == pytest.approx(list(size), abs=0.05)
    assert b[2] == pytest.approx(0.0, abs=1e-6)  # on the ground
    x, y, _ = scene.start_pose
    r = scene.roi
    assert not (r[0] <= x <= r[3] and r[1] <= y <= r[4])  # the robot starts outside the ROI
    assert scene.ground_height(x, y) == pytest.approx(0.0)
