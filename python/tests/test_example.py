"""The notebook-style example runs and saves its figure."""

import subprocess
import sys

import pytest


def test_ostrich_example_saves_the_figure(repo, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "hip.png"
    r = subprocess.run([sys.executable, str(repo / "python/examples/ostrich_running_moment_arms.py"),
                        "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "153 frames, 34 muscles" in r.stdout
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
