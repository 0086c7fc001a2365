"""The README's Python example works as written: extracted from its Python section and run from the
repository root, as the README says."""

import os
import re
import subprocess
import sys

import pytest


def python_example(readme: str) -> str:
    section = readme.split("\n## Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "the README's Python section has no python block"
    return blocks[0]


@pytest.mark.integration
def test_the_readme_example_runs_as_written(source_dir):
    code = python_example((source_dir / "README.md").read_text())
    assert len(code.strip().splitlines()) <= 10
    result = subprocess.run([sys.executable, "-c", code], cwd=source_dir, capture_output=True, text=True,
                            env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    assert re.fullmatch(r"best of 8: x = -?\d+ m, gain \d+\.\d over 9900 rays\n", result.stdout), result.stdout
