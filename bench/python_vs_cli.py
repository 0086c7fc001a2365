#!/usr/bin/env python3
"""Python's Scorer against `vantage score` on the same map and candidates (default: the fixture map,
150 candidates, every default setting): checks that the scores are equal bit for bit, then times both
in the same run, interleaved, and reports medians and ratios.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_vs_cli.py [--repeat 7]

Three ratios, Python over the program:
  job      load the map, build the scene and score, in a running interpreter, against the whole
           `vantage score` process (which also starts, reads the candidates CSV and writes the output);
  process  the same in a fresh `python3` process (interpreter start and `import vantage` included);
  scoring  what N - 1 more candidates cost: `Scorer.score()` of N less that of one, against the program
           for N less the program for one (the binding's cost per candidate shows here; it copies
           nothing per ray).
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import vantage

ROOT = pathlib.Path(__file__).resolve().parents[1]


def candidates_in(octree, n, seed):
    x0, y0, z0, x1, y1, z1 = octree.known_bounds
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [rng.uniform(x0, x1, n), rng.uniform(y0, y1, n), rng.uniform(0.5, 2.0, n), rng.uniform(-np.pi, np.pi, n)]
    )


def write_csv(path, candidates):
    with open(path, "w") as f:
        f.write("x,y,z,yaw\n")
        f.writelines(",".join(repr(float(v)) for v in row) + "\n" for row in candidates)


def wall(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=str(ROOT / "build/release/cli/vantage"))
    parser.add_argument("--map", default=str(ROOT / "tests/data/octree_bt/geb079.bt"))
    parser.add_argument("--candidates", type=int, default=150)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    octree = vantage.OccupancyMap.load(args.map)
    cands = candidates_in(octree, args.candidates, args.seed)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="vantage-bench-"))
    write_csv(tmp / "c.csv", cands)
    write_csv(tmp / "one.csv", cands[:1])
    threads = ["--threads", str(args.threads)]
    cli_n = [args.cli, "score", "--map", args.map, "--candidates", str(tmp / "c.csv"), "--out", str(tmp / "s.csv"), *threads]
    cli_1 = [args.cli, "score", "--map", args.map, "--candidates", str(tmp / "one.csv"), "--out", str(tmp / "1.csv"), *threads]

    def python_job():
        scorer = vantage.Scorer(threads=args.threads)
        scorer.set_map(vantage.OccupancyMap.load(args.map))
        return scorer.score(cands)

    fresh = [sys.executable, "-c",
             "import sys, numpy as np, vantage\n"
             "c = np.loadtxt(sys.argv[1], delimiter=',', skiprows=1, ndmin=2)\n"
             "s = vantage.Scorer(threads=int(sys.argv[3])); s.set_map(vantage.OccupancyMap.load(sys.argv[2]))\n"
             "s.score(c)\n",
             str(tmp / "c.csv"), args.map, str(args.threads)]

    # Check the result before timing it.
    subprocess.run(cli_n, check=True)
    rows = np.loadtxt(tmp / "s.csv", delimiter=",", skiprows=1, ndmin=2)
    got = python_job()
    if got["gain"].tobytes() != rows[:, 5].tobytes() or not np.array_equal(got["rays"], rows[:, 7].astype(np.int64)):
        sys.exit("python_vs_cli: Python's scores differ from the program's")
    print(f"checked: {args.candidates} candidates x {got['rays'][0]} rays, scores equal bit for bit")

    scorer = vantage.Scorer(threads=args.threads)
    scorer.set_map(octree)
    times = {k: [] for k in ("cli_n", "cli_1", "py_job", "py_process", "py_score", "py_score_1")}
    for _ in range(args.repeat):  # interleaved, so that load on the machine hits all alike
        times["cli_n"].append(wall(lambda: subprocess.run(cli_n, check=True)))
        times["py_job"].append(wall(python_job))
        times["cli_1"].append(wall(lambda: subprocess.run(cli_1, check=True)))
        times["py_process"].append(wall(lambda: subprocess.run(fresh, check=True, env=dict(os.environ))))
        times["py_score"].append(wall(lambda: scorer.score(cands)))
        times["py_score_1"].append(wall(lambda: scorer.score(cands[:1])))
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"medians of {args.repeat} (wall, s): vantage score {med['cli_n']:.3f} (1 candidate: {med['cli_1']:.3f}), "
          f"Python job {med['py_job']:.3f}, Python process {med['py_process']:.3f}, "
          f"Scorer.score {med['py_score']:.3f} (1 candidate: {med['py_score_1']:.3f})")
    print(f"ratio job     (Python / program): {med['py_job'] / med['cli_n']:.3f}")
    print(f"ratio process (Python / program): {med['py_process'] / med['cli_n']:.3f}")
    print(f"ratio scoring (Python / program): "
          f"{(med['py_score'] - med['py_score_1']) / (med['cli_n'] - med['cli_1']):.3f}")


if __name__ == "__main__":
    main()
