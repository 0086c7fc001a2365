"""vantage.Scene and vantage.simulate: the metrics of ``vantage simulate``, the per-scan callback,
configuration as the program takes it, and its messages."""

import json
import sys

import pytest

import vantage

SCAN_KEYS = [
    "scan", "x", "y", "yaw", "coverage", "returns", "processed", "object_voxels", "surface_cells",
    "new_surface_cells", "candidates", "u_best", "gain",
    "position_cost", "traversal_cost", "next_x", "next_y", "next_yaw", "path_length", "transit", "goal_x",
    "goal_y", "rule_held", "spread", "stalled", "stall_view", "t_nbv", "t_planning", "outcome",
]


def untimed(metrics):
    """Everything but the measured times (the keys ending in _s), which differ from run to run."""
    return {k: v for k, v in metrics.items() if not k.endswith("_s")}


@pytest.mark.unit
def test_scenes():
    names = vantage.Scene.builtin_names()
    assert {"car", "house", "facade", "helicopter", "hall"} <= set(names)
    car = vantage.Scene.builtin("car")
    assert car.name == "car" and repr(car) == "<vantage.Scene 'car'>"
    x0, y0, z0, x1, y1, z1 = car.roi
    b = car.object_bounds
    assert x0 < b[0] < b[3] < x1 and y0 < b[1] < b[4] < y1 and z0 < b[2] < b[5] < z1
    x, y, _ = car.start_pose
    assert car.ground_height(x, y) == pytest.approx(0.0, abs=0.5)
    with pytest.raises(ValueError, match="car"):  # the message lists the known scenes
        vantage.Scene.builtin("no-such-scene")
    with pytest.raises(OSError):
        vantage.Scene.load("/no/such/scene.yaml")


@pytest.mark.integration
def test_metrics_and_scans_are_the_programs(cli, tmp_path):
    cli.run("simulate", "--scene", "car", "--max-scans", "2", "--seed", "3", "--quiet", "--out", tmp_path / "run")
    expected = json.loads((tmp_path / "run" / "metrics.json").read_text())
    header = (tmp_path / "run" / "scans.csv").read_text().splitlines()[0].split(",")

    scans = []
    metrics = vantage.simulate(vantage.Scene.builtin("car"), max_scans=2, seed=3, on_scan=scans.append)
    assert list(metrics) == list(expected)
    assert untimed(metrics) == untimed(expected)
    assert [s["scan"] for s in scans] == [1, 2]
    assert [s["coverage"] for s in scans] == expected["coverage_per_scan"]
    assert sorted(scans[0]) == sorted(SCAN_KEYS) and set(header) <= set(SCAN_KEYS)
    assert scans[0]["outcome"] == "goal" and scans[0]["candidates"] > 0
    assert scans[1]["outcome"] == "scan_budget" and scans[1]["candidates"] is None  # no decision after it


def denormals_work():
    tiny = sys.float_info.min  # the smallest normal double: half of it is a denormal
    return tiny / 2 > 0 and (tiny / 2) * 2 == tiny


@pytest.mark.integration
def test_the_callback_can_stop_the_mission_and_its_errors_are_raised():
    assert denormals_work()
    seen = []

    def first_only(scan):
        seen.append((scan["scan"], denormals_work()))
        return False

    metrics = vantage.simulate("car", max_scans=5, on_scan=first_only)
    assert seen == [(1, True)] and metrics["scans"] == 1 and metrics["terminated_by"] == "interrupted"
    assert denormals_work()  # the engine's flush-to-zero mode does not leak into Python

    def fail(scan):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        vantage.simulate("car", max_scans=5, on_scan=fail)


@pytest.mark.integration
def test_configuration_is_the_programs(cli, tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("ig:\n  model: paper\nlidar:\n  revolutions: 10\n")
    expected = cli.run("simulate", "--config", config, "--seed", "4", "--gain", "rse", "--print-config").stdout
    assert vantage.describe_config(config=config, seed=4, gain="rse") == expected
    # A mapping, nested or dotted, is the same as the file; the keywords beat the configuration.
    assert vantage.describe_config(config={"ig": {"model": "paper"}, "lidar.revolutions": 10}, seed=4,
                                   gain="rse") == expected
    assert vantage.describe_config(config={"mission.seed": 9}, seed=4, gain="rse",
                                   max_scans=40) == vantage.describe_config(gain="rse", seed=4)
    # Other keywords are configuration keys, applied after `config` and before the flags.
    assert vantage.describe_config(config=config, seed=4, **{"ig.gain": "rse"}) == expected
    assert vantage.describe_config(seed=4, gain="rse", **{"ig.gain": "uv", "ig.model": "paper",
                                                          "lidar.revolutions": 10}) == expected
    assert vantage.describe_config() == cli.run("simulate", "--print-config").stdout


BAD = [
    ({"seed": -1}, ["--seed", "-1"]),
    ({"max_scans": 0}, ["--max-scans", "0"]),
    ({"threads": 2000}, ["--threads", "2000"]),
    ({"gain": "xx"}, ["--gain", "xx"]),
    ({"planner": "astar"}, ["--planner", "astar"]),
    ({"config": "/no/such/config.yaml"}, ["--config", "/no/such/config.yaml"]),
]


@pytest.mark.integration
@pytest.mark.parametrize("keywords,flags", BAD, ids=[f[0] for _, f in BAD])
def test_errors_are_the_programs(cli, keywords, flags):
    expected = cli.error("simulate", "--scene", "car", *flags)
    error = OSError if "config" in keywords else ValueError
    with pytest.raises(error) as raised:
        vantage.simulate("car", **keywords)
    assert str(raised.value) == expected


@pytest.mark.unit
def test_bad_configuration_keys_raise():
    with pytest.raises(ValueError, match="no_such_key"):
        vantage.describe_config(config={"ig.no_such_key": 1})
    with pytest.raises(ValueError, match="^keywords: unknown configuration key 'max_scan'$"):
        vantage.describe_config(max_scan=3)  # a misspelt flag is an unknown key, not ignored
    with pytest.raises(ValueError, match="mission.max_scans"):
        vantage.describe_config(config={"mission": {"max_scans": "many"}})
    with pytest.raises(TypeError):
        vantage.simulate(3.5)
