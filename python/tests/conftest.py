"""Shared fixtures of the Python package's tests: the repository, its fixture data and the
``vantage`` program of the same build (CTest passes their locations in the environment)."""

import os
import pathlib
import subprocess

import pytest

CATEGORIES = ("unit", "integration")


def pytest_configure(config):
    config.addinivalue_line("markers", "unit: fast, self-contained test (CTest label unit)")
    config.addinivalue_line("markers", "integration: runs the program or a mission (CTest label integration)")


def pytest_collection_modifyitems(config, items):
    # As the Catch2 tags: every test carries exactly one category.
    for item in items:
        found = [c for c in CATEGORIES if item.get_closest_marker(c)]
        if len(found) != 1:
            raise pytest.UsageError(f"{item.nodeid}: needs exactly one of the markers {CATEGORIES}, has {found}")


@pytest.fixture(scope="module")
def source_dir() -> pathlib.Path:
    env = os.environ.get("VANTAGE_SOURCE_DIR")
    return pathlib.Path(env) if env else pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def fixture_map(source_dir) -> pathlib.Path:
    """The real octree of tests/data (OctoMap's geb079 building scan, .bt)."""
    return source_dir / "tests" / "data" / "octree_bt" / "geb079.bt"


class Program:
    """The ``vantage`` program of this build."""

    def __init__(self, path: str):
        self.path = path

    def run(self, *args, cwd=None) -> subprocess.CompletedProcess:
        """Runs it and checks that it succeeded; returns the completed process (text output)."""
        result = subprocess.run([self.path, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        if result.returncode != 0:
            raise AssertionError(f"vantage {' '.join(map(str, args))} failed ({result.returncode}): {result.stderr}")
        return result

    def error(self, *args) -> str:
        """Runs it expecting the one-line report of bad input (status 2); returns the message after
        ``vantage: error: ``."""
        result = subprocess.run([self.path, *map(str, args)], capture_output=True, text=True)
        lines = result.stderr.splitlines()
        assert result.returncode == 2 and len(lines) == 1, (result.returncode, result.stderr)
        prefix = "vantage: error: "
        assert lines[0].startswith(prefix), lines[0]
        return lines[0][len(prefix):]


@pytest.fixture(scope="module")
def cli() -> Program:
    path = os.environ.get("VANTAGE_CLI")
    if not path:
        pytest.skip("VANTAGE_CLI is not set (the program is not built)")
    return Program(path)
