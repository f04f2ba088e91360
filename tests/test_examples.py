"""Every script in examples/ runs and writes what it says."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLES = sorted((pathlib.Path(__file__).parent.parent / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(script, tmp_path):
    res = subprocess.run(
        [sys.executable, str(script)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=240,
        env={"MPLBACKEND": "Agg", **_env()},
    )
    assert res.returncode == 0, res.stderr[-2000:]
    for line in res.stdout.splitlines():
        if line.startswith("wrote "):
            for name in line[6:].split(","):
                assert (tmp_path / name.strip()).stat().st_size > 0


def _env():
    import os

    return {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
