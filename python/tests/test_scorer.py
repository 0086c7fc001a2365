"""vantage.Scorer: results equal to ``vantage score`` bit for bit, its defaults and its messages; the
array contract; the GIL released while it scores."""

import csv
import os
import re
import signal
import threading
import time

import numpy as np
import pytest

import vantage


def random_candidates(n, seed=7):
    """Candidates inside the fixture map (geb079: x -8..31, y -7.5..7.4, z -0.3..2.8 m)."""
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [
            rng.uniform(-5.0, 28.0, n),
            rng.uniform(-6.0, 6.0, n),
            rng.uniform(0.5, 2.0, n),
            rng.uniform(-np.pi, np.pi, n),
        ]
    )


def write_candidates(path, candidates):
    with open(path, "w") as f:
        f.write("x,y,z,yaw\n")
        for row in candidates:
            f.write(",".join(repr(float(v)) for v in row) + "\n")  # repr round-trips exactly


def read_scores(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {
        "x": np.array([float(r["x"]) for r in rows]),
        "yaw": np.array([float(r["yaw"]) for r in rows]),
        "gain": np.array([float(r["gain"]) for r in rows]),
        "gain_per_ray": np.array([float(r["gain_per_ray"]) for r in rows]),
        "rays": np.array([int(r["rays"]) for r in rows]),
    }


@pytest.fixture(scope="module")
def fixture_octree(fixture_map):
    return vantage.OccupancyMap.load(str(fixture_map))


# Each case: the Scorer's keywords and the same settings as `vantage score` flags.
CASES = [
    ({"step": 3.0}, ["--step", "3"]),
    (
        {"gain": "rse", "model": "paper", "unknown_band": (0.2, 0.8), "frontier_weight": (0.0, 0.0),
         "endpoint_information": True, "step": 4.0},
        ["--gain", "rse", "--model", "paper", "--unknown-band", "0.2,0.8", "--frontier-weight", "0,0",
         "--endpoint-information", "true", "--step", "4"],
    ),
    (
        {"incidence_weight": True, "frontier_weight": (1.0, 7.0), "step": 3.0},
        ["--incidence-weight", "true", "--frontier-weight", "1,7", "--step", "3"],
    ),
    (
        {"gain": "uv", "roi": (-2.0, -10.0, -1.0, 15.0, 5.0, 6.0), "max_range": 12.5, "min_visibility": 0.0,
         "step": 5.0, "threads": 1},
        ["--gain", "uv", "--roi", "-2,-10,-1,15,5,6", "--max-range", "12.5", "--min-visibility", "0", "--step", "5",
         "--threads", "1"],
    ),
]


@pytest.mark.integration
@pytest.mark.parametrize("keywords,flags", CASES, ids=["default-model", "paper-model", "incidence", "uv-roi"])
def test_score_equals_the_program_bit_for_bit(cli, fixture_map, fixture_octree, tmp_path, keywords, flags):
    candidates = random_candidates(150)
    write_candidates(tmp_path / "c.csv", candidates)
    cli.run("score", "--map", fixture_map, "--candidates", tmp_path / "c.csv", "--out", tmp_path / "s.csv", *flags)
    expected = read_scores(tmp_path / "s.csv")
    assert np.array_equal(expected["x"], candidates[:, 0]) and np.array_equal(expected["yaw"], candidates[:, 3])

    scorer = vantage.Scorer(**keywords)
    scorer.set_map(fixture_octree)
    got = scorer.score(candidates)
    assert got["gain"].tobytes() == expected["gain"].tobytes()
    assert got["gain_per_ray"].tobytes() == expected["gain_per_ray"].tobytes()
    assert np.array_equal(got["rays"], expected["rays"])
    assert np.count_nonzero(got["gain"]) > 10  # the comparison is not of zeros


@pytest.mark.integration
def test_defaults_are_the_programs(cli):
    help_text = cli.run("score", "--help").stdout
    options = vantage.Scorer().options

    def default(flag):
        match = re.search(r"^\s*" + re.escape(flag) + r" [A-Z]+=(\S+)", help_text, re.M)
        assert match, f"no default shown for {flag} in:\n{help_text}"
        return match.group(1)

    assert default("--gain") == options["gain"]
    assert default("--model") == options["model"]
    assert float(default("--step")) == options["step"]
    assert float(default("--max-range")) == options["max_range"]
    assert float(default("--min-visibility")) == options["min_visibility"]
    assert int(default("--threads")) == options["threads"]
    assert default("--endpoint-information") == str(options["endpoint_information"]).lower()
    assert default("--incidence-weight") == str(options["incidence_weight"]).lower()
    band = re.search(r"ig\.unknown_low/high; default ([^,]+),([^)]+)\)", help_text)
    assert (float(band.group(1)), float(band.group(2))) == options["unknown_band"]
    weight = re.search(r"ig\.frontier_weight; default ([^,]+),([^;]+);", help_text)
    assert (float(weight.group(1)), float(weight.group(2))) == options["frontier_weight"]
    assert options["roi"] is None


# Each case: bad Scorer keywords and the same bad flag of `vantage score`.
BAD = [
    ({"gain": "xx"}, ["--gain", "xx"]),
    ({"model": "opaque"}, ["--model", "opaque"]),
    ({"step": 0.0}, ["--step", "0"]),
    ({"step": float("nan")}, ["--step", "nan"]),
    ({"max_range": -1.0}, ["--max-range", "-1"]),
    ({"min_visibility": 2.0}, ["--min-visibility", "2"]),
    ({"threads": -1}, ["--threads", "-1"]),
    ({"threads": 5000}, ["--threads", "5000"]),
    ({"roi": (0, 0, 0, 1, 1, -1)}, ["--roi", "0,0,0,1,1,-1"]),
    ({"roi": (0, 0, 0, 0.1, 1, -0.5)}, ["--roi", "0,0,0,0.1,1,-0.5"]),
    ({"unknown_band": (0.6, 0.4)}, ["--unknown-band", "0.6,0.4"]),
    ({"frontier_weight": (5.0, 2.0)}, ["--frontier-weight", "5,2"]),
]


@pytest.mark.integration
@pytest.mark.parametrize("keywords,flags", BAD, ids=[f[0] + " " + f[1] for _, f in BAD])
def test_errors_are_the_programs(cli, fixture_map, tmp_path, keywords, flags):
    write_candidates(tmp_path / "c.csv", random_candidates(2))
    expected = cli.error("score", "--map", fixture_map, "--candidates", tmp_path / "c.csv", *flags)
    with pytest.raises(ValueError) as raised:
        vantage.Scorer(**keywords)
    assert str(raised.value) == expected


@pytest.mark.integration
def test_missing_map_is_the_programs_oserror(cli, tmp_path):
    write_candidates(tmp_path / "c.csv", random_candidates(2))
    missing = tmp_path / "missing.bt"
    expected = cli.error("score", "--map", missing, "--candidates", tmp_path / "c.csv")
    with pytest.raises(OSError) as raised:
        vantage.OccupancyMap.load(str(missing))
    assert str(raised.value) == expected


@pytest.mark.unit
def test_options_are_the_documented_defaults():
    assert vantage.Scorer().options == {
        "gain": "oa",
        "model": "transparent",
        "unknown_band": (0.45, 0.55),
        "frontier_weight": (1.0, 10.0),
        "endpoint_information": False,
        "incidence_weight": False,
        "roi": None,
        "step": 1.0,
        "max_range": 20.0,
        "min_visibility": 1e-4,
        "threads": 0,
    }
    s = vantage.Scorer(gain="rse", roi=[0, 1, 2, 3, 4, 5], frontier_weight=(0, 0))
    assert s.options["gain"] == "rse"
    assert s.options["roi"] == (0.0, 1.0, 2.0, 3.0, 4.0, 5.0)
    assert s.options["frontier_weight"] == (0.0, 0.0)


@pytest.mark.unit
def test_score_returns_one_entry_per_candidate_in_input_order(fixture_octree):
    scorer = vantage.Scorer(step=6.0)
    assert scorer.roi is None
    scorer.set_map(fixture_octree)
    assert scorer.roi is not None
    candidates = random_candidates(12)
    out = scorer.score(candidates)
    assert sorted(out) == ["gain", "gain_per_ray", "rays"]
    assert out["gain"].dtype == np.float64 and out["gain_per_ray"].dtype == np.float64
    assert out["rays"].dtype == np.int64
    assert all(a.shape == (12,) for a in out.values())
    assert np.all(out["rays"] == 60 * 18)  # 6° step: 360/6 azimuths x 110/6 elevations
    np.testing.assert_allclose(out["gain_per_ray"], out["gain"] / out["rays"], rtol=1e-15)
    # Input order: scoring the candidates reversed reverses the results.
    back = scorer.score(candidates[::-1])
    assert np.array_equal(back["gain"], out["gain"][::-1])
    # float32, lists and non-contiguous arrays are converted; an empty batch gives empty arrays.
    assert np.array_equal(scorer.score(candidates.tolist())["gain"], out["gain"])
    wide = np.zeros((12, 8))
    wide[:, ::2] = candidates
    assert np.array_equal(scorer.score(wide[:, ::2])["gain"], out["gain"])
    empty = scorer.score(np.zeros((0, 4)))
    assert all(a.shape == (0,) for a in empty.values())


@pytest.mark.unit
def test_results_do_not_depend_on_threads_or_on_the_map_after_set_map(fixture_map):
    octree = vantage.OccupancyMap.load(str(fixture_map))
    candidates = random_candidates(20, seed=3)
    results = []
    for threads in (1, 2):
        scorer = vantage.Scorer(step=4.0, threads=threads)
        scorer.set_map(octree)
        results.append(scorer.score(candidates)["gain"])
    assert results[0].tobytes() == results[1].tobytes()
    # The scorer keeps its own copy: changing the map afterwards changes nothing until set_map.
    octree.insert_sweep(np.array([[5.0, 2.0, 1.0]]), (0.0, 0.0, 1.0))
    assert scorer.score(candidates)["gain"].tobytes() == results[1].tobytes()


@pytest.mark.unit
def test_bad_candidates_and_misuse_raise(fixture_octree):
    scorer = vantage.Scorer(step=10.0)
    with pytest.raises(RuntimeError, match="before setMap"):
        scorer.score(np.zeros((1, 4)))
    scorer.set_map(fixture_octree)
    with pytest.raises(ValueError, match=r"^candidates must be an \(N, 4\) array of x, y, z, yaw, got shape \(4,\)$"):
        scorer.score(np.zeros(4))
    with pytest.raises(ValueError, match=r"got shape \(2, 3\)$"):
        scorer.score(np.zeros((2, 3)))
    with pytest.raises(TypeError):
        scorer.score([["a", "b", "c", "d"]])  # not numbers
    bad = np.zeros((3, 4))
    bad[1, 3] = np.nan
    with pytest.raises(ValueError, match="^candidate 1 has a non-finite origin or yaw$"):
        scorer.score(bad)
    with pytest.raises(TypeError):
        vantage.Scorer(roi=(0, 0, 0))  # six numbers
    with pytest.raises(TypeError):
        vantage.Scorer(3.0)  # keywords only


@pytest.mark.unit
def test_progress_is_reported_and_may_stop_the_scoring(fixture_octree):
    scorer = vantage.Scorer(step=10.0)
    scorer.set_map(fixture_octree)
    candidates = random_candidates(20)
    calls = []
    with_progress = scorer.score(candidates, progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (20, 20) and [d for d, _ in calls] == sorted(d for d, _ in calls)
    assert with_progress["gain"].tobytes() == scorer.score(candidates)["gain"].tobytes()

    def stop(done, total):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        scorer.score(candidates, progress=stop)


@pytest.mark.unit
def test_ctrl_c_ends_the_scoring(fixture_octree):
    scorer = vantage.Scorer()
    scorer.set_map(fixture_octree)
    # The bound is relative to this machine's speed now: a tenth of the work, uninterrupted. Python
    # would raise KeyboardInterrupt after an uninterruptible call too, so only the time tells.
    start = time.perf_counter()
    scorer.score(random_candidates(40))
    tenth = time.perf_counter() - start
    candidates = random_candidates(400)  # some 10 s of work on two cores
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        scorer.score(candidates)
    elapsed = time.perf_counter() - start
    timer.join()
    assert elapsed < 0.3 + 5.0 * tenth, (elapsed, tenth)  # well before the whole call's 10 tenths


@pytest.mark.unit
def test_score_releases_the_gil(fixture_octree):
    scorer = vantage.Scorer(step=1.5)
    scorer.set_map(fixture_octree)
    candidates = random_candidates(120)  # long enough that one late wake-up of this thread is small beside it
    worker = threading.Thread(target=scorer.score, args=(candidates,))
    start = last = time.perf_counter()
    longest = 0.0
    worker.start()
    while worker.is_alive():  # this loop needs the GIL: it would stall for the whole call if score() kept it
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    elapsed = time.perf_counter() - start
    assert elapsed > 0.2, "too little work to tell"
    assert longest < 0.5 * elapsed, (longest, elapsed)


@pytest.mark.unit
def test_score_may_run_in_several_threads_at_once(fixture_octree):
    scorer = vantage.Scorer(step=3.0)
    scorer.set_map(fixture_octree)
    candidates = random_candidates(40)
    expected = scorer.score(candidates)["gain"]
    results = {}

    def work(i):
        results[i] = scorer.score(candidates)["gain"]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    scorer.set_map(fixture_octree)  # waits for the scoring in progress instead of racing it
    for t in threads:
        t.join()
    assert all(results[i].tobytes() == expected.tobytes() for i in range(3))
    assert scorer.score(candidates)["gain"].tobytes() == expected.tobytes()
