"""Shared fixtures of the pytest suite, which runs against the installed wheel (`.ci/run` builds
it with maturin and installs it into a fresh virtual environment).

The parity tests compare with the `paleomech` command: its path is $PALEOMECH_BIN, else
$CARGO_TARGET_DIR/debug/paleomech, else target/debug/paleomech in the repository. Without it
those tests skip with a message, except under CI=true, where a missing binary fails.
"""

import os
import pathlib
import shutil

import pytest

REPO = pathlib.Path(os.environ.get("PALEOMECH_REPO", pathlib.Path(__file__).resolve().parents[2]))


def _binary():
    candidates = []
    if os.environ.get("PALEOMECH_BIN"):
        candidates.append(pathlib.Path(os.environ["PALEOMECH_BIN"]))
    if os.environ.get("CARGO_TARGET_DIR"):
        candidates.append(pathlib.Path(os.environ["CARGO_TARGET_DIR"]) / "debug" / "paleomech")
    candidates.append(REPO / "target" / "debug" / "paleomech")
    found = shutil.which("paleomech")
    if found:
        candidates.append(pathlib.Path(found))
    return next((c for c in candidates if c.is_file()), None)


@pytest.fixture(scope="session")
def repo():
    """The repository root (scenes and test data)."""
    return REPO


@pytest.fixture(scope="session")
def paleomech_bin():
    """The `paleomech` command built from the same sources as the wheel."""
    b = _binary()
    if b is None:
        msg = (
            "the paleomech command was not found (set PALEOMECH_BIN or build it with "
            "`cargo build`); the parity tests need it"
        )
        if os.environ.get("CI") == "true":
            pytest.fail(msg)
        pytest.skip(msg)
    return b


@pytest.fixture(scope="session")
def ostrich(repo):
    import paleomech

    return paleomech.Model.from_osim(repo / "scenes/ostrich/model/Rankin2016_Ostrich.osim")
