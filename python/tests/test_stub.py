"""The type stub python/paleomech/_native.pyi matches the installed extension: mypy's stubtest
compares every name, signature and property of the runtime module with the stub."""

import importlib.util
import subprocess
import sys

import pytest


def test_stub_matches_the_extension():
    if importlib.util.find_spec("mypy") is None:
        pytest.skip("mypy is not installed (pip install 'paleomech[test]')")
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "paleomech._native"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_every_public_name_is_in_the_stub():
    import paleomech._native as native
    from pathlib import Path

    stub = (Path(native.__file__).parent / "_native.pyi").read_text()
    for name in dir(native):
        if not name.startswith("_") or name == "__version__":
            assert name in stub, f"{name} is missing from _native.pyi"
