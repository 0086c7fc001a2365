"""vantage.OccupancyMap: built from arrays as ``vantage map`` builds it from files, files read and
written, the ROI, queries, and the errors."""

import numpy as np
import pytest

import vantage


def wall_sweep():
    """Returns on a 4 x 3 m wall at x = 5 seen from (0, 0, 1), and a few void rays upwards."""
    y, z = np.meshgrid(np.arange(-2.0, 2.0, 0.05), np.arange(0.0, 3.0, 0.05))
    points = np.column_stack([np.full(y.size, 5.0), y.ravel(), z.ravel()])
    voids = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
    return points, (0.0, 0.0, 1.0), voids


@pytest.mark.integration
def test_from_cloud_equals_the_program_byte_for_byte(cli, source_dir, tmp_path):
    cloud = source_dir / "tests" / "data" / "lidar_hdl32" / "251370668.pcd"
    cli.run("map", "--cloud", cloud, "--origin", "0,0,1.5", "--resolution", "0.1", "--max-range", "30",
            "--out", tmp_path / "cli.ot")
    points = vantage.read_point_cloud(str(cloud))
    assert points.dtype == np.float32 and points.ndim == 2 and points.shape[1] == 3 and len(points) > 60000
    octree = vantage.OccupancyMap.from_cloud(points, (0, 0, 1.5), resolution=0.1, max_range=30)
    octree.save(str(tmp_path / "python.ot"))
    assert (tmp_path / "python.ot").read_bytes() == (tmp_path / "cli.ot").read_bytes()


@pytest.mark.unit
def test_insertion_observes_free_and_occupied_space():
    points, origin, voids = wall_sweep()
    octree = vantage.OccupancyMap(resolution=0.1)
    assert octree.leaf_count == 0 and octree.known_bounds is None and octree.resolution == 0.1
    octree.insert_sweep(points, origin)
    probe = np.array([[5.0, 0.0, 1.0], [2.5, 0.0, 1.0], [-3.0, 0.0, 1.0], [0.0, 0.0, 5.0]])
    p = octree.probability(probe)
    assert p[0] > 0.5 and p[1] < 0.5 and p[2] == 0.5 and p[3] == 0.5
    assert octree.is_known(probe).tolist() == [True, True, False, False]
    assert octree.occupied_leaf_count > 0 and octree.leaf_count > octree.occupied_leaf_count
    # Void rays free space only when asked to.
    octree.insert_sweep(points, origin, void_directions=voids, clear_void_rays=True, void_ray_range=3.0)
    assert octree.probability(np.array([[0.0, 0.0, 3.5]]))[0] < 0.5
    assert octree.probability(np.array([[0.0, 0.0, 4.5]]))[0] == 0.5


@pytest.mark.unit
def test_the_roi_limits_insertion_and_round_trips(tmp_path):
    points, origin, _ = wall_sweep()
    octree = vantage.OccupancyMap(resolution=0.1)
    assert octree.roi is None
    octree.roi = (3.0, -1.0, 0.0, 6.0, 1.0, 2.0)
    assert octree.roi == (3.0, -1.0, 0.0, 6.0, 1.0, 2.0)
    octree.insert_sweep(points, origin)
    x0, y0, z0, x1, y1, z1 = octree.known_bounds
    assert x0 >= 3.0 - 0.1 and x1 <= 6.0 + 0.1 and y0 >= -1.1 and y1 <= 1.1
    with pytest.raises(ValueError):
        octree.roi = (1.0, 0.0, 0.0, 0.0, 1.0, 1.0)
    # A return beyond the ROI is ignored whole, unless its ray is to clear the ROI cells it crosses.
    through = vantage.OccupancyMap(resolution=0.1)
    through.roi = (1.0, -1.0, 0.0, 3.0, 1.0, 2.0)  # between the sensor and the wall at x = 5
    through.insert_sweep(points, origin)
    assert through.leaf_count == 0
    through.insert_sweep(points, origin, clear_through_roi=True)
    assert through.leaf_count > 0 and through.occupied_leaf_count == 0
    assert through.probability(np.array([[2.0, 0.0, 1.0]]))[0] < 0.5
    octree.roi = None
    assert octree.roi is None

    for path in (tmp_path / "m.ot", str(tmp_path / "m.bt")):  # a path or a string
        octree.save(path)
        back = vantage.OccupancyMap.load(path)
        assert back.leaf_count == octree.leaf_count and back.resolution == octree.resolution
    with pytest.raises(ValueError):
        octree.save(str(tmp_path / "m.txt"))


@pytest.mark.unit
def test_bad_input_raises_value_and_os_errors(tmp_path):
    with pytest.raises(ValueError, match=r"^points must be an \(N, 3\) array of x, y, z, got shape \(3,\)$"):
        vantage.OccupancyMap.from_cloud(np.zeros(3))
    with pytest.raises(ValueError):
        vantage.OccupancyMap.from_cloud(np.array([[np.nan, 0.0, 0.0]]))
    with pytest.raises(ValueError):
        vantage.OccupancyMap(resolution=0.0)
    with pytest.raises(OSError, match="missing.ot"):
        vantage.OccupancyMap.load(str(tmp_path / "missing.ot"))
    (tmp_path / "junk.bt").write_text("not an octree\n")
    with pytest.raises(ValueError):
        vantage.OccupancyMap.load(str(tmp_path / "junk.bt"))
    with pytest.raises(OSError):
        vantage.read_point_cloud(str(tmp_path / "missing.pcd"))
